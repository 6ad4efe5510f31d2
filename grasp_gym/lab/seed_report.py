"""A seed sweep's result from speedrun results (scripts/speedrun.py's JSON) of one task: seeds_<task>.json (every
run's final success with its Wilson interval, its times to 50 / 90 / 95 %, its early warning; the aggregate over
runs) and seeds_<task>.png (every seed's success curve)."""

from __future__ import annotations

import datetime
import json
import os

from grasp_gym.lab.card import card_slug
from grasp_gym.lab.seed_stats import aggregate, wilson_interval
from grasp_gym.paths import log_root, refuse_existing

THRESHOLDS = {"0.5": "50", "0.9": "90", "0.95": "95"}  # the seeds JSON's key -> the speedrun's time_to key
SPEEDRUN_KEYS = ("task", "seed", "card", "metric", "points", "time_to", "iterations", "final")
# what makes runs one recipe: a sweep mixing them would aggregate different experiments
SAME_IN_EVERY_RUN = ("task", "card", "metric", "num_envs", "overrides")


def default_out(card: str) -> str:
    """<log root>/results/<date>_<card>_seeds: the layout of results/, kept under the log root until published."""
    return os.path.join(log_root(), "results", f"{datetime.date.today().isoformat()}_{card_slug(card)}_seeds")


def load_speedruns(paths: list) -> list:
    """The speedrun results in the files; ValueError naming a file that is not one (FileNotFoundError if absent)."""
    results = []
    for path in paths:
        with open(path) as f:
            try:
                result = json.load(f)
            except json.JSONDecodeError as err:
                raise ValueError(f"{path} is not JSON: {err}") from None
        missing = [k for k in SPEEDRUN_KEYS if not isinstance(result, dict) or k not in result]
        if missing:
            raise ValueError(f"{path} is not a speedrun result: no {', '.join(missing)}")
        if not {result["metric"], "episodes"} <= set(result["final"]):
            raise ValueError(f"{path}: its final evaluation has no {result['metric']} or no episodes")
        results.append({**result, "source": os.path.abspath(path)})
    return results


def run_summary(result: dict) -> dict:
    """One run of the sweep: its final success (the fraction of the final evaluation's episodes) with the Wilson
    95 % interval, its iterations, and the seconds of training (and the iteration) of the first evaluation at or
    above each threshold (None: never), and its early-warning verdict if the speedrun gave one."""
    metric, final = result["metric"], result["final"]
    episodes = int(final["episodes"])
    successes = final.get(f"{metric[: -len('_rate')]}_successes", round(final[metric] * episodes))
    hits = {key: result["time_to"].get(name) for key, name in THRESHOLDS.items()}
    return {
        "seed": result["seed"],
        "final_success": float(final[metric]),
        "episodes": episodes,
        "wilson_95": list(wilson_interval(successes, episodes)),
        "iterations": result["iterations"],
        "time_to": {key: None if hit is None else hit["train_s"] for key, hit in hits.items()},
        "iterations_to": {key: None if hit is None else hit["iteration"] for key, hit in hits.items()},
        "warning": result.get("early_warning"),
        "speedrun": os.path.basename(result["source"]),
    }


def _one_value(results: list, key: str):
    """The value of key shared by every result; ValueError naming two results that differ."""
    first = results[0]
    for other in results[1:]:
        if other.get(key) != first.get(key):
            raise ValueError(
                f"the speedruns differ in {key}: {first.get(key)!r} in {first['source']}, "
                f"{other.get(key)!r} in {other['source']}"
            )
    return first.get(key)


def seeds_document(results: list, commit: str | None, concurrent_runs: int | None = None) -> dict:
    """The seeds JSON of speedrun results of one task and recipe, one per seed. commit: the checkout's, used
    unless the speedruns name their own (which must then agree)."""
    if not results:
        raise ValueError("no speedrun results to aggregate")
    shared = {key: _one_value(results, key) for key in SAME_IN_EVERY_RUN}
    seeds = [r["seed"] for r in results]
    if len(set(seeds)) != len(seeds):
        raise ValueError(f"a seed appears twice: {sorted(seeds)}")
    commits = {r["commit"] for r in results if r.get("commit")}
    if len(commits) > 1:
        raise ValueError(f"the speedruns were made at different commits: {sorted(commits)}")
    runs = [run_summary(r) for r in sorted(results, key=lambda r: r["seed"])]
    return {
        "task": shared["task"],
        "card": shared["card"],
        "commit": commits.pop() if commits else commit,
        "metric": shared["metric"],
        "num_envs": shared["num_envs"],
        "overrides": shared["overrides"] or [],
        "concurrent_runs": concurrent_runs,  # runs that shared the card (None: not known, runs made elsewhere)
        "runs": runs,
        "aggregate": aggregate(runs),
    }


def plot_seed_curves(results: list, path: str) -> None:
    """Success (%) against the iteration of every evaluation, one line per seed, with the 90 % goal dashed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.6, 4.0))
    for r in sorted(results, key=lambda r: r["seed"]):
        metric = r["metric"]
        ax.plot(
            [p["iteration"] for p in r["points"]],
            [100 * p[metric] for p in r["points"]],
            marker=".",
            label=f"{r['seed']}: {100 * r['final'][metric]:.1f} %",
        )
    ax.axhline(90, linestyle="--", color="k", linewidth=0.8)
    ax.set_xlabel("iteration (as logged, from 0)")
    ax.set_ylabel(f"{results[0]['metric'].replace('_rate', '')} success (%)")
    ax.set_ylim(-2, 102)
    ax.set_title(f"{results[0]['task']} on {results[0]['card']}: {len(results)} seeds", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(title="seed: final", fontsize=7, title_fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def sweep_outputs(out_dir: str, task: str) -> tuple:
    """The paths of a sweep's JSON and figure."""
    return os.path.join(out_dir, f"seeds_{task}.json"), os.path.join(out_dir, f"seeds_{task}.png")


def write_sweep(results: list, out_dir: str, commit: str | None, force: bool, concurrent_runs=None) -> dict:
    """seeds_<task>.json and seeds_<task>.png into out_dir (an existing one is replaced only with force);
    returns the document."""
    document = seeds_document(results, commit, concurrent_runs)
    json_path, png_path = sweep_outputs(out_dir, document["task"])
    refuse_existing([json_path, png_path], force)
    os.makedirs(out_dir, exist_ok=True)
    with open(json_path, "w") as f:
        json.dump(document, f, indent=1)
    plot_seed_curves(results, png_path)
    return document


def _verdict(warning) -> str:
    """The early warning's sentence for a table cell (the logger's message; a verdict without one as JSON)."""
    if warning is None:
        return "—"
    return warning.get("message") or json.dumps(warning)


def markdown_table(document: dict) -> str:
    """One row per seed (final success with its Wilson interval, seconds of training to each threshold, the early
    warning), then the aggregate line."""

    def seconds(value):
        return "—" if value is None else f"{value:.0f} s"

    lines = [
        "| seed | final success | Wilson 95 % | iterations | 50 / 90 / 95 % after | early warning |",
        "|---|---|---|---|---|---|",
    ]
    for run in document["runs"]:
        lo, hi = run["wilson_95"]
        times = " / ".join(seconds(run["time_to"][key]) for key in THRESHOLDS)
        warning = _verdict(run["warning"])
        lines.append(
            f"| {run['seed']} | {100 * run['final_success']:.1f} % | {100 * lo:.1f}–{100 * hi:.1f} % "
            f"| {run['iterations']} | {times} | {warning} |"
        )
    agg = document["aggregate"]
    lo, hi = agg["iqm_ci95"]
    lines.append(
        f"\n{document['task']} on {document['card']}: {agg['seeds_at_0.9']} of {agg['runs']} seeds ≥ 90 %, "
        f"min {100 * agg['min']:.1f} %, IQM {100 * agg['iqm']:.1f} % (95 % CI {100 * lo:.1f}–{100 * hi:.1f} %)"
    )
    return "\n".join(lines) + "\n"
