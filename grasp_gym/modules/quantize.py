"""Per-layer symmetric integer weights for the spiking network, as neuromorphic chips store them (8 bits: Xylo).

Each Linear layer of the network (the SNN's fc_in and fc_out; an MLP's layers alike) gets one scale
s = max|W| / (2^(bits-1) - 1); its weights become the integers round(W / s) and its bias round(b / s) in the same
units, so the layer computes s * (W_q x + b_q). The neurons need nothing else: the leak lam = 0.5 is already a
one-bit shift, and the scale can be carried by the neurons' input resistance r (export_nir(weight_bits=...)) so
that the graph holds the integers themselves. The observation normalizer stays a float affine map on the host,
like the encoders of real chips.
"""

from __future__ import annotations

import copy

import torch
import torch.nn as nn


def symmetric_quantize(weight: torch.Tensor, bias: torch.Tensor, bits: int = 8) -> tuple:
    """(W_q, b_q, scale): integer-valued tensors (float dtype) with |W_q| <= 2^(bits-1) - 1 and one scale per layer."""
    if not 2 <= bits <= 16:
        raise ValueError(f"weight bits must lie in 2..16, got {bits}")
    levels = 2 ** (bits - 1) - 1
    peak = float(weight.detach().abs().max())
    scale = peak / levels if peak > 0 else 1.0
    w_q = torch.clamp(torch.round(weight.detach() / scale), -levels, levels)
    b_q = torch.round(bias.detach() / scale)
    return w_q, b_q, scale


def quantize_(model: nn.Module, bits: int = 8) -> dict:
    """Replace the weights and biases of every Linear layer of the model's network (model.mlp: the SNN's fc_in and
    fc_out, or an MLP's layers) by s * W_q and s * b_q (the integer network's function), in place; returns a
    report per layer: scale, the largest weight error (at most s / 2), the integer bias range."""
    report = {"bits": bits}
    for name, layer in model.mlp.named_modules():
        if not isinstance(layer, nn.Linear):
            continue
        w_q, b_q, scale = symmetric_quantize(layer.weight, layer.bias, bits)
        with torch.no_grad():
            error = float((layer.weight - w_q * scale).abs().max())
            layer.weight.copy_(w_q * scale)
            layer.bias.copy_(b_q * scale)
        report[name] = {"scale": scale, "max_weight_error": error, "bias_int_range": [int(b_q.min()), int(b_q.max())]}
    return report


def quantized_copy(model: nn.Module, bits: int = 8) -> tuple[nn.Module, dict]:
    """A deep copy of a SpikingModel with integer weights (quantize_) and its report; the model is left as it is."""
    quantized = copy.deepcopy(model)
    return quantized, quantize_(quantized, bits)
