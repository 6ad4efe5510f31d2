"""RegionAboveTable: a box of points above the table, sampled uniformly per env (the pick goal, the reach target)."""

from __future__ import annotations

import torch


class RegionAboveTable:
    """x, y in the world frame and z above the table top (m), each a [low, high] range of a config dict
    {"x": [..], "y": [..], "z": [..]}."""

    def __init__(self, region: dict, table_top: float, device: torch.device) -> None:
        self.low = torch.tensor([region["x"][0], region["y"][0], table_top + region["z"][0]], device=device)
        self.high = torch.tensor([region["x"][1], region["y"][1], table_top + region["z"][1]], device=device)

    def resample(self, mask: torch.Tensor, points: torch.Tensor) -> None:
        """New uniform points (n, 3) where mask is set, in place: the points are carried state of a recorded step."""
        u = torch.rand(points.shape[0], 3, device=points.device)
        sample = self.low + u * (self.high - self.low)
        torch.where(mask.unsqueeze(1), sample, points, out=points)
