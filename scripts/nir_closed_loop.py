"""Our NIR export run closed-loop by snnTorch, and the int8-weight policy: the largest action differences against
our policy on recorded observations, and the grasp success of all three on the same episodes (extra 'snntorch').

    python scripts/nir_closed_loop.py                       # the three pretrained SNN + CRL policies
    python scripts/nir_closed_loop.py --checkpoints FILE [FILE ...] [--episodes 1000] [--observations 10000]
    python scripts/nir_closed_loop.py --task franka_grasp_snn_lcc --checkpoints FILE  # LCC: snnTorch gets spike frames

Writes nir_closed_loop.json (and the NIR files it made) under $GRASP_GYM_LOG_DIR/nir_closed_loop/, or --out; an
existing result is replaced only with --force.
"""

import json
import os
import sys

from grasp_gym import GRASP_GYM_ROOT_DIR

PRETRAINED = [
    os.path.join(GRASP_GYM_ROOT_DIR, "pretrained", f"franka_grasp_snn_seed{k}", "model_299.pt") for k in (1, 2, 3)
]


def main(argv=None) -> int:
    """Run the check for each checkpoint; print a table; returns the exit code."""
    from grasp_gym import cli

    args = cli.parse_args(
        [
            {
                "name": "--episodes",
                "type": cli.positive_int,
                "default": 1000,
                "help": "closed-loop episodes per policy",
            },
            {"name": "--observations", "type": cli.positive_int, "default": 10_000, "help": "recorded observations"},
            {"name": "--checkpoints", "nargs": "+", "default": PRETRAINED, "help": "SNN checkpoints to check"},
            {"name": "--out", "default": None, "help": "folder of the result (default <log root>/nir_closed_loop)"},
            {"name": "--force", "action": "store_true", "help": "replace an existing result"},
        ],
        argv,
    )
    try:
        return run(args)
    except (ValueError, KeyError, FileNotFoundError, OSError, ImportError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2


def run(args) -> int:
    """Build the task's env once, then check every checkpoint on it."""
    from grasp_gym import cli
    from grasp_gym.config.play_variant import evaluation_settings
    from grasp_gym.lab.nir_check import closed_loop
    from grasp_gym.paths import log_root, refuse_existing
    from grasp_gym.registry import task_registry

    out_dir = args.out or os.path.join(log_root(), "nir_closed_loop")
    path = os.path.join(out_dir, "nir_closed_loop.json")
    refuse_existing([path], args.force)
    env_cfg, train_cfg = cli.configs_for(args, trains=False)
    evaluation_settings(env_cfg)  # the step not compiled, a randomized task checked on its full ranges
    env = task_registry.make_env(args.task, env_cfg, args.sim_device)
    results = []
    for k, checkpoint in enumerate(args.checkpoints):
        runner = task_registry.make_runner(env, train_cfg, None, args.rl_device, task=args.task)
        runner.load(checkpoint, load_cfg={"actor": True}, map_location=args.rl_device)
        folder = os.path.join(out_dir, f"policy_{k}")
        result = {
            "checkpoint": checkpoint,
            **closed_loop(
                env, runner, runner.alg.get_policy(), folder, args.observations, args.episodes, train_cfg.seed
            ),
        }
        results.append(result)
        print(
            f"[nir] {checkpoint}: max |action diff| snnTorch {result['max_abs_action_diff']:.2e}, int8 "
            f"{result['int8_max_abs_action_diff']:.2e} over {result['observations']} observations; grasp "
            f"{100 * result['ours']['grasp_rate']:.1f} % (ours) / {100 * result['snntorch']['grasp_rate']:.1f} % "
            f"(snnTorch) / {100 * result['int8']['grasp_rate']:.1f} % (int8) over {args.episodes} episodes",
            flush=True,
        )
    os.makedirs(out_dir, exist_ok=True)
    with open(path, "w") as f:
        json.dump(
            {"task": args.task, "device": args.sim_device, "episodes": args.episodes, "results": results}, f, indent=1
        )
    print(f"[nir] wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
