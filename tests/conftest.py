"""Shared fixtures: one small CPU env per session (warp compiles kernels once and caches them), a virtual X screen."""

import os
import shutil
import subprocess

import pytest
from helpers import make_cpu_env

from grasp_gym.eval.video import select_gl_backend

# mujoco reads MUJOCO_GL when it is first imported: a headless backend is chosen before any test module imports it,
# so in-process renders work (where none works, the render tests fail with the renderer's own error)
try:
    select_gl_backend()
except RuntimeError:
    pass


@pytest.fixture(scope="session")
def grasp_env():
    """franka_grasp_snn with 8 CPU worlds, shared by the env and task tests (they reset what they change)."""
    return make_cpu_env(8)


@pytest.fixture(scope="session")
def xvfb():
    """The DISPLAY of a virtual X screen (1024x768) for the viewer's tests; skipped where Xvfb is not installed,
    except in CI (CI=true), which installs it (.ci/run) and must not skip the viewer."""
    if shutil.which("Xvfb") is None:
        if os.environ.get("CI"):
            pytest.fail("Xvfb is needed for the viewer's tests: apt-get install xvfb")
        pytest.skip("Xvfb is not installed (apt-get install xvfb)")
    read_end, write_end = os.pipe()
    server = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write_end), "-screen", "0", "1024x768x24", "-nolisten", "tcp"],
        pass_fds=[write_end],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    os.close(write_end)
    with os.fdopen(read_end) as chosen:  # Xvfb writes the display number it took once it accepts clients
        number = chosen.readline().strip()
    if not number:
        server.kill()
        pytest.fail("Xvfb did not start")
    yield f":{number}"
    server.terminate()
    server.wait(timeout=30)
