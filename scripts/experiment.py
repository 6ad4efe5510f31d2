"""The paper's 2x2 comparison (SNN/ANN x CRL/vanilla): train, evaluate, collect logs, draw the experiment's page.

python scripts/experiment.py run --seeds 1 2 --max_iterations 300 [--parallel 4] [--out DIR] [--force]
python scripts/experiment.py report --runs DIR --out PAGE   # the page (README, figures, summary) of DIR's runs

A run writes its runs (configs, TensorBoard CSVs, checkpoints) and its page under
$GRASP_GYM_LOG_DIR/experiments/<date>_<time>/ (default: the repo's logs/), or into --out; runs already in that folder
are replaced only with --force. To publish, draw the page into results/<date>_<card>_<what>/ with report: it keeps
the README, the figures and summary.csv/json, and no raw runs.
"""

import argparse
import os
import subprocess
import sys
import time

from grasp_gym.lab.comparison_runs import collect, evaluate_all, measure_energy, train_all, warm_up
from grasp_gym.lab.report import write_report
from grasp_gym.paths import log_root

TASKS = ["franka_grasp_snn", "franka_grasp_ann", "franka_grasp_snn_vanilla", "franka_grasp_ann_vanilla"]


def parse_args(argv=None):
    """Command-line flags."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="mode", required=True)
    run = sub.add_parser("run", help="train + evaluate every task x seed, then report")
    run.add_argument("--tasks", nargs="+", default=TASKS)
    run.add_argument("--seeds", nargs="+", type=int, default=[1])
    run.add_argument("--max_iterations", type=int, default=300, help="same env-step budget for every config")
    run.add_argument("--max_seconds", type=float, default=None, help="stop a run with Ctrl-C after this (saves)")
    run.add_argument("--parallel", type=int, default=1, help="training runs at once on the device")
    run.add_argument("--num_envs", type=int, default=None)
    run.add_argument("--eval_episodes", type=int, default=1000)
    run.add_argument("--set", dest="overrides", action="append", default=[], help="passed to train.py")
    run.add_argument("--out", default=None, help="results folder (default: a new one under the log root)")
    run.add_argument("--force", action="store_true", help="replace runs of the same task and seed in --out")
    report = sub.add_parser("report", help="draw the page (README, figures, summary) of an experiment's runs")
    report.add_argument("--runs", default=None, help="the experiment folder holding runs/ (default: --out)")
    report.add_argument("--out", required=True, help="the folder of the page (e.g. results/<date>_<card>_<what>)")
    args = p.parse_args(argv)
    if args.mode == "run":
        if args.parallel < 1 or args.max_iterations < 1 or args.eval_episodes < 1:
            p.error("--parallel, --max_iterations and --eval_episodes must be positive")
        unknown = sorted(set(args.tasks) - set(_registered_tasks()))
        if unknown:
            p.error(f"unknown tasks {unknown}; registered: {', '.join(_registered_tasks())}")
        args.out = args.out or os.path.join(log_root(), "experiments", time.strftime("%Y-%m-%d_%H-%M-%S"))
        taken = [
            f"{t}_seed{s}"
            for s in args.seeds
            for t in args.tasks
            if os.path.exists(os.path.join(args.out, "runs", f"{t}_seed{s}"))
        ]
        if taken and not args.force:
            p.error(f"{os.path.join(args.out, 'runs', taken[0])} exists: pass --force to replace it, or another --out")
    return args


def _registered_tasks():
    import grasp_gym.envs  # noqa: F401
    from grasp_gym.registry import task_registry

    return task_registry.task_names


def main(argv=None) -> int:
    """Run (train, evaluate, measure energy) and/or draw the page; returns the exit code."""
    args = parse_args(argv)
    if args.mode == "run":
        stamp = time.strftime("%m%d%H%M")
        try:
            warm_up(args)
        except RuntimeError as err:
            print(f"error: {err}", file=sys.stderr)
            return 1
        os.makedirs(args.out, exist_ok=True)
        print(f"[experiment] results go to {args.out}")
        done, concurrent = train_all(args, stamp)
        collected = {}
        for task, seed, run_name, _code, _ in done:
            try:
                collected[(task, seed)] = collect(args, task, seed, run_name)
            except FileNotFoundError as err:
                print(f"[experiment] {task} seed {seed}: {err}", file=sys.stderr)
        run_dirs = evaluate_all(args, collected, concurrent)
        try:
            measure_energy(args, run_dirs)
        except subprocess.CalledProcessError as err:
            print(f"[experiment] energy: {err}", file=sys.stderr)
    try:
        print(f"[experiment] wrote {write_report(args.out, getattr(args, 'runs', None))}")
    except FileNotFoundError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
