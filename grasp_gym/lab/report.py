"""The experiment report: curves as PNGs and a results folder's README.md, drawn only from files under its runs/."""

from __future__ import annotations

import json
import os
from collections import defaultdict

from grasp_gym.lab.paper_configs import LABELS, PAPER_SUCCESS
from grasp_gym.lab.report_figures import plot_components, plot_curves
from grasp_gym.lab.run_logs import first_reaching, read_csv

THRESHOLDS = (0.5, 0.7, 0.8, 0.9)


def load_runs(runs_dir: str) -> dict:
    """{task: [run dict with 'rows', 'eval', 'meta', 'name']}, from <folder>/runs/<task>_seed<k>/."""
    runs = defaultdict(list)
    for name in sorted(os.listdir(runs_dir)) if os.path.isdir(runs_dir) else []:
        folder = os.path.join(runs_dir, name)
        meta_path = os.path.join(folder, "meta.json")
        if not os.path.isfile(meta_path):
            continue
        with open(meta_path) as f:
            meta = json.load(f)
        run = {"name": name, "meta": meta, "rows": read_csv(os.path.join(folder, "scalars.csv")), "eval": None}
        eval_path = os.path.join(folder, "eval.json")
        if os.path.isfile(eval_path):
            with open(eval_path) as f:
                run["eval"] = json.load(f)
        run["curve"] = eval_curve_rows(os.path.join(folder, "eval_curve.json"), run["rows"])
        runs[meta["task"]].append(run)
    return dict(runs)


def eval_curve_rows(path: str, rows: list) -> list | None:
    """play.py --curve points joined with the training rows: [{iteration, env_steps, wall_s, grasp, lift}].

    None where the run has no eval_curve.json; points whose iteration the rows lack are dropped."""
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        points = json.load(f)["points"]
    by_iteration = {int(r["iteration"]): r for r in rows}
    out = []
    for pt in points:
        row = by_iteration.get(int(pt["iteration"]))
        if row is not None:
            out.append(
                {
                    "iteration": int(pt["iteration"]),
                    "env_steps": row["env_steps"],
                    "wall_s": row["wall_s"],
                    "Eval/grasp": pt.get("grasp_rate"),
                    "Eval/lift": pt.get("lift_rate"),
                }
            )
    return out


def _mean_std(rates: list) -> str:
    """Mean ± std (over seeds, ddof 0 as the figures' bands) of grasp rates in %; one seed: its value alone."""
    import numpy as np

    values = 100.0 * np.array(rates, dtype=float)
    if len(values) == 1:
        return f"{values[0]:.1f} % (1 seed)"
    return f"{values.mean():.1f} ± {values.std():.1f} %"


def _fmt_time(row) -> str:
    return "—" if row is None else f"{row['wall_s']:.0f} s"


def readme_text(runs: dict, energy_md: str | None = None, notes_md: str | None = None) -> str:
    """<folder>/README.md: paper vs ours, time to thresholds, provenance of every number (notes.md, if any, first)."""
    lines = [
        "# Results: the paper's 2×2 experiment on our stack",
        "",
        "Every number here is read from the experiment's runs (written by `scripts/experiment.py run`; each "
        "run's `train_cfg.yaml`, `env_cfg.yaml` and `meta.json` hold its settings) and listed per run in "
        "`summary.csv` beside this page; redraw it with `python scripts/experiment.py report "
        "--runs <experiment folder> --out <this folder>`.",
        "",
    ]
    if notes_md:
        lines += [notes_md.strip(), ""]
    lines += [
        "| config | paper | ours: mean ± std over seeds | ours per seed: grasp success (95 % CI) | "
        "lift success | episodes | seeds | env steps | training wall-clock | card |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for task in [t for t in PAPER_SUCCESS if t in runs] + sorted(set(runs) - set(PAPER_SUCCESS)):
        task_runs = runs[task]
        evals = [r["eval"] for r in task_runs if r["eval"]]
        if evals:
            rates = ", ".join(
                f"{100 * e['grasp_rate']:.1f} % ({100 * e['grasp_ci'][0]:.1f}–{100 * e['grasp_ci'][1]:.1f})"
                for e in evals
            )
            lifts = ", ".join(f"{100 * e['lift_rate']:.1f} %" for e in evals)
            episodes = ", ".join(str(e["episodes"]) for e in evals)
            spread = _mean_std([e["grasp_rate"] for e in evals])
        else:
            rates = lifts = episodes = spread = "not evaluated"
        steps = ", ".join(f"{r['rows'][-1]['env_steps'] / 1e6:.0f} M" for r in task_runs)
        cards = ", ".join(sorted({r["meta"].get("card", "?") for r in task_runs}))
        walls = ", ".join(f"{r['rows'][-1]['wall_s'] / 60:.1f} min" for r in task_runs)
        seeds = ", ".join(str(r["meta"].get("seed", "?")) for r in task_runs)
        lines.append(
            f"| {LABELS.get(task, task)} | {PAPER_SUCCESS.get(task, '—')} | {spread} | {rates} | {lifts} | "
            f"{episodes} | {seeds} | {steps} | {walls} | {cards} |"
        )
    missing = [LABELS[t] for t in PAPER_SUCCESS if t not in runs]
    if missing:
        lines += ["", f"Not run yet: {', '.join(missing)}."]
    lines += [
        "",
        "Grasp success: the fraction of evaluation episodes (deterministic policy, randomized cube poses) "
        "in which both pads held the cube, squeezing, for 10 consecutive decisions; lift: the same while the "
        "cube was ≥ 4 cm above its rest height (docs/rewards.md).",
        "",
        "## Wall-clock time to reach a grasp success rate",
        "",
        "Where a run has `eval_curve.json` (`play.py --curve`: every saved checkpoint evaluated with the "
        "deterministic policy): the first checkpoint at or above the rate. Otherwise training-time success "
        "(stochastic policy, mean of the last 5 iterations), marked *(train)*. Wall-clock: collection + update "
        "as logged by rsl-rl, up to that iteration.",
        "",
        "| run | " + " | ".join(f"{int(100 * t)} %" for t in THRESHOLDS) + " | concurrent runs |",
        "|---|" + "---|" * (len(THRESHOLDS) + 1),
    ]
    for _, task_runs in sorted(runs.items()):
        for run in task_runs:
            if run.get("curve"):
                cells = [_fmt_time(first_reaching(run["curve"], "Eval/grasp", t, window=1)) for t in THRESHOLDS]
                name = run["name"]
            else:
                cells = [_fmt_time(first_reaching(run["rows"], "Success/grasp", t)) for t in THRESHOLDS]
                name = f"{run['name']} *(train)*"
            lines.append(f"| {name} | " + " | ".join(cells) + f" | {run['meta'].get('concurrent_runs', 1)} |")
    lines += [
        "",
        "![success](success_vs_steps.png)",
        "",
        "![return](return_vs_steps.png)",
        "",
        "![components](reward_components.png)",
        "",
    ]
    if energy_md:
        lines += ["## Energy of our trained policies", "", energy_md.strip(), ""]
    return "\n".join(lines)


def _first(run: dict, threshold: float) -> dict | None:
    """The first row at or above a grasp rate: checkpoint evaluations where the run has them, else training."""
    if run.get("curve"):
        return first_reaching(run["curve"], "Eval/grasp", threshold, window=1)
    return first_reaching(run["rows"], "Success/grasp", threshold)


def summary_rows(runs: dict) -> list:
    """One flat row per run (the published numbers of an experiment): settings, final evaluation, time to 50 / 90 %."""
    rows = []
    for task, task_runs in sorted(runs.items()):
        for run in task_runs:
            meta, last, ev = run["meta"], run["rows"][-1], run["eval"] or {}
            low, high = ev.get("grasp_ci") or (None, None)
            row = {
                "task": task,
                "label": LABELS.get(task, task),
                "seed": meta.get("seed"),
                "card": meta.get("card"),
                "concurrent_runs": meta.get("concurrent_runs", 1),
                "iterations": int(last["iteration"]) + 1,
                "env_steps": int(last["env_steps"]),
                "train_wall_s": last["wall_s"],
                "episodes": ev.get("episodes"),
                "grasp_rate": ev.get("grasp_rate"),
                "grasp_ci_low": low,
                "grasp_ci_high": high,
                "lift_rate": ev.get("lift_rate"),
                "first_source": "eval" if run.get("curve") else "train",
            }
            for threshold in (0.5, 0.9):
                hit = _first(run, threshold)
                row[f"first_{int(100 * threshold)}_iteration"] = None if hit is None else int(hit["iteration"])
                row[f"first_{int(100 * threshold)}_wall_s"] = None if hit is None else hit["wall_s"]
            rows.append(row)
    return rows


def write_summary(runs: dict, folder: str) -> str:
    """summary.csv in folder (summary_rows, one row per run); returns its path."""
    from grasp_gym.lab.run_logs import write_csv

    path = os.path.join(folder, "summary.csv")
    write_csv(summary_rows(runs), path)
    return path


def write_report(results_dir: str, runs_dir: str | None = None) -> str:
    """Draw the three figures, write summary.csv and README.md into results_dir from the runs of runs_dir
    (default: results_dir; a published page keeps only these files, its raw runs stay under logs/); return the
    README path. results_dir's energy.md and notes.md, where present, go into the README."""
    runs_dir = results_dir if runs_dir is None else runs_dir
    runs = load_runs(os.path.join(runs_dir, "runs"))
    if not runs:
        raise FileNotFoundError(f"no runs with meta.json under {runs_dir}/runs")
    os.makedirs(results_dir, exist_ok=True)
    success_png = os.path.join(results_dir, "success_vs_steps.png")
    if all(run.get("curve") for task_runs in runs.values() for run in task_runs):
        plot_curves(
            runs,
            "Eval/grasp",
            "grasp success (evaluation of checkpoints, %)",
            success_png,
            scale=100.0,
            source="curve",
            limits=(0.0, 100.0),
        )
    else:
        plot_curves(
            runs, "Success/grasp", "grasp success (training episodes, %)", success_png, scale=100.0, limits=(0.0, 100.0)
        )
    plot_curves(runs, "Train/mean_reward", "mean episode return", os.path.join(results_dir, "return_vs_steps.png"))
    snn = runs.get("franka_grasp_snn") or next(iter(runs.values()))
    plot_components(snn[0], os.path.join(results_dir, "reward_components.png"))
    energy_path = os.path.join(results_dir, "energy.md")
    energy = open(energy_path).read() if os.path.isfile(energy_path) else None
    notes_path = os.path.join(results_dir, "notes.md")  # hand-written context, kept when the page is redrawn
    notes = open(notes_path).read() if os.path.isfile(notes_path) else None
    write_summary(runs, results_dir)
    path = os.path.join(results_dir, "README.md")
    with open(path, "w") as f:
        f.write(readme_text(runs, energy, notes))
    return path
