"""Small configs, and a real env of 4 worlds, for the registry, runner and command-line tests."""

from helpers import make_cpu_env

from grasp_gym.envs.base.base_task_config import BaseTaskCfg, BaseTaskCfgPPO

SMALL_TASK = "franka_reach_snn"  # the smallest registered task: MuJoCo Warp physics, 9 actor inputs


class ChildCfg(BaseTaskCfg):
    """Overrides one field of one nested section."""

    class env(BaseTaskCfg.env):
        num_actions = 7

    class rewards(BaseTaskCfg.rewards):
        class task:
            scale = 1.5


class SmallPPO(BaseTaskCfgPPO):
    """Tiny networks and rollouts for fast runner tests."""

    class actor(BaseTaskCfgPPO.actor):
        hidden_dims = [8]

    class critic(BaseTaskCfgPPO.critic):
        hidden_dims = [8]

    class runner(BaseTaskCfgPPO.runner):
        num_steps_per_env = 4
        experiment_name = "unit"


def small_env():
    """The reach task's real env with 4 worlds on the CPU (after the first, a build takes about 0.1 s)."""
    return make_cpu_env(4, SMALL_TASK)
