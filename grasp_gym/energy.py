"""The paper's energy model (Eq. snn_energy / ann_energy), the activity-rate probes it needs, and a second,
explicitly named convention (synaptic operations, "SOP") for comparison. Energies in pJ per decision, mJ total.

Network: N0 real-valued observations -> W1 -> N1 LIF neurons (spiking) -> W2 -> N2 non-spiking N-LIF outputs.
See docs/energy.md for the formulas, the assumptions and the hand check of the paper's table.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import torch

ALPHA_M_PJ = 4.6  # energy of one multiplication (pJ), the paper's value
ALPHA_A_PJ = 0.9  # energy of one addition / accumulate (pJ), the paper's value
# the same reading for 8-bit integers, from the table the paper's values match (Horowitz, ISSCC 2014, 45 nm:
# 32-bit float add 0.9 pJ, multiply 3.7 pJ, so the paper's 4.6 is a multiply-accumulate; 8-bit int add 0.03 pJ,
# multiply 0.2 pJ): a multiply-accumulate 0.23 pJ, an add 0.03 pJ
ALPHA_M_INT8_PJ = 0.23
ALPHA_A_INT8_PJ = 0.03
PJ_PER_MJ = 1e9


# ----------------------------------------------------------------------------------------------- rates


def _check_binary(spikes: torch.Tensor) -> torch.Tensor:
    s = spikes.detach()
    if not bool(((s == 0) | (s == 1)).all()):
        raise ValueError("spikes must contain only 0 and 1")
    return s != 0


def spike_rate(spikes: torch.Tensor, mode: str = "any", time_dim: int = 0) -> float:
    """Input-layer spike rate r in [0, 1] from spikes (T, B, N1) or (B, N1); mode "any" (paper) or "per_step"."""
    s = _check_binary(spikes)
    if s.dim() == 2:  # (B, N1): already one entry per sample and neuron, both modes agree
        return s.float().mean().item()
    if s.dim() != 3:
        raise ValueError(f"spikes must be (T, B, N1) or (B, N1), got shape {tuple(s.shape)}")
    if mode == "any":
        # the paper's s_i^(b): whether neuron i fired (at least once) in sample b
        return s.any(dim=time_dim).float().mean().item()
    if mode == "per_step":
        # firing probability per neuron per SNN timestep (what the SOP convention needs)
        return s.float().mean().item()
    raise ValueError(f"mode must be 'any' or 'per_step', got {mode!r}")


def membrane_activation_rate(v: torch.Tensor, batch: str = "mean", time_dim: int = 0) -> float:
    """Output-layer r_mem: fraction of N2 neurons with sum_t |V_i(t)| > 0, from V (T, B, N2) or (T, N2)."""
    if v.dim() == 2:
        v = v.unsqueeze(1 if time_dim == 0 else 0)  # one sample
    if v.dim() != 3:
        raise ValueError(f"membrane must be (T, B, N2) or (T, N2), got shape {tuple(v.shape)}")
    active = v.detach().abs().sum(dim=time_dim) > 0  # (B, N2): the paper's indicator, per sample
    if batch == "mean":
        # average of the per-sample fraction: the expected share of output rows that cost energy per decision
        return active.float().mean().item()
    if batch == "any":
        # a neuron counts as active if it was active in any sample (upper bound of "mean")
        return active.any(dim=0).float().mean().item()
    raise ValueError(f"batch must be 'mean' or 'any', got {batch!r}")


def ann_input_rate(x: torch.Tensor, criterion: str = "positive") -> float:
    """ANN r_in: fraction of inputs x_i^(b) > 0 ("positive", the paper's formula) or != 0 ("nonzero")."""
    return _activation_fraction(x, criterion)


def ann_hidden_rate(h: torch.Tensor, criterion: str = "positive") -> float:
    """ANN r_out: fraction of hidden activations h_j^(b) > 0 ("positive", the paper's formula) or != 0."""
    return _activation_fraction(h, criterion)


def _activation_fraction(a: torch.Tensor, criterion: str) -> float:
    a = a.detach()
    if criterion == "positive":
        return (a > 0).float().mean().item()
    if criterion == "nonzero":
        # a multiply by a negative input costs as much as by a positive one; only zeros can be skipped
        return (a != 0).float().mean().item()
    raise ValueError(f"criterion must be 'positive' or 'nonzero', got {criterion!r}")


# ----------------------------------------------------------------------------- paper's convention


@dataclass(frozen=True)
class EnergyInputs:
    """Inputs of one row of the paper's energy table (r1 = r or r_in, r2 = r_mem or r_out)."""

    model: str  # "SNN" or "ANN"
    r1: float  # SNN: input-layer spike rate r; ANN: input activation rate r_in
    r2: float  # SNN: output membrane activation rate r_mem; ANN: hidden activation rate r_out
    B: int  # batch size (parallel environments)
    T: int  # "simulation steps": decisions per sample (per episode), see docs/energy.md
    N0: int
    N1: int
    N2: int
    alpha_m: float = ALPHA_M_PJ  # pJ
    alpha_a: float = ALPHA_A_PJ  # pJ
    label: str = ""


@dataclass(frozen=True)
class EnergyResult:
    """Energy of one table row: per-decision layer terms (pJ) and the total over B x T decisions (mJ)."""

    inputs: EnergyInputs
    layer1_pj: float
    layer2_pj: float
    per_decision_pj: float
    total_mj: float


def _check_common(B: int, T: int, sizes: Sequence[int], rates: Sequence[float], alpha_m: float, alpha_a: float):
    if B < 1 or T < 1:
        raise ValueError(f"B and T must be >= 1, got B={B}, T={T}")
    if any(int(n) != n or n < 1 for n in sizes):
        raise ValueError(f"layer sizes must be positive integers, got {tuple(sizes)}")
    if any(not 0.0 <= r <= 1.0 for r in rates):
        raise ValueError(f"rates must lie in [0, 1], got {tuple(rates)}")
    if alpha_m < 0 or alpha_a < 0:
        raise ValueError(f"alpha_m and alpha_a must be >= 0 pJ, got {alpha_m}, {alpha_a}")


def snn_energy(inp: EnergyInputs) -> EnergyResult:
    """Paper Eq. snn_energy: E = B T [N1 r (N0 a_m + (N0-1) a_a) + N2 r_mem N1 a_a], in mJ."""
    _check_common(inp.B, inp.T, (inp.N0, inp.N1, inp.N2), (inp.r1, inp.r2), inp.alpha_m, inp.alpha_a)
    l1 = inp.N1 * inp.r1 * (inp.N0 * inp.alpha_m + (inp.N0 - 1) * inp.alpha_a)
    l2 = inp.N2 * inp.r2 * inp.N1 * inp.alpha_a
    return _result(inp, l1, l2)


def ann_energy(inp: EnergyInputs) -> EnergyResult:
    """Paper Eq. ann_energy: E = B T [N1 r_in (N0 a_m + (N0-1) a_a) + N2 r_out (N1 a_m + (N1-1) a_a)], mJ."""
    _check_common(inp.B, inp.T, (inp.N0, inp.N1, inp.N2), (inp.r1, inp.r2), inp.alpha_m, inp.alpha_a)
    l1 = inp.N1 * inp.r1 * (inp.N0 * inp.alpha_m + (inp.N0 - 1) * inp.alpha_a)
    l2 = inp.N2 * inp.r2 * (inp.N1 * inp.alpha_m + (inp.N1 - 1) * inp.alpha_a)
    return _result(inp, l1, l2)


def _result(inp: EnergyInputs, l1: float, l2: float) -> EnergyResult:
    per = l1 + l2
    return EnergyResult(inp, l1, l2, per, inp.B * inp.T * per / PJ_PER_MJ)


def paper_energy(inp: EnergyInputs) -> EnergyResult:
    """Dispatch on inp.model ("SNN" or "ANN") to the paper's equation."""
    if inp.model.upper() == "SNN":
        return snn_energy(inp)
    if inp.model.upper() == "ANN":
        return ann_energy(inp)
    raise ValueError(f"model must be 'SNN' or 'ANN', got {inp.model!r}")


def energy_saving(e_snn: float, e_ann: float) -> float:
    """Fractional saving 1 - E_SNN / E_ANN (multiply by 100 for %)."""
    if e_ann <= 0:
        raise ValueError(f"E_ANN must be > 0, got {e_ann}")
    return 1.0 - e_snn / e_ann


def paper_inputs(alpha_m: float = ALPHA_M_PJ, alpha_a: float = ALPHA_A_PJ) -> tuple[EnergyInputs, EnergyInputs]:
    """The paper's table inputs (SNN r=0.31, r_mem=1; ANN r_in=1, r_out=0.48; B=8192, T=500, 18/256/7)."""
    dims = dict(B=8192, T=500, N0=18, N1=256, N2=7, alpha_m=alpha_m, alpha_a=alpha_a)
    return (
        EnergyInputs("SNN", 0.31, 1.0, label="paper", **dims),
        EnergyInputs("ANN", 1.0, 0.48, label="paper", **dims),
    )


# ------------------------------------------------------------------------------- SOP convention


@dataclass(frozen=True)
class SopResult:
    """Operation counts per decision (MACs, ACs, leak updates) and energies (pJ per decision, mJ total)."""

    model: str
    label: str
    macs: float
    acs: float
    leak_updates: float
    per_decision_pj: float
    total_mj: float
    B: int
    T: int
    T_snn: int  # 1 for the ANN


def sop_snn_energy(
    T_snn: int,
    sizes: Sequence[int],
    rates: Sequence[float],
    *,
    encoding: str = "direct",
    lcc_binary_input: bool = False,
    leak: bool = False,
    B: int = 1,
    T: int = 1,
    alpha_m: float = ALPHA_M_PJ,
    alpha_a: float = ALPHA_A_PJ,
    label: str = "",
) -> SopResult:
    """SOP energy of an SNN sizes=(N0, N1, ..., NL); rates[k] = per-step firing rate of spiking layer k+1."""
    sizes = tuple(sizes)
    rates = tuple(rates)
    if T_snn < 1:
        raise ValueError(f"T_snn must be >= 1, got {T_snn}")
    if len(sizes) < 2 or len(rates) != len(sizes) - 2:
        raise ValueError(f"need len(rates) == len(sizes) - 2 (one per spiking hidden layer), got {sizes}, {rates}")
    _check_common(B, T, sizes, rates, alpha_m, alpha_a)
    n0, n1 = sizes[0], sizes[1]
    macs = acs = 0.0
    if encoding == "direct":
        macs += n0 * n1  # input constant over the T_snn steps: W1 x computed once, reused as a current
    elif encoding == "lcc":
        if lcc_binary_input:
            acs += T_snn * (1.0 / T_snn) * n0 * n1  # one spike per feature per window -> rate 1/T_snn
        else:
            macs += T_snn * n0 * n1  # input changes every step and is treated as real-valued
    else:
        raise ValueError(f"encoding must be 'direct' or 'lcc', got {encoding!r}")
    for k, r in enumerate(rates):  # spike-driven layers: an AC per arriving spike per synapse
        acs += T_snn * r * sizes[k + 1] * sizes[k + 2]
    # leak: v <- beta v + I, one multiply + one add per neuron (hidden and output) per step
    leak_updates = float(T_snn * sum(sizes[1:])) if leak else 0.0
    per = macs * (alpha_m + alpha_a) + acs * alpha_a + leak_updates * (alpha_m + alpha_a)
    return SopResult("SNN", label, macs, acs, leak_updates, per, B * T * per / PJ_PER_MJ, B, T, T_snn)


def sop_ann_energy(
    sizes: Sequence[int],
    rates: Sequence[float] | None = None,
    *,
    sparsity_aware: bool = False,
    B: int = 1,
    T: int = 1,
    alpha_m: float = ALPHA_M_PJ,
    alpha_a: float = ALPHA_A_PJ,
    label: str = "",
) -> SopResult:
    """SOP energy of an ANN sizes=(N0, ..., NL): dense MACs, or only non-zero inputs (rates[k] of layer k)."""
    sizes = tuple(sizes)
    if len(sizes) < 2:
        raise ValueError(f"need at least two layer sizes, got {sizes}")
    if rates is None:
        rates = (1.0,) * (len(sizes) - 1)
    rates = tuple(rates)
    if len(rates) != len(sizes) - 1:
        raise ValueError(f"need one input rate per weight layer (len(sizes) - 1), got {sizes}, {rates}")
    _check_common(B, T, sizes, rates, alpha_m, alpha_a)
    macs = 0.0
    for k in range(len(sizes) - 1):
        density = rates[k] if sparsity_aware else 1.0  # zero inputs skipped only when sparsity_aware
        macs += density * sizes[k] * sizes[k + 1]
    per = macs * (alpha_m + alpha_a)
    return SopResult("ANN", label, macs, 0.0, 0.0, per, B * T * per / PJ_PER_MJ, B, T, 1)
