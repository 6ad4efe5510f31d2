"""Curriculum: the paper's two-stage reward-weight schedule plus the per-env dead-zone reweighting (pure torch)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import torch


class Curriculum:
    """Stage schedule w(t) over reward terms and a per-env dead-zone detector; see docs/curriculum.md.

    Call ``step(d_mid, grasped, t)`` once per env step before the reward is computed (t = the index of the env
    step, the env's common_step_counter: the curriculum keeps no clock of its own), then read ``weights``
    (term -> Tensor[num_envs]); call ``reset(env_ids)`` for finished episodes and put ``log()`` in extras["log"].
    ``step`` is ``advance(t)`` (host: stage row) + ``update(d_mid, grasped)`` (device only, no Python state, so an
    env can record it in a CUDA graph); every tensor is updated in place for the same reason. BaseTask owns it.
    """

    def __init__(
        self,
        cfg: Any,
        term_names: Sequence[str],
        num_envs: int,
        device: str | torch.device = "cpu",
        switched_off: Sequence[str] = (),
    ):
        """Build the schedule from cfg (BaseTaskCfg.curriculum instance or None = disabled) for term_names.

        switched_off: terms the task has but whose scale is 0 (e.g. --set rewards.goal.scale=0): the stages and the
        dead zone may name them, and those entries are skipped; a name in neither list is an error (a typo)."""
        self.term_names = list(term_names)
        known = set(self.term_names) | set(switched_off)
        self.num_envs = int(num_envs)
        self.device = torch.device(device)
        self.enabled = bool(getattr(cfg, "enabled", False))
        dz = getattr(cfg, "dead_zone", None)
        self.dz_enabled = self.enabled and bool(getattr(dz, "enabled", False))
        self.blend_steps = int(getattr(cfg, "blend_steps", 0)) if self.enabled else 0
        if self.blend_steps < 0:
            raise ValueError("curriculum.blend_steps must be >= 0")
        self._index = {name: i for i, name in enumerate(self.term_names)}
        n_terms = len(self.term_names)

        # stage table, on the device once so that step() never copies host -> device
        stages = list(getattr(cfg, "stages", [])) if self.enabled else []
        if not stages:
            stages = [{"until_step": None, "weights": {}}]
        self.until: list[float] = []
        rows = []
        for k, stage in enumerate(stages):
            until = stage.get("until_step")
            if until is None and k != len(stages) - 1:
                raise ValueError(f"curriculum stage {k}: only the last stage may have until_step=None")
            self.until.append(math.inf if until is None else int(until))
            row = [1.0] * n_terms  # a term a stage does not name keeps weight 1.0
            for name, w in stage.get("weights", {}).items():
                if name not in known:
                    raise ValueError(f"curriculum stage {k}: unknown reward term '{name}' (terms: {self.term_names})")
                if name in self._index:
                    row[self._index[name]] = float(w)
            rows.append(row)
        if any(b <= a for a, b in zip(self.until, self.until[1:])):
            raise ValueError(f"curriculum until_step values must increase: {self.until}")
        self.stage_weights = torch.tensor(rows, dtype=torch.float32, device=self.device)  # [n_stages, n_terms]
        self.stage_deltas = self.stage_weights[1:] - self.stage_weights[:-1]  # [n_stages-1, n_terms]

        # dead-zone parameters: one gain per term (term_gains, 1.0 for the others); the distance thresholds belong
        # to the task (its distance signal), so a task that enables the dead zone sets them
        if self.dz_enabled:
            missing = [k for k in ("near", "rise", "margin") if getattr(dz, k, None) is None]
            if missing:
                raise ValueError(
                    f"curriculum.dead_zone is enabled but the task sets no {', '.join(missing)} "
                    "(distance thresholds of its dead-zone signal, m)"
                )
        self.dz_near = float(getattr(dz, "near", None) or 0.0)
        self.dz_rise = float(getattr(dz, "rise", None) or 0.0)
        self.dz_margin = float(getattr(dz, "margin", None) or 0.0)
        self.dz_hold = int(getattr(dz, "hold_steps", 0))
        gains = [1.0] * n_terms
        if self.dz_enabled:
            for name, gain in getattr(dz, "term_gains", {}).items():
                if name not in known:
                    raise ValueError(f"dead_zone.term_gains: unknown reward term '{name}'")
                if name in self._index:
                    gains[self._index[name]] *= float(gain)
        self.dz_gains = torch.tensor(gains, dtype=torch.float32, device=self.device)[:, None]  # [n_terms, 1]

        # per-env dead-zone state (reset with the episode)
        n, dev = self.num_envs, self.device
        self.d_min = torch.full((n,), math.inf, device=dev)  # m, lowest d_mid this episode
        self.succeeded = torch.zeros(n, dtype=torch.bool, device=dev)  # a grasp succeeded this episode
        self.in_dead_zone = torch.zeros(n, dtype=torch.bool, device=dev)
        self.armed = torch.ones(n, dtype=torch.bool, device=dev)  # may (re-)enter; cleared on entry
        self.remaining = torch.zeros(n, dtype=torch.long, device=dev)  # dead-zone steps left, this one included
        self.entries = torch.zeros(n, dtype=torch.long, device=dev)  # dead-zone entries this episode
        # entries of the episodes finished since the last log(): device sums, so reset() never syncs
        self._window_entries = torch.zeros((), device=dev)
        self._window_episodes = torch.zeros((), device=dev)
        self._last_entries = torch.zeros((), device=dev)  # reported again when no episode finished in a window

        self._t_weights = 0  # the env step whose scheduled weights the stage row holds
        self._stage_row = self.stage_weights[0].clone()  # scheduled weights of step _t_weights, [n_terms]
        self._row_key = None  # (stage, blend fractions) that _stage_row holds: copy only when it changes
        self._set_stage_row(0)
        self._weights_tensor = torch.empty(n_terms, n, device=dev)
        self._weights_tensor.copy_(self._compute_weights())

    # ---- schedule ------------------------------------------------------------------------------------------
    def stage_at(self, t: int) -> int:
        """Index (0-based) of the stage that holds at env step t: the first k with t < until_step[k]."""
        for k, until in enumerate(self.until):
            if t < until:
                return k
        return len(self.until) - 1  # past the last finite until_step: stay in the last stage

    def blend_fraction(self, t: int, k: int) -> float:
        """How far (0..1) the blend from stage k to k+1 has gone at env step t (1.0 once done, jump if 0 steps)."""
        switch = self.until[k]
        if t < switch:
            return 0.0
        if self.blend_steps <= 1:
            return 1.0
        # blend starts at the switch: t = T_k gives 1/B, t = T_k + B - 1 gives 1 (stage k stays exact for t < T_k)
        return min(1.0, (t - switch + 1) / self.blend_steps)

    def stage_weights_at(self, t: int) -> torch.Tensor:
        """Scheduled weights (no dead zone) at env step t, Tensor[n_terms] on the device."""
        k = self.stage_at(t)
        fracs = [self.blend_fraction(t, j) for j in range(len(self.until) - 1)]
        if all(f in (0.0, 1.0) for f in fracs):
            return self.stage_weights[k]  # no blend in progress: a precomputed row, no kernel launch
        w = self.stage_weights[0].clone()
        for j, f in enumerate(fracs):  # sum of partial steps, so overlapping blends stay continuous
            if f > 0.0:
                w = w + f * self.stage_deltas[j]
        return w

    def _set_stage_row(self, t: int) -> None:
        """Point the device stage row at step t's scheduled weights (a device copy only when they change)."""
        key = (self.stage_at(t), tuple(self.blend_fraction(t, j) for j in range(len(self.until) - 1)))
        if key != self._row_key:
            self._stage_row.copy_(self.stage_weights_at(t))
            self._row_key = key

    def _compute_weights(self) -> torch.Tensor:
        """Per-env weights [n_terms, num_envs] of the stage row with the dead-zone gains applied where active."""
        base = self._stage_row[:, None]
        if not self.dz_enabled:
            return base.expand(-1, self.num_envs)
        return base * torch.where(self.in_dead_zone[None, :], self.dz_gains, torch.ones_like(self.dz_gains))

    # ---- per-step API ----------------------------------------------------------------------------------------
    def step(self, d_mid: torch.Tensor | None, grasped: torch.Tensor | None, t: int) -> None:
        """Env step t: dead zone from d_mid (Tensor[num_envs], m) and grasped (bool), then weights."""
        self.advance(t)
        self.update(d_mid, grasped)

    def advance(self, t: int) -> None:
        """Host half of env step t (0-based): the stage row of that step."""
        self._t_weights = int(t)
        self._set_stage_row(self._t_weights)

    def update(self, d_mid: torch.Tensor | None, grasped: torch.Tensor | None) -> None:
        """Device half of a step (after advance): dead zone from d_mid (m) and grasped, then the weights; the signals
        are read only with the dead zone on (None otherwise)."""
        if self.dz_enabled:
            self._update_dead_zone(d_mid.to(self.device, torch.float32), grasped.to(self.device, torch.bool))
        self._weights_tensor.copy_(self._compute_weights())

    def _update_dead_zone(self, d_mid: torch.Tensor, grasped: torch.Tensor) -> None:
        """The dead-zone rule of docs/curriculum.md, branch-free over envs."""
        self.succeeded |= grasped
        torch.minimum(self.d_min, d_mid, out=self.d_min)
        recovered = d_mid < self.d_min + self.dz_margin
        # leaving: back under min + margin (early), hold_steps used up, or a grasp succeeded
        self.remaining -= self.in_dead_zone.long()
        leave = self.in_dead_zone & (recovered | (self.remaining <= 0) | self.succeeded)
        self.in_dead_zone &= ~leave
        # re-arm only after a recovery, so an expired hold does not restart while the env is still drifting
        self.armed |= recovered
        enter = (
            self.armed
            & ~self.in_dead_zone
            & ~self.succeeded
            & (self.d_min < self.dz_near)
            & (d_mid > self.d_min + self.dz_rise)
        )
        if self.dz_hold <= 0:
            enter = torch.zeros_like(enter)
        self.in_dead_zone |= enter
        self.armed &= ~enter
        self.remaining.masked_fill_(enter, self.dz_hold)
        self.entries += enter.long()

    @property
    def weights(self) -> dict[str, torch.Tensor]:
        """Weights of the current step: term name -> Tensor[num_envs] (views, do not modify in place)."""
        return {name: self._weights_tensor[i] for i, name in enumerate(self.term_names)}

    @property
    def stage(self) -> int:
        """Index (0-based) of the stage of the current step (Stage I = 0, Stage II = 1)."""
        return self.stage_at(self._t_weights)

    def reset(self, env_ids: torch.Tensor, record: bool = True) -> None:
        """Clear the dead-zone state of env_ids (indices or bool mask); add their entry counts to the log window."""
        if record and self.dz_enabled:
            if env_ids.dtype == torch.bool:
                self._window_entries += (self.entries * env_ids).sum()
                self._window_episodes += env_ids.sum()
            else:
                self._window_entries += self.entries[env_ids].sum()
                self._window_episodes += env_ids.numel()
        # index_fill_/masked_fill_ take the value as a kernel scalar; `x[ids] = v` would copy v host -> device
        if env_ids.dtype == torch.bool:
            fill = lambda x, v: x.masked_fill_(env_ids, v)  # noqa: E731
        else:
            fill = lambda x, v: x.index_fill_(0, env_ids, v)  # noqa: E731
        fill(self.d_min, math.inf)
        fill(self.succeeded, False)
        fill(self.in_dead_zone, False)
        fill(self.armed, True)
        fill(self.remaining, 0)
        fill(self.entries, 0)
        if self.dz_enabled:  # the reset envs start their next step without gains
            self._weights_tensor.copy_(self._compute_weights())

    def log(self) -> dict[str, Any]:
        """Metrics for extras['log']; drains the Curriculum/dead_zone_entries window (mean per finished episode)."""
        means = self._weights_tensor.mean(dim=1)
        out: dict[str, Any] = {
            "Curriculum/t": float(self._t_weights),
            "Curriculum/stage": float(self.stage),
        }
        for i, name in enumerate(self.term_names):
            out[f"Curriculum/weight_{name}"] = means[i]
        if self.dz_enabled:
            out["Curriculum/dead_zone_fraction"] = self.in_dead_zone.float().mean()
            has = self._window_episodes > 0  # else repeat the last value (no episode finished in this window)
            mean = torch.where(has, self._window_entries / self._window_episodes.clamp(min=1.0), self._last_entries)
            self._last_entries.copy_(mean)
            out["Curriculum/dead_zone_entries"] = mean
            self._window_entries.zero_()
            self._window_episodes.zero_()
        return out

    def start_at(self, t: int) -> None:
        """Continue a resumed run at env step t: that step's stage row, per-env dead-zone state fresh."""
        self._t_weights = int(t)
        self._set_stage_row(self._t_weights)
        self.reset(torch.arange(self.num_envs, device=self.device), record=False)
        self._weights_tensor.copy_(self._compute_weights())
