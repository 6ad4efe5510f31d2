"""experiment.py sweep-report on hand-written speedrun JSONs (the seeds JSON's fields, the figure, no overwrite without
--force, one-line errors), and sweep itself on the CPU: two seeds of the reach task trained by speedrun.py at once."""

import datetime
import json
import os
import subprocess

import pytest
from helpers import run_script, speedrun_result

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.eval.wilson import wilson_interval
from grasp_gym.lab.seed_stats import stratified_bootstrap_iqm_ci

HEAD = subprocess.run(["git", "rev-parse", "HEAD"], cwd=GRASP_GYM_ROOT_DIR, capture_output=True, text=True).stdout
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture
def speedruns(tmp_path):
    """Three seeds of issue 50's table as speedrun.py would have written them on an H200: 4 never grasps (and was
    warned), 5 and 7 reach about 86 %."""
    results = [
        speedrun_result(4, [0.001, 0.003, 0.0, 0.0, 0.0, 0.0], 0, early_warning={"dead_start": True}),
        speedrun_result(5, [0.004, 0.196, 0.627, 0.785, 0.809, 0.86], 865),
        speedrun_result(7, [0.007, 0.443, 0.851, 0.761, 0.855, 0.93], 863),
    ]
    paths = []
    for result in results:
        paths.append(str(tmp_path / f"2026-12-21_h200_franka_grasp_snn_seed{result['seed']}.json"))
        with open(paths[-1], "w") as f:
            json.dump(result, f)
    return paths


def test_sweep_report_writes_the_seeds_json_and_figure_and_replaces_them_only_with_force(tmp_path, speedruns):
    out = tmp_path / "page"
    p = run_script("experiment.py", "sweep-report", "--speedruns", *speedruns, "--out", out, log_dir=tmp_path / "logs")
    assert p.returncode == 0, p.stderr[-3000:]
    doc = json.loads((out / "seeds_franka_grasp_snn.json").read_text())
    assert doc["task"] == "franka_grasp_snn" and doc["card"] == "NVIDIA H200" and doc["commit"] == HEAD.strip()
    assert doc["overrides"] == [] and doc["concurrent_runs"] is None  # made elsewhere: not known
    assert [r["seed"] for r in doc["runs"]] == [4, 5, 7]
    run4, run5, run7 = doc["runs"]
    assert run4["final_success"] == 0.0 and run4["warning"] == {"dead_start": True} and run5["warning"] is None
    assert run5["wilson_95"] == pytest.approx(list(wilson_interval(865, 1000)))
    assert run5["time_to"] == {"0.5": 75.0, "0.9": None, "0.95": None}  # 62.7 % after 150 iterations x 0.5 s
    assert run7["time_to"] == {"0.5": 75.0, "0.9": 150.0, "0.95": None} and run7["iterations"] == 300
    agg = doc["aggregate"]
    assert agg["seeds_at_0.9"] == 0 and agg["min"] == 0.0 and agg["runs"] == 3
    assert agg["iqm"] == pytest.approx((0.0 + 0.865 + 0.863) / 3)
    assert agg["iqm_ci95"] == pytest.approx(list(stratified_bootstrap_iqm_ci([0.0, 0.865, 0.863], reps=50_000)))
    assert (out / "seeds_franka_grasp_snn.png").read_bytes()[:8] == PNG
    assert "0 of 3 seeds ≥ 90 %, min 0.0 %, IQM 57.6 %" in p.stdout
    before = (out / "seeds_franka_grasp_snn.json").read_text()
    again = run_script("experiment.py", "sweep-report", "--speedruns", *speedruns[:2], "--out", out, log_dir=None)
    (line,) = again.stderr.strip().splitlines()
    assert again.returncode == 2 and "seeds_franka_grasp_snn.json exists: pass --force to replace it" in line
    assert (out / "seeds_franka_grasp_snn.json").read_text() == before
    forced = run_script(
        "experiment.py", "sweep-report", "--speedruns", *speedruns[:2], "--out", out, "--force", log_dir=None
    )
    assert forced.returncode == 0, forced.stderr[-3000:]
    assert [r["seed"] for r in json.loads((out / "seeds_franka_grasp_snn.json").read_text())["runs"]] == [4, 5]


def test_sweep_report_goes_under_the_log_root_by_default(tmp_path, speedruns):
    logs = tmp_path / "logs"
    p = run_script("experiment.py", "sweep-report", "--speedruns", *speedruns, log_dir=logs)
    assert p.returncode == 0, p.stderr[-3000:]
    folder = logs / "results" / f"{datetime.date.today().isoformat()}_h200_seeds"
    assert sorted(os.listdir(folder)) == ["seeds_franka_grasp_snn.json", "seeds_franka_grasp_snn.png"]


def test_sweep_report_of_mixed_or_wrong_files_is_a_one_line_error(tmp_path, speedruns):
    h100 = {**json.loads(open(speedruns[0]).read()), "card": "NVIDIA H100 80GB HBM3", "seed": 9}
    (tmp_path / "h100.json").write_text(json.dumps(h100))
    cases = [
        ([speedruns[0], str(tmp_path / "h100.json")], "the speedruns differ in card: 'NVIDIA H200'"),
        ([speedruns[0], speedruns[0]], r"a seed appears twice: [4, 4]"),
        ([str(tmp_path / "missing.json")], "No such file or directory"),
    ]
    for files, message in cases:
        p = run_script("experiment.py", "sweep-report", "--speedruns", *files, "--out", tmp_path / "x", log_dir=None)
        (line,) = p.stderr.strip().splitlines()
        assert p.returncode == 2 and line.startswith("error: ") and message in line, line
    assert not (tmp_path / "x").exists()


@pytest.mark.parametrize(
    "args, message",
    [
        (["--seeds", "1", "1"], "--seeds must be distinct and >= 0"),
        (["--seeds", "1", "--task", "no_such_task"], "unknown task 'no_such_task'; registered: "),
        (["--seeds", "1", "--parallel", "0"], "--eval_episodes, --max_train_s and --deadline_s must be positive"),
        (["--seeds", "1", "--deadline_s", "-5"], "--eval_episodes, --max_train_s and --deadline_s must be positive"),
        (["--seeds", "1", "--num_envs", "0"], "--num_envs: must be a positive integer, got 0"),
    ],
)
def test_sweep_refuses_bad_flags_in_one_line(tmp_path, args, message):
    p = run_script("experiment.py", "sweep", *args, "--out", tmp_path / "out", log_dir=tmp_path / "logs")
    (line,) = p.stderr.strip().splitlines()
    assert p.returncode == 2 and message in line
    assert not (tmp_path / "out").exists()


def test_sweep_refuses_an_existing_result_before_training(tmp_path):
    (tmp_path / "speedrun").mkdir()
    (tmp_path / "speedrun" / "2026-12-20_cpu_franka_reach_snn_seed2.json").write_text("{}")
    p = run_script(
        "experiment.py", "sweep", "--task", "franka_reach_snn", "--seeds", "1", "2", "--out", tmp_path, log_dir=None
    )
    (line,) = p.stderr.strip().splitlines()
    assert p.returncode == 2 and "franka_reach_snn_seed2.json exists: pass --force to replace it" in line
    assert os.listdir(tmp_path / "speedrun") == ["2026-12-20_cpu_franka_reach_snn_seed2.json"]  # nothing started


def test_sweep_trains_two_seeds_at_once_and_writes_their_seeds_json(tmp_path):
    out = tmp_path / "out"
    cmd = ["sweep", "--task", "franka_reach_snn", "--seeds", "1", "2", "--parallel", "2", "--max_iterations", "2"]
    cmd += ["--chunk", "1", "--num_envs", "4", "--eval_episodes", "4", "--metric", "reach"]
    cmd += ["--set", "env.episode_length_s=0.3", "--deadline_s", "9999", "--out", out]
    p = run_script("experiment.py", *cmd, log_dir=tmp_path / "logs", timeout=240)
    assert p.returncode == 0, p.stderr[-3000:] + p.stdout[-3000:]
    doc = json.loads((out / "seeds_franka_reach_snn.json").read_text())
    assert doc["card"] == "cpu" and doc["metric"] == "reach_rate" and doc["concurrent_runs"] == 2
    assert doc["overrides"] == ["env.episode_length_s=0.3"] and doc["num_envs"] == 4
    assert [(r["seed"], r["iterations"], r["episodes"]) for r in doc["runs"]] == [(1, 2, 4), (2, 2, 4)]
    for run in doc["runs"]:
        speedrun = json.loads((out / "speedrun" / run["speedrun"]).read_text())
        assert [pt["iteration"] for pt in speedrun["points"]] == [0, 1]  # an evaluation after each chunk of 1
        assert speedrun["deadline_s"] == 9999.0  # passed on to every run
        assert run["final_success"] == speedrun["final"]["reach_rate"]
        k = speedrun["final"]["reach_successes"]
        assert run["wilson_95"] == pytest.approx(list(wilson_interval(k, 4)))
    assert (out / "seeds_franka_reach_snn.png").read_bytes()[:8] == PNG
    assert sorted(f for f in os.listdir(out / "speedrun") if f.endswith(".log")) == ["seed1.log", "seed2.log"]
