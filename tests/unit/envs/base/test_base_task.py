"""BaseTask over MuJoCo Warp on the CPU: shapes, finiteness, time-outs, masked resets, overflow, NaN worlds."""

import pytest
import torch
from helpers import make_cpu_env

from grasp_gym.sim import ContactCapacityError


def test_obs_shapes_and_random_steps_stay_finite(grasp_env):
    env = grasp_env
    env.reset()
    obs = env.get_observations()
    assert obs["policy"].shape == (8, 18)  # the paper's N0 = 18
    assert obs["critic"].shape == (8, 18 + 7 + 2 + 3)  # + arm joints, pad contacts, cube velocity
    torch.manual_seed(0)
    for _ in range(100):
        obs, rew, dones, extras = env.step(2.0 * torch.rand(8, 7) - 1.0)
        assert torch.isfinite(obs["policy"]).all() and torch.isfinite(obs["critic"]).all()
        assert torch.isfinite(rew).all()
        assert dones.shape == (8,) and extras["time_outs"].shape == (8,)


def test_time_out_resets_every_env_at_max_episode_length(grasp_env):
    env = grasp_env
    env.reset()
    saved = env.max_episode_length
    env.max_episode_length = 5
    try:
        for step in range(1, 6):
            _, _, dones, extras = env.step(torch.zeros(8, 7))
            if step < 5:
                assert not dones.any() and (env.episode_length_buf == step).all()
        assert dones.all() and extras["time_outs"].all()
        assert (env.episode_length_buf == 0).all()
    finally:
        env.max_episode_length = saved


def test_assigned_episode_lengths_land_in_the_buffer_the_step_uses(grasp_env):
    # rsl-rl's learn(init_at_random_ep_len=True) assigns a new tensor; a recorded CUDA step graph keeps using the
    # buffer it was recorded with, so the assignment must copy into that buffer
    env = grasp_env
    env.reset()
    buffer = env.episode_length_buf
    env.episode_length_buf = torch.tensor([0, 1, 2, 3, 4, 5, 6, env.max_episode_length - 1])
    assert env.episode_length_buf is buffer
    _, _, dones, extras = env.step(torch.zeros(8, 7))
    assert extras["time_outs"].tolist() == [False] * 7 + [True]  # only the world one decision from its end
    assert env.episode_length_buf.tolist() == [1, 2, 3, 4, 5, 6, 7, 0]


def test_masked_reset_touches_only_the_selected_worlds(grasp_env):
    env = grasp_env
    env.reset()
    for _ in range(3):
        env.step(torch.zeros(8, 7))
    before = env.sim.qpos.clone()
    lengths = env.episode_length_buf.clone()
    env.reset_idx(torch.tensor([2, 5]))
    after = env.sim.qpos
    keep = [i for i in range(8) if i not in (2, 5)]
    assert torch.equal(after[keep], before[keep])
    assert torch.equal(env.episode_length_buf[keep], lengths[keep])
    assert (env.episode_length_buf[[2, 5]] == 0).all()
    cube = env.cube_qadr
    assert not torch.allclose(after[[2, 5], cube : cube + 2], before[[2, 5], cube : cube + 2])


def test_nonfinite_world_is_reset_alone_and_counted(grasp_env):
    env = grasp_env
    env.reset()
    env.step(torch.zeros(8, 7))
    env.sim.qvel[3, 0] = float("nan")
    obs, rew, dones, extras = env.step(torch.zeros(8, 7))
    assert dones[3] and int(dones.sum()) == 1
    assert torch.isfinite(obs["policy"]).all() and torch.isfinite(rew).all()
    assert torch.isfinite(env.sim.qvel).all()
    # counted in the log window, or already in this step's log if the step closed a window
    logged = float(extras["episode"].get("Sim/nonfinite_resets", 0.0))
    assert float(env.episode_stats.window_nonfinite) + logged >= 1.0


def test_contact_overflow_raises_naming_nconmax():
    # the cube resting on the table alone makes 4 box-box contacts: nconmax = 1 must overflow
    env = make_cpu_env(2, **{"sim.nconmax": 1, "sim.overflow_check_interval": 1})
    with pytest.raises(ContactCapacityError, match="nconmax"):
        for _ in range(3):
            env.step(torch.zeros(2, 7))
