"""The body of scripts/train.py: build the task's env and runner from the command line, learn for max_iterations
(one rank per GPU under torchrun), and name the play command that evaluates the policy."""

from __future__ import annotations

import os
import shlex

import torch

from grasp_gym.cli import checkpoint_to_load, configs_for, run_command
from grasp_gym.config.play_variant import evaluation_overrides
from grasp_gym.paths import log_root
from grasp_gym.registry import task_registry
from grasp_gym.rl.distributed import configure_distributed
from grasp_gym.rl.run_folder import new_run_dir
from grasp_gym.seeding import rank_seed, set_seed


def train(args) -> str | None:
    """Build the env and runner from args, learn for max_iterations, return the run folder (None off rank 0)."""
    dist = configure_distributed(args)  # before the configs: each rank's device decides its sizes
    env_cfg, train_cfg = configs_for(args)
    runner_cfg = train_cfg.runner
    if args.checkpoint_path:
        runner_cfg.resume = True  # a checkpoint file to start from is a resume
    if runner_cfg.resume:
        runner_cfg.resume_path = checkpoint_to_load(args, train_cfg)
    # each rank draws its own worlds (seed + rank); the drawn seed of seed -1 is what the run folder records
    train_cfg.seed = set_seed(rank_seed(train_cfg.seed, dist.rank))
    print(
        f"[train] building {args.task}: warp compiles its kernels now on first use (minutes on a fresh machine, "
        "seconds once cached in ~/.cache/warp)"
    )
    if not any(item.startswith("viewer.real_time=") for item in args.overrides):
        env_cfg.viewer.real_time = False  # a window on training shows it as fast as it runs (F toggles real time)
    headless = args.headless or not dist.is_main  # one window, rank 0's
    env = task_registry.make_env(args.task, env_cfg, args.sim_device, headless)
    # rsl-rl all-reduces gradients over ranks itself (WORLD_SIZE > 1); only rank 0 writes a run folder
    log_dir = (
        new_run_dir(os.path.join(log_root(), runner_cfg.experiment_name), runner_cfg.run_name) if dist.is_main else None
    )
    runner = task_registry.make_runner(env, train_cfg, log_dir, args.rl_device, task=args.task)
    print(
        f"[train] {args.task}: {env.num_envs} envs on {env.device}, {runner_cfg.max_iterations} iterations, "
        f"logging to {log_dir}"
    )
    try:
        runner.learn(num_learning_iterations=runner_cfg.max_iterations, init_at_random_ep_len=True)
    except KeyboardInterrupt:
        saved = runner.saved_on_interrupt
        print(f"\n[train] interrupted: {f'saved {saved}' if saved else 'no iteration completed, nothing saved'}")
        raise SystemExit(130) from None
    if log_dir is not None:
        print(next_steps(args, os.path.join(log_dir, f"model_{runner.current_learning_iteration}.pt")))
    return log_dir


def next_steps(args, model_path: str) -> str:
    """The closing lines: where the model is and the exact play.py command that evaluates it."""
    command = ["python", "scripts/play.py", f"--task={args.task}", f"--checkpoint_path={shlex.quote(model_path)}"]
    if str(args.sim_device).startswith("cpu") and torch.cuda.is_available():
        command.append("--sim_device=cpu")
    # the train config, a ramp and pre-grasp starts are training's: play evaluates the task's full ranges from its own
    # start (its play variant)
    command += [f"--set {shlex.quote(item)}" for item in evaluation_overrides(args.overrides)]
    return f"[train] done: the policy is {model_path}\n[train] next, evaluate it: {' '.join(command)}"


def run_train(args) -> int:
    """train(args) with one-line errors for bad input (exit 2; Ctrl-C: 130); returns the exit code."""
    return run_command(train, args)
