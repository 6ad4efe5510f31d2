"""FrankaGrasp: reach and grasp a cube with the Panda; the paper's five reward components."""

from __future__ import annotations

import mujoco
import torch

from grasp_gym.envs.base.base_task import BaseTask
from grasp_gym.envs.franka.grasp_geometry import GraspGeometry, compute_geometry
from grasp_gym.envs.franka.kinematics import damped_least_squares, point_jacobian, quat_from_yaw

ARM_JOINTS = [f"joint{i}" for i in range(1, 8)]
FINGER_JOINTS = ["finger_joint1", "finger_joint2"]
ARM_ACTUATORS = [f"actuator{i}" for i in range(1, 8)]
FINGER_ACTUATORS = ["finger_actuator1", "finger_actuator2"]


class FrankaGrasp(BaseTask):
    """Panda + Franka Hand over a table with one cube; end-effector (7) or joint (9) actions."""

    step_outputs = BaseTask.step_outputs + ("geo", "grip_vel")  # recomputed every step before they are read

    # ------------------------------------------------------------------ setup
    def _init_buffers(self) -> None:
        need = {"ee": 7, "joint": 9}.get(self.cfg.control.mode)
        if need is None:
            raise ValueError(f"control.mode must be 'ee' or 'joint', got '{self.cfg.control.mode}'")
        if self.num_actions != need:
            raise ValueError(
                f"control.mode '{self.cfg.control.mode}' takes {need} actions but env.num_actions is "
                f"{self.num_actions} (--set env.num_actions={need})"
            )
        mjm, sim, dev = self.mj_model, self.sim, self.device
        obj = mujoco.mjtObj
        jid = lambda n: sim.name_to_id(obj.mjOBJ_JOINT, n)  # noqa: E731
        self.arm_joint_ids = torch.tensor([jid(n) for n in ARM_JOINTS], device=dev)
        self.arm_qadr = torch.tensor([mjm.jnt_qposadr[jid(n)] for n in ARM_JOINTS], device=dev)
        self.arm_vadr = torch.tensor([mjm.jnt_dofadr[jid(n)] for n in ARM_JOINTS], device=dev)
        self.finger_qadr = torch.tensor([mjm.jnt_qposadr[jid(n)] for n in FINGER_JOINTS], device=dev)
        self.cube_qadr = int(mjm.jnt_qposadr[jid("cube_joint")])
        self.cube_vadr = int(mjm.jnt_dofadr[jid("cube_joint")])
        aid = lambda n: sim.name_to_id(obj.mjOBJ_ACTUATOR, n)  # noqa: E731
        self.arm_act = torch.tensor([aid(n) for n in ARM_ACTUATORS], device=dev)
        self.finger_act = torch.tensor([aid(n) for n in FINGER_ACTUATORS], device=dev)
        ctrlrange = torch.as_tensor(mjm.actuator_ctrlrange, dtype=torch.float, device=dev)
        self.arm_ctrl_low, self.arm_ctrl_high = ctrlrange[self.arm_act, 0], ctrlrange[self.arm_act, 1]
        self.finger_max = float(ctrlrange[self.finger_act, 1].min())
        site = lambda n: sim.name_to_id(obj.mjOBJ_SITE, n)  # noqa: E731
        self.site_ids = {n: site(n) for n in ("grip_site", "left_finger_site", "right_finger_site", "cube_site")}
        geom = lambda n: sim.name_to_id(obj.mjOBJ_GEOM, n)  # noqa: E731
        self.left_pad, self.right_pad, self.cube_geom = geom("left_pad"), geom("right_pad"), geom("cube_geom")
        table = geom("table")
        host = mujoco.MjData(mjm)
        mujoco.mj_kinematics(mjm, host)  # world pose of the table geom (it may sit in a body)
        self.table_top = float(host.geom_xpos[table][2] + mjm.geom_size[table][2])
        self.cube_half = float(mjm.geom_size[self.cube_geom][0])  # the scene's; per world: world_cube_half()
        self.cube_rest_z = self.table_top + self.cube_half
        self._geom_size = sim.model_field("geom_size")  # one row per world where domain_rand sizes the cube

        home = torch.as_tensor(sim.numpy_keyframe_qpos(mjm, "home"), dtype=torch.float, device=dev)
        for name, value in self.cfg.init_state.default_joint_angles.items():
            home[int(mjm.jnt_qposadr[jid(name)])] = value
        self.default_qpos = home
        self.default_qvel = torch.zeros(mjm.nv, device=dev)
        self.default_ctrl = torch.zeros(mjm.nu, device=dev)
        self.default_ctrl[self.arm_act] = home[self.arm_qadr]
        self.default_ctrl[self.finger_act] = self.finger_max

        n = self.num_envs
        self.grasp_streak = torch.zeros(n, dtype=torch.long, device=dev)
        self.grasp_success = torch.zeros(n, dtype=torch.bool, device=dev)
        self.lift_success = torch.zeros(n, dtype=torch.bool, device=dev)
        self.time_to_grasp = torch.full((n,), -1, dtype=torch.long, device=dev)
        self.prev_grip_pos = torch.zeros(n, 3, device=dev)
        self.grip_vel = torch.zeros(n, 3, device=dev)
        self.geo: GraspGeometry | None = None

    def world_cube_half(self) -> torch.Tensor:
        """(n,) every world's cube half-edge, m (the scene's unless domain_rand.box_size sizes it)."""
        return self._geom_size[:, self.cube_geom, 0].expand(self.num_envs)

    def world_cube_rest_z(self) -> torch.Tensor:
        """(n,) height of every world's cube centre resting on the table, m."""
        return self.table_top + self.world_cube_half()

    def _curriculum_signals(self) -> tuple:
        return self.geo.d_mid, self.geo.grasped

    # ------------------------------------------------------------------ control
    def _pre_physics_step(self, actions: torch.Tensor) -> None:
        ctl = self.cfg.control
        q_arm = self.sim.qpos[:, self.arm_qadr]
        if ctl.mode == "ee":
            error = torch.cat([actions[:, 0:3] * ctl.pos_scale, actions[:, 3:6] * ctl.rot_scale], dim=-1)
            jac = point_jacobian(
                self.sim.site_xpos[:, self.site_ids["grip_site"]],
                self.sim.xanchor[:, self.arm_joint_ids],
                self.sim.xaxis[:, self.arm_joint_ids],
            )
            target = q_arm + damped_least_squares(jac, error, ctl.ik_damping)
            grip = actions[:, 6:7].expand(-1, 2)
        elif ctl.mode == "joint":
            target = q_arm + actions[:, 0:7] * ctl.joint_scale
            grip = actions[:, 7:9]
        else:
            raise ValueError(f"control.mode must be 'ee' or 'joint', got '{ctl.mode}'")
        self.sim.ctrl[:, self.arm_act] = torch.clamp(target, self.arm_ctrl_low, self.arm_ctrl_high)
        self.sim.ctrl[:, self.finger_act] = 0.5 * (grip + 1.0) * self.finger_max

    # ------------------------------------------------------------------ derived state
    def _compute_derived(self, after_reset: bool = False) -> None:
        sim = self.sim
        if after_reset and self.geo is not None:
            # contacts do not change in a reset (the reset worlds start apart from the cube): reuse them
            contacts = (self.geo.left_contact & ~self.reset_buf, self.geo.right_contact & ~self.reset_buf)
        else:
            pads = sim.contacts_with([self.left_pad, self.right_pad], self.cube_geom)
            contacts = (pads[:, 0], pads[:, 1])
        self.geo = compute_geometry(
            sim,
            self.site_ids,
            self.finger_qadr,
            self.finger_act,
            self.cube_qadr,
            contacts,
            self.cfg.rewards,
            self.world_cube_half(),
            self.world_cube_rest_z(),
        )
        if after_reset:
            # the worlds that kept going keep this step's velocity; new episodes start at rest (_on_reset set
            # their previous position to the new one)
            self.grip_vel = torch.where(self.reset_buf.unsqueeze(1), 0.0, self.grip_vel)
        else:
            self.grip_vel = (self.geo.grip_pos - self.prev_grip_pos) / self.dt
            self.prev_grip_pos.copy_(self.geo.grip_pos)  # in place: carried to the next step

    def _termination(self) -> torch.Tensor:
        cube = self.geo.cube_pos
        return cube[:, 2] < self.table_top - self.cfg.env.fall_margin

    def _sample_reset_state(self, mask: torch.Tensor):
        n, dev = self.num_envs, self.device
        init = self.cfg.init_state
        qpos = self.default_qpos.expand(n, -1).clone()
        noise = (2.0 * torch.rand(n, 7, device=dev) - 1.0) * init.joint_noise
        qpos[:, self.arm_qadr] = torch.clamp(qpos[:, self.arm_qadr] + noise, self.arm_ctrl_low, self.arm_ctrl_high)
        region = init.cube_region
        u = torch.rand(n, 3, device=dev)
        c = self.cube_qadr
        qpos[:, c] = region["x"][0] + u[:, 0] * (region["x"][1] - region["x"][0])
        qpos[:, c + 1] = region["y"][0] + u[:, 1] * (region["y"][1] - region["y"][0])
        qpos[:, c + 2] = self.world_cube_rest_z()
        yaw = region["yaw"][0] + u[:, 2] * (region["yaw"][1] - region["yaw"][0])
        qpos[:, c + 3 : c + 7] = quat_from_yaw(yaw)
        ctrl = self.default_ctrl.expand(n, -1).clone()
        ctrl[:, self.arm_act] = qpos[:, self.arm_qadr]
        return qpos, self.default_qvel.expand(n, -1), ctrl

    def _on_reset(self, mask: torch.Tensor) -> None:
        self.grasp_streak.masked_fill_(mask, 0)
        self.grasp_success.masked_fill_(mask, False)
        self.lift_success.masked_fill_(mask, False)
        self.time_to_grasp.masked_fill_(mask, -1)
        grip = self.sim.site_xpos[:, self.site_ids["grip_site"]]
        torch.where(mask.unsqueeze(1), grip, self.prev_grip_pos, out=self.prev_grip_pos)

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
        q = self.sim.qpos
        return {
            "grip_pos": g.grip_pos,
            "cube_pos": g.cube_pos,
            "delta": g.cube_pos - g.grip_pos,
            "grip_yaw_rel": torch.stack([torch.sin(4.0 * g.yaw_rel), torch.cos(4.0 * g.yaw_rel)], dim=-1),
            "grip_tilt": g.grip_z_axis[:, :2],
            "finger_pos": q[:, self.finger_qadr],
            "grip_vel": self.grip_vel,
            "arm_qpos": q[:, self.arm_qadr],
            "pad_contacts": torch.stack([g.left_contact, g.right_contact], dim=-1).float(),
            "cube_lin_vel": self.sim.qvel[:, self.cube_vadr : self.cube_vadr + 3],
            "cube_size": 2.0 * self.world_cube_half().unsqueeze(1),  # edge, m
        }

    # ------------------------------------------------------------------ the paper's reward terms
    def _reward_prox_align(self) -> torch.Tensor:
        """alpha1(1-tanh(k1 (d+d_lf+d_rf)/3)) + alpha2(1-tanh(k2 d_align)) + alpha3(1-tanh(k3 d_mid)) + alpha4(...)."""
        g, r = self.geo, self.cfg.rewards
        a, k = r.alpha, r.kappa
        return (
            a[0] * (1 - torch.tanh(k[0] * (g.d + g.d_lf + g.d_rf) / 3.0))
            + a[1] * (1 - torch.tanh(k[1] * g.d_align))
            + a[2] * (1 - torch.tanh(k[2] * g.d_mid))
            + a[3] * (1 - torch.tanh(k[3] * (g.dx + g.dy)))
        )

    def _reward_grip_geom(self) -> torch.Tensor:
        """beta1(1-tanh(xi1|z_lf-z_rf|)) + beta2(1-tanh(xi2|z_mid-z_cube|)) + beta3 exp(-xi3|g-g*|)."""
        g, r = self.geo, self.cfg.rewards
        b, x = r.beta, r.xi
        return (
            b[0] * (1 - torch.tanh(x[0] * torch.abs(g.z_lf - g.z_rf)))
            + b[1] * (1 - torch.tanh(x[1] * torch.abs(g.z_mid - g.z_cube)))
            + b[2] * torch.exp(-x[2] * torch.abs(g.opening - g.opening_target))
        )

    def _reward_task(self) -> torch.Tensor:
        """gamma * 1_grasped * varsigma."""
        r = self.cfg.rewards
        return r.gamma * self.geo.grasped.float() * r.varsigma

    def _reward_pose(self) -> torch.Tensor:
        """delta1 |(R(q_eef) z)_z| + delta2 (1 - tanh(vartheta1 eps_xy))."""
        g, r = self.geo, self.cfg.rewards
        return r.delta[0] * g.nu_z + r.delta[1] * (1 - torch.tanh(r.vartheta[0] * g.eps_xy))

    def _reward_pose_penalty(self) -> torch.Tensor:
        """-(vartheta2 eps_xy + vartheta3 (1 - nu_z)) * lambda: both parts penalize (see docs/rewards.md)."""
        g, r = self.geo, self.cfg.rewards
        return -(r.vartheta[1] * g.eps_xy + r.vartheta[2] * (1.0 - g.nu_z)) * r.penalty_lambda

    def _reward_lift(self) -> torch.Tensor:
        """Beyond the paper: cube height above rest while grasped, saturating at rewards.lift_height (m)."""
        g = self.geo
        rise = g.cube_pos[:, 2] - self.world_cube_rest_z()
        height = torch.clamp(rise / self.cfg.rewards.lift_height, 0.0, 1.0)
        return height * g.grasped.float()

    def _reward_action_rate(self) -> torch.Tensor:
        """Beyond the paper: -|a|^2 keeps commands smooth (scale 0 in the paper-faithful tasks)."""
        return -torch.sum(self.actions * self.actions, dim=1)
