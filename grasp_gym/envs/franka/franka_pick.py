"""FrankaPick: grasp the cube and bring it to a goal in the air; success as ManiSkill3's PickCube (2.5 cm)."""

from __future__ import annotations

import torch

from grasp_gym.envs.franka.franka_grasp import FrankaGrasp
from grasp_gym.envs.franka.table_region import RegionAboveTable


class FrankaPick(FrankaGrasp):
    """FrankaGrasp plus a goal per env, "goal_delta" / "goal_pos" observations and a goal-tracking reward.

    Pick success: the cube centre within success.goal_tolerance of the goal while the grasp has held for
    success.hold_steps decisions; "placed and static" also needs every arm joint slower than
    success.static_joint_speed (ManiSkill3's is_robot_static)."""

    def _init_buffers(self) -> None:
        super()._init_buffers()
        n, dev = self.num_envs, self.device
        self.goal_region = RegionAboveTable(self.cfg.init_state.goal_region, self.table_top, dev)
        self.goal_pos = torch.zeros(n, 3, device=dev)
        self.pick_success = torch.zeros(n, dtype=torch.bool, device=dev)
        self.placed_static_success = torch.zeros(n, dtype=torch.bool, device=dev)
        self.time_to_pick = torch.full((n,), -1, dtype=torch.long, device=dev)

    def _on_reset(self, mask: torch.Tensor) -> None:
        super()._on_reset(mask)
        self.pick_success.masked_fill_(mask, False)
        self.placed_static_success.masked_fill_(mask, False)
        self.time_to_pick.masked_fill_(mask, -1)
        self.goal_region.resample(mask, self.goal_pos)

    def goal_distance(self) -> torch.Tensor:
        """Distance from the cube centre to the goal per env (m)."""
        return torch.linalg.norm(self.goal_pos - self.geo.cube_pos, dim=-1)

    def placed(self) -> torch.Tensor:
        """Per env: the cube centre within success.goal_tolerance of the goal, its grasp held success.hold_steps."""
        success = self.cfg.success
        return (self.goal_distance() < success.goal_tolerance) & (self.grasp_streak >= success.hold_steps)

    def check_termination(self) -> None:
        super().check_termination()  # the grasp streak of this decision first
        success = self.cfg.success
        placed = self.placed()
        arm_speed = self.sim.qvel[:, self.arm_vadr].abs().amax(dim=-1)
        newly = placed & ~self.pick_success
        torch.where(newly, self.episode_length_buf, self.time_to_pick, out=self.time_to_pick)
        self.pick_success |= placed
        self.placed_static_success |= placed & (arm_speed < success.static_joint_speed)

    def _episode_outcome(self) -> dict:
        return {
            **super()._episode_outcome(),
            "pick_success": self.pick_success,
            "placed_static_success": self.placed_static_success,
            "time_to_pick": self.time_to_pick,
        }

    def _observation_terms(self) -> dict:
        terms = super()._observation_terms()
        terms["goal_delta"] = self.goal_pos - self.geo.cube_pos
        terms["goal_pos"] = self.goal_pos
        return terms

    def _reward_lift(self, stop_at_goal: bool) -> torch.Tensor:
        """The grasp task's lift term; with stop_at_goal it saturates at the goal's height where that is lower than
        success.lift_height, so a goal just above the table is not overshot for the lift's pay."""
        ceiling = self.cfg.success.lift_height
        if stop_at_goal:
            goal_rise = self.goal_pos[:, 2] - self.world_cube_rest_z()
            ceiling = torch.clamp(goal_rise, min=0.01, max=ceiling)  # min: no goal at the cube's rest divides by 0
        return self._held_rise(ceiling)

    def _reward_goal(self, sharpness: float) -> torch.Tensor:
        """grasped x (1 - tanh(sharpness * |goal - cube|)): 1 with the held cube at the goal (m)."""
        return (1.0 - torch.tanh(sharpness * self.goal_distance())) * self.geo.grasped.float()

    def _reward_static(self, sharpness: float) -> torch.Tensor:
        """placed x (1 - tanh(sharpness * |arm joint speeds|)), ManiSkill3 PickCube's stillness reward: 1 where a pick
        succeeds (placed(), as check_termination, which runs first, counts it) with the arm at rest (s/rad)."""
        placed = self.placed()
        speed = torch.linalg.norm(self.sim.qvel[:, self.arm_vadr], dim=-1)
        return (1.0 - torch.tanh(sharpness * speed)) * placed.float()

    def _episode_metric_names(self) -> list:
        return super()._episode_metric_names() + ["Success/pick", "Success/placed_static"]

    def _episode_metrics(self) -> dict:
        return {
            **super()._episode_metrics(),
            "Success/pick": self.pick_success,
            "Success/placed_static": self.placed_static_success,
        }

    def _step_log(self) -> dict:
        return {**super()._step_log(), "Geometry/d_goal": self.goal_distance().mean()}

    def render_markers(self, env_ids) -> list:
        """The goal of each filmed world as a green sphere: [(world, position (3,), radius m, rgba)]."""
        radius, positions = self.cfg.viewer.goal_marker_radius, self.goal_pos[list(env_ids)].cpu()
        return [(i, pos, radius, (0.1, 0.9, 0.2, 0.6)) for i, pos in zip(env_ids, positions)]
