"""Experiment bookkeeping: TensorBoard scalars -> CSV rows, time-to-threshold, figures and results README."""

import csv
import json
import os

from torch.utils.tensorboard import SummaryWriter

from grasp_gym.lab.report import write_report
from grasp_gym.lab.run_logs import first_reaching, read_csv, scalar_rows, write_csv


def _write_events(folder, successes):
    """A real event file as rsl-rl's logger writes it: 1 s collection + 0.5 s update per iteration."""
    writer = SummaryWriter(log_dir=folder)
    for it, s in enumerate(successes):
        writer.add_scalar("Perf/collection_time", 1.0, it)
        writer.add_scalar("Perf/learning_time", 0.5, it)
        writer.add_scalar("Success/grasp", s, it)
        writer.add_scalar("Train/mean_reward", 10.0 * s, it)
        writer.add_scalar("Episode/rew_task", 5.0 * s, it)
        writer.add_scalar("Curriculum/stage", 0.0 if it < 3 else 1.0, it)
    writer.close()


def test_rows_wall_clock_and_threshold(tmp_path):
    _write_events(str(tmp_path), [0.0, 0.2, 0.4, 0.6, 0.8, 0.9, 0.9])
    rows = scalar_rows(str(tmp_path), num_envs=10, steps_per_env=24)
    assert [r["iteration"] for r in rows] == list(range(7))
    assert rows[3]["env_steps"] == 4 * 10 * 24
    assert rows[3]["wall_s"] == 6.0  # four iterations of 1.5 s
    # mean of the last 2 values reaches 0.7 at iteration 4 ((0.6 + 0.8) / 2)
    assert first_reaching(rows, "Success/grasp", 0.7, window=2)["iteration"] == 4
    assert first_reaching(rows, "Success/grasp", 0.95, window=2) is None
    # window 1: the first row at or above it, as a speedrun times its evaluation points
    points = [{"iteration": i, "reach_rate": r} for i, r in enumerate([0.2, 0.95, 0.5, 0.97])]
    assert first_reaching(points, "reach_rate", 0.9, window=1)["iteration"] == 1
    assert first_reaching(points, "reach_rate", 0.96, window=1)["iteration"] == 3
    assert first_reaching(points, "reach_rate", 0.99, window=1) is None
    write_csv(rows, str(tmp_path / "s.csv"))
    back = read_csv(str(tmp_path / "s.csv"))
    assert back[4]["Success/grasp"] == rows[4]["Success/grasp"] and back[4]["Success/lift"] is None


def test_report_draws_figures_and_table(tmp_path):
    runs = tmp_path / "runs"
    for task, curve, rate in (("franka_grasp_snn", [0.1, 0.5, 0.9], 0.912), ("franka_grasp_ann", [0.1, 0.2, 0.4], 0.4)):
        folder = runs / f"{task}_seed1"
        folder.mkdir(parents=True)
        events = tmp_path / f"ev_{task}"
        _write_events(str(events), curve)
        write_csv(scalar_rows(str(events), 8192, 24), str(folder / "scalars.csv"))
        (folder / "meta.json").write_text(json.dumps({"task": task, "seed": 1, "card": "TEST CARD"}))
        (folder / "eval.json").write_text(
            json.dumps({"episodes": 1000, "grasp_rate": rate, "grasp_ci": [rate - 0.02, rate + 0.02], "lift_rate": 0.0})
        )
    (tmp_path / "notes.md").write_text("These runs are made up for the test.\n")
    readme = write_report(str(tmp_path))
    text = open(readme).read()
    assert "These runs are made up for the test." in text  # notes.md is carried into the page
    assert "| SNN + CRL | ≈ 80 % | 91.2 % (1 seed) | 91.2 % (89.2–93.2)" in text
    assert "| ANN + CRL | ≈ 50 % | 40.0 % (1 seed) | 40.0 %" in text and "TEST CARD" in text
    assert "| 1 | 1 M | 0.1 min | TEST CARD |" in text  # seed 1; 3 x 8192 x 24 = 0.59 M steps in 3 x 1.5 s
    assert "Not run yet: SNN vanilla, ANN vanilla." in text
    for png in ("success_vs_steps.png", "return_vs_steps.png", "reward_components.png"):
        assert os.path.getsize(tmp_path / png) > 1000
    with open(tmp_path / "summary.csv") as f:  # one row per run: what a published page keeps
        rows = [
            {k: float(v) if k in ("grasp_rate", "iterations", "env_steps") else v for k, v in row.items()}
            for row in csv.DictReader(f)
        ]
    assert [(r["grasp_rate"], r["iterations"], r["env_steps"]) for r in rows] == [
        (0.4, 3, 3 * 8192 * 24),
        (0.912, 3, 3 * 8192 * 24),
    ]
    # a page drawn elsewhere (results/<name>/ to publish) holds the README, figures and summary, not the runs
    page = tmp_path / "page"
    write_report(str(page), str(tmp_path))
    assert sorted(os.listdir(page)) == [
        "README.md",
        "return_vs_steps.png",
        "reward_components.png",
        "success_vs_steps.png",
        "summary.csv",
    ]


def test_time_to_threshold_uses_the_checkpoint_evaluations(tmp_path):
    runs = tmp_path / "runs"
    for task, with_curve in (("franka_grasp_snn", True), ("franka_grasp_ann", False)):
        folder = runs / f"{task}_seed1"
        folder.mkdir(parents=True)
        events = tmp_path / f"ev_{task}"
        _write_events(str(events), [0.0, 0.1, 0.2])  # training success stays low: the stochastic policy
        write_csv(scalar_rows(str(events), 8192, 24), str(folder / "scalars.csv"))
        (folder / "meta.json").write_text(json.dumps({"task": task, "seed": 1, "card": "TEST CARD"}))
        if with_curve:  # play.py --curve: deterministic grasp rates of the checkpoints of iterations 0, 1, 2
            points = [{"iteration": it, "grasp_rate": r, "lift_rate": 0.0} for it, r in enumerate([0.3, 0.75, 0.92])]
            (folder / "eval_curve.json").write_text(json.dumps({"episodes_per_point": 1000, "points": points}))
    text = open(write_report(str(tmp_path))).read()
    # wall-clock after iterations 0, 1, 2: 1.5, 3.0, 4.5 s; 50 % and 70 % first reached at iteration 1, 80 and 90 at 2
    assert "| franka_grasp_snn_seed1 | 3 s | 3 s | 4 s | 4 s | 1 |" in text
    assert "| franka_grasp_ann_seed1 *(train)* | — | — | — | — | 1 |" in text


def test_report_gives_the_spread_over_seeds(tmp_path):
    runs = tmp_path / "runs"
    for seed, rate in ((1, 0.9), (2, 0.5)):
        folder = runs / f"franka_grasp_snn_seed{seed}"
        folder.mkdir(parents=True)
        events = tmp_path / f"ev_{seed}"
        _write_events(str(events), [0.0, rate, rate])
        write_csv(scalar_rows(str(events), 8192, 24), str(folder / "scalars.csv"))
        (folder / "meta.json").write_text(json.dumps({"task": "franka_grasp_snn", "seed": seed, "card": "TEST CARD"}))
        (folder / "eval.json").write_text(
            json.dumps({"episodes": 1000, "grasp_rate": rate, "grasp_ci": [rate - 0.02, rate + 0.02], "lift_rate": 0.0})
        )
    text = open(write_report(str(tmp_path))).read()
    # mean of 90 % and 50 % is 70 %; each lies 20 points from it (the std over seeds, ddof 0)
    assert "| SNN + CRL | ≈ 80 % | 70.0 ± 20.0 % | 90.0 % (88.0–92.0), 50.0 % (48.0–52.0) |" in text
    assert "| 1000, 1000 | 1, 2 |" in text
