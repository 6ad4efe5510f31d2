"""Batched rotation and inverse-kinematics helpers in torch (quaternions w, x, y, z as in MuJoCo)."""

from __future__ import annotations

import torch


def quat_from_yaw(yaw: torch.Tensor) -> torch.Tensor:
    """Quaternion (w, x, y, z) of a rotation by yaw (rad) about world z."""
    half = 0.5 * yaw
    zeros = torch.zeros_like(yaw)
    return torch.stack([torch.cos(half), zeros, zeros, torch.sin(half)], dim=-1)


def yaw_from_quat(q: torch.Tensor) -> torch.Tensor:
    """Heading (rad) of the body x axis projected on the world xy plane, from (w, x, y, z)."""
    w, x, y, z = q.unbind(-1)
    return torch.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def wrap_to_pi(angle: torch.Tensor) -> torch.Tensor:
    """Angle (rad) wrapped to [-pi, pi)."""
    return torch.remainder(angle + torch.pi, 2.0 * torch.pi) - torch.pi


def point_jacobian(point: torch.Tensor, anchors: torch.Tensor, axes: torch.Tensor) -> torch.Tensor:
    """6 x n Jacobian of a point for n hinge joints: rows (linear m/rad, angular rad/rad).

    point (B, 3), anchors (B, n, 3) and axes (B, n, 3) in world coordinates, from MuJoCo's xanchor/xaxis.
    """
    lever = point.unsqueeze(1) - anchors
    lin = torch.cross(axes, lever, dim=-1)
    return torch.cat([lin, axes], dim=-1).transpose(1, 2)


def damped_least_squares(jac: torch.Tensor, error: torch.Tensor, damping: float) -> torch.Tensor:
    """Joint step dq = J^T (J J^T + damping^2 I)^-1 e for a batch of (6, n) Jacobians and 6-D errors."""
    jjt = jac @ jac.transpose(1, 2)
    eye = torch.eye(jjt.shape[-1], device=jac.device, dtype=jac.dtype)
    # solve_ex: no error check, so no device-to-host sync (the matrix is SPD: damping > 0)
    x, _ = torch.linalg.solve_ex(jjt + (damping * damping) * eye, error.unsqueeze(-1))
    return (jac.transpose(1, 2) @ x).squeeze(-1)
