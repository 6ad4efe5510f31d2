"""The body of scripts/nir_closed_loop.py: each checkpoint's NIR export run closed-loop by snnTorch and its int8
variant against the policy (lab/nir_check.py), one env for all, the results printed and written as JSON."""

from __future__ import annotations

import json
import os

from grasp_gym.cli import configs_for, run_command
from grasp_gym.lab.nir_check import closed_loop
from grasp_gym.paths import log_root, refuse_existing


def nir_closed_loop(args) -> str:
    """Build the task's env once, check every checkpoint on it, write nir_closed_loop.json (its path returned)."""
    from grasp_gym.config.play_variant import evaluation_settings
    from grasp_gym.registry import task_registry

    out_dir = args.out or os.path.join(log_root(), "nir_closed_loop")
    path = os.path.join(out_dir, "nir_closed_loop.json")
    refuse_existing([path], args.force)
    env_cfg, train_cfg = configs_for(args, trains=False)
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
    return path


def run_nir_closed_loop(args) -> int:
    """nir_closed_loop(args) with one-line errors for bad input or a missing snnTorch (exit 2); returns the exit
    code."""
    return run_command(nir_closed_loop, args, also=(ImportError,))
