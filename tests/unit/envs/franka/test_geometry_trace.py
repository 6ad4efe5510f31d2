"""play.py --geometry's trace: one episode of grasp geometry, worlds dropping out when their episode ends."""

import pytest
import torch
from helpers import knock_cube_off

from grasp_gym.envs.franka.geometry_trace import GEOMETRY_FIELDS, format_trace, trace_geometry


def test_trace_holds_still_worlds_and_drops_a_world_whose_cube_fell(grasp_env):
    env = grasp_env
    open_wide = torch.zeros(env.num_envs, env.num_actions)
    open_wide[:, -1] = 1.0  # gripper command +1 = fully open: 2 x 0.04 m
    calls = []

    def policy(obs):
        calls.append(None)
        if len(calls) == 3:  # before the third decision: knock world 5's cube off the table
            knock_cube_off(env, 5)
        return open_wide

    try:
        trace = trace_geometry(env, policy, num_decisions=12)
    finally:
        env.reset()
    rows = trace["rows"]
    assert [r["decision"] for r in rows] == list(range(1, 13))
    assert [r["alive"] for r in rows] == [8, 8] + [7] * 10  # world 5's episode ended at decision 3
    for r in rows:
        assert set(r["mean"]) == set(GEOMETRY_FIELDS)
        # the gripper never reaches the cube from the home pose in 12 decisions: nothing touched, nothing moved
        # (world 5 restarted with a cube elsewhere; counted, it would add metres to cube_moved)
        assert r["mean"]["contact"] == 0.0 and r["mean"]["grasped"] == 0.0
        assert r["mean"]["cube_moved"] < 1e-3
        assert r["mean"]["d_mid"] > 0.1
    assert rows[-1]["mean"]["opening"] == pytest.approx(0.08, abs=1e-3)
    table = format_trace(trace, every=5).splitlines()
    assert len(table) == 2 + 3  # header, rule, decisions 5, 10 and the last one (12)
    assert table[-1].startswith("| 12 | 7 |")


def test_trace_rejects_more_than_one_episode(grasp_env):
    with pytest.raises(ValueError, match="one episode"):
        trace_geometry(grasp_env, lambda obs: None, num_decisions=grasp_env.max_episode_length)
