"""The experiment report's figures: success or return curves per task against env steps, and one run's reward
components."""

from __future__ import annotations

from grasp_gym.lab.paper_configs import LABELS


def _curve(runs: list, key: str, source: str = "rows"):
    """(env_steps, mean, std) over seeds, truncated to the shortest run; source "rows" (training log) or "curve"."""
    import numpy as np

    series = [[r[key] if r[key] is not None else np.nan for r in run[source]] for run in runs]
    length = min(len(s) for s in series)
    values = np.array([s[:length] for s in series], dtype=float)
    steps = np.array([r["env_steps"] for r in runs[0][source][:length]], dtype=float)
    return steps, np.nanmean(values, axis=0), np.nanstd(values, axis=0)


def plot_curves(
    runs: dict, key: str, ylabel: str, path: str, scale: float = 1.0, source: str = "rows", limits: tuple | None = None
) -> None:
    """One line per task (mean over seeds) with a ±std band (clipped to limits, e.g. 0-100 %), against env steps."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for task, task_runs in sorted(runs.items()):
        steps, mean, std = _curve(task_runs, key, source)
        ax.plot(steps / 1e6, scale * mean, label=f"{LABELS.get(task, task)} (n={len(task_runs)})")
        low, high = scale * (mean - std), scale * (mean + std)
        if limits is not None:
            low, high = low.clip(*limits), high.clip(*limits)
        ax.fill_between(steps / 1e6, low, high, alpha=0.2)
    ax.set_xlabel("env steps (millions)")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_components(run: dict, path: str) -> None:
    """Episode sums of each reward component of one run, with the curriculum's stage switch dashed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = run["rows"]
    steps = [r["env_steps"] / 1e6 for r in rows]
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for key in ("rew_prox_align", "rew_grip_geom", "rew_task", "rew_pose", "rew_pose_penalty"):
        col = f"Episode/{key}"
        if any(r.get(col) is not None for r in rows):
            ax.plot(steps, [r.get(col) for r in rows], label=key[4:])
    switch = next((r for r in rows if (r.get("Curriculum/stage") or 0) >= 1), None)
    if switch is not None:
        ax.axvline(switch["env_steps"] / 1e6, linestyle="--", color="k", label="stage II")
    ax.set_xlabel("env steps (millions)")
    ax.set_ylabel("episode sum")
    ax.set_title(f"reward components — {run['name']}")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
