"""Running a seed sweep's training runs: one process per seed, a few at a time on one device, each with its log; and
finding each run's result JSON afterwards."""

from __future__ import annotations

import glob
import os
import re
import subprocess
import time


def run_parallel(commands: dict, parallel: int, log_dir: str) -> dict:
    """Run every seed's command (an argv list), at most `parallel` at once, its stdout and stderr into
    log_dir/seed<seed>.log; returns {seed: exit code}. Runs still going when this is interrupted are terminated,
    so none trains on unattended."""
    pending, running, codes = sorted(commands.items()), {}, {}
    try:
        while pending or running:
            while pending and len(running) < parallel:
                seed, argv = pending.pop(0)
                log = open(os.path.join(log_dir, f"seed{seed}.log"), "w")
                running[seed] = (subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT), log)
                print(f"[sweep] started seed {seed} (log {log.name})", flush=True)
            for seed, (proc, log) in list(running.items()):
                if proc.poll() is not None:
                    log.close()
                    codes[seed] = proc.returncode
                    del running[seed]
                    print(f"[sweep] seed {seed} finished (exit {proc.returncode})", flush=True)
            time.sleep(0.5)
    finally:
        for proc, log in running.values():
            proc.terminate()
            proc.wait()
            log.close()
    return codes


def speedrun_results(folder: str, task: str, seeds: list) -> list:
    """The speedrun JSONs of task and seeds in folder, by speedrun.py's names <date>_<card>_<task>_seed<seed>.json
    (the card's slug has no underscore, so a longer task whose name ends in this one's is not matched)."""
    names = {f"{task}_seed{seed}.json" for seed in seeds}
    found = []
    for path in glob.glob(os.path.join(glob.escape(folder), "*.json")):
        date, _, rest = os.path.basename(path).partition("_")
        card, _, tail = rest.partition("_")
        if re.fullmatch(r"\d{4}-\d{2}-\d{2}", date) and card and tail in names:
            found.append(path)
    return sorted(found)


def result_written_since(folder: str, task: str, seed: int, since: float) -> str | None:
    """The newest speedrun JSON of task and seed in folder written at or after `since` (time.time()), None if none."""
    fresh = [path for path in speedrun_results(folder, task, [seed]) if os.path.getmtime(path) >= since]
    return max(fresh, key=os.path.getmtime, default=None)


def last_line(path: str) -> str:
    """The last non-empty line of a log ('(empty log)' if none): why a run failed, usually."""
    with open(path, errors="replace") as f:
        lines = [line.strip() for line in f if line.strip()]
    return lines[-1] if lines else "(empty log)"


def sweep_speedruns(commands: dict, folder: str, task: str, parallel: int) -> dict:
    """Run every seed's speedrun.py command (writing its JSON into folder), `parallel` at once; returns {seed: its
    result JSON}. RuntimeError naming every seed that failed, with its log's last line."""
    start = time.time()
    codes = run_parallel(commands, parallel, folder)
    found = {seed: result_written_since(folder, task, seed, start) for seed in commands}
    failed = [seed for seed in sorted(commands) if codes[seed] != 0 or found[seed] is None]
    if failed:
        logs = {seed: os.path.join(folder, f"seed{seed}.log") for seed in failed}
        raise RuntimeError(
            "; ".join(f"seed {s} exited {codes[s]}: {last_line(logs[s])} (log {logs[s]})" for s in failed)
        )
    return found
