"""Shared fixtures: one small CPU env per session (warp compiles kernels once and caches them)."""
import pytest


def make_cpu_env(num_envs=8, task="franka_grasp_snn", **overrides):
    """Build a registered task on the CPU with num_envs worlds; overrides are 'section.field' -> value."""
    import grasp_gym.envs  # noqa: F401  (registers the tasks)
    from grasp_gym.utils.helpers import apply_overrides
    from grasp_gym.utils.task_registry import task_registry

    env_cfg, _ = task_registry.get_cfgs(task)
    env_cfg.env.num_envs = num_envs
    apply_overrides(env_cfg, None, [f"{k}={v!r}" for k, v in overrides.items()])
    cls = task_registry.get_task_class(task)
    return cls(cfg=env_cfg, sim_device="cpu", headless=True)


def knock_cube_off(env, world: int) -> None:
    """Put world's cube beyond the table's far edge and below its top: the next step ends its episode (a fall)."""
    import torch

    c = env.cube_qadr
    qpos = env.sim.qpos.clone()
    qpos[world, c : c + 3] = torch.tensor([1.2, 0.0, -0.3], device=qpos.device)
    env.sim.set_state(qpos)


@pytest.fixture(scope="session")
def grasp_env():
    """franka_grasp_snn with 8 CPU worlds, shared by the env and task tests (they reset what they change)."""
    return make_cpu_env(8)
