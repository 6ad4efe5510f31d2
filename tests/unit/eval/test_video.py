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
    markers = env.render_markers((0, 1))
    assert [m[0] for m in markers] == [0, 1] and np.allclose(markers[1][1], env.goal_pos[1])
    assert markers[0][2] == env.cfg.viewer.goal_marker_radius
    plain = renderer.render(env.sim.qpos).astype(float)
    # world 0's goal as a large opaque green sphere, so the check does not hinge on a few pixels of shading
    big = [(0, markers[0][1], 0.06, (0.0, 1.0, 0.0, 1.0))]
    with_goal = renderer.render(env.sim.qpos, big).astype(float)

    def green(frame):
        return (frame[..., 1] > frame[..., 0] + 40) & (frame[..., 1] > frame[..., 2] + 40)

    new_green = green(with_goal) & ~green(plain)  # the sphere (its shadow on the table changes other pixels too)
    assert new_green[:, :160].sum() > 20  # drawn into world 0, the left half of the tiled frame
    assert not (np.abs(with_goal - plain)[:, 160:] > 0).any()  # world 1 is untouched


def test_the_frame_of_the_decision_that_ends_an_episode_shows_how_it_ended(tmp_path):
    """The time-out resets the world inside the last step: its frame is the state the episode ended in, not the
    next episode's reset pose (which the env holds once the video is done)."""
    import imageio.v2 as imageio
    import torch

    from grasp_gym.eval.video import make_renderer, record_video

    env = make_cpu_env(1, **{"env.episode_length_s": 0.5})  # 25 decisions
    push = lambda obs: torch.full((1, env.num_actions), 0.8)  # noqa: E731  (the arm travels far from its reset)
    path = str(tmp_path / "episode.mp4")
    record_video(
        env, push, path, num_steps=env.max_episode_length, width=160, height=128, progress=False
    )  # sizes of 16s: no padding
    reader = imageio.get_reader(path, format="FFMPEG")
    frames = [frame.astype(float) for frame in reader]
    reader.close()
    assert len(frames) == env.max_episode_length
    renderer = make_renderer(env, (0,), width=160, height=128)
    next_start = renderer.render(env.sim.qpos).astype(float)
    renderer.close()
    assert env.final_qpos is None and env.capture_step_enabled  # the env is handed back as it was
    last, before = frames[-1], frames[-2]
    step_apart, reset_apart = np.abs(last - before).mean(), np.abs(last - next_start).mean()
    assert reset_apart > 4 * step_apart, (step_apart, reset_apart)


def test_importing_the_video_module_leaves_mujoco_unimported():
    """select_gl_backend must run before mujoco is imported (it reads MUJOCO_GL once): play.py imports this module
    first, and the tests' conftest chooses the backend through it."""
    import subprocess
    import sys

    code = "import sys; import grasp_gym.eval.video; print('mujoco' in sys.modules)"
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]
    assert p.stdout.split() == ["False"]
