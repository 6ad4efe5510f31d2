"""Checkpoints made elsewhere: an H100 checkpoint plays and resumes on the CPU, a pickled payload never runs."""

import json
import os

import torch
from helpers import (
    SHORT,
    TASK,
    load_ckpt,
    run_dirs,
    run_script,
    snapshot,
)

from grasp_gym import GRASP_GYM_ROOT_DIR


def test_a_gpu_checkpoint_from_elsewhere_plays_and_resumes_on_the_cpu(tmp_path):
    """pretrained/ holds checkpoints trained on an H100 (capturable CUDA Adam): both work on the CPU, and playing
    writes under the log root, never into the tracked folder."""
    checkpoint = os.path.join("pretrained", "franka_grasp_snn_seed3", "model_299.pt")
    tracked = snapshot(os.path.join(GRASP_GYM_ROOT_DIR, "pretrained"))
    p = run_script(
        "play.py",
        "--task",
        TASK,
        "--num_envs",
        "2",
        "--episodes",
        "2",
        "--set",
        SHORT,
        "--checkpoint_path",
        checkpoint,
        "--no_progress",
        log_dir=tmp_path,
    )
    assert p.returncode == 0, p.stderr[-3000:]
    with open(tmp_path / "play" / "pretrained_franka_grasp_snn_seed3" / "eval_model_299_2ep.json") as f:
        assert json.load(f)["iteration"] == 299
    p = run_script(
        "train.py",
        "--task",
        TASK,
        "--num_envs",
        "4",
        "--max_iterations",
        "1",
        "--set",
        SHORT,
        "--checkpoint_path",
        checkpoint,
        log_dir=tmp_path,
    )
    assert p.returncode == 0, p.stderr[-3000:]
    (run,) = run_dirs(tmp_path)
    parent = load_ckpt(os.path.join(GRASP_GYM_ROOT_DIR, checkpoint))
    child = load_ckpt(os.path.join(run, "model_300.pt"))
    assert child["iter"] == 300 and "Learning iteration 300/301" in p.stdout
    updates = 5 * 4  # num_learning_epochs x num_mini_batches of the one iteration
    steps = lambda c: float(c["optimizer_state_dict"]["state"][0]["step"])  # noqa: E731
    assert steps(child) == steps(parent) + updates  # Adam's state came along, moved to the CPU
    assert snapshot(os.path.join(GRASP_GYM_ROOT_DIR, "pretrained")) == tracked


def test_a_pickled_payload_in_a_checkpoint_never_runs(tmp_path):
    marker = tmp_path / "payload_ran"
    evil = tmp_path / "model_7.pt"
    torch.save({"actor_state_dict": _Payload(f"touch {marker}"), "iter": 7}, evil)
    for script in ("play.py", "train.py"):
        p = run_script(
            script, "--task", TASK, "--num_envs", "2", "--checkpoint_path", str(evil), log_dir=tmp_path / "logs"
        )
        errors = [line for line in p.stderr.splitlines() if "error:" in line]
        assert p.returncode == 2 and len(errors) == 1, p.stderr[-2000:]
        assert f"refused {evil}: it holds a pickled object (posix.system)" in errors[0]
        assert not marker.exists()
    assert not (tmp_path / "logs").exists()  # the failed resume left no run folder


class _Payload:
    """Unpickling this calls os.system(command): what a checkpoint from an untrusted source can hold."""

    def __init__(self, command):
        self.command = command

    def __reduce__(self):
        return os.system, (self.command,)
