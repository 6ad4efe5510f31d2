"""Number checks: every number of a config finite, the fields with a range inside it, the field named."""

import pytest
from small_configs import ChildCfg, SmallPPO

from grasp_gym.config import check_numbers


def test_every_task_default_passes_the_number_checks():
    import grasp_gym.envs  # noqa: F401  (registers the tasks)
    from grasp_gym.registry import task_registry

    for name in task_registry.task_names:
        check_numbers(*task_registry.get_cfgs(name))


def test_number_checks_name_the_field():
    env_cfg, train_cfg = ChildCfg(), SmallPPO()
    env_cfg.curriculum.stages = [{"until_step": None, "weights": {"task": float("nan")}}]
    with pytest.raises(ValueError, match=r"^curriculum\.stages\[0\]\.weights\.task = nan: config numbers must be"):
        check_numbers(env_cfg, None)
    env_cfg = ChildCfg()
    env_cfg.sim.decimation = 0
    with pytest.raises(ValueError, match=r"^sim\.decimation = 0: must be >= 1$"):
        check_numbers(env_cfg, train_cfg)
    train_cfg.algorithm.learning_rate = 0.0
    with pytest.raises(ValueError, match=r"^train\.algorithm\.learning_rate = 0\.0: must be > 0 and <= 1$"):
        check_numbers(None, train_cfg)


def test_pair_fields_must_be_ordered_pairs():
    train_cfg = SmallPPO()
    train_cfg.actor.distribution_cfg.std_range = [0.0, 0.5]
    check_numbers(None, train_cfg)  # a lower end of 0 is rsl-rl's 1e-6
    for bad in ([0.5, 0.2], [-0.1, 0.5], [0.5], 0.5):
        train_cfg.actor.distribution_cfg.std_range = bad
        with pytest.raises(ValueError, match=r"^train\.actor\.distribution_cfg\.std_range = .*: must be \[low, high\]"):
            check_numbers(None, train_cfg)
