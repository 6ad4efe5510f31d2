"""The geometric quantities of the paper's reward (d, d_lf, d_rf, d_align, d_mid, ...), computed once a step."""

from __future__ import annotations

from dataclasses import dataclass

import torch

from grasp_gym.envs.franka.kinematics import wrap_to_pi, yaw_from_quat


@dataclass
class GraspGeometry:
    """Per-env tensors (m, rad) shared by the reward terms, the observations and the curriculum."""

    grip_pos: torch.Tensor  # (n, 3) grip site (TCP between the pads)
    cube_pos: torch.Tensor  # (n, 3)
    grip_z_axis: torch.Tensor  # (n, 3) approach axis of the grip site in world coordinates
    d: torch.Tensor  # |cube - grip site|
    d_lf: torch.Tensor  # |cube - left pad|
    d_rf: torch.Tensor  # |cube - right pad|
    d_align: torch.Tensor  # xy distance cube - grip site
    d_mid: torch.Tensor  # 3-D distance cube - midpoint of the two pads
    dx: torch.Tensor  # |x_cube - x_grip|
    dy: torch.Tensor  # |y_cube - y_grip|
    z_lf: torch.Tensor
    z_rf: torch.Tensor
    z_mid: torch.Tensor  # height of the pads' midpoint
    z_cube: torch.Tensor
    opening: torch.Tensor  # g: finger opening (sum of both finger joints), m
    yaw_rel: torch.Tensor  # gripper closing axis yaw minus cube yaw, rad
    eps_xy: torch.Tensor  # planar (yaw) misalignment |sin 2 yaw_rel| in [0, 1], 0 when the pads face cube faces
    nu_z: torch.Tensor  # verticality |(R z)_z| in [0, 1]
    left_contact: torch.Tensor  # bool
    right_contact: torch.Tensor  # bool
    closed: torch.Tensor  # bool: the fingers squeeze (target narrower than the opening) around cube width
    grasped: torch.Tensor  # bool: both pads touch the cube and the gripper is closed on it
    lifted: torch.Tensor  # bool: grasped and the cube >= lift_height above its resting height


def compute_geometry(
    sim, grip, grip_rot, site_ids, finger_qadr, finger_act, cube_qadr, contacts, success, cube_half, cube_rest_z
):
    """GraspGeometry from the simulation's current poses, contacts and finger state; grip (n, 3) and grip_rot
    (n, 3, 3) are the grip site's pose, cube_half and cube_rest_z per-world (n,) tensors (m); success holds the
    thresholds of "closed" and "lifted" (squeeze_margin, width_tolerance, lift_height)."""
    sx = sim.site_xpos
    lf, rf = sx[:, site_ids["left_finger_site"]], sx[:, site_ids["right_finger_site"]]
    cube = sim.qpos[:, cube_qadr : cube_qadr + 3]
    cube_quat = sim.qpos[:, cube_qadr + 3 : cube_qadr + 7]
    z_axis, y_axis = grip_rot[:, :, 2], grip_rot[:, :, 1]
    mid = 0.5 * (lf + rf)
    rel = cube - grip
    d_align = torch.linalg.norm(rel[:, :2], dim=-1)
    opening = sim.qpos[:, finger_qadr].sum(dim=-1)
    width = (2.0 * cube_half).expand_as(opening)
    yaw_rel = wrap_to_pi(torch.atan2(y_axis[:, 1], y_axis[:, 0]) - yaw_from_quat(cube_quat))
    squeeze = sim.ctrl[:, finger_act].sum(dim=-1) < opening - success.squeeze_margin
    closed = squeeze & (opening < width + success.width_tolerance) & (opening > width - success.width_tolerance)
    left, right = contacts
    grasped = left & right & closed
    return GraspGeometry(
        grip_pos=grip,
        cube_pos=cube,
        grip_z_axis=z_axis,
        d=torch.linalg.norm(rel, dim=-1),
        d_lf=torch.linalg.norm(cube - lf, dim=-1),
        d_rf=torch.linalg.norm(cube - rf, dim=-1),
        d_align=d_align,
        d_mid=torch.linalg.norm(cube - mid, dim=-1),
        dx=torch.abs(rel[:, 0]),
        dy=torch.abs(rel[:, 1]),
        z_lf=lf[:, 2],
        z_rf=rf[:, 2],
        z_mid=mid[:, 2],
        z_cube=cube[:, 2],
        opening=opening,
        yaw_rel=yaw_rel,
        eps_xy=torch.abs(torch.sin(2.0 * yaw_rel)),
        nu_z=torch.abs(z_axis[:, 2]),
        left_contact=left,
        right_contact=right,
        closed=closed,
        grasped=grasped,
        lifted=grasped & (cube[:, 2] - cube_rest_z >= success.lift_height),
    )
