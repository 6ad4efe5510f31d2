"""A spiking (or rsl-rl MLP) actor/critic pair in rsl-rl's PPO and in GraphedPPO, with identical stored rollouts:
what the GraphedPPO and diagnostics tests update and compare."""

import copy

import torch
from rsl_rl.algorithms import PPO
from rsl_rl.models import MLPModel
from rsl_rl.storage import RolloutStorage
from tensordict import TensorDict

from grasp_gym.algorithms.graphed_ppo import GraphedPPO
from grasp_gym.modules.spiking import SpikingModel
from grasp_gym.rl.runner_cfg import GRAPHED_PPO_KEYS

NUM_ENVS, STEPS, NUM_ACTIONS = 32, 6, 7


def rollout_obs(gen: torch.Generator) -> TensorDict:
    return TensorDict(
        {"policy": torch.randn(NUM_ENVS, 18, generator=gen), "critic": torch.randn(NUM_ENVS, 30, generator=gen)},
        batch_size=[NUM_ENVS],
    )


def ppo_pair(model: str = "snn", prepare: bool = False, **alg_cfg):
    """(rsl-rl PPO, GraphedPPO) with identical models (spiking or rsl-rl's MLP) and identical stored rollouts;
    prepare=True calls GraphedPPO.prepare_update before the rollout, as speedrun.py does."""
    torch.manual_seed(0)
    gen = torch.Generator().manual_seed(1)
    obs = rollout_obs(gen)
    groups = {"actor": ["policy"], "critic": ["critic"]}
    cls, kwargs = (SpikingModel, {}) if model == "snn" else (MLPModel, {"hidden_dims": [32], "activation": "elu"})
    actor = cls(
        obs,
        groups,
        "actor",
        NUM_ACTIONS,
        obs_normalization=True,
        distribution_cfg={"class_name": "GaussianDistribution", "init_std": 0.5},
        **kwargs,
    )
    critic = cls(obs, groups, "critic", 1, obs_normalization=True, **kwargs)
    algs = []
    for cls in (PPO, GraphedPPO):
        storage = RolloutStorage("rl", NUM_ENVS, STEPS, obs, [NUM_ACTIONS], "cpu")
        # GraphedPPO's own arguments go to it alone
        cfg = alg_cfg if cls is GraphedPPO else {k: v for k, v in alg_cfg.items() if k not in GRAPHED_PPO_KEYS}
        algs.append(cls(copy.deepcopy(actor), copy.deepcopy(critic), storage, device="cpu", **cfg))
    reference, graphed = algs
    if prepare:
        graphed.prepare_update()
    for _ in range(STEPS):  # the rollout: the reference acts, both store the same transition
        step_obs = rollout_obs(gen)
        reference.act(step_obs)
        graphed.transition = copy.copy(reference.transition)
        rewards, dones = torch.randn(NUM_ENVS, generator=gen), torch.rand(NUM_ENVS, generator=gen) < 0.1
        for alg in algs:
            alg.process_env_step(step_obs, rewards, dones, {"time_outs": torch.zeros(NUM_ENVS)})
            alg.transition = RolloutStorage.Transition()
    last = rollout_obs(gen)
    for alg in algs:
        alg.compute_returns(last)
    return reference, graphed
