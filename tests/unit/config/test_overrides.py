"""--set overrides: literals parsed by the default's type, unknown paths and wrong types rejected."""

import pytest
from small_configs import ChildCfg

from grasp_gym.config import apply_overrides
from grasp_gym.envs.base.base_task_config import BaseTaskCfgPPO


def test_set_overrides_env_and_train():
    env_cfg, train_cfg = ChildCfg(), BaseTaskCfgPPO()
    apply_overrides(
        env_cfg,
        train_cfg,
        [
            "rewards.task.scale=2",
            "sim.decimation=8",
            "sim.integrator=euler",
            "sim.use_cuda_graph=false",
            "curriculum.stages=[{'until_step': 10, 'weights': {'task': 1.0}}]",
            "sim.gravity=(0, 0, -1)",
            "train.algorithm.learning_rate=3e-4",
            "train.runner.torch_compile_mode='default'",
            "train.runner.run_name=2024",
            "train.seed=7",
            "train.runner.obs_groups.critic=['policy']",
            "sim.compile_env_step=true",  # a tri-state field ("auto" / True / False) takes true and false as bools
        ],
    )
    assert env_cfg.sim.compile_env_step is True
    assert env_cfg.rewards.task.scale == 2.0 and isinstance(env_cfg.rewards.task.scale, float)
    assert env_cfg.sim.decimation == 8 and env_cfg.sim.integrator == "euler"
    assert env_cfg.sim.use_cuda_graph is False
    assert env_cfg.curriculum.stages == [{"until_step": 10, "weights": {"task": 1.0}}]
    assert env_cfg.sim.gravity == [0, 0, -1] and isinstance(env_cfg.sim.gravity, list)
    assert train_cfg.algorithm.learning_rate == 3e-4
    assert train_cfg.runner.torch_compile_mode == "default"
    assert train_cfg.runner.run_name == "2024" and train_cfg.seed == 7
    assert train_cfg.runner.obs_groups["critic"] == ["policy"]
    assert not hasattr(env_cfg, "train")


@pytest.mark.parametrize(
    "item, pattern",
    [
        ("rewards.task.sclae=1.0", r"'rewards\.task' has no field 'sclae'; valid fields: scale"),
        ("simm.dt=0.01", r"unknown config path 'simm\.dt'.*valid fields: .*sim"),
        ("train.algorithm.lr=1e-3", r"'train\.algorithm' has no field 'lr'.*learning_rate"),
        ("sim.decimation=4.5", r"'sim\.decimation': expected int, got float"),
        ("sim.decimation=True", r"expected int, got bool"),
        ("sim.use_cuda_graph=1", r"expected bool, got int"),
        ("sim.dt=fast", r"cannot parse value 'fast' for 'sim\.dt'"),
        ("sim.gravity=3", r"expected list or tuple, got int"),
        ("train.runner.obs_groups=[1]", r"expected dict, got list"),
        ("sim=1", r"'sim' is a config section"),
        ("sim.dt.x=1", r"'sim\.dt' is a float field, not a section"),
        (
            "sim.compile_env_step=sometimes",
            r"compile_env_step': expected 'auto', true or false, got str \('sometimes'\)",
        ),
        ("sim.dt", r"--set expects section\.field=value"),
    ],
)
def test_set_override_errors(item, pattern):
    with pytest.raises(ValueError, match=pattern):
        apply_overrides(ChildCfg(), BaseTaskCfgPPO(), [item])
