"""Two-layer fully spiking network: LIF input layer (N0 → N1) and N-LIF readout layer (N1 → N2).

One decision: encode (direct: I = W_in x + b_in computed once; lcc: I[t] = W_in R[:, t] + b_in), run T LIF steps
from v = 0, feed the spikes through W_out (one matmul over all T), integrate them in the N-LIF layer from u = 0
and read the decision from its membrane (mean over t, or last t). The module's forward is TorchScript- and
ONNX-exportable; the optional torch.compile path is a Python-only branch around it.
"""

import copy
import math
from functools import reduce

import torch
import torch.nn as nn

from grasp_gym.modules.encoders import LatencyEncoder
from grasp_gym.modules.neurons import LIFNeurons, NLIFNeurons
from grasp_gym.modules.snn_config import snn_settings


class SpikingNetwork(nn.Module):
    """LIF → N-LIF network over T SNN timesteps, indexable like rsl-rl's MLP ([-2] is the output Linear)."""

    def __init__(
        self,
        input_dim: int,
        output_dim: int | tuple[int, ...] | list[int],
        hidden_dim: int = 256,
        snn=None,
    ) -> None:
        """Build the layers from snn, the settings of SnnCfg (None, a dict or a config section; SnnCfg's defaults for
        what it leaves out); input_gain sets std(W_in x) on unit-variance inputs (healthy initial spike rate)."""
        super().__init__()
        cfg = snn_settings(snn)
        self.input_dim = int(input_dim)
        self.hidden_dim = int(hidden_dim)
        self.timesteps = int(cfg.timesteps)
        self.mean_readout = cfg.readout == "mean"
        self.use_lcc = cfg.encoder == "lcc"
        self.compile_mode = cfg.compile
        # Same convention as rsl-rl's MLP: a list/tuple output_dim is flattened, then unflattened
        if isinstance(output_dim, int):
            flat_out, self.output_reshape = output_dim, nn.Identity()
        else:
            flat_out = reduce(lambda a, b: a * b, output_dim)
            self.output_reshape = nn.Unflatten(-1, tuple(output_dim))
        self.encoder = (
            LatencyEncoder(input_dim, self.timesteps, cfg.encoder_low, cfg.encoder_high) if self.use_lcc else None
        )
        self.fc_in = nn.Linear(input_dim, hidden_dim)
        self.lif = LIFNeurons(
            self.timesteps, cfg.lam, cfg.resistance, cfg.v_threshold, cfg.reset, cfg.surrogate, cfg.surrogate_slope
        )
        self.fc_out = nn.Linear(hidden_dim, flat_out)
        self.nlif = NLIFNeurons(cfg.lam, cfg.resistance)
        # LCC inputs are {0,1} spikes (one per T steps), not unit-variance currents: scale the gain accordingly
        fan_scale = math.sqrt(self.timesteps) if self.use_lcc else 1.0
        nn.init.normal_(self.fc_in.weight, std=cfg.input_gain * fan_scale / math.sqrt(input_dim))
        nn.init.zeros_(self.fc_in.bias)
        self._compiled = None

    def __getitem__(self, idx: int) -> nn.Module:
        """Layer view for rsl-rl's distribution.init_mlp_weights: (fc_in, fc_out, reshape)[idx]."""
        return (self.fc_in, self.fc_out, self.output_reshape)[idx]

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Return the readout [B, *output_dim] for inputs x [B, N0] (compiled on CUDA if configured)."""
        if not torch.jit.is_scripting() and self.compile_mode is not False and self.use_surrogate:
            return self._dispatch(x)
        return self.simulate(x)

    def simulate(self, x: torch.Tensor) -> torch.Tensor:
        """Eager simulation of one decision; the one implementation of the network's math."""
        spikes = self.hidden_spikes(x)
        membranes = self.readout_membranes(spikes)
        out = membranes.mean(0) if self.mean_readout else membranes[-1]
        return self.output_reshape(out)

    def hidden_spikes(self, x: torch.Tensor) -> torch.Tensor:
        """LIF spikes [T, B, N1] in {0, 1} for inputs x [B, N0]."""
        spikes, _ = self.lif(self._input_current(x))
        return spikes

    def hidden_trace(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """LIF spikes and pre-reset membranes [T, B, N1] of one decision, for diagnostics and plots."""
        return self.lif(self._input_current(x), record=True)

    def _input_current(self, x: torch.Tensor) -> torch.Tensor:
        """The LIF layer's input current: [T, B, N1] from LCC spikes, [1, B, N1] (reused each step) if direct."""
        if self.encoder is not None:
            return self.fc_in(self.encoder(x))  # one matmul for all steps
        return self.fc_in(x).unsqueeze(0)  # W x computed once

    def readout_membranes(self, spikes: torch.Tensor) -> torch.Tensor:
        """N-LIF membrane trace [T, B, N2] driven by W_out s[t] + b_out."""
        return self.nlif(self.fc_out(spikes))

    def trace(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Spikes [T, B, N1] and readout membranes [T, B, N2] of one decision, for probes and plots."""
        spikes = self.hidden_spikes(x)
        return spikes, self.readout_membranes(spikes)

    def readout_gain(self) -> float:
        """Readout value per unit constant output current (used to keep init_mlp_weights' bias meaning)."""
        return self.nlif.constant_gain(self.timesteps, self.mean_readout)

    @property
    def use_surrogate(self) -> bool:
        """Whether spikes carry the surrogate gradient (False in export copies)."""
        return self.lif.use_surrogate

    def export_copy(self) -> "SpikingNetwork":
        """A deep copy with plain Heaviside spikes and no compile branch, for JIT/ONNX export."""
        net = copy.deepcopy(self)
        net.lif.use_surrogate = False
        net.compile_mode = False
        return net

    @torch.jit.unused
    def _dispatch(self, x: torch.Tensor) -> torch.Tensor:
        """Run torch.compile'd simulate when configured ("auto": only on CUDA), else eager."""
        if self.compile_mode == "auto" and not x.is_cuda:
            return self.simulate(x)
        if self._compiled is None:
            self._compiled = torch.compile(self.simulate)
        return self._compiled(x)

    def __getstate__(self) -> dict:
        """Drop the compiled function so the module pickles and deep-copies."""
        state = self.__dict__.copy()
        state["_compiled"] = None
        return state
