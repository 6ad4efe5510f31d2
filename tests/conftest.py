"""Shared fixtures: one small CPU env per session (warp compiles kernels once and caches them)."""

import pytest
from helpers import make_cpu_env


@pytest.fixture(scope="session")
def grasp_env():
    """franka_grasp_snn with 8 CPU worlds, shared by the env and task tests (they reset what they change)."""
    return make_cpu_env(8)
