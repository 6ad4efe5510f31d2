"""GraspGymRunner: env state in checkpoints, iteration numbers across a resume, safe and device-fitted loading."""

import os

import pytest
import torch
from small_configs import SmallPPO, small_env

from grasp_gym.rl.checkpoints import CheckpointError
from grasp_gym.rl.runner import GraspGymRunner
from grasp_gym.rl.runner_cfg import train_cfg_to_runner_dict


def make_runner(log_dir=None):
    """A CPU GraspGymRunner with tiny networks on the reach task's env of 4 worlds."""
    return GraspGymRunner(small_env(), train_cfg_to_runner_dict(SmallPPO()), log_dir, device="cpu")


def test_runner_checkpoints_env_state(tmp_path):
    env = small_env()
    runner = GraspGymRunner(env, train_cfg_to_runner_dict(SmallPPO()), None, device="cpu")
    runner.learn(2)
    assert env.common_step_counter == 2 * 4  # 2 iterations of 4 steps (SmallPPO)
    env.common_step_counter = 123
    runner.save(str(tmp_path / "model_1.pt"), infos={"note": 1})
    saved = torch.load(tmp_path / "model_1.pt", weights_only=True)
    assert saved["infos"]["env_state"]["common_step_counter"] == 123 and saved["infos"]["note"] == 1
    env2 = small_env()
    runner2 = GraspGymRunner(env2, train_cfg_to_runner_dict(SmallPPO()), None, device="cpu")
    runner2.load(str(tmp_path / "model_1.pt"))
    assert env2.common_step_counter == 123 and runner2.current_learning_iteration == 1
    env3 = small_env()
    GraspGymRunner(env3, train_cfg_to_runner_dict(SmallPPO()), None).load(
        str(tmp_path / "model_1.pt"), load_cfg={"actor": True}
    )
    assert env3.common_step_counter == 0  # a partial load_cfg without env_state leaves the env alone


def test_learning_after_a_load_continues_after_the_loaded_iteration(tmp_path):
    runner = GraspGymRunner(small_env(), train_cfg_to_runner_dict(SmallPPO()), None, device="cpu")
    runner.learn(2)  # iterations 0 and 1
    assert runner.current_learning_iteration == 1
    runner.save(str(tmp_path / "model_1.pt"))
    resumed = GraspGymRunner(small_env(), train_cfg_to_runner_dict(SmallPPO()), None, device="cpu")
    resumed.load(str(tmp_path / "model_1.pt"))
    resumed.learn(1)  # iteration 2, not iteration 1 a second time
    assert resumed.current_learning_iteration == 2
    runner.learn(1)  # learning again in the same process also goes on from the last iteration
    assert runner.current_learning_iteration == 2


def test_a_checkpoint_of_a_capturable_cuda_optimizer_loads_and_trains_on_the_cpu(tmp_path):
    """GraphedPPO on CUDA saves a capturable, foreach Adam; those flags must not come along into a CPU Adam
    (rsl-rl's load passed them on: 'lr as a Tensor is not supported for capturable=False and foreach=True')."""
    runner = make_runner()
    runner.learn(1)
    saved = runner.alg.save()
    for group in saved["optimizer_state_dict"]["param_groups"]:
        group.update(capturable=True, foreach=True)  # as torch writes them for GraphedPPO on a GPU
    torch.save({**saved, "iter": 0, "infos": None}, tmp_path / "model_0.pt")
    resumed = make_runner()
    resumed.load(str(tmp_path / "model_0.pt"))
    assert {g["capturable"] for g in resumed.alg.optimizer.param_groups} == {False}
    resumed.learn(1)  # the optimizer steps with the CPU flags
    assert resumed.current_learning_iteration == 1


def test_unsafe_corrupt_and_unfitting_checkpoints_are_refused_in_one_line(tmp_path):
    runner = make_runner()
    evil = tmp_path / "evil.pt"
    torch.save({"actor_state_dict": _Payload(), "iter": 1}, evil)
    with pytest.raises(CheckpointError, match=r"^refused \S*evil\.pt: it holds a pickled object \(posix\.system\)"):
        runner.load(str(evil))
    wrong = tmp_path / "wrong.pt"
    saved = runner.alg.save()
    saved["actor_state_dict"] = {"mlp.0.weight": torch.zeros(2, 2)}
    torch.save({**saved, "iter": 0, "infos": None}, wrong)
    with pytest.raises(CheckpointError, match=r"wrong\.pt does not fit the models of this task") as err:
        runner.load(str(wrong))
    assert "\n" not in str(err.value)


class _Payload:
    """Unpickling this would run a shell command."""

    def __reduce__(self):
        return os.system, ("echo payload ran",)


def test_learn_flushes_the_tensorboard_writer_after_its_last_scalar(tmp_path, monkeypatch):
    """A SummaryWriter writes from a thread and flushes every 10 s; a process that exits right after learn() (the
    training subprocesses of experiment.py) must not lose the last scalars, so learn() flushes at its end."""
    from torch.utils.tensorboard import SummaryWriter

    from grasp_gym.lab.run_logs import read_scalars

    calls = []
    for name in ("add_scalar", "flush"):
        original = getattr(SummaryWriter, name)

        def spy(self, *a, _name=name, _original=original, **k):
            calls.append(_name)
            return _original(self, *a, **k)

        monkeypatch.setattr(SummaryWriter, name, spy)
    runner = make_runner(str(tmp_path / "run"))
    runner.learn(num_learning_iterations=2)
    assert "add_scalar" in calls and calls[-1] == "flush"
    assert sorted(read_scalars(runner.logger.log_dir)["Perf/collection_time"]) == [0, 1]


def test_a_run_keeps_its_diagnostics_with_the_episode_log(tmp_path, capsys):
    cfg = SmallPPO()
    cfg.algorithm.diagnostics_interval = 3
    runner = GraspGymRunner(small_env(), train_cfg_to_runner_dict(cfg), str(tmp_path), device="cpu")
    runner.learn(7)  # iterations 0..6 of 4 steps: measured at updates 1, 4 and 7
    history = runner.logger.diagnostics_history
    assert [r["iteration"] for r in history] == [0, 3, 6]
    assert {"actor/update_kl", "critic/explained_variance", "actor/action_std_0"} <= set(history[0])
    # the env logs its episode window every 24 steps: from iteration 6 (28 steps) the reward terms come along
    assert not any(k.startswith("rew_") for k in history[0]) and any(k.startswith("rew_") for k in history[2])
    assert "Diagnostics (iteration 6)" in capsys.readouterr().out
