"""FrankaBase: the Panda over the table, apart from any task: its ids, control and reset (Playground's PandaBase)."""

from __future__ import annotations

import mujoco
import torch

from grasp_gym.envs.base.base_task import BaseTask
from grasp_gym.envs.franka.kinematics import damped_least_squares, point_jacobian

ARM_JOINTS = [f"joint{i}" for i in range(1, 8)]
FINGER_JOINTS = ["finger_joint1", "finger_joint2"]
ARM_ACTUATORS = [f"actuator{i}" for i in range(1, 8)]
FINGER_ACTUATORS = ["finger_actuator1", "finger_actuator2"]
ACTIONS_OF_MODE = {"ee": 7, "joint": 9}


class FrankaBase(BaseTask):
    """Panda + Franka Hand over a table: end-effector (7) or joint (9) actions, the arm reset around its home pose
    with joint noise, the grip site's pose and velocity every step, and the arm's observation terms. A task adds
    its objects, observations, rewards and success (FrankaGrasp: the cube; FrankaReach: a target point)."""

    step_outputs = BaseTask.step_outputs + ("grip_pos", "grip_rot", "grip_vel")  # recomputed every step

    # ------------------------------------------------------------------ setup
    def _init_buffers(self) -> None:
        need = ACTIONS_OF_MODE.get(self.cfg.control.mode)
        if need is None:
            raise ValueError(f"control.mode must be 'ee' or 'joint', got '{self.cfg.control.mode}'")
        if self.num_actions != need:
            raise ValueError(
                f"control.mode '{self.cfg.control.mode}' takes {need} actions but env.num_actions is "
                f"{self.num_actions} (--set env.num_actions={need})"
            )
        mjm, dev = self.mj_model, self.device
        jid = self.joint_id
        self.arm_joint_ids = torch.tensor([jid(n) for n in ARM_JOINTS], device=dev)
        self.arm_qadr = torch.tensor([mjm.jnt_qposadr[jid(n)] for n in ARM_JOINTS], device=dev)
        self.arm_vadr = torch.tensor([mjm.jnt_dofadr[jid(n)] for n in ARM_JOINTS], device=dev)
        self.finger_qadr = torch.tensor([mjm.jnt_qposadr[jid(n)] for n in FINGER_JOINTS], device=dev)
        aid = lambda n: self.sim.name_to_id(mujoco.mjtObj.mjOBJ_ACTUATOR, n)  # noqa: E731
        self.arm_act = torch.tensor([aid(n) for n in ARM_ACTUATORS], device=dev)
        self.finger_act = torch.tensor([aid(n) for n in FINGER_ACTUATORS], device=dev)
        ctrlrange = torch.as_tensor(mjm.actuator_ctrlrange, dtype=torch.float, device=dev)
        self.arm_ctrl_low, self.arm_ctrl_high = ctrlrange[self.arm_act, 0], ctrlrange[self.arm_act, 1]
        self.finger_max = float(ctrlrange[self.finger_act, 1].min())
        site = lambda n: self.sim.name_to_id(mujoco.mjtObj.mjOBJ_SITE, n)  # noqa: E731
        self.site_ids = {n: site(n) for n in ("grip_site", "left_finger_site", "right_finger_site")}
        table = self.geom_id("table")
        host = mujoco.MjData(mjm)
        mujoco.mj_kinematics(mjm, host)  # world pose of the table geom (it may sit in a body)
        self.table_top = float(host.geom_xpos[table][2] + mjm.geom_size[table][2])

        home = torch.as_tensor(self.sim.numpy_keyframe_qpos(mjm, "home"), dtype=torch.float, device=dev)
        for name, value in self.cfg.init_state.default_joint_angles.items():
            home[int(mjm.jnt_qposadr[jid(name)])] = value
        self.default_qpos = home
        self.default_qvel = torch.zeros(mjm.nv, device=dev)
        self.default_ctrl = torch.zeros(mjm.nu, device=dev)
        self.default_ctrl[self.arm_act] = home[self.arm_qadr]
        self.default_ctrl[self.finger_act] = self.finger_max

        n = self.num_envs
        self.prev_grip_pos = torch.zeros(n, 3, device=dev)
        self.grip_pos = torch.zeros(n, 3, device=dev)  # the grip site (TCP between the pads), m
        self.grip_rot = torch.eye(3, device=dev).expand(n, 3, 3)  # its rotation matrix (columns: site axes)
        self.grip_vel = torch.zeros(n, 3, device=dev)

    def joint_id(self, name: str) -> int:
        """MuJoCo id of a joint of the scene."""
        return self.sim.name_to_id(mujoco.mjtObj.mjOBJ_JOINT, name)

    def geom_id(self, name: str) -> int:
        """MuJoCo id of a geom of the scene."""
        return self.sim.name_to_id(mujoco.mjtObj.mjOBJ_GEOM, name)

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
        grip_site = self.site_ids["grip_site"]
        self.grip_pos = self.sim.site_xpos[:, grip_site]
        self.grip_rot = self.sim.site_rotation(grip_site)
        if after_reset:
            # the worlds that kept going keep this step's velocity; new episodes start at rest (_on_reset set
            # their previous position to the new one)
            self.grip_vel = torch.where(self.reset_buf.unsqueeze(1), 0.0, self.grip_vel)
        else:
            self.grip_vel = (self.grip_pos - self.prev_grip_pos) / self.dt
            self.prev_grip_pos.copy_(self.grip_pos)  # in place: carried to the next step

    # ------------------------------------------------------------------ reset
    def _sample_reset_state(self, mask: torch.Tensor):
        """The home pose with uniform joint noise on the arm (clamped to the actuator range), at rest; the arm's
        position targets start where it stands. A task extends the qpos with its objects."""
        n, dev = self.num_envs, self.device
        qpos = self.default_qpos.expand(n, -1).clone()
        noise = (2.0 * torch.rand(n, 7, device=dev) - 1.0) * self.cfg.init_state.joint_noise
        qpos[:, self.arm_qadr] = torch.clamp(qpos[:, self.arm_qadr] + noise, self.arm_ctrl_low, self.arm_ctrl_high)
        ctrl = self.default_ctrl.expand(n, -1).clone()
        ctrl[:, self.arm_act] = qpos[:, self.arm_qadr]
        return qpos, self.default_qvel.expand(n, -1), ctrl

    def _on_reset(self, mask: torch.Tensor) -> None:
        grip = self.sim.site_xpos[:, self.site_ids["grip_site"]]
        torch.where(mask.unsqueeze(1), grip, self.prev_grip_pos, out=self.prev_grip_pos)

    # ------------------------------------------------------------------ observations and rewards
    def _observation_terms(self) -> dict:
        q = self.sim.qpos
        return {
            "grip_pos": self.grip_pos,
            "grip_tilt": self.grip_rot[:, :2, 2],  # x, y of the approach axis: 0, 0 pointing straight down
            "finger_pos": q[:, self.finger_qadr],
            "grip_vel": self.grip_vel,
            "arm_qpos": q[:, self.arm_qadr],
        }

    def _reward_action_rate(self) -> torch.Tensor:
        """Beyond the paper: -|a|^2 keeps commands smooth (scale 0 in the paper-faithful tasks)."""
        return -torch.sum(self.actions * self.actions, dim=1)
