"""Train a registered task with rsl-rl-lib 5's OnPolicyRunner: python scripts/train.py --task=franka_grasp_snn."""

import sys

from grasp_gym import cli
from grasp_gym.cli.train import run_train

TRAIN_FLAGS = [
    {
        "name": "--distributed",
        "action": "store_true",
        "default": False,
        "help": "multi-GPU under torchrun: one rank per GPU (cuda:LOCAL_RANK), num_envs per rank, rank 0 logs",
    },
]


def main(argv=None) -> int:
    """Train as the flags ask; returns the exit code (2: bad input, one line on stderr)."""
    return run_train(cli.parse_args(TRAIN_FLAGS, argv))


if __name__ == "__main__":
    sys.exit(main())
