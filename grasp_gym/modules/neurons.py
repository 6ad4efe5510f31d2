"""LIF and non-spiking LIF (N-LIF) neuron dynamics with an STBP surrogate gradient for the spike function.

The paper's membrane equation dv/dt = λ(−v + R·I) is discretized with forward Euler and a step of one SNN
timestep: v[t] = v[t−1] + λ(−v[t−1] + R·I[t]), λ = 1/τ (τ in SNN timesteps). A LIF neuron emits
s[t] = H(v[t] − v_th) with H(x) = 1 for x ≥ 0, else 0, and is then reset (hard: v ← 0, subtract: v ← v − v_th).
An N-LIF neuron integrates the same way but never spikes. Both start from v = 0 at every decision.
"""

import math

import torch
import torch.nn as nn

SURROGATES = ("atan", "fast_sigmoid")
RESETS = ("hard", "subtract")


def heaviside(x: torch.Tensor) -> torch.Tensor:
    """Spike function H(x): 1.0 where x ≥ 0, else 0.0 (same dtype as x)."""
    return (x >= 0).to(x.dtype)


def surrogate_derivative(x: torch.Tensor, kind: str, slope: float) -> torch.Tensor:
    """Analytic surrogate dH/dx at x = v − v_th: atan α/2/(1+(πα x/2)²) or fast_sigmoid 1/(1+α|x|)²."""
    if kind == "atan":
        return (slope / 2.0) / (1.0 + (math.pi / 2.0 * slope * x) ** 2)
    if kind == "fast_sigmoid":
        return 1.0 / (1.0 + slope * x.abs()) ** 2
    raise ValueError(f"Unknown surrogate '{kind}', expected one of {SURROGATES}.")


class SurrogateSpike(torch.autograd.Function):
    """Heaviside forward, surrogate-derivative backward (STBP); both surrogates peak at 1 for α = 2."""

    @staticmethod
    def forward(x: torch.Tensor, kind: str, slope: float) -> torch.Tensor:
        """Return H(x) exactly in {0, 1}."""
        return heaviside(x)

    @staticmethod
    def setup_context(ctx, inputs, output) -> None:
        """Keep x for the backward pass."""
        x, kind, slope = inputs
        ctx.save_for_backward(x)
        ctx.kind = kind
        ctx.slope = slope

    @staticmethod
    def backward(ctx, grad_output: torch.Tensor):
        """Chain rule with the surrogate derivative in place of the Dirac delta."""
        (x,) = ctx.saved_tensors
        return grad_output * surrogate_derivative(x, ctx.kind, ctx.slope), None, None


class LIFNeurons(nn.Module):
    """Spiking LIF dynamics over T timesteps for a given input current (weights live in the caller)."""

    def __init__(
        self,
        timesteps: int,
        lam: float = 0.5,
        resistance: float = 1.0,
        v_threshold: float = 1.0,
        reset: str = "hard",
        surrogate: str = "atan",
        surrogate_slope: float = 2.0,
    ) -> None:
        """Store the neuron constants; λ in (0, 1] is the per-timestep leak (1/τ)."""
        super().__init__()
        if reset not in RESETS:
            raise ValueError(f"Unknown reset '{reset}', expected one of {RESETS}.")
        if surrogate not in SURROGATES:
            raise ValueError(f"Unknown surrogate '{surrogate}', expected one of {SURROGATES}.")
        if not 0.0 < lam <= 1.0:
            raise ValueError(f"lam must be in (0, 1] for a stable Euler step, got {lam}.")
        if timesteps < 1:
            raise ValueError(f"timesteps must be >= 1, got {timesteps}.")
        self.timesteps = int(timesteps)
        self.lam = float(lam)
        self.resistance = float(resistance)
        self.v_threshold = float(v_threshold)
        self.subtract_reset = reset == "subtract"
        self.surrogate = surrogate
        self.surrogate_slope = float(surrogate_slope)
        # Export copies switch this off: TorchScript/ONNX see only the exact Heaviside
        self.use_surrogate = True

    def forward(self, current: torch.Tensor, record: bool = False) -> tuple[torch.Tensor, torch.Tensor | None]:
        """Simulate from v = 0; current [1, B, N] (same every step) or [T, B, N] → spikes [T, B, N], v or None."""
        constant = current.shape[0] == 1
        # v + λ(−v + R·I) = (1 − λ)·v + λR·I: precompute λR·I once for all steps
        drive = (self.lam * self.resistance) * current
        decay = 1.0 - self.lam
        v = torch.zeros_like(current[0])
        spikes = []
        membranes = []
        for t in range(self.timesteps):
            v = decay * v + (drive[0] if constant else drive[t])
            s = self._spike(v - self.v_threshold)
            if record:
                # Pre-reset membrane, so a trace shows the threshold crossing
                membranes.append(v)
            if self.subtract_reset:
                v = v - s * self.v_threshold
            else:
                v = v * (1.0 - s)
            spikes.append(s)
        return torch.stack(spikes), (torch.stack(membranes) if record else None)

    def _spike(self, x: torch.Tensor) -> torch.Tensor:
        """Spike with the surrogate in training copies, plain Heaviside in export copies."""
        if self.use_surrogate:
            return self._surrogate_spike(x)
        return heaviside(x)

    @torch.jit.unused
    def _surrogate_spike(self, x: torch.Tensor) -> torch.Tensor:
        """Call the custom autograd function (not scriptable, so export copies never reach it)."""
        return SurrogateSpike.apply(x, self.surrogate, self.surrogate_slope)

    def extra_repr(self) -> str:
        """Show the neuron constants in print(model)."""
        reset = "subtract" if self.subtract_reset else "hard"
        return (
            f"T={self.timesteps}, lam={self.lam}, R={self.resistance}, v_th={self.v_threshold}, reset={reset}, "
            f"surrogate={self.surrogate}(slope={self.surrogate_slope})"
        )


class NLIFNeurons(nn.Module):
    """Non-spiking LIF readout dynamics: leaky integration of a [T, B, N] current from u = 0, no spikes."""

    def __init__(self, lam: float = 0.5, resistance: float = 1.0) -> None:
        """Store the leak λ and resistance R (the same as the LIF layer's)."""
        super().__init__()
        self.lam = float(lam)
        self.resistance = float(resistance)

    def forward(self, current: torch.Tensor) -> torch.Tensor:
        """Return the membrane trace u[t] = u[t−1] + λ(−u[t−1] + R·I[t]) for all t, shape [T, B, N]."""
        drive = (self.lam * self.resistance) * current
        decay = 1.0 - self.lam
        u = torch.zeros_like(current[0])
        membranes = []
        for t in range(current.shape[0]):
            u = decay * u + drive[t]
            membranes.append(u)
        return torch.stack(membranes)

    def constant_gain(self, timesteps: int, mean_readout: bool) -> float:
        """Readout / (R·I) for a constant current I: mean_t(1 − (1−λ)^t) or 1 − (1−λ)^T."""
        decay = 1.0 - self.lam
        if mean_readout:
            gain = sum(1.0 - decay**t for t in range(1, timesteps + 1)) / timesteps
        else:
            gain = 1.0 - decay**timesteps
        return self.resistance * gain

    def extra_repr(self) -> str:
        """Show the neuron constants in print(model)."""
        return f"lam={self.lam}, R={self.resistance}"
