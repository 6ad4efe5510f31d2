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

import os
import subprocess
import sys
import time

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.cli import OneLineParser, positive_int
from grasp_gym.lab.comparison_runs import collect, evaluate_all, measure_energy, train_all, warm_up
from grasp_gym.lab.provenance import git_commit
from grasp_gym.lab.report import write_report
from grasp_gym.lab.seed_report import default_out, load_speedruns, markdown_table, sweep_outputs, write_sweep
from grasp_gym.lab.seed_sweep import speedrun_results, sweep_speedruns
from grasp_gym.paths import log_root, refuse_existing

TASKS = ["franka_grasp_snn", "franka_grasp_ann", "franka_grasp_snn_vanilla", "franka_grasp_ann_vanilla"]
SPEEDRUN = os.path.join(GRASP_GYM_ROOT_DIR, "scripts", "speedrun.py")


def parse_args(argv=None):
    """Command-line flags."""
    p = OneLineParser(description=__doc__.splitlines()[0])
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
    sweep = sub.add_parser("sweep", help="speedrun.py on every seed of one task: the seeds JSON and figure")
    sweep.add_argument("--task", default="franka_grasp_snn")
    sweep.add_argument("--seeds", nargs="+", type=int, required=True, help="chosen before, not after the runs")
    sweep.add_argument("--parallel", type=int, default=1, help="runs at once on the device")
    sweep.add_argument("--max_iterations", type=int, default=300, help="every run trains this many iterations")
    sweep.add_argument("--chunk", type=int, default=50, help="training iterations between evaluations")
    sweep.add_argument("--max_train_s", type=float, default=None, help="also end each run after this much training")
    sweep.add_argument("--num_envs", type=positive_int, default=None)
    sweep.add_argument("--eval_episodes", type=int, default=1000, help="episodes of every evaluation")
    sweep.add_argument("--metric", default="grasp", help="the success flag of the result (grasp, lift, reach, ...)")
    sweep.add_argument("--set", dest="overrides", action="append", default=[], help="passed to speedrun.py")
    sweep.add_argument("--out", default=None, help="default: <log root>/results/<date>_<card>_seeds")
    sweep.add_argument("--force", action="store_true", help="replace the seeds JSON, figure and speedruns in --out")
    again = sub.add_parser("sweep-report", help="the seeds JSON and figure of speedrun JSONs made elsewhere")
    again.add_argument("--speedruns", nargs="+", required=True, metavar="JSON", help="one per seed, one task")
    again.add_argument("--out", default=None, help="default: <log root>/results/<date>_<card>_seeds")
    again.add_argument("--force", action="store_true", help="replace the seeds JSON and figure in --out")
    args = p.parse_args(argv)
    if args.mode == "sweep":
        numbers = (args.parallel, args.max_iterations, args.chunk, args.eval_episodes, args.max_train_s or 1)
        if min(numbers) <= 0:
            p.error("--parallel, --max_iterations, --chunk, --eval_episodes and --max_train_s must be positive")
        if min(args.seeds) < 0 or len(set(args.seeds)) != len(args.seeds):
            p.error(f"--seeds must be distinct and >= 0 (a sweep names its seeds), got {args.seeds}")
        if args.task not in _registered_tasks():
            p.error(f"unknown task {args.task!r}; registered: {', '.join(_registered_tasks())}")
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


def _speedrun_command(args, seed):
    cmd = [
        sys.executable,
        SPEEDRUN,
        f"--task={args.task}",
        f"--seed={seed}",
        f"--max_iterations={args.max_iterations}",
        f"--chunk={args.chunk}",
        f"--eval_episodes={args.eval_episodes}",
        f"--metric={args.metric}",
        # no time limit unless asked: the iteration budget ends the run (speedrun.py needs a finite number)
        f"--max_train_s={args.max_train_s or 1e9}",
        "--keep_training",
        f"--out={os.path.join(args.out, 'speedrun')}",
    ]
    cmd += [f"--num_envs={args.num_envs}"] if args.num_envs else []
    cmd += ["--force"] if args.force else []
    for item in args.overrides:
        cmd += ["--set", item]
    return cmd


def sweep(args) -> int:
    """Every seed's speedrun, args.parallel at once, then the seeds JSON and figure; 1 if a run failed."""
    import torch

    args.out = args.out or default_out(torch.cuda.get_device_name(0) if torch.cuda.is_available() else "cpu")
    folder = os.path.join(args.out, "speedrun")
    # refused before anything trains: a clash found after the runs would throw their results away
    refuse_existing([*sweep_outputs(args.out, args.task), *speedrun_results(folder, args.task, args.seeds)], args.force)
    os.makedirs(folder, exist_ok=True)
    try:
        found = sweep_speedruns({s: _speedrun_command(args, s) for s in args.seeds}, folder, args.task, args.parallel)
    except RuntimeError as err:
        print(f"error: {err}; no seeds JSON written (sweep-report the finished runs)", file=sys.stderr)
        return 1
    concurrent = min(args.parallel, len(args.seeds))
    return _write_sweep(load_speedruns([found[s] for s in args.seeds]), args.out, args.force, concurrent)


def _write_sweep(results, out, force, concurrent=None) -> int:
    document = write_sweep(results, out, git_commit(), force, concurrent)
    print(markdown_table(document), end="")
    print(f"[experiment] wrote {sweep_outputs(out, document['task'])[0]} and its figure")
    return 0


def main(argv=None) -> int:
    """Run (train, evaluate, measure energy) and/or draw the page, or sweep seeds; returns the exit code."""
    args = parse_args(argv)
    if args.mode in ("sweep", "sweep-report"):
        try:
            if args.mode == "sweep":
                return sweep(args)
            results = load_speedruns(args.speedruns)
            return _write_sweep(results, args.out or default_out(results[0]["card"]), args.force)
        except (ValueError, OSError) as err:  # FileExistsError and FileNotFoundError are OSErrors
            print(f"error: {err}", file=sys.stderr)
            return 2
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
