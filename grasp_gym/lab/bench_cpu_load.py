"""CPU training under load: the README's training command timed as the machine is, then with busy loops holding
cores, to show how the CPU path degrades when something else runs (issue 51: 49 s idle, 11 min 44 s with one core
taken, before the fix)."""

from __future__ import annotations

import datetime
import glob
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import torch

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.lab.run_logs import read_scalars
from grasp_gym.paths import log_root, refuse_existing

TRAIN_SCRIPT = os.path.join(GRASP_GYM_ROOT_DIR, "scripts", "train.py")


def _at_niceness(nice: int | None):
    """A preexec_fn that sets the child's niceness (None: inherit ours)."""
    return None if nice is None else (lambda: os.setpriority(os.PRIO_PROCESS, 0, nice))


def start_busy_loops(count: int, nice: int | None = None) -> list[subprocess.Popen]:
    """count processes that each keep one core busy (a pure-Python loop: one thread, no I/O), at niceness nice."""
    loop = [sys.executable, "-c", "while True: pass"]
    return [subprocess.Popen(loop, preexec_fn=_at_niceness(nice)) for _ in range(count)]


def stop_busy_loops(loops: list[subprocess.Popen]) -> None:
    """End the loops start_busy_loops started (by their handles) and reap them."""
    for loop in loops:
        loop.kill()
    for loop in loops:
        loop.wait()


def load_average() -> float:
    """The machine's 1-minute load average (what else ran before a measurement), or -1 where unknown."""
    try:
        return float(open("/proc/loadavg").read().split()[0])
    except (OSError, ValueError, IndexError):
        return -1.0


def time_training(task: str, iterations: int, env: dict | None = None, nice: int | None = None) -> dict:
    """Run scripts/train.py (the CPU defaults, --max_iterations iterations) in a subprocess with env added to its
    environment, at niceness nice: wall seconds of the whole command and, from the run's logs, seconds per
    iteration."""
    with tempfile.TemporaryDirectory() as log_root:
        cmd = [sys.executable, TRAIN_SCRIPT, f"--task={task}", f"--max_iterations={iterations}", "--headless"]
        run_env = {**os.environ, **(env or {}), "GRASP_GYM_LOG_DIR": log_root, "CUDA_VISIBLE_DEVICES": ""}
        start = time.perf_counter()
        done = subprocess.run(cmd, env=run_env, capture_output=True, text=True, preexec_fn=_at_niceness(nice))
        wall = time.perf_counter() - start
        if done.returncode != 0:
            raise RuntimeError(f"train.py exited {done.returncode}: {done.stderr.strip().splitlines()[-1:]}")
        runs = glob.glob(os.path.join(log_root, "*", "*", "events.out.tfevents.*"))
        scalars = read_scalars(os.path.dirname(runs[0]))
    collect = [v for _, v in sorted(scalars["Perf/collection_time"].items())]
    learn = [v for _, v in sorted(scalars["Perf/learning_time"].items())]
    cpu_line = next((line for line in done.stdout.splitlines() if "on the CPU" in line), "")
    return {
        "wall_s": round(wall, 2),
        "iterations": len(collect),
        "iteration_s_median": round(statistics.median(c + u for c, u in zip(collect, learn)), 3),
        "collection_s_median": round(statistics.median(collect), 3),
        "learning_s_median": round(statistics.median(learn), 3),
        "learning_s_max": round(max(learn), 3),
        "cpu_line": cpu_line.strip(),
    }


def measure_under_load(task: str, iterations: int, busy_counts, env=None, nice: int | None = None) -> list[dict]:
    """One row per count of busy loops (0 = the machine as it is): the load average before, then time_training
    with that many loops running, both at niceness nice (on a shared machine a negative one, as root, puts other
    users' work behind ours and the loops). A 1-iteration run first fills warp's kernel cache, untimed."""
    time_training(task, 1, env, nice)
    rows = []
    for count in busy_counts:
        before = load_average()
        loops = start_busy_loops(count, nice)
        try:
            time.sleep(1.0)  # let the loops take their cores before the clock starts
            row = {"busy_loops": count, "load_average_before": before, **time_training(task, iterations, env, nice)}
        finally:
            stop_busy_loops(loops)
        rows.append(row)
        print(f"[cpu_load] {count} busy loop(s): {row['wall_s']} s, {row['iteration_s_median']} s an iteration")
    return rows


def slowdowns(rows: list[dict]) -> dict:
    """wall and per-iteration time of each loaded row over the row with no busy loop (absent without one)."""
    base = next((row for row in rows if row["busy_loops"] == 0), None)
    if base is None:
        return {}
    return {
        f"{row['busy_loops']}_busy": {
            "wall": round(row["wall_s"] / base["wall_s"], 2),
            "iteration": round(row["iteration_s_median"] / base["iteration_s_median"], 2),
        }
        for row in rows
        if row["busy_loops"]
    }


def markdown(results: dict) -> str:
    """The benchmark page: the setting, one table row per load, and the slowdowns."""
    lines = [
        f"# CPU training under load, {results['date']}",
        "",
        f"`{results['command']}` on {results['cpu_count']} cores ({results['cpu']}), torch {results['torch']}, "
        f"extra environment: {results['env'] or 'none'}, niceness {results['nice']}. {results['note']}",
        "",
        "| busy loops | load before | wall | iteration (median) | collection | learning (median / max) |",
        "|---|---|---|---|---|---|",
    ]
    for row in results["rows"]:
        lines.append(
            f"| {row['busy_loops']} | {row['load_average_before']:.2f} | {row['wall_s']:.1f} s | "
            f"{row['iteration_s_median']:.2f} s | {row['collection_s_median']:.2f} s | "
            f"{row['learning_s_median']:.2f} / {row['learning_s_max']:.2f} s |"
        )
    for name, ratio in results["slowdown"].items():
        busy = name.replace("_", " ")
        lines.append(f"\nWith {busy} loop(s): {ratio['wall']}x the wall time, {ratio['iteration']}x an iteration.")
    cpu_line = next((row["cpu_line"] for row in results["rows"] if row["cpu_line"]), "")
    if cpu_line:
        lines.append(f"\ntrain.py said: `{cpu_line}`")
    return "\n".join(lines) + "\n"


def complete_flags(args) -> None:
    """Check scripts/cpu_load_benchmark.py's flags (ValueError), make --env a dict and fill in the output folder."""
    if args.iterations < 1 or min(args.busy) < 0:
        raise ValueError("--iterations must be positive and --busy counts not negative")
    if any("=" not in item or not item.split("=", 1)[0] for item in args.env):
        raise ValueError(f"--env takes KEY=VALUE, got {args.env}")
    args.env = dict(item.split("=", 1) for item in args.env)
    args.out = args.out or os.path.join(log_root(), "benchmarks")


def cpu_model() -> str:
    """The CPU's model name from /proc/cpuinfo ('unknown' elsewhere)."""
    try:
        return next(line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name"))
    except (OSError, StopIteration):
        return "unknown"


def run_cpu_load(args) -> int:
    """Measure every --busy count (args complete_flags'd), print the page and write <date>_cpu_load[_<label>].json
    and .md in args.out; 2 where they exist (without --force), else 0."""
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
