"""BaseConfig instantiation, field reflection and dict round trips of config objects."""

import inspect

import pytest
from small_configs import ChildCfg

from grasp_gym.config import class_to_dict, update_class_from_dict
from grasp_gym.envs.base.base_task_config import BaseTaskCfg


def test_nested_instantiation_and_inheritance():
    cfg = ChildCfg()
    assert not inspect.isclass(cfg.rewards) and not inspect.isclass(cfg.rewards.task)
    assert cfg.rewards.task.scale == 1.5
    assert cfg.rewards.only_positive_rewards is False  # inherited sibling field kept
    assert cfg.sim.dt == 0.005 and cfg.env.num_envs == 8192
    assert not hasattr(BaseTaskCfg().rewards, "task")


def test_class_to_dict_round_trip():
    data = class_to_dict(ChildCfg())
    assert data["rewards"]["task"] == {"scale": 1.5}
    assert data["curriculum"]["blend_steps"] == 0
    assert "init_member_classes" not in data and not any(k.startswith("_") for k in data)
    assert class_to_dict(ChildCfg) == data  # a class gives the same dict as an instance
    data["sim"]["dt"] = 0.01
    data["rewards"]["task"]["scale"] = 3.0
    data["env"]["num_envs"] = 16
    cfg = ChildCfg()
    update_class_from_dict(cfg, data)
    assert class_to_dict(cfg) == data
    assert cfg.sim.dt == 0.01 and cfg.env.num_envs == 16


def test_update_class_from_dict_errors():
    cfg = ChildCfg()
    with pytest.raises(ValueError, match=r"unknown config field 'sim\.dtt'.*dt"):
        update_class_from_dict(cfg, {"sim": {"dtt": 0.01}})
    assert not hasattr(cfg.sim, "dtt")
    with pytest.raises(ValueError, match=r"'env\.num_envs': expected int, got str"):
        update_class_from_dict(cfg, {"env": {"num_envs": "many"}})
    with pytest.raises(ValueError, match="config section"):
        update_class_from_dict(cfg, {"sim": 3})
