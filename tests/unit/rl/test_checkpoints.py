"""Checkpoint files: which one a run folder offers, which run is the latest, what a safe load accepts."""

import os

import pytest
import torch

from grasp_gym.rl.checkpoints import CheckpointError, find_checkpoint, latest_run, load_checkpoint


def _touch(path):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    open(path, "w").close()


def test_find_checkpoint(tmp_path):
    root = tmp_path / "franka_grasp_snn"
    with pytest.raises(FileNotFoundError, match=f"no runs in {root}"):
        find_checkpoint(str(root))
    for f in (
        "2024-01-01_00-00-00_a/model_50.pt",
        "2024-01-02_00-00-00_b/model_2.pt",
        "2024-01-02_00-00-00_b/model_10.pt",
        "2024-01-02_00-00-00_b/model_9.pt.tmp",
        "2024-01-03_00-00-00_crashed/train_cfg.yaml",
    ):
        _touch(str(root / f))
    latest = root / "2024-01-02_00-00-00_b"
    assert find_checkpoint(str(root)) == str(latest / "model_10.pt")
    assert find_checkpoint(str(root), "2024-01-02_00-00-00_b", 2) == str(latest / "model_2.pt")
    assert find_checkpoint(str(root), str(root / "2024-01-01_00-00-00_a")).endswith("a/model_50.pt")
    with pytest.raises(FileNotFoundError, match=r"no model_7\.pt in .*saved iterations: 2, 10"):
        find_checkpoint(str(root), -1, 7)
    with pytest.raises(FileNotFoundError, match="run 'nope' not found"):
        find_checkpoint(str(root), "nope")
    with pytest.raises(FileNotFoundError, match="no model_\\*\\.pt in .*crashed.*--checkpoint_path FILE"):
        find_checkpoint(str(root), "2024-01-03_00-00-00_crashed")


def test_the_latest_run_is_the_one_saved_last_not_the_last_name(tmp_path):
    # a hand-named folder sorts after every dated one; it holds an older checkpoint, so it is not the latest run
    for name, mtime in (("my_good_run", 1_000), ("2024-01-01_00-00-00", 2_000), ("2024-01-02_00-00-00", 3_000)):
        _touch(str(tmp_path / name / "model_5.pt"))
        os.utime(tmp_path / name / "model_5.pt", (mtime, mtime))
    assert latest_run(str(tmp_path)) == str(tmp_path / "2024-01-02_00-00-00")
    os.utime(tmp_path / "my_good_run" / "model_5.pt", (4_000, 4_000))  # trained on: now it is the latest
    assert latest_run(str(tmp_path)) == str(tmp_path / "my_good_run")


def test_load_checkpoint_takes_tensors_and_refuses_the_rest(tmp_path):
    good = tmp_path / "good.pt"
    torch.save(
        {
            "actor_state_dict": {"w": torch.ones(2)},
            "critic_state_dict": {},
            "optimizer_state_dict": {},
            "iter": 4,
            "infos": {"env_state": {"common_step_counter": 96}},
        },
        good,
    )
    assert load_checkpoint(str(good))["iter"] == 4
    (tmp_path / "noise.pt").write_bytes(b"x" * 100)
    with pytest.raises(CheckpointError, match=r"cannot read \S*noise\.pt: not a torch checkpoint or corrupt"):
        load_checkpoint(str(tmp_path / "noise.pt"))
    torch.save({"iter": 1}, tmp_path / "partial.pt")
    with pytest.raises(CheckpointError, match="not an rsl-rl policy checkpoint: it has no actor_state_dict"):
        load_checkpoint(str(tmp_path / "partial.pt"))
    with pytest.raises(CheckpointError, match="no checkpoint file"):
        load_checkpoint(str(tmp_path / "absent.pt"))
