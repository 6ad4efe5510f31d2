"""play.py and train.py without --headless: a window on a display (Xvfb here), one line and a headless run without."""

import os
import subprocess
import sys

from helpers import SHORT, display_env, run_script

from grasp_gym import GRASP_GYM_ROOT_DIR

PRETRAINED = os.path.join(GRASP_GYM_ROOT_DIR, "pretrained", "franka_grasp_snn_seed3", "model_299.pt")
PLAY = ["--checkpoint_path", PRETRAINED, "--episodes", "2", "--num_envs", "2", "--no_progress", "--set", SHORT]


def _in_processes_of_their_own(cases, env, timeout=600):
    """Run [(script, args)] at once as fresh interpreters (not forks of the test's script server, which imported
    mujoco under this session's offscreen MUJOCO_GL: GLFW's GL then fails to load in a fork); CompletedProcesses."""
    started = [
        subprocess.Popen(
            [sys.executable, os.path.join(GRASP_GYM_ROOT_DIR, "scripts", script), "--sim_device", "cpu", *args],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=env,
            cwd=GRASP_GYM_ROOT_DIR,
        )
        for script, args in cases
    ]
    done = []
    for process, (script, args) in zip(started, cases):
        out, err = process.communicate(timeout=timeout)
        done.append(subprocess.CompletedProcess([script, *args], process.returncode, out, err))
    return done


def test_play_and_train_open_a_window_on_the_env_asked_for(xvfb, tmp_path):
    env = dict(display_env(xvfb), GRASP_GYM_LOG_DIR=str(tmp_path), PYTHONUNBUFFERED="1")
    train = ["--num_envs", "2", "--max_iterations", "1", "--viewer_env", "1", "--set", SHORT]
    trained, played = _in_processes_of_their_own(
        [("train.py", train), ("play.py", [*PLAY, "--out", str(tmp_path / "play")])], env
    )
    assert trained.returncode == 0, trained.stderr[-3000:]
    assert "[viewer] env 1 of 2 in a window at as fast as it runs" in trained.stdout
    assert played.returncode == 0, played.stderr[-3000:]
    assert "[viewer] env 0 of 2 in a window at real time" in played.stdout
    assert "grasp success rate" in played.stdout  # the evaluation ran with the window open


def test_without_a_display_play_says_so_in_one_line_and_runs_headless(tmp_path):
    played = run_script("play.py", *PLAY, "--out", str(tmp_path / "play"), log_dir=tmp_path)
    assert played.returncode == 0, played.stderr[-3000:]
    viewer_lines = [line for line in played.stdout.splitlines() if line.startswith("[viewer]")]
    assert viewer_lines == ["[viewer] no display (DISPLAY is not set): running headless (--headless skips the viewer)"]
    assert "grasp success rate" in played.stdout


def test_a_viewer_env_the_run_does_not_have_is_one_line_and_exit_2(tmp_path):
    played = run_script("play.py", *PLAY, "--viewer_env", "5", log_dir=tmp_path)
    assert played.returncode == 2
    assert played.stderr.strip().splitlines() == [
        "error: viewer.env_id = 5: this run has 2 envs (0..1); --viewer_env picks one"
    ]
