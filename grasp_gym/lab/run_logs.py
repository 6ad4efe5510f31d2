"""Read a run's TensorBoard scalars (written by rsl-rl's logger) into per-iteration rows and CSV."""

from __future__ import annotations

import csv
import glob
import os

# the columns an experiment keeps, in order; missing tags become empty cells
COLUMNS = [
    "Success/grasp",
    "Success/lift",
    "Success/grasped_now",
    "Train/mean_reward",
    "Train/mean_episode_length",
    "Episode/rew_prox_align",
    "Episode/rew_grip_geom",
    "Episode/rew_task",
    "Episode/rew_pose",
    "Episode/rew_pose_penalty",
    "Episode/rew_lift",
    "Curriculum/stage",
    "Curriculum/dead_zone_fraction",
    "Geometry/d_mid",
    "Perf/collection_time",
    "Perf/learning_time",
    "Perf/total_fps",
    "Policy/mean_std",
]


def read_scalars(run_dir: str) -> dict:
    """{tag: {iteration: value}} of every scalar in the run's event files."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    if not glob.glob(os.path.join(run_dir, "events.out.tfevents.*")):
        raise FileNotFoundError(f"no TensorBoard event files in {run_dir}")
    acc = EventAccumulator(run_dir, size_guidance={"scalars": 0})
    acc.Reload()
    return {tag: {e.step: e.value for e in acc.Scalars(tag)} for tag in acc.Tags()["scalars"]}


def scalar_rows(run_dir: str, num_envs: int, steps_per_env: int) -> list:
    """One dict per iteration: iteration, env_steps, wall_s (cumulative collection + update) and COLUMNS."""
    scalars = read_scalars(run_dir)
    iterations = sorted(scalars.get("Perf/collection_time", {}))
    rows, wall = [], 0.0
    for it in iterations:
        wall += scalars["Perf/collection_time"][it] + scalars.get("Perf/learning_time", {}).get(it, 0.0)
        row = {"iteration": it, "env_steps": (it + 1) * num_envs * steps_per_env, "wall_s": round(wall, 3)}
        for tag in COLUMNS:
            row[tag] = scalars.get(tag, {}).get(it, "")
        rows.append(row)
    return rows


def write_csv(rows: list, path: str) -> None:
    """Write rows (dicts with the same keys) as CSV."""
    if not rows:
        raise ValueError(f"no rows to write to {path}")
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def read_csv(path: str) -> list:
    """Rows of a CSV written by write_csv, numbers as floats (empty cells as None)."""
    with open(path) as f:
        return [{k: (float(v) if v not in ("", None) else None) for k, v in row.items()} for row in csv.DictReader(f)]


def first_reaching(rows: list, key: str, threshold: float, window: int = 5) -> dict | None:
    """First row where the mean of `key` over the last `window` rows reaches threshold (None if never)."""
    values = []
    for row in rows:
        if row.get(key) is None:
            continue
        values.append(row[key])
        recent = values[-window:]
        if len(recent) == window and sum(recent) / window >= threshold:
            return row
    return None
