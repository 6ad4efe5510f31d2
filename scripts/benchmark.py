"""Throughput of grasp_gym: raw physics ceiling, env.step, policy inference, PPO loop, memory, soak.

python scripts/benchmark.py                      # CUDA if present: 8192 and 32768 envs
python scripts/benchmark.py --device cpu         # 8, 64, 256 envs on the CPU
Writes <date>_<card>.json and .md (the card a slug of torch.cuda.get_device_name(), e.g. h100-80gb-hbm3, or "cpu")
under $GRASP_GYM_LOG_DIR/benchmarks/ (default: the repo's logs/), or into --out (benchmarks/ to publish); a page of the
same card and day is replaced only with --force.
"""

import sys

from grasp_gym import cli
from grasp_gym.lab.bench_run import SECTIONS, complete_flags, run_benchmark

BENCHMARK_FLAGS = [
    {"name": "--device", "default": None, "help": "cpu | cuda | cuda:N (default: cuda:0 where CUDA is, else cpu)"},
    {"name": "--num_envs", "type": int, "nargs": "+", "default": None, "help": "env counts (default by device)"},
    {"name": "--task", "default": "franka_grasp_snn"},
    {"name": "--steps", "type": int, "default": None, "help": "timed env steps per measurement"},
    {"name": "--repeats", "type": int, "default": 3, "help": "repeats per measurement (median reported)"},
    {"name": "--train_iterations", "type": int, "default": None, "help": "PPO iterations timed per model"},
    {"name": "--soak", "type": int, "default": None, "help": "env steps of the soak test (0 = skip)"},
    {"name": "--graph_steps", "type": int, "default": None, "help": "steps of the recorded-vs-eager check"},
    {"name": "--sections", "default": ",".join(SECTIONS)},
    {"name": "--out", "default": None, "help": "folder of the JSON and Markdown (default <log root>/benchmarks)"},
    {"name": "--force", "action": "store_true", "help": "replace the page of the same card and day"},
]


def main(argv=None) -> int:
    """Run the chosen sections for every env count; returns the exit code."""
    args = cli.parse_flags(BENCHMARK_FLAGS, argv, __doc__.splitlines()[0], check=complete_flags)
    return run_benchmark(args, argv)


if __name__ == "__main__":
    sys.exit(main())
