"""GraphedPPO: rsl-rl-lib 5's PPO with a sync-free mini-batch step that runs as one CUDA graph on the GPU.

rsl-rl's update is host-bound at 8192 envs (docs/performance.md: 229 ms wall for 60 ms of kernels on an H100) because
each mini-batch synchronizes four to six times (the adaptive-KL comparisons, the `.item()` of the logged losses), so
the host cannot queue the next mini-batch's kernels while the GPU runs this one. Here the same arithmetic is written
without a host read:

- the learning rate is a device tensor that Adam reads (capturable Adam on CUDA) and the adaptive-KL rule updates
  with `torch.where`;
- the logged losses are summed on the device and read once per update, with the learning rate;
- each mini-batch is gathered into static buffers (`index_select(..., out=...)`), so on CUDA the whole step
  (actor and critic forward, loss, backward, gradient clipping, Adam) is recorded once as a CUDA graph and replayed.

With `cuda_graph_act`, the rollout's act is likewise computed from static buffers and, on CUDA, replayed as one
graph per step (act_graph.py).

On the CPU the step runs eagerly (the same function), which is what the tests compare against rsl-rl's PPO.update.
Features outside that step (recurrent models, RND, symmetry, multi-GPU, mixed precision, per-mini-batch advantage
normalization) fall back to rsl-rl's own update, unchanged.
"""

from __future__ import annotations

from itertools import chain

import torch
from rsl_rl.algorithms import PPO
from rsl_rl.modules import EmpiricalNormalization
from tensordict import TensorDict

from grasp_gym.algorithms.act_graph import ActGraph, record_graph
from grasp_gym.algorithms.diagnostics import rollout_diagnostics, update_diagnostics
from grasp_gym.algorithms.mini_batch_step import mini_batch_step
from grasp_gym.algorithms.update_buffers import flat_sources, run_undone, zeroed_buffers


class GraphedPPO(PPO):
    """PPO whose update makes one host read per call; on CUDA each mini-batch step is a replayed CUDA graph."""

    def __init__(
        self,
        actor,
        critic,
        storage,
        optimizer: str = "adam",
        cuda_graph: bool = True,
        cuda_graph_act: bool = False,
        critic_learning_rate: float | None = None,
        diagnostics_interval: int = 5,
        bounds_loss_coef: float = 0.0,
        bounds_soft_bound: float = 1.0,
        **kwargs,
    ) -> None:
        """rsl-rl's PPO arguments, plus cuda_graph (False: the same sync-free step, launched eagerly),
        cuda_graph_act (the rollout's act from static buffers, recorded as a CUDA graph on CUDA: act_graph.py),
        critic_learning_rate (None: the critic shares the actor's KL-adapted rate, as in rsl-rl; a number: the
        critic steps at that fixed rate while the KL rule adapts the actor's alone) and diagnostics_interval
        (every how many updates `diagnostics` is measured: algorithms/diagnostics.py; 0 = never).

        bounds_loss_coef adds coef x sum over actions of (|mean| - bounds_soft_bound)^2 where the action mean lies
        beyond the soft bound (rl_games' bound loss, `a2c_continuous.py`): a mean past the env's clip gets no
        gradient from the returns, since every action beyond the clip acts the same (docs/diagnostics.md)."""
        if optimizer != "adam":
            raise ValueError(f"GraphedPPO steps a capturable Adam; optimizer must be 'adam', got {optimizer!r}.")
        if critic_learning_rate is not None and not critic_learning_rate > 0:
            raise ValueError(f"critic_learning_rate must be positive or None, got {critic_learning_rate!r}.")
        if diagnostics_interval < 0:
            raise ValueError(f"diagnostics_interval must be >= 0, got {diagnostics_interval}.")
        if not (bounds_loss_coef >= 0.0 and bounds_soft_bound > 0.0):
            raise ValueError(
                f"bounds_loss_coef must be >= 0 and bounds_soft_bound > 0, got {bounds_loss_coef!r}, "
                f"{bounds_soft_bound!r}."
            )
        super().__init__(actor, critic, storage, optimizer=optimizer, **kwargs)
        self.bounds_loss_coef, self.bounds_soft_bound = float(bounds_loss_coef), float(bounds_soft_bound)
        if self.bounds_loss_coef and self._falls_back():
            raise ValueError(
                "bounds_loss_coef is part of GraphedPPO's own step, which this configuration does not "
                "run (recurrent models, RND, symmetry, several GPUs, mixed precision or per-mini-batch "
                "advantage normalization): set it to 0"
            )
        self.on_cuda = torch.device(self.device).type == "cuda"
        self.cuda_graph = cuda_graph and self.on_cuda
        self.lr_tensor = torch.tensor(float(self.learning_rate), device=self.device)
        # a tensor lr needs capturable (CUDA) or the single-tensor path (CPU)
        adam = {"capturable": self.on_cuda, "foreach": self.on_cuda}
        if critic_learning_rate is None:
            params = list(chain(self.actor.parameters(), self.critic.parameters()))
            self.optimizer = torch.optim.Adam(params, lr=self.lr_tensor, **adam)
            self.critic_lr_tensor = None
        else:
            self.critic_lr_tensor = torch.tensor(float(critic_learning_rate), device=self.device)
            groups = [
                {"params": list(self.actor.parameters()), "lr": self.lr_tensor},
                {"params": list(self.critic.parameters()), "lr": self.critic_lr_tensor},
            ]
            self.optimizer = torch.optim.Adam(groups, **adam)
        self.diagnostics_interval = int(diagnostics_interval)
        self.num_updates = 0
        self.diagnostics: dict[str, torch.Tensor] | None = None  # the last measurement, device tensors; see take_
        self.loss_sums = torch.zeros(3, device=self.device)  # value, surrogate, entropy
        self._static: dict | None = None
        self._graph: torch.cuda.CUDAGraph | None = None
        self._normalizer_std = self._normalizer_buffers()
        self._act_graph = ActGraph(self, record=self.on_cuda) if cuda_graph_act else None

    # ------------------------------------------------------------------ rollout
    def act(self, obs: TensorDict) -> torch.Tensor:
        """rsl-rl's act; with cuda_graph_act, computed by the ActGraph (in the rollout's inference mode)."""
        if self._act_graph is None or self._falls_back() or not torch.is_inference_mode_enabled():
            return super().act(obs)
        out = self._act_graph(obs)
        t = self.transition
        t.hidden_states = (None, None)  # feed-forward models (recurrent ones fall back above)
        t.actions, t.values, t.actions_log_prob = out["actions"], out["values"], out["actions_log_prob"]
        t.distribution_params = out["distribution_params"]
        t.observations = obs
        return t.actions

    def prepare_act(self, obs: TensorDict) -> None:
        """Do the rollout act's one-off work now (the inference graph of a torch.compile'd model; with
        cuda_graph_act on CUDA, the eager calls and the recording), acting on obs as many times as that takes."""
        with torch.inference_mode():
            self.act(obs)
            while self._act_graph is not None and self._act_graph.record and self._act_graph.graph is None:
                self.act(obs)

    # ------------------------------------------------------------------ update
    def _falls_back(self) -> bool:
        """True where the update needs what the graphed step does not do (then rsl-rl's own update runs)."""
        return bool(
            self.actor.is_recurrent
            or self.critic.is_recurrent
            or self.rnd
            or self.symmetry
            or self.is_multi_gpu
            or self.use_mixed_precision
            or self.normalize_advantage_per_mini_batch
        )

    def update(self) -> dict[str, float]:
        """Optimization epochs over the stored rollout; returns the mean losses like rsl-rl's PPO.update."""
        self.num_updates += 1
        measure = self.diagnostics_interval > 0 and (self.num_updates - 1) % self.diagnostics_interval == 0
        diagnostics, sample = (
            rollout_diagnostics(self.actor, self.critic, self.storage, self.gamma) if measure else (None, None)
        )
        update_value_normalization = getattr(self.critic, "update_value_normalization", None)
        if update_value_normalization is not None:  # a value-normalized critic learns this rollout's returns' scale
            update_value_normalization(self.storage.returns.flatten(0, 1))
            self._keep_normalizer_buffers()
        if self._falls_back():
            losses = self._rsl_rl_update()
        else:
            losses = self._graphed_update()
        # RolloutStorage.clear only rewinds its cursor: the rollout is still there to measure the update's KL on
        self._finish_diagnostics(diagnostics, sample)
        return losses

    def take_diagnostics(self) -> dict[str, torch.Tensor] | None:
        """The diagnostics of the last update if it measured them (then forgotten, so each is read once)."""
        out, self.diagnostics = self.diagnostics, None
        return out

    def _finish_diagnostics(self, diagnostics: dict | None, sample: torch.Tensor | None) -> None:
        """Add the update's KL and the learning rates to the rollout's diagnostics (before the storage clears)."""
        if diagnostics is None:
            return
        diagnostics.update(update_diagnostics(self.actor, self.storage, sample))
        diagnostics["actor/learning_rate"] = self.lr_tensor.clone()
        if self.critic_lr_tensor is not None:
            diagnostics["critic/learning_rate"] = self.critic_lr_tensor.clone()
        self.diagnostics = diagnostics

    def _group_lrs(self) -> list[torch.Tensor]:
        """The lr tensor of each optimizer param group (actor and critic, or one shared)."""
        return [self.lr_tensor] if self.critic_lr_tensor is None else [self.lr_tensor, self.critic_lr_tensor]

    def _rsl_rl_update(self) -> dict[str, float]:
        """rsl-rl's own update (features the graphed step does not do), with float learning rates meanwhile."""
        if self.critic_lr_tensor is not None:
            raise ValueError("critic_learning_rate needs GraphedPPO's own update; this configuration falls back")
        self.learning_rate = float(self.lr_tensor)
        for group in self.optimizer.param_groups:
            group["lr"] = self.learning_rate
        losses = super().update()
        self._keep_normalizer_buffers()
        self.lr_tensor.fill_(self.learning_rate)
        for group in self.optimizer.param_groups:
            group["lr"] = self.lr_tensor
        return losses

    def _graphed_update(self) -> dict[str, float]:
        """The sync-free epochs over the stored rollout, one host read at the end."""
        st = self.storage
        mini_batch = st.num_envs * st.num_transitions_per_env // self.num_mini_batches
        # the same draw as rsl-rl's mini_batch_generator: one permutation, reused by every epoch
        indices = torch.randperm(self.num_mini_batches * mini_batch, requires_grad=False, device=self.device)
        sources = flat_sources(st)
        if self._static is None:
            self._static = zeroed_buffers(sources, mini_batch, self.device)
        self.loss_sums.zero_()
        for _ in range(self.num_learning_epochs):
            for i in range(self.num_mini_batches):
                batch_idx = indices[i * mini_batch : (i + 1) * mini_batch]
                for key, src in sources.items():
                    torch.index_select(src, 0, batch_idx, out=self._static[key])
                self._run_step()
        obs = st.observations.flatten(0, 1)
        self.actor.update_normalization(obs)  # type: ignore
        self.critic.update_normalization(obs)  # type: ignore
        self._keep_normalizer_buffers()
        num_updates = self.num_learning_epochs * self.num_mini_batches
        value, surrogate, entropy, lr = torch.cat([self.loss_sums / num_updates, self.lr_tensor.view(1)]).tolist()
        self.learning_rate = lr
        st.clear()
        return {"value": value, "surrogate": surrogate, "entropy": entropy}

    def prepare_update(self) -> None:
        """Do the first update's one-off work now, before any timed iteration (call it before the first rollout):
        allocate the mini-batch buffers, run the step three times from them and undo every effect (a torch.compile'd
        model, the SNN on CUDA, builds its training graph here), and on CUDA record the graph. Training afterwards
        computes exactly what it would have computed without this call."""
        if self._falls_back() or self._graph is not None:
            return
        if self._static is None:
            st = self.storage
            sources = flat_sources(st, with_old_dist=False)
            with torch.inference_mode():  # the storage makes the distribution's buffers on the first rollout step
                self.actor.distribution.update(self.actor.mlp(self.actor.get_latent(st.observations[0])))
            for k, p in enumerate(self.actor.output_distribution_params):
                sources[f"old_dist/{k}"] = p
            mini_batch = st.num_envs * st.num_transitions_per_env // self.num_mini_batches
            self._static = zeroed_buffers(sources, mini_batch, self.device)
        if self.cuda_graph:
            self._record_graph()
        else:
            self._warm_up_restoring_state()

    def _run_step(self) -> None:
        """One mini-batch step from the static buffers: replay the graph (recorded on first use) or run eagerly."""
        if not self.cuda_graph:
            self.optimizer.zero_grad()
            self._mini_batch_step()
            return
        if self._graph is None:
            self._record_graph()
        self._graph.replay()

    def _mini_batch_step(self) -> None:
        """rsl-rl's per-mini-batch arithmetic from the static buffers, with no host read (mini_batch_step.py)."""
        mini_batch_step(self, self._static)

    # ------------------------------------------------------------------ CUDA graph
    def _record_graph(self) -> None:
        """Warm up on a side stream (every effect undone), then record one step."""
        self._graph = record_graph(warm_up=self._warm_up_restoring_state, step=self._mini_batch_step)

    def _warm_up_restoring_state(self) -> None:
        """Three steps from the static buffers (compiles, allocates Adam state), then every effect undone in place."""
        run_undone(self.optimizer, self._mini_batch_step, [self.lr_tensor, self.loss_sums])

    def _normalizer_buffers(self) -> list:
        """[(normalizer, its std tensor)]: what both graphs read; EmpiricalNormalization.update rebinds the tensor
        (_keep_normalizer_buffers copies it back)."""
        modules = chain(self.actor.modules(), self.critic.modules())
        return [(m, m._std) for m in modules if isinstance(m, EmpiricalNormalization)]

    def _keep_normalizer_buffers(self) -> None:
        """EmpiricalNormalization.update rebinds `_std` to a new tensor; copy it back into the one the graphs read."""
        for module, recorded in self._normalizer_std:
            if module._std is not recorded:
                recorded.copy_(module._std)
                module._std = recorded

    # ------------------------------------------------------------------ checkpoints
    def save(self) -> dict:
        """rsl-rl's checkpoint dict, with the learning rate stored as a float (loadable by plain PPO)."""
        saved = super().save()
        opt = saved["optimizer_state_dict"]
        opt["param_groups"] = [{**g, "lr": float(lr)} for g, lr in zip(opt["param_groups"], self._group_lrs())]
        return saved

    def load(self, loaded_dict: dict, load_cfg: dict | None, strict: bool) -> bool:
        """rsl-rl's load; the optimizer keeps reading this algorithm's lr tensor. (A checkpoint from another device
        needs its optimizer flags fitted first: GraspGymRunner.load does that.)"""
        iteration = super().load(loaded_dict, load_cfg, strict)
        self._graph = None  # the optimizer's state tensors were replaced: record again on the next update
        # a checkpoint may bring a critic's value normalizer the model was built without, or drop one
        self._normalizer_std = self._normalizer_buffers()
        if self._act_graph is not None:
            self._act_graph = ActGraph(self, record=self.on_cuda)
        for group, lr in zip(self.optimizer.param_groups, self._group_lrs()):
            lr.fill_(float(group["lr"]))
            group["lr"] = lr
        self.learning_rate = float(self.lr_tensor)
        return iteration
