"""FrankaReach: move the grip site to a random target point above the table (no cube); the example task."""

from __future__ import annotations

import torch

from grasp_gym.envs.franka.franka_base import FrankaBase
from grasp_gym.envs.franka.table_region import RegionAboveTable


class FrankaReach(FrankaBase):
    """The Panda (FrankaBase) plus a target point per env, a "target_delta" observation and a "reach" reward."""

    def _init_buffers(self) -> None:
        super()._init_buffers()
        n, dev = self.num_envs, self.device
        self.target_region = RegionAboveTable(self.cfg.init_state.target_region, self.table_top, dev)
        self.target_pos = torch.zeros(n, 3, device=dev)
        self.reach_streak = torch.zeros(n, dtype=torch.long, device=dev)
        self.reach_success = torch.zeros(n, dtype=torch.bool, device=dev)
        self.time_to_reach = torch.full((n,), -1, dtype=torch.long, device=dev)

    def _on_reset(self, mask: torch.Tensor) -> None:
        super()._on_reset(mask)
        self.reach_streak.masked_fill_(mask, 0)
        self.reach_success.masked_fill_(mask, False)
        self.time_to_reach.masked_fill_(mask, -1)
        self.target_region.resample(mask, self.target_pos)

    def _episode_outcome(self) -> dict:
        return {"reach_success": self.reach_success, "time_to_reach": self.time_to_reach}

    def target_distance(self) -> torch.Tensor:
        """Distance from the grip site to the target point per env (m)."""
        return torch.linalg.norm(self.target_pos - self.grip_pos, dim=-1)

    def check_termination(self) -> None:
        # success as for the grasp: within reach_tolerance for success.hold_steps consecutive decisions
        near = self.target_distance() < self.cfg.success.reach_tolerance
        self.reach_streak.add_(1).mul_(near)  # carried state in place (a recorded step graph reads the buffers)
        newly = (self.reach_streak >= self.cfg.success.hold_steps) & ~self.reach_success
        torch.where(newly, self.episode_length_buf, self.time_to_reach, out=self.time_to_reach)
        self.reach_success |= newly
        super().check_termination()

    def _observation_terms(self) -> dict:
        terms = super()._observation_terms()
        terms["target_delta"] = self.target_pos - self.grip_pos
        return terms

    def _reward_reach(self, sharpness: float) -> torch.Tensor:
        """1 - tanh(sharpness * d_target): 1 at the target, falling towards 0 with the distance (m)."""
        return 1.0 - torch.tanh(sharpness * self.target_distance())

    def _episode_metric_names(self) -> list:
        return super()._episode_metric_names() + ["Success/reach"]

    def _episode_metrics(self) -> dict:
        return {**super()._episode_metrics(), "Success/reach": self.reach_success}

    def _step_log(self) -> dict:
        return {**super()._step_log(), "Geometry/d_target": self.target_distance().mean()}
