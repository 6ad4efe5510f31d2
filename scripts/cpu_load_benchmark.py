"""How CPU training degrades when other processes hold cores: the README's training command, timed idle and with
busy loops running (issue 51's goal: at most about 2x slower with one core of two taken).

    python scripts/cpu_load_benchmark.py                         # 0 and 1 busy loops, 10 iterations each
    python scripts/cpu_load_benchmark.py --busy 0 1 2 --iterations 30
    python scripts/cpu_load_benchmark.py --env OMP_NUM_THREADS=2 --label two_threads   # another thread setting

Writes <date>_cpu_load[_<label>].json and .md under $GRASP_GYM_LOG_DIR/benchmarks/ (default: the repo's logs/), or
into --out (benchmarks/ to publish); an existing page is replaced only with --force. "load before" is the machine's
1-minute load average: another user's work shows there, and then the 0-loop row is not idle (--nice -15, as root, puts
that work behind the measured runs and their busy loops).
"""

import sys

from grasp_gym import cli
from grasp_gym.lab.bench_cpu_load import complete_flags, run_cpu_load

CPU_LOAD_FLAGS = [
    {"name": "--task", "default": "franka_grasp_snn"},
    {"name": "--iterations", "type": int, "default": 10, "help": "PPO iterations of each timed training run"},
    {"name": "--busy", "type": int, "nargs": "+", "default": [0, 1], "help": "busy loops running during each run"},
    {
        "name": "--env",
        "action": "append",
        "default": [],
        "metavar": "KEY=VALUE",
        "help": "added to train.py's environment",
    },
    {
        "name": "--nice",
        "type": int,
        "default": None,
        "help": "niceness of train.py and the busy loops (as root, e.g. -15 on a shared machine: others' work waits)",
    },
    {"name": "--label", "default": None, "help": "suffix of the page's name"},
    {"name": "--out", "default": None, "help": "folder of the JSON and Markdown (default <log root>/benchmarks)"},
    {"name": "--force", "action": "store_true", "help": "replace a page of the same name"},
]


def main(argv=None) -> int:
    """Measure, print the page, write the JSON and Markdown; returns the exit code (2: bad input, one line)."""
    return run_cpu_load(cli.parse_flags(CPU_LOAD_FLAGS, argv, __doc__.splitlines()[0], check=complete_flags))


if __name__ == "__main__":
    sys.exit(main())
