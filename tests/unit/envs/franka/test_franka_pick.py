"""The pick task on the CPU: goals inside their region, the goal terms by hand, success only placed and held."""

import dataclasses
import math

import pytest
import torch
from helpers import closing_axis_yaw, ee_action_towards, grasp_script, make_cpu_env, place_cube

TASK = "franka_pick_snn"
NUM_ENVS = 4


@pytest.fixture(scope="module")
def pick_env():
    return make_cpu_env(NUM_ENVS, task=TASK)


def test_builds_with_18_actor_inputs_and_the_pick_rewards(pick_env):
    env = pick_env
    assert env.obs_buf["policy"].shape == (NUM_ENVS, 18)  # the paper's N0: goal_delta in place of cube_pos
    assert env.obs_buf["critic"].shape == (NUM_ENVS, 18 + 3 + 3 + 7 + 2 + 3)  # + cube, goal, arm, contacts, cube vel
    assert {"lift", "goal"} <= set(env.reward_scales) and env.curriculum is not None
    assert {"pick_success", "placed_static_success", "time_to_pick"} <= set(env.extras["final"])


def test_goals_lie_in_the_region_and_only_reset_envs_get_new_ones(pick_env):
    env = pick_env
    env.reset()
    region = env.cfg.init_state.goal_region
    low = torch.tensor([region["x"][0], region["y"][0], env.table_top + region["z"][0]])
    high = torch.tensor([region["x"][1], region["y"][1], env.table_top + region["z"][1]])
    assert torch.all((env.goal_pos >= low) & (env.goal_pos <= high))
    assert torch.unique(env.goal_pos[:, 2]).numel() == NUM_ENVS  # drawn per env
    before = env.goal_pos.clone()
    env.reset_idx(torch.tensor([2]))
    assert torch.any(env.goal_pos != before, dim=1).tolist() == [False, False, True, False]


def test_goal_observation_and_reward_by_hand(pick_env):
    env = pick_env
    env.reset()
    cube = env.geo.cube_pos.clone()
    env.goal_pos.copy_(cube + torch.tensor([0.06, 0.0, 0.08]))  # 0.1 m away (6-8-10)
    layout = {name: (a, b) for name, a, b in env.obs_builder.layout(env._observation_terms())}
    a, b = layout["goal_delta"]
    expected = torch.tensor([0.06, 0.0, 0.08]).expand(NUM_ENVS, 3)
    assert torch.allclose(env.compute_observations()["policy"][:, a:b], expected, atol=1e-6)
    assert torch.allclose(env.goal_distance(), torch.full((NUM_ENVS,), 0.1), atol=1e-6)
    assert torch.all(env.reward_functions["goal"]() == 0.0)  # nothing is grasped at the start: the term is off
    env.geo = dataclasses.replace(env.geo, grasped=torch.ones(NUM_ENVS, dtype=torch.bool))  # as if held:
    # 1 - tanh(rewards.goal.sharpness x 0.1) = 1 - tanh(0.5)
    assert torch.allclose(env.reward_functions["goal"](), torch.full((NUM_ENVS,), 1.0 - math.tanh(0.5)), atol=1e-6)
    env.reset()


def test_the_lift_term_can_stop_paying_at_a_low_goals_height(pick_env):
    env = pick_env
    env.reset()
    rest = env.world_cube_rest_z()
    lift_height = env.cfg.success.lift_height  # 4 cm
    cube = env.geo.cube_pos.clone()
    cube[:, 2] = rest + torch.tensor([0.01, 0.02, 0.03, 0.05])  # rises of 1, 2, 3 and 5 cm, held
    env.geo = dataclasses.replace(env.geo, cube_pos=cube, grasped=torch.ones(NUM_ENVS, dtype=torch.bool))
    env.goal_pos[:, 2] = rest + 0.025  # a goal 2.5 cm above the resting cube: below the lift's 4 cm
    as_grasp_task = torch.tensor([0.01, 0.02, 0.03, 0.05]).div(lift_height).clamp(max=1.0)
    assert torch.allclose(env._reward_lift(stop_at_goal=False), as_grasp_task, atol=1e-5)  # 0.25 0.5 0.75 1
    assert torch.allclose(env._reward_lift(stop_at_goal=True), torch.tensor([0.4, 0.8, 1.0, 1.0]), atol=1e-5)
    env.goal_pos[:, 2] = rest + 0.20  # a goal above the lift height: the same as the grasp task's term
    assert torch.allclose(env._reward_lift(stop_at_goal=True), as_grasp_task, atol=1e-5)
    assert env.cfg.rewards.lift.stop_at_goal is False  # the trained default, until a run shows it helps
    env.reset()


def test_the_stillness_term_pays_a_held_cube_at_the_goal_with_the_arm_at_rest(pick_env, monkeypatch):
    from grasp_gym.envs.base.reward_terms import bind_reward_terms

    env = pick_env
    env.reset()
    assert "static" not in env.reward_functions  # scale 0 by default: neither computed nor logged
    held = torch.tensor([True, True, True, False])
    env.grasp_streak.copy_(torch.where(held, env.cfg.success.hold_steps, 0))  # grasps held as long as success asks
    env.goal_pos.copy_(env.geo.cube_pos)  # every cube at its goal ...
    env.goal_pos[2, 2] += 0.03  # ... but env 2's, 3 cm off (beyond the 2.5 cm tolerance); env 3's is not held
    qvel = env.sim.qvel.clone()
    qvel[:, env.arm_vadr] = 0.0
    qvel[1, env.arm_vadr] = 0.1  # env 1: each of the seven arm joints at 0.1 rad/s, |q_dot| = 0.1 sqrt(7)
    env.sim.qvel.copy_(qvel)
    expected = torch.tensor([1.0, 1.0 - math.tanh(5.0 * 0.1 * math.sqrt(7)), 0.0, 0.0])
    monkeypatch.setattr(env.cfg.rewards.static, "scale", 1.0)  # as --set rewards.static.scale=1 would
    _, functions, _ = bind_reward_terms(env, env.cfg.rewards)
    assert torch.allclose(functions["static"](), expected, atol=1e-6)
    env.reset()


def test_success_needs_the_cube_held_within_the_tolerance_of_the_goal(pick_env, monkeypatch):
    env = pick_env
    monkeypatch.setattr(env.cfg.init_state, "joint_noise", 0.0)
    env.reset()
    cube = torch.tensor([0.5, 0.0, env.cube_rest_z])
    place_cube(env, cube, closing_axis_yaw(env))  # square to the fingers, below the grip site
    env.goal_pos.copy_(cube + torch.tensor([0.0, 0.0, 0.14]))  # 4 cm above where the script lifts to
    for target, grip, steps in grasp_script(cube, lift=0.10):
        for _ in range(steps):
            env.step(ee_action_towards(env, target, grip))
    assert env.grasp_success.all() and torch.all(env.goal_distance() > 0.03)
    assert not env.pick_success.any()  # held, but 4 cm from the goal: no success
    for _ in range(40):
        env.step(ee_action_towards(env, env.goal_pos, -1.0))  # the held cube sits at the grip site
    assert torch.all(env.goal_distance() < env.cfg.success.goal_tolerance)
    assert env.pick_success.all() and torch.all(env.time_to_pick > 195)
    env.reset()  # the outcome reaches the evaluation before the reset clears it
    assert env.extras["final"]["pick_success"].all() and not env.pick_success.any()


def test_one_training_iteration(tmp_path):
    from grasp_gym.registry import task_registry
    from grasp_gym.rl.run_folder import new_run_dir

    env_cfg, train_cfg = task_registry.get_cfgs(TASK)
    env_cfg.env.num_envs, env_cfg.env.episode_length_s = 4, 0.3
    env = task_registry.make_env(TASK, env_cfg, "cpu")
    runner = task_registry.make_runner(env, train_cfg, new_run_dir(str(tmp_path)), "cpu")
    runner.learn(num_learning_iterations=1)
    (run,) = tmp_path.iterdir()
    assert (run / "model_0.pt").is_file() and train_cfg.runner.experiment_name == TASK


def test_the_curriculum_is_the_grasp_tasks_with_the_pick_terms_added():
    from grasp_gym.envs.franka.franka_grasp_config import FrankaGraspCfg
    from grasp_gym.envs.franka.franka_pick_config import FrankaPickCfg

    stages = FrankaPickCfg().curriculum.stages
    assert stages == [
        {
            "until_step": 2000,
            "weights": {"prox_align": 1.0, "grip_geom": 0.3, "task": 0.5, "pose": 1.0, "lift": 0.5, "goal": 0.5},
        },
        {
            "until_step": None,
            "weights": {"prox_align": 0.7, "grip_geom": 1.0, "task": 1.0, "pose": 0.5, "lift": 1.0, "goal": 1.0},
        },
    ]
    assert "lift" not in FrankaGraspCfg.curriculum.stages[0]["weights"]  # the grasp task's stages left alone


def test_the_dr_pick_task_randomizes_the_grasp_dr_tasks_way_and_its_critic_sees_each_cube():
    from grasp_gym.envs.franka.franka_grasp_config import FrankaGraspDrCfg
    from grasp_gym.registry import task_registry

    env = make_cpu_env(
        NUM_ENVS, task="franka_pick_snn_dr", **{"domain_rand.ramp_from": 1.0, "domain_rand.ramp_steps": 0}
    )
    edges = 2.0 * env.world_cube_half()
    assert torch.unique(edges).numel() == NUM_ENVS and bool(((edges >= 0.035) & (edges <= 0.065)).all())
    obs = env.compute_observations()
    critic_layout = {name: (a, b) for name, a, b in env.obs_builder.layout(env._observation_terms(), "critic")}
    assert list(critic_layout)[-1] == "cube_size" and obs["critic"].shape == (NUM_ENVS, 18 + 3 + 3 + 7 + 2 + 3 + 1)
    assert torch.allclose(obs["critic"][:, -1], edges)  # the edge in m (the task's observations are unscaled)
    # the actor's goal - cube carries the DR task's camera noise, up to 5 mm; the critic's is exact
    policy_layout = {name: (a, b) for name, a, b in env.obs_builder.layout(env._observation_terms())}
    (a, b), (c, d) = policy_layout["goal_delta"], critic_layout["goal_delta"]
    error = obs["policy"][:, a:b] - obs["critic"][:, c:d]
    assert 0.0 < float(error.abs().max()) <= 0.005 + 1e-6
    training = task_registry.get_cfgs("franka_pick_snn_dr")[0].domain_rand
    grasp_dr = FrankaGraspDrCfg().domain_rand
    assert (training.ramp_from, training.ramp_success, training.ramp_metric) == (0.0, 0.3, "grasp_success")
    assert (training.box_size, training.body_mass) == (grasp_dr.box_size, grasp_dr.body_mass)
