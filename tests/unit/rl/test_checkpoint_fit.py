"""A checkpoint that does not fit the task's models says, in one line, which task it was trained on and which keys
or shapes differ (torch's own error lists them on lines a one-line error cuts off)."""

import json
import os

import pytest
import torch
from small_configs import SmallPPO, small_env

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.registry import task_registry
from grasp_gym.rl.checkpoints import CheckpointError

ANN_PRETRAINED = os.path.join(GRASP_GYM_ROOT_DIR, "pretrained", "franka_grasp_ann_seed1", "model_299.pt")


def _runner(task):
    return task_registry.make_runner(small_env(), SmallPPO(), None, "cpu", task=task)


def test_the_task_is_saved_in_the_checkpoint_and_named_when_it_does_not_fit(tmp_path):
    theirs = _runner("their_task")
    theirs.save(str(tmp_path / "model_0.pt"))
    assert torch.load(tmp_path / "model_0.pt", weights_only=True)["infos"]["task"] == "their_task"
    saved = torch.load(tmp_path / "model_0.pt", weights_only=True)
    weight = next(k for k in saved["actor_state_dict"] if k.endswith("weight"))
    wide = saved["actor_state_dict"][weight]
    saved["actor_state_dict"][weight] = torch.zeros(wide.shape[0], wide.shape[1] + 3)
    saved["critic_state_dict"]["extra.bias"] = torch.zeros(2)
    torch.save(saved, tmp_path / "other.pt")
    with pytest.raises(CheckpointError) as err:
        _runner("our_task").load(str(tmp_path / "other.pt"))
    message = str(err.value)
    assert "\n" not in message
    assert message == (
        f"{tmp_path / 'other.pt'} does not fit the models of this task (our_task): trained on their_task (saved in "
        f"the checkpoint); actor: shapes differ: {weight} {[wide.shape[0], wide.shape[1] + 3]} in the file, "
        f"{list(wide.shape)} here; critic: 1 keys not in this model (extra.bias)"
    )


def test_an_older_checkpoint_is_placed_by_the_files_beside_it(tmp_path):
    # pretrained/: run.yaml names the task; the small test models have the ANN's keys, not its widths
    wanted = r"trained on franka_grasp_ann \(its run\.yaml\); actor: shapes differ: mlp\.0\.bias \[256\] in the file, "
    with pytest.raises(CheckpointError, match=wanted):
        _runner("franka_grasp_snn").load(ANN_PRETRAINED)
    run = tmp_path / "run"
    run.mkdir()
    saved = torch.load(ANN_PRETRAINED, weights_only=True, map_location="cpu")
    saved["infos"] = None
    torch.save(saved, run / "model_299.pt")
    (run / "train_cfg.json").write_text(json.dumps({"runner": {"experiment_name": "franka_grasp_ann"}}))
    with pytest.raises(CheckpointError, match=r"trained on experiment franka_grasp_ann \(its run folder's train_cfg"):
        _runner("franka_grasp_snn").load(str(run / "model_299.pt"))
    (run / "train_cfg.json").unlink()
    with pytest.raises(CheckpointError, match=r"does not fit the models of this task \(franka_grasp_snn\): actor: "):
        _runner("franka_grasp_snn").load(str(run / "model_299.pt"))  # nothing says whose: the keys alone
