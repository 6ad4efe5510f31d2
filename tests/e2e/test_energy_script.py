"""scripts/energy.py: --paper's table, and --task's rates measured on real trained SNN and ANN checkpoints."""

import json
import os

import pytest
from helpers import run_script

SHORT = "env.episode_length_s=0.2"


def _run(script, *argv, log_dir):
    return run_script(script, *argv, log_dir=log_dir, timeout=600)


@pytest.fixture(scope="module")
def trained_pair(tmp_path_factory):
    log_dir = tmp_path_factory.mktemp("logs")
    for task in ("franka_grasp_snn", "franka_grasp_ann"):
        p = _run(
            "train.py",
            f"--task={task}",
            "--sim_device=cpu",
            "--num_envs=4",
            "--max_iterations=1",
            "--set",
            SHORT,
            log_dir=log_dir,
        )
        assert p.returncode == 0, p.stderr[-2000:]
    return log_dir


def _measure(log_dir, *extra):
    """energy.py --task on the trained pair: 4 envs, 3 decisions."""
    args = ["--task", "franka_grasp_snn", "--device", "cpu", "--num_envs", "4", "--steps", "3", *extra]
    return _run("energy.py", *args, log_dir=log_dir)


def test_energy_of_trained_policies(trained_pair):
    p = _measure(trained_pair)
    assert p.returncode == 0, p.stderr[-2000:]
    assert "Paper convention" in p.stdout and "SOP" in p.stdout
    (run,) = os.listdir(os.path.join(trained_pair, "franka_grasp_snn"))
    with open(os.path.join(trained_pair, "franka_grasp_snn", run, "energy.json")) as f:
        out = json.load(f)
    for rate in (*out["snn_rates"].values(), *out["ann_rates"].values()):
        assert 0.0 <= rate <= 1.0
    assert out["snn_rates"]["r_step"] <= out["snn_rates"]["r"]  # firing at a step implies firing in the decision
    assert [r["inputs"]["model"] for r in out["paper"]["rows"]] == ["SNN", "ANN"]
    e_snn, e_ann = (r["total_mj"] for r in out["paper"]["rows"])
    assert out["paper"]["saving"] == pytest.approx(1.0 - e_snn / e_ann)
    assert os.path.isfile(os.path.join(trained_pair, "franka_grasp_snn", run, "energy.md"))
    # a log root outside the repository is left out of the report: <experiment>/<run>/<checkpoint>
    assert out["snn_checkpoint"].startswith(f"franka_grasp_snn/{run}/model_") and out["snn_checkpoint"].endswith(".pt")
    again = _measure(trained_pair)  # the tables exist: not measured again, not replaced
    assert again.returncode == 2 and "energy.md exists: pass --force to replace it" in again.stderr
    # int8 weights priced at int8 energies, in files of their own beside the float32 ones
    int8 = _measure(trained_pair, "--quantize", "int8")
    assert int8.returncode == 0, int8.stderr[-2000:]
    with open(os.path.join(trained_pair, "franka_grasp_snn", run, "energy_int8.json")) as f:
        out8 = json.load(f)
    assert out8["weights"] == "int8" and (out8["alpha_m_pj"], out8["alpha_a_pj"]) == (0.23, 0.03)
    assert out["weights"] == "float32" and out["alpha_m_pj"] == 4.6
    assert out8["paper"]["rows"][0]["total_mj"] < out["paper"]["rows"][0]["total_mj"] / 10


def test_wrong_model_kind_is_refused(trained_pair):
    p = _run(
        "energy.py",
        "--task",
        "franka_grasp_snn",
        "--ann_task",
        "franka_grasp_snn_vanilla",
        "--device",
        "cpu",
        "--num_envs",
        "4",
        "--steps",
        "1",
        log_dir=trained_pair,
    )
    assert p.returncode == 2 and "error" in p.stderr.strip().splitlines()[-1]


def test_missing_checkpoint_says_where_it_looked(tmp_path):
    p = _run("energy.py", "--task", "franka_grasp_snn", "--device", "cpu", log_dir=tmp_path)
    assert p.returncode == 2
    assert str(tmp_path) in p.stderr and len(p.stderr.strip().splitlines()) == 1


def _run_paper(*args):
    return run_script("energy.py", *args, log_dir=None, timeout=120)


def test_script_paper(tmp_path):
    out = tmp_path / "e.json"
    p = _run_paper("--paper", "--json", str(out))
    assert p.returncode == 0, p.stderr
    for number in ("38.49", "122.23", "68.51"):
        assert number in p.stdout
    assert "T_snn = 8" in p.stdout and "ASSUMED" in p.stdout
    assert json.loads(out.read_text())["paper"]["saving"] == pytest.approx(0.68507, abs=1e-5)


def test_script_bad_arguments():
    p = _run_paper()
    assert p.returncode == 2 and p.stderr.strip() == (
        "energy.py: error: give a mode: --paper, or --task NAME to measure a trained policy (see --help)"
    )
    for bad in (["--paper", "--t_snn", "0"], ["--bogus"], ["--paper", "--alpha_a", "-1"]):
        p = _run_paper(*bad)
        assert p.returncode != 0
        assert len(p.stderr.strip().splitlines()) == 1, p.stderr
