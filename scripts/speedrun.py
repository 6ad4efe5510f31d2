"""Seconds to a grasping policy: train one task alone, evaluate it every few seconds of training on 1000 fixed
deterministic episodes (untimed), and report the time to 50 / 90 / 95 % success.

    python scripts/speedrun.py --task=franka_grasp_snn --seed 1 [--max_train_s 120] [--chunk 5] [--keep_training]
                               [--save_best]   # also keep the best evaluated policy, not only the final one
    python scripts/speedrun.py --summarize RESULT.json [...]      # the Markdown table of several runs

Writes <date>_<card>_<task>_seed<seed>.json under $GRASP_GYM_LOG_DIR/speedrun/ (or --out; an existing one is replaced
only with --force): the start-up phases (imports of torch, then of warp / mujoco_warp / rsl-rl and the tasks, CUDA
context, configs, env build = warp compile or cache load and physics graph capture, runner build = models, env warm-up
= the step's torch.compile and CUDA-graph recording, policy warm-up = the actor's compile, update warm-up = the
update's compile and CUDA-graph recording, which the first training iteration paid before), every evaluation point,
the time to each threshold in seconds of training and from process start (start-up + training, evaluations excluded),
and the final policy's success.
"""

import time

START = time.perf_counter()  # the clock starts before the heavy imports

import datetime  # noqa: E402
import json  # noqa: E402
import os  # noqa: E402
import sys  # noqa: E402

SPEEDRUN_FLAGS = [
    {
        "name": "--max_train_s",
        "type": float,
        "default": 120.0,
        "help": "stop after this much training (s): the last chunk is cut to end within an iteration of it",
    },
    {"name": "--chunk", "type": int, "default": 5, "help": "training iterations between evaluations"},
    {"name": "--eval_episodes", "type": int, "default": 1000, "help": "episodes of every evaluation"},
    {"name": "--eval_seed", "type": int, "default": 12345, "help": "seed of the fixed evaluation episodes"},
    {"name": "--metric", "default": "grasp", "help": "the success flag to time (grasp, lift, reach, ...)"},
    {
        "name": "--keep_training",
        "action": "store_true",
        "help": "train on after 95 %% up to --max_train_s / max_iterations (a policy for robustness, not a time)",
    },
    {
        "name": "--save_best",
        "action": "store_true",
        "help": "also keep the policy of the best evaluation (<result name>_best.pt beside the final one)",
    },
    {
        "name": "--weights_seed",
        "type": int,
        "default": None,
        "help": "CUDA only: draw the networks' initial weights (the CPU generator) from this seed, while env resets, "
        "action noise and mini-batch order (the CUDA generator) keep --seed's: which of the two carries an outcome",
    },
    {"name": "--out", "default": None, "help": "folder of the result JSON (default <log root>/speedrun)"},
    {"name": "--force", "action": "store_true", "help": "replace a result of the same day, card, task and seed"},
    {"name": "--summarize", "nargs": "+", "default": None, "metavar": "JSON", "help": "print the table of results"},
]


def speedrun(args) -> dict:
    """Build, warm up, train with evaluations, evaluate the final policy; returns the result dict."""
    import torch

    from grasp_gym.lab.speedrun import Clock, evaluate_fixed, train_with_evaluations, warm_up_env

    clock = Clock(START, args.sim_device)
    clock.lap("import_torch", sync=False)
    import grasp_gym.envs  # noqa: F401  (registers the tasks)
    from grasp_gym import cli
    from grasp_gym.config.play_variant import PLAY_NUM_ENVS
    from grasp_gym.lab.card import card_name, card_slug
    from grasp_gym.paths import log_root, refuse_existing
    from grasp_gym.registry import task_registry
    from grasp_gym.seeding import set_seed

    clock.lap("import_sim_rl", sync=False)  # warp, mujoco_warp, rsl-rl, tensordict and the tasks
    clock.lap("cuda_init")  # the first device sync creates the CUDA context (nothing on the CPU)
    card = card_name(args.sim_device)
    env_cfg, train_cfg = cli.configs_for(args)
    out_dir = args.out or os.path.join(log_root(), "speedrun")
    weights = "" if args.weights_seed is None else f"_weights{args.weights_seed}"
    name = f"{datetime.date.today().isoformat()}_{card_slug(card)}_{args.task}_seed{train_cfg.seed}{weights}.json"
    path = os.path.join(out_dir, name)
    # the policy stays under the log root even when --out is a tracked folder (benchmarks/): no .pt is published
    checkpoint = os.path.join(log_root(), "speedrun", os.path.basename(path)[: -len(".json")] + ".pt")
    refuse_existing([path], args.force)
    metric = f"{args.metric}_rate"
    # the evaluations run on the task's play env config (the step not compiled, domain randomization from its full
    # ranges while training may ramp it), with the same --set overrides
    eval_cfg = task_registry.get_cfgs(args.task, play=True)[0]
    cli.apply_args(args, eval_cfg, task_registry.get_cfgs(args.task)[1])
    eval_cfg.env.num_envs = min(args.eval_episodes, PLAY_NUM_ENVS)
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
        "env_steps_per_s": steps / run["train_s"],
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


def main(argv=None) -> int:
    """Entry point with one-line errors for bad input."""
    from grasp_gym import cli
    from grasp_gym.lab.speedrun import markdown_table

    args = cli.parse_args(SPEEDRUN_FLAGS, argv)
    try:
        if args.summarize:
            results = []
            for name in args.summarize:
                with open(name) as f:
                    results.append(json.load(f))
            print(markdown_table(results), end="")
            return 0
        if args.chunk < 1 or args.eval_episodes < 1 or args.max_train_s <= 0:
            raise ValueError("--chunk, --eval_episodes and --max_train_s must be positive")
        result = speedrun(args)
    except (ValueError, KeyError, FileNotFoundError, OSError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(markdown_table([result]), end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
