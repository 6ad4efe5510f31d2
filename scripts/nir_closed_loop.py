"""Our NIR export run closed-loop by snnTorch, and the int8-weight policy: the largest action differences against
our policy on recorded observations, and the grasp success of all three on the same episodes (extra 'snntorch').

    python scripts/nir_closed_loop.py                       # the three pretrained SNN + CRL policies
    python scripts/nir_closed_loop.py --checkpoints FILE [FILE ...] [--episodes 1000] [--observations 10000]
    python scripts/nir_closed_loop.py --task franka_grasp_snn_lcc --checkpoints FILE  # LCC: snnTorch gets spike frames

Writes nir_closed_loop.json (and the NIR files it made) under $GRASP_GYM_LOG_DIR/nir_closed_loop/, or --out; an
existing result is replaced only with --force.
"""

import sys

from grasp_gym import cli
from grasp_gym.cli.nir_closed_loop import run_nir_closed_loop
from grasp_gym.lab.nir_check import PRETRAINED_SNN

NIR_FLAGS = [
    {"name": "--episodes", "type": cli.positive_int, "default": 1000, "help": "closed-loop episodes per policy"},
    {"name": "--observations", "type": cli.positive_int, "default": 10_000, "help": "recorded observations"},
    {"name": "--checkpoints", "nargs": "+", "default": PRETRAINED_SNN, "help": "SNN checkpoints to check"},
    {"name": "--out", "default": None, "help": "folder of the result (default <log root>/nir_closed_loop)"},
    {"name": "--force", "action": "store_true", "help": "replace an existing result"},
]


def main(argv=None) -> int:
    """Check every checkpoint, write the JSON; returns the exit code (2: bad input, one line on stderr)."""
    return run_nir_closed_loop(cli.parse_args(NIR_FLAGS, argv))


if __name__ == "__main__":
    sys.exit(main())
