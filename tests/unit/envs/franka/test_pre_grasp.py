"""Pre-grasp starts on the CPU: where they put the fingers and the cube, that closing from there grasps in the
physics, that the success metrics and the evaluations leave them out, and the error for a grid the arm cannot
reach."""

import math

import pytest
import torch
from helpers import make_cpu_env

from grasp_gym.envs.base.episode_stats import EpisodeStats
from grasp_gym.envs.franka.pre_grasp import solve_arm_poses

OFFSET, YAW_NOISE = 0.005, 0.1  # the task's defaults (m, rad)
HELD_Z = 0.10  # m: a start that holds the cube this far above its resting height


@pytest.fixture(scope="module")
def helped_env():
    """franka_grasp_snn with 6 CPU worlds, every episode a pre-grasp start."""
    return make_cpu_env(6, **{"init_state.pre_grasp.share": 1.0})


def test_the_start_puts_the_open_fingers_around_the_resting_cube(helped_env):
    env = helped_env
    env.reset()
    g = env.geo
    assert env.episode_stats.assisted.all()
    # the grip site on a grid point, the cube within the offset of it in x and y: d_align <= offset * sqrt(2)
    assert float(g.d_align.max()) <= OFFSET * math.sqrt(2) + 1e-4
    assert float((g.z_mid - g.z_cube).abs().max()) < 1e-3  # the pads at the cube's centre height
    assert torch.allclose(g.opening, torch.full_like(g.opening, 0.08), atol=1e-4)  # fully open
    assert not (g.left_contact | g.right_contact).any()  # 15 mm of clearance each side of the 50 mm cube
    assert float(g.eps_xy.max()) <= math.sin(2 * YAW_NOISE) + 1e-3  # faces square to the closing axis
    assert torch.allclose(g.z_cube, env.world_cube_rest_z(), atol=1e-5)
    assert float(g.nu_z.min()) > 0.999  # pointing down, as at home


def test_closing_from_the_start_grasps_the_cube(helped_env):
    env = helped_env
    env.reset()
    close = torch.zeros(env.num_envs, 7)
    close[:, 6] = -1.0  # no arm motion, fingers shut
    grasped_at = torch.full((env.num_envs,), -1)
    for step in range(15):
        env.step(close)
        grasped_at = torch.where((grasped_at < 0) & env.geo.grasped, step, grasped_at)
    # the fingers travel 15 mm each at the actuator's speed: every world holds the cube within 15 decisions, still
    # at rest on the table
    assert (grasped_at >= 0).all(), grasped_at
    assert env.geo.grasped.all()
    assert float((env.geo.z_cube - env.world_cube_rest_z()).abs().max()) < 2e-3


@pytest.fixture(scope="module")
def held_env():
    """franka_grasp_snn with 4 CPU worlds, every episode a start 10 cm above the table."""
    return make_cpu_env(4, **{"init_state.pre_grasp.share": 1.0, "init_state.pre_grasp.grid_z": [HELD_Z]})


def test_a_start_above_the_table_holds_the_cube_in_the_closed_fingers(held_env):
    env = held_env
    env.reset()
    g, rest = env.geo, env.world_cube_rest_z()
    assert env.episode_stats.assisted.all()
    assert torch.allclose(g.z_cube, rest + HELD_Z, atol=1e-4)  # the cube's centre at the grip site
    assert float(g.d_align.max()) < 1e-4 and float(g.eps_xy.max()) < 1e-3  # centred, square to the pads
    assert torch.allclose(g.opening, 2.0 * env.world_cube_half(), atol=1e-4)  # the pads on its faces
    hold = torch.zeros(env.num_envs, 7)
    hold[:, 6] = -1.0  # no arm motion, fingers shut
    for _ in range(25):
        env.step(hold)
    # half a second later the fingers still hold it: in free fall it would have dropped 10 cm in 0.14 s
    assert env.geo.grasped.all() and env.geo.lifted.all()
    assert float((env.geo.z_cube - rest - HELD_Z).abs().max()) < 0.01


def test_a_grid_below_the_resting_cube_is_refused_by_name():
    with pytest.raises(ValueError, match=r"init_state\.pre_grasp\.grid_z: heights above the resting cube"):
        make_cpu_env(1, **{"init_state.pre_grasp.share": 1.0, "init_state.pre_grasp.grid_z": [0.0, -0.01]})


def test_the_evaluation_config_has_no_pre_grasp_starts():
    import grasp_gym.envs  # noqa: F401
    from grasp_gym.config.play_variant import evaluation_settings
    from grasp_gym.registry import task_registry

    env_cfg, _ = task_registry.get_cfgs("franka_grasp_snn")
    env_cfg.init_state.pre_grasp.share = 0.5
    evaluation_settings(env_cfg)
    assert env_cfg.init_state.pre_grasp.share == 0.0
    assert task_registry.get_cfgs("franka_grasp_snn", play=True)[0].init_state.pre_grasp.share == 0.0


def test_a_speedrun_evaluates_from_the_tasks_own_start_whatever_set_gives_training():
    from grasp_gym.cli import parse_args
    from grasp_gym.cli.speedrun import evaluation_config

    argv = ["--task", "franka_grasp_snn_dr", "--sim_device", "cpu", "--set", "init_state.pre_grasp.share=0.5"]
    args = parse_args(argv=argv + ["--set", "domain_rand.ramp_from=0.2"])
    args.eval_episodes = 64
    cfg = evaluation_config(args)
    assert cfg.init_state.pre_grasp.share == 0.0
    assert (cfg.domain_rand.ramp_from, cfg.domain_rand.ramp_steps) == (1.0, 0)  # the full ranges
    assert cfg.env.num_envs == 64 and cfg.sim.compile_env_step is False


def test_play_evaluates_from_the_tasks_own_start_whatever_set_gives_training(capsys):
    from grasp_gym.cli import parse_args
    from grasp_gym.cli.play import play_configs

    argv = ["--task", "franka_grasp_snn", "--sim_device", "cpu", "--set", "init_state.pre_grasp.share=0.5"]
    args = parse_args(argv=argv)
    env_cfg, _ = play_configs(args)
    assert env_cfg.init_state.pre_grasp.share == 0.0
    assert "play evaluates from the task's own start" in capsys.readouterr().out


def test_success_metrics_count_the_episodes_of_the_tasks_own_start():
    stats = EpisodeStats(["prox", "Success/grasp"], 4, torch.device("cpu"), 1, ["Success/grasp"], True)
    stats.assisted.copy_(torch.tensor([True, False, False, True]))
    stats.add("prox", torch.tensor([1.0, 2.0, 3.0, 6.0]))
    stats.accumulate_metrics({"Success/grasp": torch.tensor([True, True, False, True])})
    stats.finish(torch.ones(4, dtype=torch.bool), torch.zeros(4, dtype=torch.bool))
    log = stats.log_dict(0, dict)
    assert float(log["rew_prox"]) == pytest.approx(3.0)  # a reward term: all four episodes, (1 + 2 + 3 + 6) / 4
    assert float(log["Success/grasp"]) == pytest.approx(0.5)  # worlds 1 and 2 alone: one grasp of two
    assert float(log["Episode/assisted_share"]) == pytest.approx(0.5)
    assert float(log["Episode/finished"]) == 4.0


def test_a_grid_point_out_of_reach_is_refused_by_name(helped_env):
    env = helped_env
    home, joints = env.default_qpos.numpy(), env.arm_joint_ids.numpy()
    with pytest.raises(ValueError, match=r"init_state.pre_grasp: no arm pose .*\[1.5, 0.0, 0.025\]"):
        solve_arm_poses(env.mj_model, home, joints, env.site_ids["grip_site"], [[1.5, 0.0, 0.025]])
