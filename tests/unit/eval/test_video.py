"""The offscreen renderer draws a task's markers (the pick task's goals) into the frames it films."""

import numpy as np
import pytest
from helpers import make_cpu_env


@pytest.fixture(scope="module")
def renderer_and_env():
    from grasp_gym.eval.video import make_renderer

    env = make_cpu_env(2, task="franka_pick_snn")
    renderer = make_renderer(env, env_ids=(0, 1), width=160, height=120)
    yield renderer, env
    renderer.close()


def test_the_goal_marker_is_drawn_in_its_world_only(renderer_and_env):
    renderer, env = renderer_and_env
    plain = renderer.render(env.sim.qpos).astype(float)
    markers = env.render_markers((0, 1))
    assert [m[0] for m in markers] == [0, 1] and np.allclose(markers[1][1], env.goal_pos[1])
    with_goal = renderer.render(env.sim.qpos, [m for m in markers if m[0] == 0]).astype(float)
    changed = np.abs(with_goal - plain).sum(axis=2) > 30
    left, right = changed[:, :160], changed[:, 160:]  # the two worlds side by side
    assert left.sum() > 3 and right.sum() == 0
    assert (with_goal - plain)[changed][:, 1].mean() > 0  # greener where it is drawn
