"""Pre-grasp starts: a share of training episodes begins with the open fingers around the cube, or with the cube
held in the closed fingers above the table where the grid has heights (init_state.pre_grasp.grid_z).

A training aid against the task's trap (a policy that earns the approach terms and never closes on the cube, so
never sees the grasp's reward): from such a start, closing the fingers is the only thing left to do, and the value of
being there reaches back to the approach. It is the "start near the goal" of reverse curriculum generation (Florensa
et al., CoRL 2017). Evaluations never use it (config/play_variant.py), and the success metrics of training count the
episodes of the task's own start alone (EpisodeStats.assisted). A start in the air does for the pick task what one on
the table does for the grasp: the reward of carrying a held cube to its goal, found from there, reaches back to the
lift that a grasping policy does not try.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import torch

from grasp_gym.envs.franka.kinematics import damped_least_squares, quat_from_yaw


def _rotation_error(current: np.ndarray, target: np.ndarray) -> np.ndarray:
    """World-frame rotation vector (small-angle) that turns the 3x3 rotation `current` towards `target`."""
    return 0.5 * sum(np.cross(current[:, i], target[:, i]) for i in range(3))


def solve_arm_poses(mjm, start_qpos, joint_ids, site_id, targets, iterations=400, damping=0.02):
    """Angles (K, n) of the hinge joints joint_ids that put the site at each target position (K, 3), m, with the
    orientation the site has at start_qpos: damped least squares on the CPU model, within the joints' ranges; raises
    if one is missed by more than 1 mm or 0.01 rad. Returns the angles and the closing-axis yaw (K,) of the site
    (its y axis)."""
    qadr, vadr = mjm.jnt_qposadr[joint_ids], mjm.jnt_dofadr[joint_ids]
    low, high = mjm.jnt_range[joint_ids, 0], mjm.jnt_range[joint_ids, 1]
    data = mujoco.MjData(mjm)
    data.qpos[:] = start_qpos
    mujoco.mj_kinematics(mjm, data)
    orientation = data.site_xmat[site_id].reshape(3, 3).copy()
    jacp, jacr = np.zeros((3, mjm.nv)), np.zeros((3, mjm.nv))
    poses, yaws = [], []
    for target in np.asarray(targets, dtype=float):
        data.qpos[:] = start_qpos
        for _ in range(iterations):
            mujoco.mj_kinematics(mjm, data)
            mujoco.mj_comPos(mjm, data)
            rot = data.site_xmat[site_id].reshape(3, 3)
            error = np.concatenate([target - data.site_xpos[site_id], _rotation_error(rot, orientation)])
            if np.linalg.norm(error[:3]) < 1e-4 and np.linalg.norm(error[3:]) < 1e-3:
                break
            mujoco.mj_jacSite(mjm, data, jacp, jacr, site_id)
            jac = torch.as_tensor(np.vstack([jacp, jacr])[:, vadr]).unsqueeze(0)
            step = damped_least_squares(jac, torch.as_tensor(error).unsqueeze(0), damping)[0].numpy()
            data.qpos[qadr] = np.clip(data.qpos[qadr] + step, low, high)
        mujoco.mj_kinematics(mjm, data)
        rot = data.site_xmat[site_id].reshape(3, 3)
        miss = np.linalg.norm(target - data.site_xpos[site_id]), np.linalg.norm(_rotation_error(rot, orientation))
        if miss[0] > 1e-3 or miss[1] > 1e-2:
            raise ValueError(
                f"init_state.pre_grasp: no arm pose puts the grip site at {target.round(3).tolist()} pointing as at "
                f"home (missed by {miss[0] * 1000:.1f} mm, {miss[1]:.3f} rad): choose grid points the arm reaches"
            )
        poses.append(data.qpos[qadr].copy())
        yaws.append(math.atan2(rot[1, 1], rot[0, 1]))
    return np.stack(poses), np.array(yaws)


class PreGraspStarts:
    """The arm poses of the grid of init_state.pre_grasp (grip site at the cube's centre height plus each of grid_z,
    pointing as at home), solved once, and the draw that puts a share of resets into one of them: on the table with
    the cube between the open fingers, its faces square to the closing axis up to the offset and the yaw noise; above
    it with the cube centred and square between the closed fingers, which touch its faces and squeeze."""

    def __init__(self, cfg, mjm, home_qpos, arm_joint_ids, site_id, cube_centre_z: float, device) -> None:
        self.share = float(cfg.share)
        self.offset, self.yaw_noise = float(cfg.offset), float(cfg.yaw_noise)
        if min(cfg.grid_z) < 0:
            raise ValueError(f"init_state.pre_grasp.grid_z: heights above the resting cube (>= 0), got {cfg.grid_z}")
        grid = [(x, y, cube_centre_z + z) for z in cfg.grid_z for x in cfg.grid_x for y in cfg.grid_y]
        q, yaw = solve_arm_poses(mjm, home_qpos, arm_joint_ids, site_id, grid)
        self.arm_qpos = torch.as_tensor(q, dtype=torch.float, device=device)
        self.cube_xy = torch.as_tensor([g[:2] for g in grid], dtype=torch.float, device=device)
        self.cube_yaw = torch.as_tensor(yaw, dtype=torch.float, device=device)
        self.site_z = torch.as_tensor([g[2] for g in grid], dtype=torch.float, device=device)
        self.held = torch.as_tensor([g[2] > cube_centre_z for g in grid], device=device)

    def draw(self, qpos, ctrl, arm, fingers, cube_qadr: int, cube_rest_z, cube_half) -> torch.Tensor:
        """Overwrite qpos and ctrl (full batch, in place) with a pre-grasp start in a share of the worlds; returns
        the (n,) bool of those worlds. arm and fingers are (qpos addresses, actuators) pairs; cube_rest_z and
        cube_half are (n,), m. On the table the fingers stay as the arm's reset left them (open)."""
        n, dev = qpos.shape[0], qpos.device
        chosen = torch.rand(n, device=dev) < self.share
        k = torch.randint(len(self.cube_xy), (n,), device=dev)
        u = 2.0 * torch.rand(n, 3, device=dev) - 1.0
        held = chosen & self.held[k]
        u = u * (~held).unsqueeze(1)  # a held cube sits centred and square: an offset would press it into a pad
        c, (arm_qadr, arm_act), (finger_qadr, finger_act) = chosen.unsqueeze(1), arm, fingers
        qpos[:, arm_qadr] = torch.where(c, self.arm_qpos[k], qpos[:, arm_qadr])
        ctrl[:, arm_act] = torch.where(c, self.arm_qpos[k], ctrl[:, arm_act])
        xy = self.cube_xy[k] + self.offset * u[:, :2]
        qpos[:, cube_qadr : cube_qadr + 2] = torch.where(c, xy, qpos[:, cube_qadr : cube_qadr + 2])
        z = torch.where(held, self.site_z[k], cube_rest_z)  # held: the cube's centre at the grip site
        qpos[:, cube_qadr + 2] = torch.where(chosen, z, qpos[:, cube_qadr + 2])
        quat = quat_from_yaw(self.cube_yaw[k] + self.yaw_noise * u[:, 2])
        qpos[:, cube_qadr + 3 : cube_qadr + 7] = torch.where(c, quat, qpos[:, cube_qadr + 3 : cube_qadr + 7])
        # each finger joint is half the opening: the pads on the cube's faces, the actuators' target shut
        h = held.unsqueeze(1)
        qpos[:, finger_qadr] = torch.where(h, cube_half.unsqueeze(1), qpos[:, finger_qadr])
        ctrl[:, finger_act] = torch.where(h, 0.0, ctrl[:, finger_act])
        return chosen
