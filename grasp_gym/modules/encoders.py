"""Spike encoders: `direct` current injection and the paper's latency coding (LCC).

LCC: x̂ = clip((x − low) / (high − low), 0, 1) per input, spike time t_i = ⌊(1 − x̂_i)(T − 1)⌋, and a binary
tensor with exactly one spike per input at t_i (larger values spike earlier). The bounds are fixed (config),
not the batch's min/max, so that one env's action never depends on the other envs in the batch.
"""

from __future__ import annotations

import torch
import torch.nn as nn

ENCODERS = ("direct", "lcc")


def lcc_spike_times(x: torch.Tensor, low: torch.Tensor, high: torch.Tensor, timesteps: int) -> torch.Tensor:
    """Integer spike time per input (same shape as x, int64): ⌊(1 − x̂)(T − 1)⌋ of the min-max normalized x̂."""
    x_hat = ((x - low) / (high - low)).clamp(0.0, 1.0)
    return torch.floor((1.0 - x_hat) * (timesteps - 1)).to(torch.int64)


def lcc_encode(x: torch.Tensor, low: torch.Tensor, high: torch.Tensor, timesteps: int) -> torch.Tensor:
    """Latency-code x [..., d] into spikes [T, ..., d] in {0, 1} with one spike per input over the T steps."""
    times = lcc_spike_times(x, low, high, timesteps)
    steps = torch.arange(timesteps, device=x.device).view([timesteps] + [1] * x.dim())
    return (steps == times.unsqueeze(0)).to(x.dtype)


class LatencyEncoder(nn.Module):
    """LCC encoder with fixed per-input (or scalar) bounds stored as buffers."""

    def __init__(self, input_dim: int, timesteps: int, low, high) -> None:
        """Broadcast low/high (scalars or length-input_dim lists; SnnCfg holds the defaults) and check low < high."""
        super().__init__()
        low_t = torch.as_tensor(low, dtype=torch.float32).flatten()
        high_t = torch.as_tensor(high, dtype=torch.float32).flatten()
        for name, bound in (("encoder_low", low_t), ("encoder_high", high_t)):
            if bound.numel() not in (1, input_dim):
                raise ValueError(f"{name} must be a scalar or have {input_dim} entries, got {bound.numel()}.")
        low_t = low_t.expand(input_dim).clone()
        high_t = high_t.expand(input_dim).clone()
        if not bool((high_t > low_t).all()):
            raise ValueError("encoder_high must be larger than encoder_low for every input.")
        self.timesteps = int(timesteps)
        self.register_buffer("low", low_t)
        self.register_buffer("high", high_t)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Return spikes [T, B, d] for observations x [B, d]."""
        return lcc_encode(x, self.low, self.high, self.timesteps)

    def extra_repr(self) -> str:
        """Show T in print(model)."""
        return f"T={self.timesteps}"
