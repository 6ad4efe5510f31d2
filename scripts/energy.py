"""Energy estimates of the spiking and the ANN policy.

  python scripts/energy.py --paper               # the paper's table from its own inputs + the SOP convention
  python scripts/energy.py --paper --json out.json
  python scripts/energy.py --task franka_grasp_snn [--load_run RUN] [--ann_task franka_grasp_ann --ann_load_run RUN]
                                                  # rates measured on our trained SNN and ANN, both conventions
  python scripts/energy.py --task franka_grasp_snn --quantize int8   # both with int8 weights, int8 energies

Modes are a mutually exclusive group; a mode is a function run_<mode>(args) -> dict registered in
grasp_gym/lab/energy_modes.py's MODES, so a measuring mode (e.g. --task NAME [--load_run ...] on trained checkpoints)
is added beside --paper.
"""

from __future__ import annotations

import argparse
import sys

from grasp_gym import energy as E
from grasp_gym.cli import OneLineParser
from grasp_gym.lab.energy_modes import run_energy


def build_parser() -> argparse.ArgumentParser:
    """Command-line interface: one mode flag plus shared options."""
    p = OneLineParser(prog="energy.py", description="Theoretical inference energy of the SNN and ANN policies.")
    modes = p.add_mutually_exclusive_group()
    modes.add_argument("--paper", action="store_true", help="reproduce the paper's table from its own inputs")
    modes.add_argument("--task", default=None, help="SNN task whose trained policy is measured (e.g. franka_grasp_snn)")
    p.add_argument("--load_run", default=None, help="SNN run folder (default: the latest)")
    p.add_argument("--checkpoint", type=int, default=-1, help="SNN checkpoint iteration (default: the last)")
    p.add_argument("--ann_task", default=None, help="ANN task (default: --task with _snn -> _ann)")
    p.add_argument("--ann_load_run", default=None, help="ANN run folder (default: the latest)")
    p.add_argument(
        "--num_envs",
        type=int,
        default=None,
        help="envs rolled out to measure rates (default: the task's, env.cpu_num_envs on the CPU)",
    )
    p.add_argument("--steps", type=int, default=100, help="decisions rolled out to measure rates")
    p.add_argument("--batch", type=int, default=8192, help="B of the energy formulas (the paper's 8192)")
    p.add_argument("--device", default=None, help="cpu | cuda:N (default: cuda:0 if available)")
    p.add_argument(
        "--t_snn",
        type=int,
        default=8,
        help="SNN timesteps per decision for the SOP convention (assumed; the paper gives none)",
    )
    p.add_argument(
        "--quantize",
        choices=["int8"],
        default=None,
        help="--task: measure both policies with int8 weights (modules/quantize.py), priced at int8 energies",
    )
    p.add_argument(
        "--alpha_m",
        type=float,
        default=None,
        help=f"energy of a multiplication in pJ (default {E.ALPHA_M_PJ}, with --quantize int8 {E.ALPHA_M_INT8_PJ})",
    )
    p.add_argument(
        "--alpha_a",
        type=float,
        default=None,
        help=f"energy of an addition in pJ (default {E.ALPHA_A_PJ}, with --quantize int8 {E.ALPHA_A_INT8_PJ})",
    )
    p.add_argument("--json", metavar="PATH", default=None, help="also write the tables as JSON to PATH")
    p.add_argument(
        "--out",
        metavar="DIR",
        default=None,
        help="--task: folder of energy.md/json (default: beside the SNN checkpoint, logs/play/ for a tracked one)",
    )
    p.add_argument("--force", action="store_true", help="replace files that exist")
    return p


def main(argv=None) -> int:
    """Parse the flags, run the selected mode; returns the exit code (2: bad input, one line on stderr)."""
    parser = build_parser()
    return run_energy(parser, parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
