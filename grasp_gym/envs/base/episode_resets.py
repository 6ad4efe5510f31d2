"""EpisodeResets: which worlds' episodes end each step (time-outs, task terminations, a non-finite state), and the
one masked reset (reset_envs) that restarts them, which reset() and reset_idx() use too.

A mask, not a list of ids, keeps the step's reset free of host syncs and of shapes that change from step to step,
so it runs inside the recorded step graph.
"""

from __future__ import annotations

import torch
from tensordict import TensorDict


class EpisodeResets:
    """BaseTask's episode ends and resets (a mixin: it reads the task's buffers, sim, curriculum and hooks)."""

    def check_termination(self) -> None:
        """Time-outs, task terminations and non-finite worlds set reset_buf (env.bootstrap_terminations: the
        terminations count as time-outs too)."""
        terminated = self._termination()
        self.time_out_buf = self.episode_length_buf >= self.max_episode_length
        if self.cfg.env.bootstrap_terminations:
            self.time_out_buf = self.time_out_buf | terminated
        self.reset_buf = self.time_out_buf | terminated | self.nonfinite_buf

    def _nonfinite_worlds(self) -> torch.Tensor:
        """Per-world bool: the state went NaN/inf (reset alone, counted in the log)."""
        q, v = self.sim.qpos, self.sim.qvel
        return ~(torch.isfinite(q).all(dim=1) & torch.isfinite(v).all(dim=1))

    @torch.inference_mode()
    def reset(self) -> TensorDict:
        """Reset every world and return the observations."""
        everyone = torch.ones(self.num_envs, dtype=torch.bool, device=self.device)
        self.reset_envs(everyone)
        self.episode_stats.discard(everyone)
        self._compute_derived()
        self.obs_buf = self.compute_observations()
        self.extras = dict(self.step_extras)
        return self.obs_buf

    @torch.inference_mode()
    def reset_idx(self, env_ids: torch.Tensor) -> None:
        """Reset the listed envs (legged_gym signature); the step path itself uses masks."""
        mask = torch.zeros(self.num_envs, dtype=torch.bool, device=self.device)
        mask[env_ids] = True
        self.reset_envs(mask)
        self.episode_stats.discard(mask)

    @torch.inference_mode()
    def reset_envs(self, mask: torch.Tensor) -> None:
        """Masked reset: sample new states (and physical parameters) for the envs in mask, write them into the
        simulation."""
        if self.domain_rand is not None:
            if self.domain_rand.ramping:  # before the outcome is cleared: the finished episodes move the ramp
                self.domain_rand.advance_ramp(mask & ~self.episode_stats.assisted, self._episode_outcome())
            self.domain_rand.resample(mask)  # first: the reset state may depend on them (the cube's rest height)
        if self.final_qpos is not None:  # the ending episodes' last state, for a video's last frame (record_video)
            torch.where(mask.unsqueeze(1), self.sim.qpos, self.final_qpos, out=self.final_qpos)
        qpos, qvel, ctrl = self._sample_reset_state(mask)
        self.sim.reset_worlds(mask, qpos, qvel, ctrl)
        self.episode_length_buf.masked_fill_(mask, 0)
        if self.curriculum is not None:
            self.curriculum.reset(mask)
        for name, value in self._episode_outcome().items():
            self.step_extras["final"][name].copy_(value)
        self._on_reset(mask)
