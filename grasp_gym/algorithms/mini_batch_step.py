"""One PPO mini-batch step with no host read: rsl-rl's per-mini-batch arithmetic (rsl_rl/algorithms/ppo.py,
feed-forward path), plus the optional bound loss.

GraphedPPO records it as a CUDA graph (or runs it eagerly on the CPU): every input comes from its static mini-batch
buffers and every effect is in place (parameters, Adam's state, the learning-rate tensor, the summed losses), so a
replay repeats the whole step.
"""

from __future__ import annotations

import torch
import torch.nn as nn
from tensordict import TensorDict

# Bounds and factors of rsl-rl's adaptive schedule (rsl_rl/algorithms/ppo.py, rsl-rl-lib 5.5)
_LR_MIN, _LR_MAX, _LR_FACTOR = 1e-5, 1e-2, 1.5


def bound_loss(mean: torch.Tensor, soft_bound: float) -> torch.Tensor:
    """Mean over the batch of sum over actions of (|mean| - soft_bound)^2 where |mean| exceeds soft_bound."""
    return torch.relu(mean.abs() - soft_bound).square().sum(dim=-1).mean()


def mini_batch_step(alg, b: dict[str, torch.Tensor]) -> None:
    """One optimizer step of the GraphedPPO alg on the mini-batch in its static buffers b (the eager caller zeroes
    the gradients first)."""
    obs = TensorDict(
        {key[4:]: v for key, v in b.items() if key.startswith("obs/")},
        batch_size=[b["actions"].shape[0]],
        device=alg.device,
    )
    old_dist = tuple(b[f"old_dist/{k}"] for k in range(sum(key.startswith("old_dist/") for key in b)))
    # the distribution is refreshed without drawing a sample (rsl-rl draws one and discards it)
    alg.actor.distribution.update(alg.actor.mlp(alg.actor.get_latent(obs)))
    log_prob = alg.actor.get_output_log_prob(b["actions"])
    values = alg.critic(obs)
    entropy = alg.actor.output_entropy
    if alg.desired_kl is not None and alg.schedule == "adaptive":
        with torch.no_grad():
            kl_mean = alg.actor.get_kl_divergence(old_dist, alg.actor.output_distribution_params).mean()
            lr = alg.lr_tensor
            lowered = torch.clamp(lr / _LR_FACTOR, min=_LR_MIN)
            raised = torch.clamp(lr * _LR_FACTOR, max=_LR_MAX)
            grow = (kl_mean < alg.desired_kl / 2.0) & (kl_mean > 0.0)
            lr.copy_(torch.where(kl_mean > alg.desired_kl * 2.0, lowered, torch.where(grow, raised, lr)))
    advantages = torch.squeeze(b["advantages"])
    ratio = torch.exp(log_prob - torch.squeeze(b["old_log_prob"]))
    clipped_ratio = torch.clamp(ratio, 1.0 - alg.clip_param, 1.0 + alg.clip_param)
    surrogate_loss = torch.max(-advantages * ratio, -advantages * clipped_ratio).mean()
    if alg.use_clipped_value_loss:
        clipped = b["values"] + (values - b["values"]).clamp(-alg.clip_param, alg.clip_param)
        value_loss = torch.max((values - b["returns"]).pow(2), (clipped - b["returns"]).pow(2)).mean()
    else:
        value_loss = (b["returns"] - values).pow(2).mean()
    loss = surrogate_loss + alg.value_loss_coef * value_loss - alg.entropy_coef * entropy.mean()
    if alg.bounds_loss_coef:
        mean = alg.actor.output_distribution_params[0]
        loss = loss + alg.bounds_loss_coef * bound_loss(mean, alg.bounds_soft_bound)
    loss.backward()
    nn.utils.clip_grad_norm_(alg.actor.parameters(), alg.max_grad_norm)
    nn.utils.clip_grad_norm_(alg.critic.parameters(), alg.max_grad_norm)
    alg.optimizer.step()
    with torch.no_grad():
        alg.loss_sums += torch.stack([value_loss, surrogate_loss, entropy.mean()]).detach()
