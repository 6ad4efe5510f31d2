"""Training diagnostics: the quantities in which a run that never learns to grasp parts from one that does.

Measured on a fixed, evenly strided sample of the rollout's observations (no random draw, so training computes the
same with diagnostics on or off), as device tensors: the caller reads them once (docs/diagnostics.md says how to
read them). Per spiking network (actor, critic): the LIF layer's firing rate (spikes per neuron and SNN step), the
share of silent neurons (no spike over the sample x T) and of saturated ones (a spike at every step of every sample),
and the pre-reset membrane's mean and std. For the critic: the explained variance of the rollout's returns and the value
and return means, and the reward horizon value (the mean reward a decision over 1 - gamma: a critic that has not
reached the returns' scale shows against it, not against the returns it bootstraps). After the update: its KL on the
sample and the policy's action std per dimension.
"""

from __future__ import annotations

import torch

from grasp_gym.modules.network import SpikingNetwork

SAMPLE = 4096  # observations per measurement: tiny against an update's 5 x 4 mini-batches of the whole rollout


def sample_index(total: int, sample: int = SAMPLE, device=None) -> torch.Tensor:
    """Evenly strided indices 0, k, 2k, ... (at most `sample` of them) into a flattened rollout of `total` rows."""
    stride = max(1, total // sample)
    return torch.arange(0, total, stride, device=device)[:sample]


def spiking_layer_stats(net: SpikingNetwork, latent: torch.Tensor) -> dict[str, torch.Tensor]:
    """Firing rate, silent and saturated shares and membrane mean / std of net's LIF layer on latent [B, N0]."""
    with torch.no_grad():
        spikes, membranes = net.hidden_trace(latent)
    steps_x_samples = spikes.shape[0] * spikes.shape[1]
    count = spikes.sum(dim=(0, 1))  # spikes of each neuron over the sample and the T steps
    return {
        "firing_rate": spikes.mean(),
        "silent": (count == 0).float().mean(),
        "saturated": (count == steps_x_samples).float().mean(),
        "membrane_mean": membranes.mean(),
        "membrane_std": membranes.std(),
    }


def network_output(model, latent: torch.Tensor) -> torch.Tensor:
    """The model's network output on latent, eagerly (a compiled SNN would compile again for the sample's size)."""
    net = model.mlp
    return net.simulate(latent) if isinstance(net, SpikingNetwork) else net(latent)


def explained_variance(returns: torch.Tensor, values: torch.Tensor) -> torch.Tensor:
    """1 - Var(returns - values) / Var(returns): 1 for a perfect critic, 0 for a constant one, below 0 for worse."""
    return 1.0 - (returns - values).var() / returns.var().clamp(min=1e-8)


def rollout_diagnostics(actor, critic, storage, gamma: float) -> tuple[dict[str, torch.Tensor], torch.Tensor]:
    """The diagnostics of the stored rollout before the update, and the sample's indices (for update_diagnostics).

    critic/reward_horizon_value is the rollout's mean reward a decision over 1 - gamma: the value a critic that has
    caught up shows where episodes are much longer than 1 / (1 - gamma) decisions. The returns cannot show a lag:
    GAE bootstraps them from the critic, so a low value makes low returns that agree with it."""
    obs = storage.observations.flatten(0, 1)
    idx = sample_index(obs.batch_size[0], device=storage.actions.device)
    sample = obs[idx]
    out: dict[str, torch.Tensor] = {}
    for name, model in (("actor", actor), ("critic", critic)):
        if isinstance(getattr(model, "mlp", None), SpikingNetwork):
            with torch.no_grad():
                latent = model.get_latent(sample)
            for key, value in spiking_layer_stats(model.mlp, latent).items():
                out[f"{name}/{key}"] = value
    returns, values = storage.returns.flatten(), storage.values.flatten()
    out["critic/explained_variance"] = explained_variance(returns, values)
    out["critic/value_mean"] = values.mean()
    out["critic/return_mean"] = returns.mean()
    out["critic/reward_horizon_value"] = storage.rewards.mean() / (1.0 - gamma)
    return out, idx


def update_diagnostics(actor, storage, idx: torch.Tensor) -> dict[str, torch.Tensor]:
    """After the update, on the sampled observations: the mean KL(rollout policy || updated policy), how far the
    whole update moved, and the updated policy's action std per dimension."""
    with torch.no_grad():
        sample = storage.observations.flatten(0, 1)[idx]
        old = tuple(p.flatten(0, 1)[idx] for p in storage.distribution_params)
        actor.distribution.update(network_output(actor, actor.get_latent(sample)))
        out = {"actor/update_kl": actor.get_kl_divergence(old, actor.output_distribution_params).mean()}
        std = actor.output_std.reshape(-1, storage.actions.shape[-1]).mean(0)
    for i, value in enumerate(std):
        out[f"actor/action_std_{i}"] = value
    return out
