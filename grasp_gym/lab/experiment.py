"""The modes of scripts/experiment.py, one call each: run (the paper's 2x2 comparison: train, evaluate, measure
energy, draw the page), report (the page of runs made before), sweep (speedrun.py on every seed of one task: the
seeds JSON and figure) and sweep-report (the same of speedruns made elsewhere); and the checks of their flags."""

from __future__ import annotations

import os
import subprocess
import sys
import time

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.lab.card import card_name
from grasp_gym.lab.comparison_runs import collect, evaluate_all, measure_energy, train_all, warm_up
from grasp_gym.lab.provenance import git_commit
from grasp_gym.lab.report import write_report
from grasp_gym.lab.seed_report import default_out, load_speedruns, markdown_table, sweep_outputs, write_sweep
from grasp_gym.lab.seed_sweep import speedrun_results, sweep_speedruns
from grasp_gym.paths import log_root, refuse_existing

SPEEDRUN = os.path.join(GRASP_GYM_ROOT_DIR, "scripts", "speedrun.py")


def _registered_tasks() -> list:
    import grasp_gym.envs  # noqa: F401  (registers the tasks)
    from grasp_gym.registry import task_registry

    return task_registry.task_names


def check_flags(args) -> None:
    """ValueError for flags of args.mode that cannot be; fills in run's default --out."""
    if args.mode == "sweep":
        numbers = (args.parallel, args.max_iterations, args.chunk, args.eval_episodes)
        optional = [value for value in (args.max_train_s, args.deadline_s) if value is not None]  # 0 too
        if min([*numbers, *optional]) <= 0:
            raise ValueError(
                "--parallel, --max_iterations, --chunk, --eval_episodes, --max_train_s and --deadline_s must be "
                "positive"
            )
        if min(args.seeds) < 0 or len(set(args.seeds)) != len(args.seeds):
            raise ValueError(f"--seeds must be distinct and >= 0 (a sweep names its seeds), got {args.seeds}")
        if args.task not in _registered_tasks():
            raise ValueError(f"unknown task {args.task!r}; registered: {', '.join(_registered_tasks())}")
    if args.mode == "run":
        if args.parallel < 1 or args.max_iterations < 1 or args.eval_episodes < 1:
            raise ValueError("--parallel, --max_iterations and --eval_episodes must be positive")
        unknown = sorted(set(args.tasks) - set(_registered_tasks()))
        if unknown:
            raise ValueError(f"unknown tasks {unknown}; registered: {', '.join(_registered_tasks())}")
        args.out = args.out or os.path.join(log_root(), "experiments", time.strftime("%Y-%m-%d_%H-%M-%S"))
        runs = os.path.join(args.out, "runs")
        taken = [
            f"{t}_seed{s}" for s in args.seeds for t in args.tasks if os.path.exists(os.path.join(runs, f"{t}_seed{s}"))
        ]
        if taken and not args.force:
            raise ValueError(f"{os.path.join(runs, taken[0])} exists: pass --force to replace it, or another --out")


def run_mode(args) -> int:
    """Run args.mode; returns the exit code (2: bad input, said in one line; 1: a run failed)."""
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
        failed = compare(args)
        if failed:
            return failed
    try:
        print(f"[experiment] wrote {write_report(args.out, getattr(args, 'runs', None))}")
    except FileNotFoundError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    return 0


def compare(args) -> int:
    """Train, evaluate and measure the energy of every task x seed into args.out; 1 if the warm-up failed, else 0."""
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
    return 0


def speedrun_command(args, seed: int) -> list:
    """The speedrun.py command of one seed of the sweep: the whole budget (--keep_training), its JSON in the
    sweep's speedrun/ folder."""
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
    cmd += [f"--deadline_s={args.deadline_s}"] if args.deadline_s else []
    cmd += ["--force"] if args.force else []
    for item in args.overrides:
        cmd += ["--set", item]
    return cmd


def sweep(args) -> int:
    """Every seed's speedrun, args.parallel at once, then the seeds JSON and figure; 1 if a run failed."""
    args.out = args.out or default_out(card_name())
    folder = os.path.join(args.out, "speedrun")
    # refused before anything trains: a clash found after the runs would throw their results away
    refuse_existing([*sweep_outputs(args.out, args.task), *speedrun_results(folder, args.task, args.seeds)], args.force)
    os.makedirs(folder, exist_ok=True)
    try:
        found = sweep_speedruns({s: speedrun_command(args, s) for s in args.seeds}, folder, args.task, args.parallel)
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
