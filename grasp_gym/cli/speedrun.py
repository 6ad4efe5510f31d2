"""The body of scripts/speedrun.py: train one task alone with an evaluation on fixed episodes every few seconds of
training, time the start-up's phases and the thresholds, write the result JSON (or print the table of results)."""

from __future__ import annotations

import datetime
import json
import os

from grasp_gym.cli import apply_args, configs_for, run_command


def evaluation_config(args):
    """The env config the evaluations run on: the task's play env config with the same --set overrides, then the
    evaluation settings on top of them (the step not compiled, domain randomization from its full ranges while
    training may ramp it, no pre-grasp starts while training may have them), one world per episode."""
    import grasp_gym.envs  # noqa: F401  (registers the tasks)
    from grasp_gym.config.play_variant import PLAY_NUM_ENVS, evaluation_settings
    from grasp_gym.registry import task_registry

    eval_cfg = task_registry.get_cfgs(args.task, play=True)[0]
    apply_args(args, eval_cfg, task_registry.get_cfgs(args.task)[1])
    evaluation_settings(eval_cfg)
    eval_cfg.env.num_envs = min(args.eval_episodes, PLAY_NUM_ENVS)
    return eval_cfg


def speedrun(args, start: float) -> dict:
    """Build, warm up, train with evaluations, evaluate the final policy, the clock running from start (the
    script's first line); returns the result dict."""
    import torch

    from grasp_gym.lab.speedrun import Clock, evaluate_fixed, train_with_evaluations, warm_up_env

    clock = Clock(start, args.sim_device)
    clock.lap("import_torch", sync=False)
    import grasp_gym.envs  # noqa: F401  (registers the tasks)
    from grasp_gym.lab.card import card_name, card_slug
    from grasp_gym.paths import log_root, refuse_existing
    from grasp_gym.registry import task_registry
    from grasp_gym.seeding import set_seed

    clock.lap("import_sim_rl", sync=False)  # warp, mujoco_warp, rsl-rl, tensordict and the tasks
    clock.lap("cuda_init")  # the first device sync creates the CUDA context (nothing on the CPU)
    card = card_name(args.sim_device)
    env_cfg, train_cfg = configs_for(args)
    out_dir = args.out or os.path.join(log_root(), "speedrun")
    weights = "" if args.weights_seed is None else f"_weights{args.weights_seed}"
    name = f"{datetime.date.today().isoformat()}_{card_slug(card)}_{args.task}_seed{train_cfg.seed}{weights}.json"
    path = os.path.join(out_dir, name)
    # the policy stays under the log root even when --out is a tracked folder (benchmarks/): no .pt is published.
    # Its name is the run's own (time and process), so a run of the same day, task and seed with another --out, or
    # several at once, never replaces another run's policy
    stamp = f"{datetime.datetime.now():%H%M%S}_pid{os.getpid()}"
    checkpoint = os.path.join(log_root(), "speedrun", f"{os.path.basename(path)[: -len('.json')]}_{stamp}.pt")
    refuse_existing([path], args.force)
    metric = f"{args.metric}_rate"
    eval_cfg = evaluation_config(args)
    train_cfg.seed = set_seed(train_cfg.seed)
    clock.lap("configs")
    env = task_registry.make_env(args.task, env_cfg, args.sim_device)
    clock.lap("env_build")
    if args.weights_seed is not None:
        if not str(args.rl_device).startswith("cuda"):
            raise ValueError(
                "--weights_seed needs CUDA: on the CPU one generator draws the weights and the env's noise"
            )
        torch.default_generator.manual_seed(args.weights_seed)  # the models are built on the CPU, then moved
    runner = task_registry.make_runner(env, train_cfg, None, args.rl_device, task=args.task)
    clock.lap("runner_build")
    warm_up_env(env)
    clock.lap("env_warm_up")
    obs = env.get_observations().to(args.rl_device)
    if hasattr(runner.alg, "prepare_act"):  # GraphedPPO: also records the act graph (cuda_graph_act)
        runner.alg.prepare_act(obs)
    else:
        with torch.inference_mode():
            runner.alg.act(obs)
    clock.lap("policy_warm_up")
    if hasattr(runner.alg, "prepare_update"):  # GraphedPPO: the update's compile and graph recording
        runner.alg.prepare_update()
    clock.lap("update_warm_up")
    startup = sum(clock.phases.values())  # the phases so far, from the script's first line
    with torch.random.fork_rng(devices=[env.device] if env.device.type == "cuda" else []):
        eval_env = task_registry.make_env(args.task, eval_cfg, args.sim_device)  # its resets leave training's draws
    clock.lap("eval_env_build")  # the harness: not part of the start-up
    run = train_with_evaluations(
        runner,
        eval_env,
        clock,
        metric,
        args.chunk,
        args.max_train_s,
        train_cfg.runner.max_iterations,
        args.eval_episodes,
        args.eval_seed,
        startup,
        stop_at_last_threshold=not args.keep_training,
        best_path=checkpoint[: -len(".pt")] + "_best.pt" if args.save_best else None,
        deadline_s=args.deadline_s,
    )
    final = evaluate_fixed(eval_env, runner, args.eval_episodes, args.eval_seed)
    steps = run["iterations"] * env.num_envs * train_cfg.runner.num_steps_per_env
    result = {
        "task": args.task,
        "seed": train_cfg.seed,
        "weights_seed": args.weights_seed,
        "card": card,
        "device": args.sim_device,
        "metric": metric,
        "num_envs": env.num_envs,
        "overrides": args.overrides,
        "phases_s": clock.phases,
        "startup_s": startup,
        "env_steps_per_s": steps / run["train_s"] if run["train_s"] else 0.0,  # 0: the deadline came first
        "deadline_s": args.deadline_s,
        **run,
        "final": final,
        "torch": torch.__version__,
        # the training diagnostics every diagnostics_interval iterations (docs/diagnostics.md)
        "diagnostics": runner.logger.diagnostics_history,
        "early_warning": runner.logger.early_warning,  # the dead-start verdict at iteration 100 (None before)
    }
    os.makedirs(os.path.dirname(checkpoint), exist_ok=True)
    os.makedirs(out_dir, exist_ok=True)
    runner.save(checkpoint)
    result["checkpoint"] = checkpoint
    with open(path, "w") as f:
        json.dump(result, f, indent=1)
    print(f"[speedrun] wrote {path}")
    return result


def speedrun_or_summary(args, start: float) -> str:
    """The Markdown table of --summarize's results, or of a speedrun timed from start."""
    from grasp_gym.lab.speedrun import markdown_table

    if args.summarize:
        results = []
        for name in args.summarize:
            with open(name) as f:
                results.append(json.load(f))
        return markdown_table(results)
    bad_deadline = args.deadline_s is not None and args.deadline_s <= 0
    if args.chunk < 1 or args.eval_episodes < 1 or args.max_train_s <= 0 or bad_deadline:
        raise ValueError("--chunk, --eval_episodes, --max_train_s and --deadline_s must be positive")
    flags = ("resume", "load_run", "checkpoint", "checkpoint_path")
    loading = [flag for flag in flags if getattr(args, flag) is not None and getattr(args, flag) is not False]
    if loading:  # otherwise --checkpoint_path alone would be ignored and the run timed from scratch in silence
        raise ValueError(
            f"speedrun.py times a training from scratch: --{', --'.join(loading)} belong to train.py "
            "(resume there, then evaluate with play.py)"
        )
    return markdown_table([speedrun(args, start)])


def run_speedrun(args, start: float) -> int:
    """Print speedrun_or_summary's table; one-line errors for bad input (exit 2); returns the exit code."""
    return run_command(lambda args: print(speedrun_or_summary(args, start), end=""), args)
