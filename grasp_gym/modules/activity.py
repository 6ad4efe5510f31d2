"""Activity probes for the energy model: spike / membrane rates (SNN) and activation rates (ANN).

Forward hooks exist only inside a `with ActivityProbe(model):` block, so probes cost nothing when off.
Definitions (paper, section "Estimation of Energy Consumption"), averaged over every sample seen while probing:
- SNN r: mean over samples b and LIF neurons i of s_i^(b) ∈ {0, 1}, where s_i^(b) = 1 iff neuron i fired at
  least once during the decision (T_snn steps). r_step: the per-timestep rate mean_{b,i,t} s_i^(b)[t].
- SNN r_mem: mean over samples and N-LIF neurons of 1(Σ_t |V_i(t)| > 0).
- ANN r_in: fraction of MLP inputs (after normalization) > 0; r_out: fraction of hidden activations > 0.
"""

import torch
import torch.nn as nn
from rsl_rl.models import MLPModel

from grasp_gym.modules.network import SpikingNetwork


class ActivityProbe:
    """Context manager that records activity rates of an MLPModel / SpikingModel's forward passes."""

    def __init__(self, model: nn.Module) -> None:
        """Pick the SNN or ANN probe from the model's network (model.mlp)."""
        net = getattr(model, "mlp", model)
        self.is_snn = isinstance(net, SpikingNetwork)
        if not self.is_snn:
            linears = [m for m in net if isinstance(m, nn.Linear)]
            if len(linears) != 2 or isinstance(net[1], nn.Linear):
                raise ValueError("ANN probes need an MLP with exactly one hidden layer (hidden_dims=[N1]).")
        self.net = net
        self._handles = []
        self._counts: dict[str, torch.Tensor] = {}

    def __enter__(self) -> "ActivityProbe":
        """Register the hooks."""
        self._counts = {}
        if self.is_snn:
            self._handles.append(self.net.register_forward_hook(self._snn_hook))
        else:
            self._handles.append(self.net.register_forward_pre_hook(self._ann_input_hook))
            # net[1] is the hidden activation module (rsl-rl's MLP: Linear, act, Linear)
            self._handles.append(self.net[1].register_forward_hook(self._ann_hidden_hook))
        return self

    def __exit__(self, *exc) -> None:
        """Remove the hooks."""
        for handle in self._handles:
            handle.remove()
        self._handles = []

    def _add(self, key: str, active: torch.Tensor) -> None:
        """Accumulate active / total counts on the device (no host sync in the hook)."""
        hits, total = self._counts.get(key, (0, 0))
        self._counts[key] = (hits + active.sum(), total + active.numel())

    def _snn_hook(self, module: SpikingNetwork, args: tuple, output: torch.Tensor) -> None:
        """Re-simulate the decision with recording (the fast/compiled path keeps no traces)."""
        with torch.no_grad():
            spikes, membranes = module.trace(args[0])
        self._add("r", spikes.amax(0) > 0)
        self._add("r_step", spikes > 0)
        self._add("r_mem", membranes.abs().sum(0) > 0)

    def _ann_input_hook(self, module: nn.Module, args: tuple) -> None:
        """Count MLP inputs > 0."""
        self._add("r_in", args[0].detach() > 0)

    def _ann_hidden_hook(self, module: nn.Module, args: tuple, output: torch.Tensor) -> None:
        """Count hidden activations > 0."""
        self._add("r_out", output.detach() > 0)

    def rates(self) -> dict[str, float]:
        """Rates over everything seen so far: {'r', 'r_step', 'r_mem'} (SNN) or {'r_in', 'r_out'} (ANN)."""
        return {key: float(hits) / total for key, (hits, total) in self._counts.items()}


def measure_activity(model: MLPModel, obs) -> dict[str, float]:
    """Activity rates of one deterministic, gradient-free forward pass of model on the observation TensorDict obs."""
    with torch.no_grad(), ActivityProbe(model) as probe:
        model(obs)
    return probe.rates()
