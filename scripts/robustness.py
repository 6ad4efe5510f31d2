"""Grasp success on fixed held-out cube settings, and the share of the grasps that survive a scripted lift.

    python scripts/robustness.py --task franka_grasp_snn_dr --checkpoints FILE [FILE ...] [--episodes 1000]

Each setting is one fixed world (docs/domain_randomization.md): the task's own randomization is replaced by it, the
other parameters stay the scene's. Once a world's grasp has held for success.hold_steps decisions, the policy is
replaced by a lift (gripper closed, hand straight up): the episode's lift flag then says whether the cube rose
success.lift_height with the grasp. Writes robustness.json under $GRASP_GYM_LOG_DIR/robustness/, or --out; an
existing result is replaced only with --force.
"""

import sys

from grasp_gym import cli
from grasp_gym.cli.robustness import run_robustness
from grasp_gym.lab.robustness import SETTINGS

ROBUSTNESS_FLAGS = [
    {"name": "--checkpoints", "nargs": "+", "required": True, "help": "policies to evaluate"},
    {"name": "--episodes", "type": cli.positive_int, "default": 1000, "help": "episodes per setting"},
    {"name": "--settings", "nargs": "+", "default": list(SETTINGS), "help": "held-out settings to run"},
    {"name": "--out", "default": None, "help": "folder of the result (default <log root>/robustness)"},
    {"name": "--force", "action": "store_true", "help": "replace an existing result"},
]


def main(argv=None) -> int:
    """Evaluate every checkpoint on every setting, write the JSON; returns the exit code (2: bad input)."""
    return run_robustness(cli.parse_args(ROBUSTNESS_FLAGS, argv))


if __name__ == "__main__":
    sys.exit(main())
