"""SpikingModel: the fully spiking actor / critic for rsl-rl-lib 5 (an MLPModel whose MLP is a LIF → N-LIF SNN).

Build it through rsl-rl's config dicts, e.g. ``{"class_name": "grasp_gym.modules.spiking:SpikingModel",
"hidden_dims": [256], "snn": {"timesteps": 8, ...}, ...}`` for both "actor" (with a distribution_cfg) and "critic";
``snn`` holds the network's settings (SnnCfg, snn_config.py) and goes to SpikingNetwork whole. It is the spiking
counterpart of the old rsl-rl ``ActorCritic``: rsl-rl 5 builds actor and critic as separate models, so "spiking
actor-critic" = one SpikingModel for each. See docs/spiking.md.
"""

from __future__ import annotations

import copy

import torch
import torch.nn as nn
from rsl_rl.models import MLPModel
from rsl_rl.modules import EmpiricalNormalization
from rsl_rl.modules.distribution import Distribution
from tensordict import TensorDict

from grasp_gym.modules.network import SpikingNetwork


class SpikingModel(MLPModel):
    """rsl-rl model with a spiking network in place of the MLP; normalization/distribution are MLPModel's."""

    def __init__(
        self,
        obs: TensorDict,
        obs_groups: dict[str, list[str]],
        obs_set: str,
        output_dim: int,
        hidden_dims: tuple[int, ...] | list[int] = (256,),
        activation: str = "elu",
        obs_normalization: bool = False,
        distribution_cfg: dict | None = None,
        snn: dict | None = None,
        value_normalization: bool = False,
    ) -> None:
        """MLPModel's normalizer and distribution, and a SpikingNetwork of hidden_dims[0] LIF neurons built from snn
        (SnnCfg's settings) in place of its MLP; `activation` only reaches the MLP that the network replaces.

        value_normalization (critics only): the network outputs the value in units of the running mean and std of
        the returns (GraphedPPO updates them before each update), so a readout of O(1) spikes x weights reaches
        returns of order 100 from the first update instead of after hundreds of Adam steps (docs/spiking.md)."""
        if len(hidden_dims) != 1:
            raise ValueError(
                f"SpikingModel has exactly one hidden (LIF) layer: hidden_dims must have one entry, got {hidden_dims}."
            )
        if value_normalization and distribution_cfg is not None:
            raise ValueError("value_normalization is for a critic: the actor's output is a distribution.")
        # MLPModel's MLP is replaced below: its random initialization is undone, so the network's initial weights
        # are drawn as if it had never been built (the runs of one seed keep their initial policy)
        with torch.random.fork_rng(devices=[]):
            super().__init__(
                obs, obs_groups, obs_set, output_dim, hidden_dims, activation, obs_normalization, distribution_cfg
            )
        net_output_dim = output_dim if self.distribution is None else self.distribution.input_dim
        self.value_normalizer = EmpiricalNormalization(net_output_dim) if value_normalization else None
        # Named `mlp` because rsl-rl's MLPModel.forward and init_mlp_weights address the network by that name
        self.mlp = SpikingNetwork(self._get_latent_dim(), net_output_dim, hidden_dims[0], snn)
        own_init = self.distribution is not None and (
            type(self.distribution).init_mlp_weights is not Distribution.init_mlp_weights
        )
        if own_init:
            self.distribution.init_mlp_weights(self.mlp)
            # The hook sets output biases as if they were the output; divide by the N-LIF gain so they still are
            with torch.no_grad():
                self.mlp.fc_out.bias /= self.mlp.readout_gain()

    def forward(self, obs: TensorDict, *args, **kwargs) -> torch.Tensor:
        """MLPModel's forward; with value normalization the network's output is mapped back to return units."""
        out = super().forward(obs, *args, **kwargs)
        return out if self.value_normalizer is None else self.value_normalizer.inverse(out)

    def update_value_normalization(self, returns: torch.Tensor) -> None:
        """Fold a batch of returns [N, 1] into the running statistics the value is expressed in (no-op if off)."""
        if self.value_normalizer is not None:
            self.value_normalizer.update(returns)

    def load_state_dict(self, state_dict, strict: bool = True, assign: bool = False):
        """nn.Module's, with value normalization as the saved critic had it (on or off): the units of its value
        are part of what its weights learned, and checkpoints from before it was the default have none."""
        saved = any(key.startswith("value_normalizer.") for key in state_dict)
        if self.distribution is None and saved != (self.value_normalizer is not None):
            out = self.mlp.fc_out
            self.value_normalizer = EmpiricalNormalization(out.out_features).to(out.weight.device) if saved else None
        return super().load_state_dict(state_dict, strict=strict, assign=assign)

    @property
    def snn(self) -> SpikingNetwork:
        """The spiking network (same object as self.mlp)."""
        return self.mlp

    def as_jit(self) -> nn.Module:
        """Return a TorchScript-able deterministic copy (normalizer → SNN with Heaviside spikes → mean)."""
        return _JitSpikingModel(self)

    def as_onnx(self, verbose: bool = False) -> nn.Module:
        """Return an ONNX-exportable deterministic copy with rsl-rl's dummy-input / name interface.

        rsl-rl-lib 5.5.1's runner calls ``as_onnx(verbose)``, 5.5.2's ``as_onnx()``: both forms work."""
        return _OnnxSpikingModel(self, verbose)


class _JitSpikingModel(nn.Module):
    """Exportable SpikingModel for TorchScript (input: concatenated raw observations)."""

    def __init__(self, model: SpikingModel) -> None:
        """Copy normalizer and SNN; the SNN copy uses exact Heaviside spikes."""
        super().__init__()
        self.obs_normalizer = copy.deepcopy(model.obs_normalizer)
        self.snn = model.mlp.export_copy()
        if model.distribution is not None:
            self.deterministic_output = model.distribution.as_deterministic_output_module()
        else:
            self.deterministic_output = nn.Identity()
        if model.value_normalizer is not None:
            self.deterministic_output = _ReturnUnits(model.value_normalizer)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Deterministic action (or value) for observations x [B, obs_dim]."""
        return self.deterministic_output(self.snn(self.obs_normalizer(x)))

    @torch.jit.export
    def reset(self) -> None:
        """No state between decisions: membranes restart from 0 at every call."""
        pass


class _ReturnUnits(nn.Module):
    """A value-normalized critic's output in return units: y * (std + eps) + mean (EmpiricalNormalization.inverse,
    which TorchScript cannot call)."""

    def __init__(self, normalizer: EmpiricalNormalization) -> None:
        super().__init__()
        self.register_buffer("scale", (normalizer._std + normalizer.eps).detach().clone())
        self.register_buffer("shift", normalizer._mean.detach().clone())

    def forward(self, y: torch.Tensor) -> torch.Tensor:
        return y * self.scale + self.shift


class _OnnxSpikingModel(_JitSpikingModel):
    """Exportable SpikingModel for torch.onnx.export as called by rsl-rl's runner."""

    is_recurrent: bool = False

    def __init__(self, model: SpikingModel, verbose: bool) -> None:
        """Copy the model and remember the input size for the dummy input."""
        super().__init__(model)
        self.verbose = verbose
        self.input_size = model.obs_dim

    def get_dummy_inputs(self) -> tuple[torch.Tensor]:
        """One zero observation for tracing."""
        return (torch.zeros(1, self.input_size),)

    @property
    def input_names(self) -> list[str]:
        """ONNX input names."""
        return ["obs"]

    @property
    def output_names(self) -> list[str]:
        """ONNX output names."""
        return ["actions"]
