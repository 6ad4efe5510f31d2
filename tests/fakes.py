"""Small configs and a fake VecEnv for the registry, runner and command-line tests (no simulator needed)."""

import torch
from rsl_rl.env import VecEnv
from tensordict import TensorDict

from grasp_gym.envs.base.base_task_config import BaseTaskCfg, BaseTaskCfgPPO


class ChildCfg(BaseTaskCfg):
    """Overrides one field of one nested section."""

    class env(BaseTaskCfg.env):
        num_actions = 7

    class rewards(BaseTaskCfg.rewards):
        class scales(BaseTaskCfg.rewards.scales):
            task = 1.5


class SmallPPO(BaseTaskCfgPPO):
    """Tiny networks and rollouts for fast runner tests."""

    class actor(BaseTaskCfgPPO.actor):
        hidden_dims = [8]

    class critic(BaseTaskCfgPPO.critic):
        hidden_dims = [8]

    class runner(BaseTaskCfgPPO.runner):
        num_steps_per_env = 4
        experiment_name = "unit"


class FakeEnv(VecEnv):
    """Minimal VecEnv with a step counter checkpointed through state_dict()."""

    def __init__(self, cfg=None, sim_device="cpu", headless=True):
        self.cfg = cfg if cfg is not None else ChildCfg()
        self.num_envs = self.cfg.env.num_envs
        self.num_actions = self.cfg.env.num_actions
        self.device = sim_device
        self.headless = headless
        self.max_episode_length = 10
        self.episode_length_buf = torch.zeros(self.num_envs, dtype=torch.long)
        self.counter = 0

    def get_observations(self):
        n = self.num_envs
        return TensorDict({"policy": torch.randn(n, 18), "critic": torch.randn(n, 18)}, batch_size=[n])

    def step(self, actions):
        self.counter += 1
        zeros = torch.zeros(self.num_envs)
        return self.get_observations(), torch.randn(self.num_envs), zeros.bool(), {"time_outs": zeros}

    def state_dict(self):
        return {"counter": torch.tensor(self.counter)}

    def load_state_dict(self, state):
        self.counter = int(state["counter"])


def small_env():
    """FakeEnv with 4 worlds."""
    cfg = ChildCfg()
    cfg.env.num_envs = 4
    return FakeEnv(cfg)
