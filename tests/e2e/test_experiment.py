"""experiment.py run: the kernel-compiling warm-up before the measured runs, a failing one, and a whole toy run."""

import csv
import json
import os

from helpers import run_script

from grasp_gym import GRASP_GYM_ROOT_DIR


def test_failed_warm_up_stops_the_experiment_with_one_line(tmp_path):
    logs = tmp_path / "logs"
    results = os.path.join(GRASP_GYM_ROOT_DIR, "results")
    before = sorted(os.listdir(results))
    cmd = [
        "run",
        "--tasks",
        "franka_grasp_snn",
        "--max_iterations",
        "1",
        "--set",
        "env.nope=1",
    ]
    p = run_script("experiment.py", *cmd, log_dir=logs)
    assert p.returncode == 1
    (line,) = [x for x in p.stderr.splitlines() if x.startswith("error:")]
    assert "warm-up training of franka_grasp_snn exited 2" in line and "unknown config path 'env.nope'" in line
    # no training started, no results folder or run folder written; the default results folder is under the log
    # root, so the repository's results/ is never touched
    assert not logs.exists() and sorted(os.listdir(results)) == before


def test_runs_already_in_the_results_folder_are_not_replaced_without_force(tmp_path):
    (tmp_path / "runs" / "franka_grasp_snn_seed1").mkdir(parents=True)
    cmd = [
        "run",
        "--tasks",
        "franka_grasp_snn",
        "--out",
        str(tmp_path),
    ]
    p = run_script("experiment.py", *cmd, log_dir=tmp_path / "logs")
    assert p.returncode == 2 and "franka_grasp_snn_seed1 exists: pass --force to replace it" in p.stderr
    assert os.listdir(tmp_path) == ["runs"]


def test_run_trains_evaluates_and_reports_two_configs(tmp_path):
    """The whole experiment on the CPU at toy size: warm-ups of both tasks, two runs at once, evaluation, energy."""
    results, logs = tmp_path / "results", tmp_path / "logs"
    cmd = [
        "run",
        "--tasks",
        "franka_grasp_snn",
        "franka_grasp_ann",
        "--seeds",
        "1",
        "--max_iterations",
        "1",
        "--num_envs",
        "4",
        "--eval_episodes",
        "4",
        "--parallel",
        "2",
        "--out",
        str(results),
        "--set",
        "env.episode_length_s=3.0",  # the training's and, as trained, the evaluation's (10 s by default)
    ]
    p = run_script("experiment.py", *cmd, log_dir=logs, timeout=900)
    assert p.returncode == 0, p.stderr[-3000:]
    assert "warm-up (kernel compilation, 2 tasks)" in p.stdout
    for task in ("franka_grasp_snn", "franka_grasp_ann"):
        assert len(os.listdir(logs / task)) == 1  # the measured run only: warm-ups wrote to a throwaway folder
        run = results / "runs" / f"{task}_seed1"
        with open(run / "eval.json") as f:
            evaluation = json.load(f)
        assert evaluation["episodes"] == 4 and evaluation["episode_length_s"] == 3.0
        with open(run / "meta.json") as f:
            meta = json.load(f)
        assert meta["concurrent_runs"] == 2 and meta["checkpoint"] == "model_0.pt" and meta["card"] == "cpu"
        assert meta["overrides"] == ["env.episode_length_s=3.0"]
        with open(run / "scalars.csv") as f:
            rows = list(csv.DictReader(f))
        assert [r["env_steps"] for r in rows] == ["96"]  # 4 envs x 24 steps per env in the one iteration
        assert (run / "model_final.pt").is_file()
    with open(results / "energy.json") as f:
        assert json.load(f)["ann_checkpoint"].startswith("franka_grasp_ann/")
    readme = (results / "README.md").read_text()
    assert "| SNN + CRL | ≈ 80 % |" in readme and "| ANN + CRL | ≈ 50 % |" in readme
