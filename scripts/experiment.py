"""The paper's 2x2 comparison (SNN/ANN x CRL/vanilla) and the seed sweep: train, evaluate, draw the result.

python scripts/experiment.py run --seeds 1 2 --max_iterations 300 [--parallel 4] [--out DIR] [--force]
python scripts/experiment.py report --runs DIR --out PAGE   # the page (README, figures, summary) of DIR's runs
python scripts/experiment.py sweep --task franka_grasp_snn --seeds 1 2 3 4 5 --parallel 5 [--max_iterations 300]
python scripts/experiment.py sweep-report --speedruns A.json B.json ... [--out DIR]   # of speedruns made elsewhere

A run writes its runs (configs, TensorBoard CSVs, checkpoints) and its page under
$GRASP_GYM_LOG_DIR/experiments/<date>_<time>/ (default: the repo's logs/), or into --out; runs already in that folder
are replaced only with --force. To publish, draw the page into results/<date>_<card>_<what>/ with report: it keeps
the README, the figures and summary.csv/json, and no raw runs.

sweep trains one task on every seed with scripts/speedrun.py (--keep_training: the whole budget), --parallel at once
on the device, and writes DIR/seeds_<task>.json (each seed's final success, Wilson interval, times to 50/90/95 %,
early warning; seeds >= 90 %, min, IQM with its stratified-bootstrap interval) and DIR/seeds_<task>.png (every
seed's curve); DIR defaults to <log root>/results/<date>_<card>_seeds (docs/experiments.md).
"""

import sys

from grasp_gym import cli
from grasp_gym.lab.comparison_runs import PAPER_TASKS
from grasp_gym.lab.experiment import check_flags, run_mode

RUN_FLAGS = [
    {"name": "--tasks", "nargs": "+", "default": PAPER_TASKS},
    {"name": "--seeds", "nargs": "+", "type": int, "default": [1]},
    {"name": "--max_iterations", "type": int, "default": 300, "help": "same env-step budget for every config"},
    {"name": "--max_seconds", "type": float, "default": None, "help": "stop a run with Ctrl-C after this (saves)"},
    {"name": "--parallel", "type": int, "default": 1, "help": "training runs at once on the device"},
    {"name": "--num_envs", "type": int, "default": None},
    {"name": "--eval_episodes", "type": int, "default": 1000},
    {
        "name": "--set",
        "dest": "overrides",
        "action": "append",
        "default": [],
        "help": "passed to train.py; to play.py too, but train.*, domain_rand.ramp_* and init_state.pre_grasp.*",
    },
    {"name": "--out", "default": None, "help": "results folder (default: a new one under the log root)"},
    {"name": "--force", "action": "store_true", "help": "replace runs of the same task and seed in --out"},
]
REPORT_FLAGS = [
    {"name": "--runs", "default": None, "help": "the experiment folder holding runs/ (default: --out)"},
    {"name": "--out", "required": True, "help": "the folder of the page (e.g. results/<date>_<card>_<what>)"},
]
SWEEP_FLAGS = [
    {"name": "--task", "default": "franka_grasp_snn"},
    {"name": "--seeds", "nargs": "+", "type": int, "required": True, "help": "chosen before, not after the runs"},
    {"name": "--parallel", "type": int, "default": 1, "help": "runs at once on the device"},
    {"name": "--max_iterations", "type": int, "default": 300, "help": "every run trains this many iterations"},
    {"name": "--chunk", "type": int, "default": 50, "help": "training iterations between evaluations"},
    {"name": "--max_train_s", "type": float, "default": None, "help": "also end each run after this much training"},
    {
        "name": "--deadline_s",
        "type": float,
        "default": None,
        "help": "each run writes its result within this many seconds of its start (speedrun.py --deadline_s)",
    },
    {"name": "--num_envs", "type": cli.positive_int, "default": None},
    {"name": "--eval_episodes", "type": int, "default": 1000, "help": "episodes of every evaluation"},
    {"name": "--metric", "default": "grasp", "help": "the success flag of the result (grasp, lift, reach, ...)"},
    {"name": "--set", "dest": "overrides", "action": "append", "default": [], "help": "passed to speedrun.py"},
    {"name": "--out", "default": None, "help": "default: <log root>/results/<date>_<card>_seeds"},
    {"name": "--force", "action": "store_true", "help": "replace the seeds JSON, figure and speedruns in --out"},
]
SWEEP_REPORT_FLAGS = [
    {"name": "--speedruns", "nargs": "+", "required": True, "metavar": "JSON", "help": "one per seed, one task"},
    {"name": "--out", "default": None, "help": "default: <log root>/results/<date>_<card>_seeds"},
    {"name": "--force", "action": "store_true", "help": "replace the seeds JSON and figure in --out"},
]
MODES = {
    "run": ("train + evaluate every task x seed, then report", RUN_FLAGS),
    "report": ("draw the page (README, figures, summary) of an experiment's runs", REPORT_FLAGS),
    "sweep": ("speedrun.py on every seed of one task: the seeds JSON and figure", SWEEP_FLAGS),
    "sweep-report": ("the seeds JSON and figure of speedrun JSONs made elsewhere", SWEEP_REPORT_FLAGS),
}


def main(argv=None) -> int:
    """Run (train, evaluate, measure energy) and/or draw the page, or sweep seeds; returns the exit code."""
    return run_mode(cli.parse_modes(MODES, argv, __doc__.splitlines()[0], check=check_flags))


if __name__ == "__main__":
    sys.exit(main())
