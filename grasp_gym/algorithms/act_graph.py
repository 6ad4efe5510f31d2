"""ActGraph: a rollout step's PPO.act (actor sample, critic value, log-prob, distribution parameters) computed from
static buffers; on CUDA recorded once as a CUDA graph and replayed every step.

Why: rsl-rl's act launches every kernel of two network forwards, the sampling and the log-prob from Python, one by
one, every rollout step; a replay is one launch. The arithmetic is rsl-rl's PPO.act, unchanged. On the CPU (and for
the first calls on CUDA, which compile and warm up) the same function runs eagerly from the same buffers, which is
what the tests compare against rsl-rl's own act.

The outputs are buffers that the next call overwrites: rsl-rl copies them into its rollout storage in
process_env_step, before it acts again.
"""

from __future__ import annotations

import torch
from rsl_rl.modules.distribution import GaussianDistribution
from tensordict import TensorDict

EAGER_CALLS = 2  # before recording: the compiled SNN builds its inference graph, cuBLAS its handles


class ActGraph:
    """Records and replays PPO.act for one algorithm; call it with the step's observations."""

    def __init__(self, alg, record: bool) -> None:
        """alg: the PPO whose actor and critic act; record: capture a CUDA graph after EAGER_CALLS eager calls."""
        self.alg = alg
        self.record = record
        self.obs: TensorDict | None = None
        self.out: dict | None = None
        self.graph: torch.cuda.CUDAGraph | None = None
        self.calls = 0

    def __call__(self, obs: TensorDict) -> dict:
        """{"actions", "values", "actions_log_prob", "distribution_params"} for obs, in the static buffers."""
        if self.obs is None:
            self.obs = obs.clone()
        elif set(obs.keys()) != set(self.obs.keys()) or obs.batch_size != self.obs.batch_size:
            raise ValueError(
                f"act got observation groups {sorted(obs.keys())} of batch {list(obs.batch_size)}; the recorded act "
                f"reads {sorted(self.obs.keys())} of batch {list(self.obs.batch_size)}"
            )
        else:
            for key in self.obs.keys():
                self.obs[key].copy_(obs[key])
        self.calls += 1
        if self.graph is not None:
            self.graph.replay()
        elif self.record and self.calls > EAGER_CALLS:
            self._record()
            self.graph.replay()
        else:
            self._act_into_buffers()
        return self.out

    def _act(self) -> tuple:
        """rsl-rl's PPO.act arithmetic (rsl_rl/algorithms/ppo.py, rsl-rl-lib 5) on the static observations."""
        actor, critic = self.alg.actor, self.alg.critic
        actor.distribution.update(actor.mlp(actor.get_latent(self.obs)))  # MLPModel.forward, stochastic, unmasked
        actions = sample(actor.distribution)
        values = critic(self.obs)
        log_prob = actor.get_output_log_prob(actions)
        return actions, values, log_prob, tuple(actor.output_distribution_params)

    def _act_into_buffers(self) -> None:
        actions, values, log_prob, params = self._act()
        if self.out is None:
            self.out = {
                "actions": torch.empty_like(actions),
                "values": torch.empty_like(values),
                "actions_log_prob": torch.empty_like(log_prob),
                "distribution_params": tuple(torch.empty_like(p) for p in params),
            }
        self.out["actions"].copy_(actions)
        self.out["values"].copy_(values)
        self.out["actions_log_prob"].copy_(log_prob)
        for buffer, p in zip(self.out["distribution_params"], params):
            buffer.copy_(p)

    def _record(self) -> None:
        self.graph = record_graph(warm_up=self._act_into_buffers, step=self._act_into_buffers)


def sample(distribution) -> torch.Tensor:
    """rsl-rl's distribution.sample(), recordable in a CUDA graph: a Gaussian's torch.normal(mean, std) checks
    std >= 0 on the host first (a sync that capture refuses); the rest of it is exactly this (ATen's normal_out_impl),
    bit for bit. Other distributions sample as rsl-rl does."""
    if not isinstance(distribution, GaussianDistribution):
        return distribution.sample()
    with torch.no_grad():
        mean, std = distribution.mean, distribution.std
        return torch.randn_like(mean).mul_(std).add_(mean)


def record_graph(warm_up, step) -> torch.cuda.CUDAGraph:
    """warm_up() on a side stream (capture needs the lazy work of a first call done), then step() recorded."""
    side = torch.cuda.Stream()
    side.wait_stream(torch.cuda.current_stream())
    with torch.cuda.stream(side):
        warm_up()
    torch.cuda.current_stream().wait_stream(side)
    graph = torch.cuda.CUDAGraph()
    with torch.cuda.graph(graph):
        step()
    return graph
