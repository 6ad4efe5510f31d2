"""The Franka grasp task on the CPU: reward terms by hand, delta observation, IK, a scripted grasp, termination."""

import dataclasses
import math

import mujoco
import numpy as np
import pytest
import torch
from helpers import closing_axis_yaw, ee_action_towards, grasp_script, knock_cube_off, place_cube

from grasp_gym.sim.warp_sim import quat_to_matrix


def _geometry_with(env, **fields):
    """A copy of the env's current GraspGeometry with some per-env fields replaced by constants."""
    n = env.num_envs
    values = {k: (torch.full((n,), v) if not isinstance(v, torch.Tensor) else v) for k, v in fields.items()}
    return dataclasses.replace(env.geo, **values)


# round parameters of each term, so the expected rewards can be written down by hand
PROX_ALIGN = dict(
    distance_weight=1.0,
    distance_sharpness=10.0,
    xy_alignment_weight=0.5,
    xy_alignment_sharpness=20.0,
    pad_midpoint_weight=1.0,
    pad_midpoint_sharpness=10.0,
    axis_offset_weight=0.5,
    axis_offset_sharpness=20.0,
)
GRIP_GEOM = dict(
    level_pads_weight=1.0,
    level_pads_sharpness=50.0,
    pad_height_weight=1.0,
    pad_height_sharpness=20.0,
    opening_weight=1.0,
    opening_sharpness=50.0,
    open_width=0.05,  # g* while not positioned: the pads are 5 cm above the cube centre below
    close_radius=0.02,
    open_ramp=0.0,
)
POSE = dict(verticality_weight=1.0, yaw_alignment_weight=1.0, yaw_alignment_sharpness=5.0)
POSE_PENALTY = dict(yaw_misalignment_weight=1.0, tilt_weight=2.0, penalty_factor=0.5)


def test_every_term_takes_the_parameters_of_its_section(grasp_env):
    r = grasp_env.cfg.rewards
    assert r.prox_align.distance_sharpness == 3.0 and r.task.grasp_bonus == 5.0  # the paper task's kappa1, varsigma
    for name, bound in grasp_env.reward_functions.items():
        section = {k: v for k, v in vars(type(getattr(r, name))).items() if not k.startswith("_") and k != "scale"}
        assert getattr(bound, "keywords", {}) == section, name


def test_prox_align_by_hand(grasp_env):
    env = grasp_env
    env.geo = _geometry_with(env, d=0.1, d_lf=0.1, d_rf=0.1, d_align=0.05, d_mid=0.1, dx=0.02, dy=0.03)
    # 1-tanh(1) = 0.2384058 for every part: 1.0 + 0.5 + 1.0 + 0.5 of it
    assert torch.allclose(env._reward_prox_align(**PROX_ALIGN), torch.full((8,), 3.0 * 0.2384058), atol=1e-6)


def test_grip_geom_by_hand(grasp_env):
    env = grasp_env
    env.geo = _geometry_with(env, z_lf=0.03, z_rf=0.02, z_mid=0.075, z_cube=0.025, opening=0.07)
    # (1 - tanh(50*0.01)) + (1 - tanh(20*0.05)) + exp(-50*0.02) = 0.5378828 + 0.2384058 + 0.3678794
    assert torch.allclose(env._reward_grip_geom(**GRIP_GEOM), torch.full((8,), 1.1441680), atol=1e-6)


def test_target_opening_steps_or_ramps_from_the_cube_width_to_open(grasp_env):
    env = grasp_env
    width = 2.0 * env.world_cube_half()[0].item()
    # the positioning box's size max(d_align, |z_mid - z_cube|) per env: 0.01, 0.03, 0.03 (by height), 0.05
    z_cube = env.geo.z_cube
    env.geo = _geometry_with(
        env, d_align=torch.tensor([0.01, 0.03, 0.005, 0.05] * 2), z_mid=z_cube + torch.tensor([0, 0, 0.03, 0] * 2)
    )
    step = env.target_opening(0.08, 0.02)
    assert step.tolist() == pytest.approx([width, 0.08, 0.08, 0.08] * 2)
    # a 2 cm ramp: g* half-way open at 3 cm, fully open from 4 cm
    ramp = env.target_opening(0.08, 0.02, open_ramp=0.02)
    half = width + 0.5 * (0.08 - width)
    assert ramp.tolist() == pytest.approx([width, half, half, 0.08] * 2, abs=1e-6)


def test_the_ramp_leaves_no_ridge_at_close_radius(grasp_env):
    env = grasp_env
    # fingers fully open, just outside and just inside the box: the step drops the opening reward, the ramp not
    env.geo = _geometry_with(env, d_align=torch.tensor([0.0201, 0.0199] * 4), z_mid=env.geo.z_cube, opening=0.08)
    only_opening = {**GRIP_GEOM, "level_pads_weight": 0.0, "pad_height_weight": 0.0, "open_width": 0.08}
    out_step, in_step = env._reward_grip_geom(**only_opening)[:2].tolist()
    width = 2.0 * env.world_cube_half()[0].item()
    assert (out_step, in_step) == pytest.approx((1.0, math.exp(-50.0 * (0.08 - width))), abs=1e-6)
    out_ramp, in_ramp = env._reward_grip_geom(**{**only_opening, "open_ramp": 0.02})[:2].tolist()
    # g* = width + share x (0.08 - width), share 0.005 outside and 0 inside: the two differ by under 1 %
    assert (out_ramp, in_ramp) == pytest.approx((math.exp(-50.0 * 0.995 * (0.08 - width)), in_step), rel=1e-4)


def test_task_pose_and_penalty_by_hand(grasp_env):
    env = grasp_env
    grasped = torch.tensor([True, False] * 4)
    env.geo = _geometry_with(env, grasped=grasped, nu_z=0.8, eps_xy=0.2)
    assert torch.equal(env._reward_task(grasp_weight=1.0, grasp_bonus=5.0), torch.where(grasped, 5.0, 0.0))
    # 1.0 * 0.8 + 1.0 * (1 - tanh(5 * 0.2))
    assert torch.allclose(env._reward_pose(**POSE), torch.full((8,), 1.0384058), atol=1e-6)
    # -(1.0 * 0.2 + 2.0 * (1 - 0.8)) * 0.5: both parts penalize
    assert torch.allclose(env._reward_pose_penalty(**POSE_PENALTY), torch.full((8,), -0.3), atol=1e-6)


def test_delta_observation_is_cube_minus_grip_site(grasp_env):
    env = grasp_env
    env.reset()
    grip = env.sim.site_xpos[:, env.site_ids["grip_site"]].clone()
    offset = torch.tensor([0.03, 0.04, -0.05])
    place_cube(env, grip[0] + offset)
    obs = env.compute_observations()
    layout = {name: (a, b) for name, a, b in env.obs_builder.layout(env._observation_terms())}
    a, b = layout["delta"]
    assert torch.allclose(obs["policy"][:, a:b], grip[0] + offset - grip, atol=1e-5)
    assert torch.allclose(obs["policy"][0, a:b], offset, atol=1e-5)
    assert torch.allclose(env.geo.d_align[0], torch.tensor(0.05), atol=1e-5)  # the 3-4-5 triangle
    assert torch.allclose(env.geo.dx[0] + env.geo.dy[0], torch.tensor(0.07), atol=1e-5)
    env.reset()


def test_ee_delta_moves_the_grip_site_by_that_delta(grasp_env):
    env = grasp_env
    env.reset()
    for _ in range(5):
        env.step(torch.zeros(8, 7))
    start = env.sim.site_xpos[:, env.site_ids["grip_site"]].clone()
    actions = torch.zeros(8, 7)
    commanded = torch.tensor([0.010, 0.0, -0.005])  # m: +1 cm in x, -0.5 cm in z
    actions[:, 0:3] = commanded / env.cfg.control.pos_scale
    env._pre_physics_step(actions)
    for _ in range(15):  # let the position actuators settle on the IK targets (0.3 s)
        env.sim.step()
    moved = env.sim.site_xpos[:, env.site_ids["grip_site"]] - start
    assert torch.all(torch.linalg.norm(moved - commanded, dim=1) <= 0.05 * torch.linalg.norm(commanded))
    env.reset()


def test_scripted_grasp_sets_grasped_then_lifted(grasp_env, monkeypatch):
    env = grasp_env
    monkeypatch.setattr(env.cfg.init_state, "joint_noise", 0.0)
    env.reset()
    cube = torch.tensor([0.5, 0.0, env.cube_rest_z])
    place_cube(env, cube, closing_axis_yaw(env))  # faces square to the fingers' closing axis
    assert torch.all(env.geo.eps_xy < 1e-3)
    grasped_seen = torch.zeros(8, dtype=torch.bool)
    for target, grip, steps in grasp_script(cube):
        for _ in range(steps):
            env.step(ee_action_towards(env, target, grip))
            grasped_seen |= env.geo.grasped
    assert grasped_seen.all(), "closing on the cube must register as grasped in every world"
    assert env.geo.grasped.all() and env.geo.lifted.all()
    assert torch.all(env.geo.cube_pos[:, 2] > env.cube_rest_z + 0.04)
    assert env.grasp_success.all() and env.lift_success.all()
    env.reset()


def test_cube_off_the_table_terminates_the_episode(grasp_env):
    env = grasp_env
    env.reset()
    env.step(torch.zeros(8, 7))
    knock_cube_off(env, 3)
    _, _, dones, extras = env.step(torch.zeros(8, 7))
    assert dones[3] and not extras["time_outs"][3]
    assert int(dones.sum()) == 1


def test_bootstrap_terminations_passes_the_fall_as_a_time_out_and_evaluation_still_counts_it(grasp_env):
    from grasp_gym.eval.evaluation import evaluate_policy

    env, zeros = grasp_env, torch.zeros(8, 7)
    env.cfg.env.bootstrap_terminations = True
    try:
        env.reset()
        env.step(zeros)
        knock_cube_off(env, 3)
        _, _, dones, extras = env.step(zeros)
        assert dones[3] and extras["time_outs"][3]
        assert int(dones.sum()) == 1 and int(extras["time_outs"].sum()) == 1
        calls = []

        def policy(obs):
            calls.append(None)
            if len(calls) == 3:
                knock_cube_off(env, 5)
            return zeros

        # one episode per world: world 5 ends after 3 decisions, the other seven at the time-out
        result = evaluate_policy(env, policy, num_episodes=8, progress=False)
        assert result["terminated"] == 1 and result["steps"] == env.max_episode_length
    finally:
        env.cfg.env.bootstrap_terminations = False
        env.reset()


def test_joint_mode_moves_the_commanded_joint():
    from helpers import make_cpu_env

    env = make_cpu_env(2, **{"control.mode": "joint", "env.num_actions": 9, "init_state.joint_noise": 0.0})
    env.reset()
    q0 = env.sim.qpos[:, env.arm_qadr].clone()
    actions = torch.zeros(2, 9)
    actions[:, 0] = 0.5  # joint1 by 0.5 * joint_scale rad; fingers at a = 0 -> half open
    env._pre_physics_step(actions)
    for _ in range(15):
        env.sim.step()
    dq = env.sim.qpos[:, env.arm_qadr] - q0
    expected = 0.5 * env.cfg.control.joint_scale
    assert torch.allclose(dq[:, 0], torch.full((2,), expected), atol=0.05 * expected)
    assert torch.all(dq[:, 1:].abs() < 0.1 * expected)
    assert torch.allclose(env.sim.qpos[:, env.finger_qadr], torch.full((2, 2), 0.02), atol=2e-3)


def test_control_mode_and_action_count_must_agree():
    from helpers import make_cpu_env

    with pytest.raises(ValueError, match="takes 9 actions but env.num_actions is 7"):
        make_cpu_env(1, **{"control.mode": "joint"})


def test_vanilla_drops_the_delta_and_minmax_maps_to_unit_interval():
    from helpers import make_cpu_env

    vanilla = make_cpu_env(2, task="franka_grasp_snn_vanilla")
    assert vanilla.get_observations()["policy"].shape == (2, 15)  # 18 minus the 3-D delta
    assert "delta" not in vanilla.obs_builder.policy_terms
    scaled = make_cpu_env(4, **{"normalization.minmax": True})
    for _ in range(5):
        obs, _, _, _ = scaled.step(2.0 * torch.rand(4, 7) - 1.0)
        for group in ("policy", "critic"):
            assert obs[group].min() >= 0.0 and obs[group].max() <= 1.0
    # finger_pos bounds are (0, 0.04) m: a 0.02 m finger reads 0.5
    terms = scaled._observation_terms()
    layout = {name: (a, b) for name, a, b in scaled.obs_builder.layout(terms)}
    a, b = layout["finger_pos"]
    assert torch.allclose(obs["policy"][:, a:b], terms["finger_pos"] / 0.04, atol=1e-5)


def test_observation_noise_is_uniform_within_its_scale():
    from helpers import make_cpu_env

    env = make_cpu_env(2, **{"noise.add_noise": True, "noise.noise_scales.delta": 0.01})
    terms = env._observation_terms()
    layout = {name: (a, b) for name, a, b in env.obs_builder.layout(terms)}
    a, b = layout["delta"]
    samples = torch.stack([env.compute_observations()["policy"][:, a:b] for _ in range(200)])
    noise = samples - terms["delta"]
    assert noise.abs().max() <= 0.01 + 1e-6 and noise.abs().max() > 0.008  # U(-0.01, 0.01)
    critic = env.compute_observations()["critic"]
    assert torch.allclose(critic[:, a:b], terms["delta"])  # the critic sees noise-free values


def test_grip_velocity_observation_is_the_last_decision_displacement(grasp_env):
    env = grasp_env
    env.reset()
    grip = lambda: env.sim.site_xpos[:, env.site_ids["grip_site"]].clone()  # noqa: E731
    actions = torch.zeros(8, 7)
    actions[:, 0] = 1.0  # +x at full speed: the grip site moves several mm per decision
    env.step(actions)
    before = grip()
    obs, _, dones, _ = env.step(actions)
    assert not dones.any()
    expected = (grip() - before) / env.dt  # m/s over one decision (dt = 0.02 s)
    assert torch.all(expected[:, 0] > 0.05)  # it moved: the check below cannot pass with zeros
    assert torch.allclose(env.grip_vel, expected, atol=1e-5)
    a, b = {n: (a, b) for n, a, b in env.obs_builder.layout(env._observation_terms())}["grip_vel"]
    assert not env.cfg.normalization.minmax and env.cfg.normalization.obs_scales.grip_vel == 0.5
    assert torch.allclose(obs["policy"][:, a:b], 0.5 * expected, atol=1e-5)
    env.reset()


def test_the_step_keeps_carried_state_in_place(grasp_env):
    """What a recorded CUDA-graph step relies on: only the declared outputs are rebound by a step."""
    env = grasp_env
    env.reset()
    assert env.rebound_by_step() == []
    grip_before = env.prev_grip_pos

    def rebinding_on_reset(mask):  # the mistake the check exists for: a carried buffer rebound
        type(env)._on_reset(env, mask)
        env.prev_grip_pos = env.prev_grip_pos.clone()

    env._on_reset = rebinding_on_reset
    saved = env.max_episode_length
    try:
        env.max_episode_length = 1  # every env times out, so the step runs the reset path
        assert env.rebound_by_step() == ["prev_grip_pos"]
    finally:
        del env._on_reset
        env.max_episode_length = saved
        env.prev_grip_pos = grip_before
    env.reset()


def test_the_grip_sites_rotation_is_mujocos(grasp_env):
    """WarpSim.site_rotation (a view of site_xmat on mujoco_warp 4.0, from site_xquat on 4.1) against MuJoCo's
    own forward kinematics of world 0's pose."""
    grasp_env.step(torch.full((grasp_env.num_envs, grasp_env.num_actions), 0.3))
    site = grasp_env.site_ids["grip_site"]
    data = mujoco.MjData(grasp_env.mj_model)
    data.qpos[:] = grasp_env.sim.qpos[0].cpu().numpy()
    mujoco.mj_kinematics(grasp_env.mj_model, data)
    ours = grasp_env.sim.site_rotation(site)[0].cpu().numpy()
    assert np.abs(ours - data.site_xmat[site].reshape(3, 3)).max() < 1e-5


def test_quaternions_become_mujocos_rotation_matrices():
    quats = np.random.default_rng(0).normal(size=(16, 4))
    quats /= np.linalg.norm(quats, axis=1, keepdims=True)
    ours = quat_to_matrix(torch.tensor(quats)).numpy()
    for q, mat in zip(quats, ours):
        expected = np.zeros(9)
        mujoco.mju_quat2Mat(expected, q)
        assert np.abs(mat - expected.reshape(3, 3)).max() < 1e-12
