"""scripts/benchmark.py in CI size on the CPU.

It runs every section and writes a valid JSON + Markdown; no timing is asserted.
"""

import datetime
import json
import os

from helpers import run_script, run_scripts

from grasp_gym import GRASP_GYM_ROOT_DIR


def test_cpu_benchmark_writes_json_and_markdown(tmp_path):
    earlier = tmp_path / f"{datetime.date.today().isoformat()}_cpu.json"  # a page of the same day
    earlier.write_text("{}")
    cmd = [
        "--device",
        "cpu",
        "--num_envs",
        "4",
        "--steps",
        "2",
        "--repeats",
        "1",
        "--train_iterations",
        "3",
        "--soak",
        "16",
        "--out",
        str(tmp_path),
    ]
    run = lambda *extra: run_script("benchmark.py", *cmd, *extra, log_dir=tmp_path / "logs", timeout=600)  # noqa
    p = run()
    assert p.returncode == 2 and f"{earlier} exists: pass --force to replace it" in p.stderr
    assert earlier.read_text() == "{}"  # refused before any measurement
    p = run("--force")
    assert p.returncode == 0, p.stderr[-3000:]
    json_name = earlier.name
    with open(tmp_path / json_name) as f:
        result = json.load(f)
    (row,) = result["runs"]
    assert result["card"] == "cpu" and row["num_envs"] == 4
    for key in ("physics_steps_per_s", "env_steps_per_s", "snn_forward_ms_eager", "ann_forward_ms"):
        assert row[key] > 0
    assert set(row["step_parts_ms"]) >= {"physics", "derived", "reward", "reset_empty_mask", "step", "step_eager"}
    g = row["graph_agreement"]  # on the CPU nothing is recorded: eager vs eager, the same seed and actions
    assert g["recorded"] is False and g["steps"] == 5 and g["eager_vs_graph_done_mismatches"] == 0
    assert row["step_graph_launches"] == 0 and row["env_steps_per_s_eager"] > 0
    assert min(row["step_parts_ms"].values()) > 0
    assert row["train_snn"]["iterations_timed"] == 1 and row["train_ann"]["env_steps_per_s"] > 0
    assert row["train_snn"]["algorithm"] == "grasp_gym.algorithms.graphed_ppo:GraphedPPO"  # the task default
    assert row["update"]["update_ms"] > 0 and row["update"]["update_ms_half_mini_batches"] > 0
    assert "update_gpu_ms" not in row["update"]  # the kernel time is only read on CUDA
    assert row["update"]["update_ms_graphed"] > 0
    g = row["update"]["graphed_vs_eager"]  # on the CPU both runs are eager: bit-for-bit the same update
    assert g["recorded"] is False and g["max_param_diff"] == 0.0 and g["max_param_change"] > 0
    assert row["step_compiled"] is False  # "auto" keeps the CPU step eager ...
    c = row["compile_flipped"]  # ... so the A/B env compiles it (on the CPU nothing is recorded)
    assert c["compile_env_step"] is True
    assert c["env_step_ms"] > 0 and c["first_steps_s"] > 0 and c["step_graph_launches"] == 0
    assert row["soak"] == {**row["soak"], "nonfinite_worlds_reset": 0, "nan_observations": 0}
    assert os.path.isfile(tmp_path / json_name.replace(".json", ".md"))


def test_bad_arguments_exit_with_a_message(tmp_path):
    cases = (
        (["--num_envs", "0"], "--num_envs must be positive"),
        (["--sections", "physics,warp"], "unknown --sections"),
    )
    runs = run_scripts(
        [("benchmark.py", ["--device", "cpu", "--out", str(tmp_path), *argv]) for argv, _ in cases], log_dir=None
    )
    for p, (_, message) in zip(runs, cases):
        assert p.returncode == 2 and message in p.stderr
    assert os.listdir(tmp_path) == []


def test_by_default_the_benchmark_writes_under_the_log_root(tmp_path):
    tracked = sorted(os.listdir(os.path.join(GRASP_GYM_ROOT_DIR, "benchmarks")))
    cmd = [
        "--device",
        "cpu",
        "--num_envs",
        "2",
        "--steps",
        "1",
        "--repeats",
        "1",
        "--sections",
        "physics",
    ]
    p = run_script("benchmark.py", *cmd, log_dir=tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    assert sorted(os.listdir(tmp_path / "benchmarks")) == [
        f"{datetime.date.today().isoformat()}_cpu.{ext}" for ext in ("json", "md")
    ]
    assert sorted(os.listdir(os.path.join(GRASP_GYM_ROOT_DIR, "benchmarks"))) == tracked


def test_profile_step_writes_its_summary_for_the_step_and_the_rollout_step(tmp_path):
    outs = [tmp_path / "step.txt", tmp_path / "rollout.txt"]
    cmd = ["--device", "cpu", "--num_envs", "4", "--steps", "1"]
    # 20 + 50 + 1 rollout steps: the storage (24 steps a rollout) fills and starts over twice
    cases = [
        ("profile_step.py", [*cmd, "--out", outs[0]]),
        ("profile_step.py", [*cmd, "--collection", "--out", outs[1]]),
    ]
    for p, out, what in zip(run_scripts(cases, log_dir=None), outs, ["env.step", "rollout step (act + env.step"]):
        assert p.returncode == 0, p.stderr[-3000:]
        first, second, third = out.read_text().splitlines()[:3]
        assert first.startswith("4 envs: wall ") and "0 kernels/step" in first  # the CPU launches no device kernels
        assert second.endswith("step compiled: False")  # "auto" leaves the CPU step eager
        assert third.startswith(f"host launches per {what}") and third.endswith(": 0 = 0 kernel, 0 graph, 0 copy/fill")
        assert "aten::" in out.read_text()  # the profiler's table of CPU ops
