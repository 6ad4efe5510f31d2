"""The body of scripts/robustness.py: every checkpoint on one env per held-out setting (lab/robustness.py), the
rows printed and written as robustness.json."""

from __future__ import annotations

import json
import os

from grasp_gym.cli import configs_for, run_command
from grasp_gym.lab.robustness import SETTINGS, robustness_row, setting_overrides
from grasp_gym.paths import log_root, refuse_existing


def evaluate_settings(args) -> list:
    """One env per setting; every checkpoint evaluated on each. Returns one row per (checkpoint, setting)."""
    from grasp_gym.config import apply_overrides
    from grasp_gym.config.play_variant import evaluation_settings
    from grasp_gym.registry import task_registry

    rows = []
    for name in args.settings:
        env_cfg, train_cfg = configs_for(args, trains=False)
        apply_overrides(env_cfg, None, setting_overrides(name, env_cfg))
        evaluation_settings(env_cfg)
        env = task_registry.make_env(args.task, env_cfg, args.sim_device)
        for checkpoint in args.checkpoints:
            runner = task_registry.make_runner(env, train_cfg, None, args.rl_device, task=args.task)
            runner.load(checkpoint, load_cfg={"actor": True}, map_location=args.rl_device)
            policy = runner.get_inference_policy(device=args.rl_device)
            row = robustness_row(env, policy, checkpoint, name, args.episodes)
            rows.append(row)
            share = "-" if row["lift_share"] is None else f"{100 * row['lift_share']:.1f} %"
            pick = f", pick {100 * row['pick_rate']:.1f} %" if "pick_rate" in row else ""
            line = f"grasp {100 * row['grasp_rate']:.1f} %, lift ({row['lift_by']}) {share}{pick}"
            print(f"[robustness] {name}: {checkpoint}: {line}", flush=True)
    return rows


def robustness(args) -> str:
    """Check the flags, evaluate every setting and write robustness.json (its path returned)."""
    unknown = [s for s in args.settings if s not in SETTINGS]
    if unknown:
        raise ValueError(f"unknown setting {unknown[0]!r}; available: {', '.join(SETTINGS)}")
    missing = [c for c in args.checkpoints if not os.path.isfile(c)]
    if missing:
        raise FileNotFoundError(f"no checkpoint file {missing[0]}")
    out_dir = args.out or os.path.join(log_root(), "robustness")
    path = os.path.join(out_dir, "robustness.json")
    refuse_existing([path], args.force)
    rows = evaluate_settings(args)
    os.makedirs(out_dir, exist_ok=True)
    with open(path, "w") as f:
        json.dump({"task": args.task, "device": args.sim_device, "episodes": args.episodes, "rows": rows}, f, indent=1)
    print(f"[robustness] wrote {path}")
    return path


def run_robustness(args) -> int:
    """robustness(args) with one-line errors for bad input (exit 2); returns the exit code."""
    return run_command(robustness, args)
