"""The body of scripts/play.py: load a checkpoint into the task's play variant, then export, evaluate (the success
table and its JSON, optionally every checkpoint of the run), trace the grasp geometry and film, as the flags ask."""

from __future__ import annotations

import json
import os
import sys

from grasp_gym.cli import checkpoint_to_load, configs_for, run_command
from grasp_gym.eval.export import parse_formats
from grasp_gym.eval.video import select_gl_backend
from grasp_gym.paths import outputs_beside, refuse_existing

PLAY_EPISODES = 1000  # episodes evaluated on a GPU; on the CPU one per env (env.cpu_num_envs), under a minute


def planned_outputs(args, out_dir: str, stem: str, episodes: int, formats: list) -> dict:
    """kind -> path of every file or folder this call will write; FileExistsError for one that exists (no --force)."""
    outputs = {}
    if not args.no_eval:
        outputs["eval"] = os.path.join(out_dir, f"eval_{stem}_{episodes}ep.json")
    if args.curve:
        outputs["curve"] = os.path.join(out_dir, f"eval_curve_{stem}_{episodes}ep.json")
    if args.geometry:
        outputs["geometry"] = os.path.join(out_dir, f"geometry_{stem}.json")
    if args.video:
        outputs["video"] = os.path.join(out_dir, f"play_{stem}.mp4")
    if formats:
        outputs["export"] = os.path.join(out_dir, "exported", stem)
    refuse_existing(outputs.values(), args.force)
    return outputs


def _write_json(path: str, data: dict) -> None:
    """Write data as JSON via a temporary file, so a failed write leaves the old file whole."""
    partial = path + ".partial"
    try:
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(partial, "w") as f:
            json.dump(data, f, indent=2)
        os.replace(partial, path)
    except OSError as err:
        if os.path.exists(partial):
            os.remove(partial)
        raise type(err)(f"cannot write {path}: {err.strerror or err}") from None


def play_configs(args) -> tuple:
    """(env_cfg, train_cfg) that play evaluates with: the task's play variant, the command line on top, then the
    evaluation settings again, as every evaluation has them (a policy is measured from the task's own start)."""
    from grasp_gym.config.play_variant import evaluation_settings

    env_cfg, train_cfg = configs_for(args, play=True)
    pre_grasp = getattr(env_cfg.init_state, "pre_grasp", None)
    if pre_grasp is not None and pre_grasp.share > 0:
        print("[play] init_state.pre_grasp.share is a training aid: play evaluates from the task's own start")
    evaluation_settings(env_cfg)
    return env_cfg, train_cfg


def evaluate_curve(env, runner, final_path: str, args, progress: bool) -> list:
    """Evaluate each model_<it>.pt of the run before final_path (args.episodes each), oldest first.

    Success vs training progress of the deterministic policy; the final checkpoint is evaluated by play() after
    this and appended. The runner is left holding the final checkpoint."""
    from grasp_gym.eval.evaluation import evaluate_policy
    from grasp_gym.rl.checkpoints import model_iterations

    run_dir = os.path.dirname(final_path)
    models = model_iterations(run_dir)
    final_it = next((it for it, name in models.items() if name == os.path.basename(final_path)), None)
    if final_it is None:
        raise ValueError(f"--curve needs a model_<it>.pt of a run folder, got {final_path}")
    curve = []
    for it in sorted(i for i in models if i < final_it):
        runner.load(os.path.join(run_dir, models[it]), map_location=str(args.rl_device))
        result = evaluate_policy(env, runner.get_inference_policy(device=env.device), args.episodes, progress=progress)
        curve.append({"iteration": it, **result})
        print(f"[play] {models[it]}: grasp {100 * result.get('grasp_rate', 0.0):.1f} %")
    runner.load(final_path, map_location=str(args.rl_device))
    return curve


def play(args) -> dict | None:
    """Load the checkpoint, export / evaluate / film as asked; returns the evaluation result (None with --no_eval)."""
    formats = parse_formats(args.export) if args.export is not None else []  # bad format: fail before any work
    if args.no_eval and args.curve:
        raise ValueError("--curve evaluates every checkpoint: it cannot go with --no_eval")
    progress = not args.no_progress
    backend = select_gl_backend() if args.video else None  # before anything imports mujoco
    from grasp_gym.eval.evaluation import evaluate_policy, format_table
    from grasp_gym.eval.export import export_policy
    from grasp_gym.eval.video import make_renderer, record_video
    from grasp_gym.registry import task_registry
    from grasp_gym.seeding import set_seed

    episodes_given, num_envs_given = args.episodes is not None, args.num_envs is not None
    env_cfg, train_cfg = play_configs(args)
    path = checkpoint_to_load(args, train_cfg)
    stem = os.path.splitext(os.path.basename(path))[0] + (f"_{args.quantize}" if args.quantize else "")
    on_cpu = str(args.sim_device).startswith("cpu")
    if not episodes_given:  # one episode per env on the CPU (under a minute), else PLAY_EPISODES
        args.episodes = env_cfg.env.num_envs if on_cpu else PLAY_EPISODES
    outputs = planned_outputs(args, outputs_beside(path, args.out), stem, args.episodes, formats)
    if num_envs_given and env_cfg.env.num_envs > args.episodes:
        print(f"[play] --num_envs {env_cfg.env.num_envs} > --episodes {args.episodes}: using {args.episodes} envs")
    env_cfg.env.num_envs = min(env_cfg.env.num_envs, args.episodes)
    set_seed(train_cfg.seed)  # the same episodes at every call
    env = task_registry.make_env(args.task, env_cfg, args.sim_device, args.headless)
    if args.video:
        if args.video_envs > env.num_envs:
            raise ValueError(f"--video_envs {args.video_envs} > the {env.num_envs} envs of this run")
        make_renderer(env, range(args.video_envs)).close()  # camera, size and GL fail now, not after the evaluation
    train_cfg.runner.resume = False  # play loads the checkpoint itself, into a runner that writes nothing
    runner = task_registry.make_runner(env, train_cfg, None, args.rl_device, task=args.task)
    print(f"[play] {args.task}: loading {path}")
    runner.load(path, map_location=str(args.rl_device))
    if args.quantize:
        from grasp_gym.modules.quantize import quantize_

        report = quantize_(runner.alg.get_policy(), bits=8)
        print(
            f"[play] {args.quantize} weights: "
            + ", ".join(
                f"{name} scale {r['scale']:.3g} (largest change {r['max_weight_error']:.2g})"
                for name, r in report.items()
                if name != "bits"
            )
        )
    policy = runner.get_inference_policy(device=env.device)

    if formats:
        options = {"nir": {"readout_node": args.nir_readout, "weight_bits": 8 if args.quantize else None}}
        for name, written in export_policy(runner, outputs["export"], formats, options).items():
            print(f"[play] exported {name}: {written}")

    result = None
    if not args.no_eval:
        rounds = -(-args.episodes // env.num_envs)
        why = "" if episodes_given or not on_cpu else " (the CPU default: one episode per env; --episodes to change)"
        print(
            f"[play] evaluating {args.episodes} episodes{why} on {env.num_envs} envs ({env.device}), up to "
            f"{rounds} episode(s) per env of {env.max_episode_length} decisions"
        )
        curve = evaluate_curve(env, runner, path, args, progress) if args.curve else None
        result = evaluate_policy(env, policy, args.episodes, progress=progress)
        result.update(
            {
                "task": args.task,
                "checkpoint": path,
                "iteration": runner.current_learning_iteration,
                "device": str(env.device),
            }
        )
        print(format_table(result))
        _write_json(outputs["eval"], result)
        print(f"[play] wrote {outputs['eval']}")
        if curve is not None:
            _write_json(
                outputs["curve"], {"task": args.task, "episodes_per_point": args.episodes, "points": curve + [result]}
            )
            print(f"[play] wrote {outputs['curve']}")

    if args.geometry:
        from grasp_gym.envs.franka.geometry_trace import format_trace, trace_geometry

        trace = trace_geometry(env, policy)
        trace.update({"task": args.task, "checkpoint": path, "device": str(env.device)})
        print(format_trace(trace))
        _write_json(outputs["geometry"], trace)
        print(f"[play] wrote {outputs['geometry']}")

    if args.video:
        os.makedirs(os.path.dirname(outputs["video"]), exist_ok=True)
        info = record_video(
            env, policy, outputs["video"], env_ids=range(args.video_envs), num_steps=args.video_steps, progress=progress
        )
        print(
            f"[play] wrote {outputs['video']}: {info['frames']} frames at {info['fps']:g} fps of env(s) "
            f"{info['envs']}, camera '{info['camera']}', MUJOCO_GL={backend}"
        )
    return result


def run_play(args) -> int:
    """play(args) with one-line errors for bad input (exit 2), 130 on Ctrl-C; returns the exit code."""
    try:
        return run_command(play, args, also=(RuntimeError,))
    except KeyboardInterrupt:
        print("\n[play] interrupted", file=sys.stderr)
        return 130
