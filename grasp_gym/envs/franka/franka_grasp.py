"""FrankaGrasp: reach and grasp a cube with the Panda; the paper's five reward components."""

from __future__ import annotations

import torch

from grasp_gym.envs.franka.franka_base import FrankaBase
from grasp_gym.envs.franka.grasp_geometry import GraspGeometry, compute_geometry
from grasp_gym.envs.franka.kinematics import quat_from_yaw
from grasp_gym.envs.franka.pre_grasp import PreGraspStarts


class FrankaGrasp(FrankaBase):
    """The Panda and one cube on the table: the cube placed at every reset, its grasp geometry every step, the
    episode ended when it falls off the table, grasp and lift success."""

    step_outputs = FrankaBase.step_outputs + ("geo",)  # recomputed every step before it is read

    # ------------------------------------------------------------------ setup
    def _init_buffers(self) -> None:
        super()._init_buffers()
        mjm, dev = self.mj_model, self.device
        self.cube_qadr = int(mjm.jnt_qposadr[self.joint_id("cube_joint")])
        self.cube_vadr = int(mjm.jnt_dofadr[self.joint_id("cube_joint")])
        self.left_pad, self.right_pad = self.geom_id("left_pad"), self.geom_id("right_pad")
        self.cube_geom = self.geom_id("cube_geom")
        self.cube_half = float(mjm.geom_size[self.cube_geom][0])  # the scene's; per world: world_cube_half()
        self.cube_rest_z = self.table_top + self.cube_half
        self._geom_size = self.sim.model_field("geom_size")  # one row per world where domain_rand sizes the cube

        n = self.num_envs
        self.grasp_streak = torch.zeros(n, dtype=torch.long, device=dev)
        self.grasp_success = torch.zeros(n, dtype=torch.bool, device=dev)
        self.lift_success = torch.zeros(n, dtype=torch.bool, device=dev)
        self.time_to_grasp = torch.full((n,), -1, dtype=torch.long, device=dev)
        self.geo: GraspGeometry | None = None
        pre_grasp = self.cfg.init_state.pre_grasp
        self.pre_grasp = None  # no solve and no draws where the share is 0: those runs compute what they did
        if pre_grasp.share > 0:
            home, joints = self.default_qpos.cpu().numpy(), self.arm_joint_ids.cpu().numpy()
            site, rest = self.site_ids["grip_site"], self.cube_rest_z
            self.pre_grasp = PreGraspStarts(pre_grasp, mjm, home, joints, site, rest, dev)

    def world_cube_half(self) -> torch.Tensor:
        """(n,) every world's cube half-edge, m (the scene's unless domain_rand.box_size sizes it)."""
        return self._geom_size[:, self.cube_geom, 0].expand(self.num_envs)

    def world_cube_rest_z(self) -> torch.Tensor:
        """(n,) height of every world's cube centre resting on the table, m."""
        return self.table_top + self.world_cube_half()

    def _curriculum_signals(self) -> tuple:
        return self.geo.d_mid, self.geo.grasped

    # ------------------------------------------------------------------ derived state
    def _compute_derived(self, after_reset: bool = False) -> None:
        super()._compute_derived(after_reset)  # the grip site's pose and velocity
        if after_reset and self.geo is not None:
            # no collision pass in a reset: the other worlds' contacts are reused, the reset worlds' are none until
            # the next step (even a start that holds the cube)
            contacts = (self.geo.left_contact & ~self.reset_buf, self.geo.right_contact & ~self.reset_buf)
        else:
            pads = self.sim.contacts_with([self.left_pad, self.right_pad], self.cube_geom)
            contacts = (pads[:, 0], pads[:, 1])
        self.geo = compute_geometry(
            self.sim,
            self.grip_pos,
            self.grip_rot,
            self.site_ids,
            self.finger_qadr,
            self.finger_act,
            self.cube_qadr,
            contacts,
            self.cfg.success,
            self.world_cube_half(),
            self.world_cube_rest_z(),
        )

    def _termination(self) -> torch.Tensor:
        cube = self.geo.cube_pos
        return cube[:, 2] < self.table_top - self.cfg.env.fall_margin

    def _sample_reset_state(self, mask: torch.Tensor):
        """The arm's reset (FrankaBase), and the cube at rest on the table: uniform x, y and yaw in
        init_state.cube_region."""
        qpos, qvel, ctrl = super()._sample_reset_state(mask)
        region = self.cfg.init_state.cube_region
        u = torch.rand(self.num_envs, 3, device=self.device)
        c = self.cube_qadr
        qpos[:, c] = region["x"][0] + u[:, 0] * (region["x"][1] - region["x"][0])
        qpos[:, c + 1] = region["y"][0] + u[:, 1] * (region["y"][1] - region["y"][0])
        qpos[:, c + 2] = self.world_cube_rest_z()
        yaw = region["yaw"][0] + u[:, 2] * (region["yaw"][1] - region["yaw"][0])
        qpos[:, c + 3 : c + 7] = quat_from_yaw(yaw)
        if self.pre_grasp is not None:
            arm, fingers = (self.arm_qadr, self.arm_act), (self.finger_qadr, self.finger_act)
            helped = self.pre_grasp.draw(qpos, ctrl, arm, fingers, c, self.world_cube_rest_z(), self.world_cube_half())
            assisted = self.episode_stats.assisted
            torch.where(mask, helped, assisted, out=assisted)  # in place: a recorded step reads the buffer
        return qpos, qvel, ctrl

    def _on_reset(self, mask: torch.Tensor) -> None:
        super()._on_reset(mask)
        self.grasp_streak.masked_fill_(mask, 0)
        self.grasp_success.masked_fill_(mask, False)
        self.lift_success.masked_fill_(mask, False)
        self.time_to_grasp.masked_fill_(mask, -1)

    # ------------------------------------------------------------------ success bookkeeping
    def check_termination(self) -> None:
        geo, hold = self.geo, self.cfg.success.hold_steps
        # carried state is updated in place (a recorded step graph reads these buffers every replay)
        self.grasp_streak.add_(1).mul_(geo.grasped)
        newly = (self.grasp_streak >= hold) & ~self.grasp_success
        torch.where(newly, self.episode_length_buf, self.time_to_grasp, out=self.time_to_grasp)
        self.grasp_success |= self.grasp_streak >= hold
        self.lift_success |= geo.lifted & (self.grasp_streak >= hold)
        super().check_termination()

    def _has_assisted_starts(self) -> bool:
        return self.pre_grasp is not None

    def _episode_outcome(self) -> dict:
        return {
            "grasp_success": self.grasp_success,
            "lift_success": self.lift_success,
            "time_to_grasp": self.time_to_grasp,
        }  # decisions, -1 = never

    def _episode_metric_names(self) -> list:
        return ["Success/grasp", "Success/lift"]

    def _episode_metrics(self) -> dict:
        return {"Success/grasp": self.grasp_success, "Success/lift": self.lift_success}

    def _step_log(self) -> dict:
        log = {
            "Success/grasped_now": self.geo.grasped.float().mean(),
            "Success/lifted_now": self.geo.lifted.float().mean(),
            "Geometry/d_mid": self.geo.d_mid.mean(),
        }
        return log

    # ------------------------------------------------------------------ observations
    def _observation_terms(self) -> dict:
        g = self.geo
        return {
            **super()._observation_terms(),
            "cube_pos": g.cube_pos,
            "delta": g.cube_pos - g.grip_pos,
            "grip_yaw_rel": torch.stack([torch.sin(4.0 * g.yaw_rel), torch.cos(4.0 * g.yaw_rel)], dim=-1),
            "pad_contacts": torch.stack([g.left_contact, g.right_contact], dim=-1).float(),
            "cube_lin_vel": self.sim.qvel[:, self.cube_vadr : self.cube_vadr + 3],
            "cube_size": 2.0 * self.world_cube_half().unsqueeze(1),  # edge, m
        }

    # ------------------------------------------------------------------ the paper's reward terms
    # each takes its parameters from its section of cfg.rewards (docs/rewards.md has the paper's symbols)
    def _reward_prox_align(
        self,
        *,
        distance_weight: float,
        distance_sharpness: float,
        xy_alignment_weight: float,
        xy_alignment_sharpness: float,
        pad_midpoint_weight: float,
        pad_midpoint_sharpness: float,
        axis_offset_weight: float,
        axis_offset_sharpness: float,
    ) -> torch.Tensor:
        """alpha1(1-tanh(k1 (d+d_lf+d_rf)/3)) + alpha2(1-tanh(k2 d_align)) + alpha3(1-tanh(k3 d_mid)) + alpha4(...)."""
        g = self.geo
        return (
            distance_weight * (1 - torch.tanh(distance_sharpness * (g.d + g.d_lf + g.d_rf) / 3.0))
            + xy_alignment_weight * (1 - torch.tanh(xy_alignment_sharpness * g.d_align))
            + pad_midpoint_weight * (1 - torch.tanh(pad_midpoint_sharpness * g.d_mid))
            + axis_offset_weight * (1 - torch.tanh(axis_offset_sharpness * (g.dx + g.dy)))
        )

    def target_opening(self, open_width: float, close_radius: float, open_ramp: float = 0.0) -> torch.Tensor:
        """g* per env (m): the world's cube width once d_align and |z_mid - z_cube| are both within close_radius,
        open_width once the larger of them is close_radius + open_ramp or more, linear in between (0: a step).

        The step leaves a ridge at close_radius: a policy that steps in with open fingers loses most of the opening
        reward at once, and one that learned to stay outside never meets a grasp (docs/diagnostics.md)."""
        g = self.geo
        width = (2.0 * self.world_cube_half()).expand_as(g.opening)
        reach = torch.maximum(g.d_align, torch.abs(g.z_mid - g.z_cube))  # the positioning box's size
        if open_ramp <= 0.0:
            return torch.where(reach < close_radius, width, torch.full_like(g.opening, open_width))
        share_open = torch.clamp((reach - close_radius) / open_ramp, 0.0, 1.0)
        return width + share_open * (open_width - width)

    def _reward_grip_geom(
        self,
        *,
        level_pads_weight: float,
        level_pads_sharpness: float,
        pad_height_weight: float,
        pad_height_sharpness: float,
        opening_weight: float,
        opening_sharpness: float,
        open_width: float,
        close_radius: float,
        open_ramp: float,
    ) -> torch.Tensor:
        """beta1(1-tanh(xi1|z_lf-z_rf|)) + beta2(1-tanh(xi2|z_mid-z_cube|)) + beta3 exp(-xi3|g-g*|)."""
        g = self.geo
        opening_error = torch.abs(g.opening - self.target_opening(open_width, close_radius, open_ramp))
        return (
            level_pads_weight * (1 - torch.tanh(level_pads_sharpness * torch.abs(g.z_lf - g.z_rf)))
            + pad_height_weight * (1 - torch.tanh(pad_height_sharpness * torch.abs(g.z_mid - g.z_cube)))
            + opening_weight * torch.exp(-opening_sharpness * opening_error)
        )

    def _reward_task(self, *, grasp_weight: float, grasp_bonus: float) -> torch.Tensor:
        """gamma * 1_grasped * varsigma."""
        return grasp_weight * self.geo.grasped.float() * grasp_bonus

    def _reward_pose(
        self, *, verticality_weight: float, yaw_alignment_weight: float, yaw_alignment_sharpness: float
    ) -> torch.Tensor:
        """delta1 |(R(q_eef) z)_z| + delta2 (1 - tanh(vartheta1 eps_xy))."""
        g = self.geo
        return verticality_weight * g.nu_z + yaw_alignment_weight * (1 - torch.tanh(yaw_alignment_sharpness * g.eps_xy))

    def _reward_pose_penalty(
        self, *, yaw_misalignment_weight: float, tilt_weight: float, penalty_factor: float
    ) -> torch.Tensor:
        """-(vartheta2 eps_xy + vartheta3 (1 - nu_z)) * lambda: both parts penalize (see docs/rewards.md)."""
        g = self.geo
        return -(yaw_misalignment_weight * g.eps_xy + tilt_weight * (1.0 - g.nu_z)) * penalty_factor

    def _reward_lift(self) -> torch.Tensor:
        """Beyond the paper: cube height above rest while grasped, saturating at success.lift_height (m)."""
        return self._held_rise(self.cfg.success.lift_height)

    def _held_rise(self, ceiling) -> torch.Tensor:
        """grasped x the cube's rise above its rest as a fraction of ceiling (m, one or per env), at most 1."""
        g = self.geo
        rise = g.cube_pos[:, 2] - self.world_cube_rest_z()
        return torch.clamp(rise / ceiling, 0.0, 1.0) * g.grasped.float()
