"""Train a registered task with rsl-rl-lib 5's OnPolicyRunner: python scripts/train.py --task=franka_grasp_snn."""
import os
import shlex
import sys

import torch

import grasp_gym.envs  # noqa: F401  (registers the tasks)
from grasp_gym.sim import set_warp_verbose
from grasp_gym.utils.distributed import configure_distributed
from grasp_gym.utils.helpers import get_args
from grasp_gym.utils.task_registry import task_registry

TRAIN_FLAGS = [
    {"name": "--distributed", "action": "store_true", "default": False,
     "help": "multi-GPU under torchrun: one rank per GPU (cuda:LOCAL_RANK), num_envs per rank, rank 0 logs"},
]


def train(args) -> str:
    """Build the env and runner from args, learn for max_iterations, return the run folder."""
    if args.checkpoint_path:
        args.resume = True  # a checkpoint file to start from is a resume
    dist = configure_distributed(args)
    print(f"[train] building {args.task}: warp compiles its kernels now on first use (minutes on a fresh machine, "
          "seconds once cached in ~/.cache/warp)")
    env, _ = task_registry.make_env(name=args.task, args=args)
    # rsl-rl all-reduces gradients over ranks itself (WORLD_SIZE > 1); only rank 0 writes a run folder
    runner, train_cfg = task_registry.make_alg_runner(env=env, name=args.task, args=args,
                                                      log_root="default" if dist.is_main else None)
    log_dir = runner.logger.log_dir
    cpu_default = " (the CPU default; use --max_iterations to change)" if (
        args.max_iterations is None and str(env.device).startswith("cpu")) else ""
    print(f"[train] {args.task}: {env.num_envs} envs on {env.device}, {train_cfg.runner.max_iterations} iterations"
          f"{cpu_default}, logging to {log_dir}")
    try:
        runner.learn(num_learning_iterations=train_cfg.runner.max_iterations, init_at_random_ep_len=True)
    except KeyboardInterrupt:
        saved = runner.saved_on_interrupt
        print(f"\n[train] interrupted: {f'saved {saved}' if saved else 'no iteration completed, nothing saved'}")
        raise SystemExit(130)
    if log_dir is not None:
        print(next_steps(args, os.path.join(log_dir, f"model_{runner.current_learning_iteration}.pt")))
    return log_dir


def next_steps(args, model_path: str) -> str:
    """The closing lines: where the model is and the exact play.py command that evaluates it."""
    command = ["python", "scripts/play.py", f"--task={args.task}", f"--checkpoint_path={shlex.quote(model_path)}"]
    if str(args.sim_device).startswith("cpu") and torch.cuda.is_available():
        command.append("--sim_device=cpu")
    command += [f"--set {shlex.quote(item)}" for item in args.overrides if not item.startswith("train.")]
    return f"[train] done: the policy is {model_path}\n[train] next, evaluate it: {' '.join(command)}"


def main(argv=None) -> int:
    """Entry point with one-line errors for bad input."""
    args = get_args(TRAIN_FLAGS, argv=argv)
    set_warp_verbose(args.verbose)
    try:
        train(args)
    except (ValueError, KeyError, FileNotFoundError, OSError) as err:  # CheckpointError is a ValueError
        message = err.args[0] if isinstance(err, KeyError) and err.args else err
        print(f"error: {message}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
