"""Statistics of a seed sweep (numpy only): each run's Wilson interval, the interquartile mean (IQM) over the runs
with its stratified-bootstrap 95 % interval as rliable computes them (Agarwal et al., "Deep Reinforcement Learning
at the Edge of the Statistical Precipice", NeurIPS 2021; google-research/rliable), and the sweep's aggregate."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from grasp_gym.eval.wilson import wilson_interval

__all__ = ["wilson_interval", "iqm", "stratified_bootstrap_iqm_ci", "aggregate"]

# resamples of the published interval: rliable's default for interval estimates. With 2000, the lower bound of ten
# seeds with two at 0 % moved by 4 points between bootstrap seeds; 50 000 resamples of ten runs take milliseconds
AGGREGATE_REPS = 50_000


def _trimmed_rows(rows: np.ndarray) -> np.ndarray:
    """The IQM of each row of a 2-D array (all rows have the same length, so the same count is cut)."""
    n = rows.shape[1]
    cut = int(0.25 * n)  # rounded down, as scipy.stats.trim_mean does
    return np.sort(rows, axis=1)[:, cut : n - cut].mean(axis=1)


def iqm(values) -> float:
    """Interquartile mean: the mean of the middle 50 % of the values, pooled over tasks.

    The convention is rliable's (metrics.aggregate_iqm = scipy.stats.trim_mean(x, 0.25, axis=None)): sort the n
    values, drop int(0.25 n) from each end (rounded down), average the rest. So [0, 1, ..., 9] drops 2 at each end
    and gives mean(2..7) = 4.5; [0, 1, ..., 7] drops 2 and gives mean(2..5) = 3.5; with n < 4 nothing is dropped
    and it is the plain mean."""
    x = np.asarray(values, dtype=float).ravel()
    if x.size == 0 or not np.all(np.isfinite(x)):
        raise ValueError(f"iqm needs at least one finite value, got {list(x)}")
    return float(_trimmed_rows(x[None, :])[0])


def _strata(values) -> list[np.ndarray]:
    """The runs of each task: a 1-D sequence is one task; a 2-D array is rliable's (runs, tasks) layout; a mapping
    {task: runs} may give the tasks different numbers of runs."""
    if isinstance(values, Mapping):
        strata = [np.asarray(v, dtype=float).ravel() for v in values.values()]
    else:
        array = np.asarray(values, dtype=float)
        if array.ndim not in (1, 2):
            raise ValueError(f"values must be 1-D (runs) or 2-D (runs, tasks), got shape {array.shape}")
        strata = [array] if array.ndim == 1 else [array[:, task] for task in range(array.shape[1])]
    if not strata or any(s.size == 0 for s in strata):
        raise ValueError("every task needs at least one run")
    if not all(np.all(np.isfinite(s)) for s in strata):
        raise ValueError("values must be finite")
    return strata


def stratified_bootstrap_iqm_ci(values, reps: int = 2000, alpha: float = 0.05, seed: int = 0) -> tuple[float, float]:
    """Percentile interval (1 - alpha) of the IQM by rliable's stratified bootstrap over runs.

    Each of `reps` resamples draws, within every task (stratum), as many runs as the task has, with replacement,
    from that task's own runs (rliable's StratifiedBootstrap with task_bootstrap=False: the uncertainty of the same
    tasks run with other seeds); the IQM of the pooled resample is one bootstrap value. The interval is their
    alpha/2 and 1 - alpha/2 percentiles (numpy's linear interpolation; rliable's default method "percentile"). With
    one task this is the plain bootstrap over seeds. Deterministic for a seed; the draws are numpy's Generator, not
    rliable's, so its bounds differ from rliable's at the same seed by the bootstrap's noise only."""
    if int(reps) != reps or reps < 1:
        raise ValueError(f"reps must be a positive integer, got {reps}")
    if not 0.0 < alpha < 1.0:
        raise ValueError(f"alpha must lie in (0, 1), got {alpha}")
    rng = np.random.default_rng(seed)
    resamples = np.concatenate([s[rng.integers(0, s.size, size=(int(reps), s.size))] for s in _strata(values)], axis=1)
    lo, hi = np.percentile(_trimmed_rows(resamples), [100 * alpha / 2, 100 * (1 - alpha / 2)])
    return float(lo), float(hi)


def _median_or_never(iterations: list) -> float | None:
    """Median of iterations where None is 'never reached' (later than any): None when the median is never."""
    ordered = sorted(iterations, key=lambda i: float("inf") if i is None else i)
    middle = ordered[(len(ordered) - 1) // 2 : len(ordered) // 2 + 1]
    return None if any(i is None for i in middle) else float(np.mean(middle))


def aggregate(runs: list, threshold: float = 0.9) -> dict:
    """The sweep's summary of its runs' final_success (fractions): how many runs reached threshold, the worst run,
    the IQM and its 95 % stratified-bootstrap interval (one task: the bootstrap over seeds; AGGREGATE_REPS
    resamples, seed 0); and, where the runs carry "iterations_to", the median over runs of the iteration that first
    reached threshold (None when at least half never did)."""
    if not runs:
        raise ValueError("aggregate needs at least one run")
    finals = np.array([run["final_success"] for run in runs], dtype=float)
    if not np.all((finals >= 0.0) & (finals <= 1.0)):
        raise ValueError(f"final_success must be fractions in [0, 1], got {list(finals)}")
    key = f"{threshold:g}"
    out = {
        "runs": len(runs),
        f"seeds_at_{key}": int(np.sum(finals >= threshold)),
        "min": float(finals.min()),
        "iqm": iqm(finals),
        "iqm_ci95": list(stratified_bootstrap_iqm_ci(finals, reps=AGGREGATE_REPS)),
    }
    if all(key in run.get("iterations_to", {}) for run in runs):
        out[f"median_iteration_to_{key}"] = _median_or_never([run["iterations_to"][key] for run in runs])
    return out
