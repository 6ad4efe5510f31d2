"""Shared fixtures: one small CPU env per session (warp compiles kernels once and caches them)."""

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
