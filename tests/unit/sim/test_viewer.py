"""The viewer of play.py and train.py in a real window under Xvfb: a screenshot of it shows the arm as a headless
render of the same state does, with the pick task's goal; Space holds the run and Right steps it once; real time is
paced; without a display the task says so in one line and runs headless."""

import json
import os
import subprocess
import sys
import time

import numpy as np
import pytest
import torch
from helpers import display_env, make_cpu_env

from grasp_gym.sim.viewer import display_problem

CHILD = os.path.join(os.path.dirname(__file__), "viewer_child.py")
TASK, ENV_ID = "franka_pick_snn", 1


def _screenshot(display):
    from PIL import ImageGrab

    return np.asarray(ImageGrab.grab(xdisplay=display).convert("RGB"))


def _settled_window(display, timeout=60.0):
    """The screen once the window has drawn and two screenshots a second apart agree."""
    deadline, last = time.monotonic() + timeout, None
    while time.monotonic() < deadline:
        shot = _screenshot(display)
        if last is not None and shot.any() and np.array_equal(shot, last):
            return shot
        last = shot
        time.sleep(1.0)
    raise AssertionError("the viewer's window never drew a steady picture")


@pytest.fixture(scope="module")
def shown(xvfb):
    """(the child's report, its output lines, a screenshot) of a pick task shown on env 1 under Xvfb."""
    child = subprocess.Popen(
        [sys.executable, CHILD, TASK, str(ENV_ID)],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        env=display_env(xvfb),
    )
    try:
        lines = []
        for line in child.stdout:
            lines.append(line.rstrip("\n"))
            if line.startswith("{"):
                break
        assert lines and lines[-1].startswith("{"), "\n".join(lines[-20:])
        report = json.loads(lines[-1])
        shot = _settled_window(xvfb) if report["opened"] else None
        yield report, lines, shot
    finally:
        child.stdin.write("\n")
        child.stdin.flush()
        try:
            child.wait(timeout=60)
        except subprocess.TimeoutExpired:
            child.kill()
            child.wait()
            raise
    assert child.returncode == 0, "\n".join(lines[-20:])


def _small_grey(image, k=8):
    """Block means of k x k pixels of the grey image: compares pictures, not the last bit of shading."""
    grey = image.astype(float).mean(axis=2)
    h, w = grey.shape[0] // k * k, grey.shape[1] // k * k
    return grey[:h, :w].reshape(h // k, k, w // k, k).mean(axis=(1, 3))


def _correlation(a, b):
    return float(np.corrcoef(_small_grey(a).ravel(), _small_grey(b).ravel())[0, 1])


def test_the_window_shows_the_arm_as_a_headless_render_of_the_same_state(shown):
    from grasp_gym.eval.video import WorldRenderer

    report, lines, shot = shown
    assert report["opened"], lines
    lit = np.argwhere(shot.max(axis=2) > 0)
    height, width = lit.max(axis=0) + 1  # no window manager: the window sits at the screen's top left
    window = shot[:height, :width]
    assert 300 < width < 1024 and 200 < height < 768  # a window, not the whole screen

    env = make_cpu_env(1, task=TASK)
    renderer = WorldRenderer(env, [0], env.cfg.viewer.camera, int(width), int(height))
    goal = [(0, report["goal"], env.cfg.viewer.goal_marker_radius, (0.1, 0.9, 0.2, 0.6))]
    qpos = torch.tensor([report["qpos"]])
    moved = qpos.clone()
    moved[0, :7] += 0.5  # the arm's seven joints elsewhere: the same scene with the arm in another pose
    try:
        same, other = renderer.render(qpos, goal), renderer.render(moved, goal)
    finally:
        renderer.close()
    assert _correlation(window, same) > 0.98
    assert np.abs(window.astype(float) - same).mean() < 3.0  # grey levels of 255, per pixel
    # the arm is what tells them apart: the window is far from the render of the arm posed elsewhere
    assert _correlation(window, other) < _correlation(window, same) - 0.05
    assert np.abs(window.astype(float) - other).mean() > 3 * np.abs(window.astype(float) - same).mean()


def test_the_viewed_env_and_its_goal_marker(shown):
    report, lines, _ = shown
    assert any(line.startswith(f"[viewer] env {ENV_ID} of 2 in a window at real time") for line in lines), lines
    assert len(report["markers"]) == 1 and np.allclose(report["markers"][0], report["goal"], atol=1e-5)


def test_space_holds_the_run_and_right_steps_it_once(shown):
    report, _, _ = shown
    assert report["held_while_paused"] and report["one_step_on_right"]


def test_real_time_is_paced_and_f_lets_it_run_fast(shown):
    report, _, _ = shown
    assert report["real_time_s"] >= 9 * report["dt"]  # 10 shows: 9 full steps after the first
    assert report["real_time_after_f"] is False


def test_without_a_display_the_task_says_so_and_runs_headless(monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert display_problem() == "no display (DISPLAY is not set)"
    import grasp_gym.envs  # noqa: F401
    from grasp_gym.registry import task_registry

    env_cfg, _ = task_registry.get_cfgs("franka_grasp_snn")
    env_cfg.env.num_envs = 1
    env = task_registry.make_env("franka_grasp_snn", env_cfg, "cpu", headless=False)
    assert env.viewer is None
    assert capsys.readouterr().out.splitlines() == [
        "[viewer] no display (DISPLAY is not set): running headless (--headless skips the viewer)"
    ]
    env.step(torch.zeros(1, env.num_actions))  # and the run goes on


def test_an_env_the_batch_does_not_have_is_refused():
    import grasp_gym.envs  # noqa: F401
    from grasp_gym.registry import task_registry

    env_cfg, _ = task_registry.get_cfgs("franka_grasp_snn")
    env_cfg.env.num_envs, env_cfg.viewer.env_id = 2, 2
    with pytest.raises(ValueError, match=r"viewer.env_id = 2: this run has 2 envs \(0..1\); --viewer_env picks one"):
        task_registry.make_env("franka_grasp_snn", env_cfg, "cpu", headless=False)
