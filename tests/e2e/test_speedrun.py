"""scripts/speedrun.py at toy size on the CPU: the start-up phases, evaluation points on the fixed episodes, the
result JSON and its table; a second run of the same day, card, task and seed is refused, one into another folder
keeps the first run's policy."""

import json
import os

import pytest
from helpers import run_script


def test_speedrun_writes_phases_points_and_time_to_thresholds(tmp_path):
    args = [
        "--task",
        "franka_reach_snn",
        "--num_envs",
        "4",
        "--max_iterations",
        "4",
        "--chunk",
        "2",
        "--eval_episodes",
        "4",
        "--metric",
        "reach",
        "--set",
        "env.episode_length_s=0.3",
        "--sim_device",
        "cpu",
        "--save_best",
    ]
    p = run_script("speedrun.py", *args, log_dir=tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    (name,) = [f for f in os.listdir(tmp_path / "speedrun") if f.endswith(".json")]
    assert name.endswith("_cpu_franka_reach_snn_seed1.json")
    with open(tmp_path / "speedrun" / name) as f:
        result = json.load(f)
    assert list(result["phases_s"]) == [
        "import_torch",
        "import_sim_rl",
        "cuda_init",
        "configs",
        "env_build",
        "runner_build",
        "env_warm_up",
        "policy_warm_up",
        "update_warm_up",
        "eval_env_build",
    ]
    assert result["startup_s"] == pytest.approx(sum(v for k, v in result["phases_s"].items() if k != "eval_env_build"))
    # 4 iterations in chunks of 2: an evaluation after iterations 1 and 3 (counted from 0), 4 envs x 24 steps each
    assert [(pt["iteration"], pt["env_steps"]) for pt in result["points"]] == [(1, 2 * 96), (3, 4 * 96)]
    for pt in result["points"]:
        assert pt["process_s"] == pytest.approx(result["startup_s"] + pt["train_s"]) and 0.0 <= pt["reach_rate"] <= 1.0
        # every success rate of the evaluation is kept, the untimed ones too
        assert {k for k in pt if k.endswith("_rate")} == {k for k in result["final"] if k.endswith("_rate")}
    assert set(result["time_to"]) == {"50", "90", "95"} and result["final"]["episodes"] == 4
    assert os.path.isfile(result["checkpoint"]) and "| franka_reach_snn | 1 | cpu |" in p.stdout
    assert result["best"]["checkpoint"] == result["checkpoint"][: -len(".pt")] + "_best.pt"
    assert os.path.isfile(result["best"]["checkpoint"])
    assert result["best"]["reach_rate"] == max(pt["reach_rate"] for pt in result["points"])
    again = run_script("speedrun.py", *args, log_dir=tmp_path)
    assert again.returncode == 2 and "exists: pass --force to replace it" in again.stderr
    resumed = run_script("speedrun.py", *args, "--force", "--checkpoint_path", result["checkpoint"], log_dir=tmp_path)
    assert resumed.returncode == 2 and "--checkpoint_path belong to train.py" in resumed.stderr
    assert os.path.isfile(result["checkpoint"])  # refused before anything was replaced
    bad = run_script("speedrun.py", *args, "--deadline_s", "0", log_dir=tmp_path)
    assert bad.returncode == 2 and "--deadline_s must be positive" in bad.stderr
    # the same day, task and seed into another folder: its own policy file, the first one's left as it was. Its
    # deadline came before the start-up ended: no training, but the result is written, the untrained policy evaluated
    with open(result["checkpoint"], "rb") as f:
        first_policy = f.read()
    other = run_script("speedrun.py", *args, "--out", str(tmp_path / "other"), "--deadline_s", "1", log_dir=tmp_path)
    assert other.returncode == 0, other.stderr[-3000:]
    with open(tmp_path / "other" / name) as f:
        second = json.load(f)
    assert second["deadline_s"] == 1.0 and second["iterations"] == 0 and second["points"] == []
    assert second["env_steps_per_s"] == 0.0 and second["final"]["episodes"] == 4
    assert os.path.basename(second["checkpoint"]).startswith(name[: -len(".json")] + "_")
    assert second["checkpoint"] != result["checkpoint"] and os.path.isfile(second["checkpoint"])
    with open(result["checkpoint"], "rb") as f:
        assert f.read() == first_policy
