"""The example task franka_reach_snn (docs/new_task.md): build, observation, reward by hand, success, training."""

import os
import re

import pytest
import torch
from helpers import make_cpu_env

TASK = "franka_reach_snn"
NUM_ENVS = 4


@pytest.fixture(scope="module")
def reach_env():
    return make_cpu_env(NUM_ENVS, task=TASK)


def _read(path):
    with open(path) as f:
        return f.read()


def test_builds_with_the_listed_observations_and_only_the_reach_reward(reach_env):
    env = reach_env
    assert env.obs_buf["policy"].shape == (NUM_ENVS, 9)  # grip_pos 3 + target_delta 3 + grip_vel 3
    assert env.obs_buf["critic"].shape == (NUM_ENVS, 16)  # + arm_qpos 7
    # the Panda alone (FrankaBase): no grasp terms, no curriculum
    assert env.reward_scales == {"reach": 1.0}
    assert env.curriculum is None
    assert env.max_episode_length == 200
    # the robot apart from the grasp task: no cube ids, no grasp geometry, no fall that ends an episode
    assert not hasattr(env, "cube_qadr") and not hasattr(env, "geo")
    assert not env._termination().any()


def test_targets_lie_in_the_region_and_only_reset_envs_get_new_ones(reach_env):
    env = reach_env
    env.reset()
    region = env.cfg.init_state.target_region
    low = torch.tensor([region["x"][0], region["y"][0], env.table_top + region["z"][0]])
    high = torch.tensor([region["x"][1], region["y"][1], env.table_top + region["z"][1]])
    assert torch.all((env.target_pos >= low) & (env.target_pos <= high))
    assert torch.unique(env.target_pos[:, 0]).numel() == NUM_ENVS  # sampled per env
    before = env.target_pos.clone()
    env.reset_idx(torch.tensor([1]))
    changed = torch.any(env.target_pos != before, dim=1)
    assert changed.tolist() == [False, True, False, False]


def test_target_delta_and_reach_reward_by_hand(reach_env):
    env = reach_env
    env.reset()
    grip = env.grip_pos.clone()
    offset = torch.tensor([0.03, 0.04, 0.12])  # |offset| = 0.13 m (3-4-12-13)
    env.target_pos = grip + offset
    layout = {name: (a, b) for name, a, b in env.obs_builder.layout(env._observation_terms())}
    a, b = layout["target_delta"]
    assert torch.allclose(env.compute_observations()["policy"][:, a:b], offset.expand(NUM_ENVS, 3), atol=1e-6)
    # 1 - tanh(rewards.reach.sharpness * d) = 1 - tanh(5 * 0.13) = 1 - 0.5716700
    expected = torch.full((NUM_ENVS,), 0.4283300)
    assert torch.allclose(env.reward_functions["reach"](), expected, atol=1e-6)
    with torch.inference_mode():
        env.compute_reward()  # the total: the only non-zero term, scale 1, no curriculum weight
    assert torch.allclose(env.rew_buf, expected, atol=1e-6)
    env.target_pos = grip.clone()
    assert torch.allclose(env.reward_functions["reach"](), torch.ones(NUM_ENVS))
    env.reset()


def test_scripted_reach_gets_there_and_counts_as_success(reach_env):
    env = reach_env
    torch.manual_seed(0)
    env.reset()
    target = env.target_pos.clone()  # random points of the region: they must be reachable
    for _ in range(80):
        a = torch.zeros(NUM_ENVS, 7)
        a[:, 0:3] = torch.clamp((target - env.grip_pos) / env.cfg.control.pos_scale, -1.0, 1.0)
        _, rew, dones, _ = env.step(a)
        assert not dones.any()
    assert torch.all(env.target_distance() < env.cfg.success.reach_tolerance)
    assert torch.all(rew > 0.9)
    assert env.reach_success.all()
    assert torch.all((env.time_to_reach >= env.cfg.success.hold_steps) & (env.time_to_reach < 80))
    env.reset()  # the outcome is handed to evaluation (extras["final"]) before it is cleared
    final = env.extras["final"]
    # the task's outcome, and the reward term's episode sum that the base class adds for every term
    assert sorted(final) == ["reach_success", "return_reach", "time_to_reach"] and final["reach_success"].all()
    assert not env.reach_success.any() and torch.all(env.time_to_reach == -1)


def test_one_training_iteration_through_the_registry(tmp_path):
    import grasp_gym.envs  # noqa: F401  (registers the tasks)
    from grasp_gym.registry import task_registry
    from grasp_gym.rl.run_folder import new_run_dir

    env_cfg, train_cfg = task_registry.get_cfgs(TASK)
    env_cfg.env.num_envs, env_cfg.env.episode_length_s = 8, 0.3
    env = task_registry.make_env(TASK, env_cfg, "cpu")
    runner = task_registry.make_runner(env, train_cfg, new_run_dir(str(tmp_path)), "cpu")
    assert train_cfg.runner.experiment_name == TASK
    runner.learn(num_learning_iterations=1)
    (run,) = os.listdir(tmp_path)
    models = [f for f in os.listdir(tmp_path / run) if re.fullmatch(r"model_\d+\.pt", f)]
    assert models, os.listdir(tmp_path / run)
    ckpt = torch.load(tmp_path / run / models[0], weights_only=True, map_location="cpu")
    weights = [v for k, v in ckpt["actor_state_dict"].items() if k.endswith("weight") and v.dim() == 2]
    assert weights[0].shape[1] == 9  # the SNN's input layer sees the 9 policy observations
    assert "reach" in _read(tmp_path / run / "env_cfg.yaml")


def test_the_example_task_can_be_recorded_as_a_graph(reach_env):
    reach_env.reset()
    assert reach_env.rebound_by_step() == []  # docs/new_task.md says so
    reach_env.reset()
