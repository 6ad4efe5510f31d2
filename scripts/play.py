"""Evaluate a trained policy: success table with Wilson 95 % intervals, a JSON per evaluation, optional MP4 and exports.

    python scripts/play.py --task=franka_grasp_snn [--load_run RUN] [--checkpoint IT] [--episodes N]
    python scripts/play.py --task=franka_grasp_snn --checkpoint_path pretrained/franka_grasp_snn/model.pt
        [--num_envs N] [--video [--video_envs 1] [--video_steps N]] [--export [jit,onnx,nir]] [--geometry]
        [--no_eval] [--out DIR] [--force] [--set env.x=...]
    python scripts/play.py --task=franka_grasp_snn --load_run RUN --curve   # every checkpoint of the run

Runs are looked up in $GRASP_GYM_LOG_DIR/<experiment_name>/ (default: the repo's logs/): the run whose last
checkpoint is newest and its highest checkpoint, unless named. The env is the task's play variant
(grasp_gym/config/play_variant.py: 1000 worlds on a GPU, the step not compiled, domain randomization from its full
ranges), the command line on top. The policy acts deterministically (the actor's mean action). Without --headless
a window shows env 0 (--viewer_env N) at real time: Space pauses, Right steps, F runs fast. Outputs go beside the
checkpoint (a checkpoint in a tracked folder of the repo, such as pretrained/: under logs/play/ instead), or into
--out; a file that exists is replaced only with --force.
"""

import json
import os
import sys

from grasp_gym import cli
from grasp_gym.eval.export import DEFAULT_FORMATS, parse_formats
from grasp_gym.eval.video import select_gl_backend
from grasp_gym.paths import outputs_beside, refuse_existing

PLAY_EPISODES = 1000  # episodes evaluated on a GPU; on the CPU one per env (env.cpu_num_envs), under a minute

PLAY_PARAMETERS = [
    {
        "name": "--episodes",
        "type": cli.positive_int,
        "default": None,
        "help": f"episodes to evaluate (default {PLAY_EPISODES} on a GPU, one per env on the CPU)",
    },
    {
        "name": "--no_eval",
        "action": "store_true",
        "default": False,
        "help": "skip the evaluation (e.g. only --export or --video)",
    },
    {"name": "--video", "action": "store_true", "default": False, "help": "write an MP4 of the policy"},
    {"name": "--video_envs", "type": cli.positive_int, "default": 1, "help": "worlds shown in the video, tiled"},
    {
        "name": "--video_steps",
        "type": cli.positive_int,
        "default": None,
        "help": "decisions filmed (default 1 episode)",
    },
    {
        "name": "--export",
        "nargs": "?",
        "const": DEFAULT_FORMATS,
        "default": None,
        "metavar": "FORMATS",
        "help": f"export the actor into exported/<checkpoint>/ (comma list, default {DEFAULT_FORMATS})",
    },
    {
        "name": "--nir_readout",
        "choices": ["li", "lif"],
        "default": "li",
        "help": "--export nir: the readout as NIR's LI, or as a LIF that never spikes (targets without LI)",
    },
    {
        "name": "--quantize",
        "choices": ["int8"],
        "default": None,
        "help": "play and export the actor with per-layer symmetric int8 weights (outputs named <checkpoint>_int8)",
    },
    {"name": "--no_progress", "action": "store_true", "default": False, "help": "no progress bars"},
    {
        "name": "--curve",
        "action": "store_true",
        "default": False,
        "help": "evaluate every checkpoint of the run up to the chosen one (oldest first) too",
    },
    {
        "name": "--geometry",
        "action": "store_true",
        "default": False,
        "help": "trace one episode's grasp geometry (mean over envs per decision)",
    },
    {
        "name": "--out",
        "type": str,
        "default": None,
        "metavar": "DIR",
        "help": "folder for every output (default: beside the checkpoint, or logs/play/ for a tracked one)",
    },
    {"name": "--force", "action": "store_true", "default": False, "help": "replace outputs that exist"},
]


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
    env_cfg, train_cfg = cli.configs_for(args, play=True)  # the task's play variant, the command line on top
    path = cli.checkpoint_to_load(args, train_cfg)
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


def main(argv=None) -> int:
    """Entry point with one-line errors for bad input."""
    args = cli.parse_args(PLAY_PARAMETERS, argv)
    try:
        play(args)
    except (ValueError, KeyError, FileNotFoundError, OSError, RuntimeError) as err:
        message = err.args[0] if isinstance(err, KeyError) and err.args else err
        print(f"error: {message}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("\n[play] interrupted", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
