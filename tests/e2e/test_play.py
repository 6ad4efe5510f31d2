"""scripts/play.py end to end on the CPU: success table, geometry, video, exports, curve, nothing replaced."""

import json
import math
import os
import re

import pytest
import torch
from helpers import (
    NUM_ENVS,
    SHORT,
    TASK,
    make_cpu_env,
    run_script,
)

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.eval.evaluation import wilson_interval


def test_play_prints_success_table_and_writes_eval_json(played):
    p, run = played
    out = p.stdout
    for label in ("grasp success rate", "lift success rate", "mean episode return", "mean time to grasp"):
        assert label in out
    assert re.search(r"grasp success rate\s+\d+\.\d\d %\s+\[95 % CI\s+\d+\.\d\d – \s*\d+\.\d\d %\]", out)
    # the progress bars; the evaluation's counts decisions (25 per episode), so it moves from the first step
    assert re.search(r"evaluate: .*\| *\d+/25 ", p.stderr) and "video" in p.stderr
    with open(os.path.join(run, "eval_model_3_16ep.json")) as f:  # one file per checkpoint and episode count
        result = json.load(f)
    assert result["checkpoint"] == os.path.join(run, "model_3.pt") and result["iteration"] == 3
    assert result["episodes"] == 16 and result["num_envs"] == NUM_ENVS and result["episode_length_s"] == 0.5
    assert result["steps"] == 25  # one episode per world: every world's first episode ends by its time-out
    for key in ("grasp", "lift"):
        k = result[f"{key}_successes"]
        assert result[f"{key}_rate"] == k / 16
        assert result[f"{key}_ci"] == pytest.approx(list(wilson_interval(k, 16)))
    assert result["lift_successes"] <= result["grasp_successes"]  # lifted implies grasped
    assert math.isfinite(result["mean_return"]) and result["episodes_per_s"] > 0


def test_a_cpu_play_says_once_where_it_runs_and_nothing_that_looks_like_failure(played):
    p, _ = played
    for noise in ("Warp CUDA warning", "torchvision", "LeafSpec", "Warning"):  # warp, the ONNX exporter, pytree
        assert noise not in p.stderr, p.stderr[-3000:]
    assert [line for line in p.stdout.splitlines() if "CPU" in line] == [
        "running on the CPU (no CUDA device): 1 torch thread (OMP_NUM_THREADS to change)"
    ]


def test_play_geometry_traces_the_episode_up_to_its_time_out(played):
    p, run = played
    with open(os.path.join(run, "geometry_model_3.json")) as f:
        trace = json.load(f)
    # 25-decision episodes: decisions 1..24 are traced, the 25th is the time-out that resets every world
    assert [r["decision"] for r in trace["rows"]] == list(range(1, 25))
    assert trace["checkpoint"] == os.path.join(run, "model_3.pt") and trace["num_envs"] == NUM_ENVS
    assert "| decision | alive | d_mid |" in p.stdout and "| 24 |" in p.stdout


def test_play_video_has_one_frame_per_decision(played):
    import imageio.v2 as imageio

    p, run = played
    path = os.path.join(run, "play_model_3.mp4")
    assert os.path.getsize(path) > 1000 and not any(".partial" in f for f in os.listdir(run))
    reader = imageio.get_reader(path, format="FFMPEG")
    frames = [frame for frame in reader]
    reader.close()
    assert len(frames) == 25  # --video_steps defaults to one episode of 0.5 s at 50 Hz
    assert frames[0].shape == (480, 2 * 640, 3)  # two worlds side by side
    assert frames[0].std() > 5 and abs(frames[0][:, :640].astype(float) - frames[0][:, 640:]).mean() > 0.5
    assert "MUJOCO_GL=" in p.stdout


def test_play_exports_reproduce_the_policy(played):
    import onnx

    from grasp_gym.registry import task_registry

    _, run = played
    exported = os.path.join(run, "exported", "model_3")
    assert sorted(os.listdir(exported)) == ["policy.onnx", "policy.pt"]  # ONNX weights embedded, no .data file
    jit_path, onnx_path = os.path.join(exported, "policy.pt"), os.path.join(exported, "policy.onnx")
    env = make_cpu_env(4, TASK, **{"env.episode_length_s": 0.5})
    runner = task_registry.make_runner(env, task_registry.get_cfgs(TASK)[1], None, "cpu")
    runner.load(os.path.join(run, "model_3.pt"))
    policy = runner.get_inference_policy(device="cpu")
    obs_rows, ref_rows = [], []
    with torch.inference_mode():
        obs = env.reset()
        for _ in range(3):  # a few steps, so the observations are not all reset states
            actions = policy(obs)
            obs_rows.append(obs["policy"].clone())
            ref_rows.append(actions.clone())
            obs, _, _, _ = env.step(actions)
    x, ref = torch.cat(obs_rows), torch.cat(ref_rows)
    assert ref.abs().max() > 1e-3 and not torch.allclose(ref[0], ref[-1])
    jit = torch.jit.load(jit_path)
    torch.testing.assert_close(jit(x), ref, atol=1e-5, rtol=1e-5)
    onnx.checker.check_model(onnx_path)
    try:
        import onnxruntime

        session = onnxruntime.InferenceSession(onnx_path)
        run_onnx = lambda row: session.run(None, {"obs": row})[0]  # noqa: E731
    except ImportError:  # onnx's own reference interpreter runs the graph when onnxruntime is absent
        from onnx.reference import ReferenceEvaluator

        evaluator = ReferenceEvaluator(onnx.load(onnx_path))
        run_onnx = lambda row: evaluator.run(None, {"obs": row})[0]  # noqa: E731
    out = torch.cat([torch.as_tensor(run_onnx(x[i : i + 1].numpy())) for i in range(len(x))])  # batch 1 graph
    torch.testing.assert_close(out, ref, atol=1e-5, rtol=1e-5)


def test_play_curve_evaluates_every_checkpoint_oldest_first(log_dir, trained, played):
    # --load_run takes a run folder relative to the working directory too (here the repository root)
    p = run_script(
        "play.py",
        "--task",
        TASK,
        "--num_envs",
        "4",
        "--episodes",
        "4",
        "--set",
        SHORT,
        "--load_run",
        os.path.relpath(trained, GRASP_GYM_ROOT_DIR),
        "--curve",
        "--no_progress",
        log_dir=log_dir,
    )
    assert p.returncode == 0, p.stderr[-3000:]
    with open(os.path.join(trained, "eval_curve_model_1_4ep.json")) as f:
        curve = json.load(f)
    points = curve["points"]
    assert curve["episodes_per_point"] == 4 and [pt["iteration"] for pt in points] == [0, 1]
    assert [os.path.basename(pt["checkpoint"]) for pt in points if "checkpoint" in pt] == ["model_1.pt"]
    for pt in points:
        assert pt["episodes"] == 4 and pt["grasp_rate"] == pt["grasp_successes"] / 4
    with open(os.path.join(trained, "eval_model_1_4ep.json")) as f:  # the final point is the run's evaluation
        assert json.load(f) == points[-1]


# ------------------------------------------------------------------------------------------------ nothing lost
def test_an_evaluation_is_never_replaced_without_force(log_dir, trained, played):
    """The CPU default evaluates one episode per env (64, under a minute); a second identical call refuses to
    replace its file, --force replaces it."""
    play = lambda *extra: run_script(
        "play.py",
        "--task",
        TASK,
        "--set",
        SHORT,
        "--checkpoint_path",  # noqa: E731
        os.path.join(trained, "model_1.pt"),
        "--no_progress",
        *extra,
        log_dir=log_dir,
    )
    p = play()
    assert p.returncode == 0, p.stderr[-3000:]
    assert "evaluating 64 episodes (the CPU default: one episode per env; --episodes to change)" in p.stdout
    path = os.path.join(trained, "eval_model_1_64ep.json")
    before = os.stat(path).st_mtime_ns
    again = play()
    (error,) = [line for line in again.stderr.splitlines() if "error:" in line]
    assert again.returncode == 2 and f"{path} exists: pass --force to replace it" in error
    assert os.stat(path).st_mtime_ns == before
    assert play("--force").returncode == 0 and os.stat(path).st_mtime_ns > before


def test_export_and_video_without_an_evaluation(log_dir, trained):
    before = set(os.listdir(trained))
    p = run_script(
        "play.py",
        "--task",
        TASK,
        "--num_envs",
        "2",
        "--set",
        SHORT,
        "--checkpoint_path",
        os.path.join(trained, "model_0.pt"),
        "--no_eval",
        "--export",
        "jit",
        "--video",
        "--video_steps",
        "3",
        "--no_progress",
        log_dir=log_dir,
    )
    assert p.returncode == 0, p.stderr[-3000:]
    assert "evaluating" not in p.stdout
    assert set(os.listdir(trained)) - before == {"play_model_0.mp4", "exported"}  # no eval_*.json
    assert os.listdir(os.path.join(trained, "exported")) == ["model_0"]
