"""Reward terms with their parameters (envs/base/reward_terms.py) on the reach task's real env."""

import copy

import pytest
import torch
from small_configs import small_env

from grasp_gym.envs.base.reward_terms import bind_reward_terms


@pytest.fixture(scope="module")
def env():
    return small_env()


def test_a_term_is_its_scale_and_its_parameters_as_keyword_arguments(env):
    scales, functions, switched_off = bind_reward_terms(env, env.cfg.rewards)
    assert scales == {"reach": 1.0} and switched_off == ["action_rate"]
    assert functions["reach"].keywords == {"sharpness": 5.0}
    assert torch.equal(functions["reach"](), env._reward_reach(sharpness=5.0))


def test_a_misnamed_parameter_or_a_missing_method_is_refused(env):
    rewards = copy.deepcopy(env.cfg.rewards)
    rewards.reach.sharpnes = 3.0  # a typo beside the real field
    with pytest.raises(ValueError, match=r"rewards\.reach has the fields \['sharpnes', 'sharpness'\] but FrankaReach"):
        bind_reward_terms(env, rewards)
    rewards = copy.deepcopy(env.cfg.rewards)
    rewards.action_rate.scale = 0.5  # a term the robot has: bound, without parameters
    assert bind_reward_terms(env, rewards)[0] == {"action_rate": 0.5, "reach": 1.0}
    rewards.reach.scale = 0.0
    rewards.hover = copy.deepcopy(rewards.reach)
    rewards.hover.scale = 1.0
    with pytest.raises(AttributeError, match=r"rewards\.hover\.scale is non-zero but FrankaReach has no _reward_hover"):
        bind_reward_terms(env, rewards)
