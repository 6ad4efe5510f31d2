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

import argparse
import datetime
import json
import os
import sys

import torch

from grasp_gym.lab.bench_cpu_load import markdown, measure_under_load, slowdowns
from grasp_gym.paths import log_root, refuse_existing


def parse_args(argv=None):
    """Command-line flags; a bad one is a one-line error (exit 2)."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--task", default="franka_grasp_snn")
    p.add_argument("--iterations", type=int, default=10, help="PPO iterations of each timed training run")
    p.add_argument("--busy", type=int, nargs="+", default=[0, 1], help="busy loops running during each run")
    p.add_argument("--env", action="append", default=[], metavar="KEY=VALUE", help="added to train.py's environment")
    p.add_argument(
        "--nice",
        type=int,
        default=None,
        help="niceness of train.py and the busy loops (as root, e.g. -15 on a shared machine: others' work waits)",
    )
    p.add_argument("--label", default=None, help="suffix of the page's name")
    p.add_argument("--out", default=None, help="folder of the JSON and Markdown (default <log root>/benchmarks)")
    p.add_argument("--force", action="store_true", help="replace a page of the same name")
    args = p.parse_args(argv)
    if args.iterations < 1 or min(args.busy) < 0:
        p.error("--iterations must be positive and --busy counts not negative")
    if any("=" not in item or not item.split("=", 1)[0] for item in args.env):
        p.error(f"--env takes KEY=VALUE, got {args.env}")
    args.env = dict(item.split("=", 1) for item in args.env)
    args.out = args.out or os.path.join(log_root(), "benchmarks")
    return args


def cpu_model() -> str:
    """The CPU's model name from /proc/cpuinfo ('unknown' elsewhere)."""
    try:
        return next(line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name"))
    except (OSError, StopIteration):
        return "unknown"


def main(argv=None) -> int:
    """Measure, print the page, write the JSON and Markdown."""
    args = parse_args(argv)
    date = datetime.date.today().isoformat()
    stem = os.path.join(args.out, f"{date}_cpu_load" + (f"_{args.label}" if args.label else ""))
    try:
        refuse_existing([stem + ".json", stem + ".md"], args.force)
    except FileExistsError as err:
        print(f"cpu_load_benchmark.py: error: {err}", file=sys.stderr)
        return 2
    rows = measure_under_load(args.task, args.iterations, args.busy, args.env, args.nice)
    results = {
        "date": date,
        "command": f"python scripts/train.py --task={args.task} --max_iterations={args.iterations} --headless",
        "cpu_count": os.cpu_count(),
        "cpu": cpu_model(),
        "torch": torch.__version__,
        "env": " ".join(f"{k}={v}" for k, v in args.env.items()),
        "nice": "inherited" if args.nice is None else args.nice,
        "note": "Each run after an untimed 1-iteration run that fills warp's kernel cache.",
        "rows": rows,
        "slowdown": slowdowns(rows),
    }
    os.makedirs(args.out, exist_ok=True)
    with open(stem + ".json", "w") as f:
        json.dump(results, f, indent=1)
    page = markdown(results)
    with open(stem + ".md", "w") as f:
        f.write(page)
    print(page)
    print(f"wrote {stem}.json and {stem}.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
