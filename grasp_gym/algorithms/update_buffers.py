"""The graphed PPO update's static mini-batch buffers, and a warm-up that leaves no trace.

A recorded CUDA graph reads and writes fixed addresses, so the update gathers each mini-batch into buffers made once
(`zeroed_buffers`) from the stored rollout flattened to one source per tensor the step reads (`flat_sources`). Before
recording, the step runs a few times (torch.compile builds its training graph, Adam allocates its state); `run_undone`
then puts every parameter, Adam state and extra tensor back in place, so training computes what it would have
computed without the warm-up.
"""

from __future__ import annotations

from collections.abc import Callable

import torch


def flat_sources(storage, with_old_dist: bool = True) -> dict[str, torch.Tensor]:
    """The stored rollout flattened to [num_envs * steps, ...], one entry per tensor the step reads."""
    obs = storage.observations.flatten(0, 1)
    sources = {f"obs/{key}": obs[key] for key in obs.keys()}
    sources.update(
        actions=storage.actions.flatten(0, 1),
        values=storage.values.flatten(0, 1),
        returns=storage.returns.flatten(0, 1),
        old_log_prob=storage.actions_log_prob.flatten(0, 1),
        advantages=storage.advantages.flatten(0, 1),
    )
    for k, p in enumerate(storage.distribution_params if with_old_dist else ()):
        sources[f"old_dist/{k}"] = p.flatten(0, 1)
    return sources


def zeroed_buffers(sources: dict[str, torch.Tensor], mini_batch: int, device) -> dict[str, torch.Tensor]:
    """One zeroed [mini_batch, ...] buffer per source, which the step reads."""
    return {
        key: torch.zeros((mini_batch, *src.shape[1:]), dtype=src.dtype, device=device) for key, src in sources.items()
    }


def run_undone(optimizer: torch.optim.Optimizer, step: Callable[[], None], extra: list[torch.Tensor], times: int = 3):
    """Run step `times` times with fresh gradients, then restore in place (the graph keeps these addresses) the
    optimizer's parameters and state and the extra tensors; a parameter without Adam state before gets zeros, which
    is what fresh Adam state is."""
    params = [p for g in optimizer.param_groups for p in g["params"]]
    saved_params = [p.detach().clone() for p in params]
    saved_state = {p: {k: v.clone() for k, v in optimizer.state[p].items()} for p in params if p in optimizer.state}
    saved_extra = [t.clone() for t in extra]
    for _ in range(times):
        optimizer.zero_grad(set_to_none=True)
        step()
    with torch.no_grad():
        for p, saved in zip(params, saved_params):
            p.copy_(saved)
        for p in params:
            for k, v in optimizer.state[p].items():
                v.copy_(saved_state[p][k]) if p in saved_state else v.zero_()
        for t, saved in zip(extra, saved_extra):
            t.copy_(saved)
    optimizer.zero_grad(set_to_none=True)
