"""A NIR policy run by snnTorch, a spiking-network library from outside this project: snnTorch's own importer
(snntorch.import_nir.import_from_nir) builds its network from our exported file, with snnTorch's neuron dynamics,
and this adapter runs it as the env's policy (optional extra: pip install -e .[snntorch]).

What the adapter has to know about snnTorch's import (snntorch 1.0):
- it has no LI node, so the file's readout must be the LIF that never spikes (export_nir(readout_node="lif"));
- it steps every LIF as mem <- beta * mem + I with beta = 1 - dt/tau for a fixed dt of 1e-4 s (SNNTORCH_DT), so the
  file must be exported with that dt (tau = dt/lam) for beta to be our 1 - lam; another dt is another
  discretization of the same continuous neuron;
- instead of scaling the input by r * dt / tau (= lam * R, our update v <- v + lam (R I - v)) it divides the
  threshold by it, so its membrane is ours divided by lam * R: the action is lam * R times the readout's membrane.

An encoder="lcc" file takes spike frames, not the observation: the adapter then needs input_frames (obs [B, N0] ->
frames [T_snn, B, N0], e.g. functools.partial(lcc_input_frames, model)) and feeds snnTorch frame t at step t.
"""

from __future__ import annotations

import contextlib
import io
from collections.abc import Callable

import torch

SNNTORCH_DT = 1e-4  # s: the step snnTorch's NIR import assumes for every LIF


class SnnTorchPolicy:
    """obs TensorDict -> actions, computed by snnTorch from a NIR file (states reset at every decision)."""

    def __init__(
        self,
        path: str,
        obs_groups=("policy",),
        device: str | torch.device = "cpu",
        input_frames: Callable[[torch.Tensor], torch.Tensor] | None = None,
    ) -> None:
        import nir
        import snntorch.utils
        from snntorch.import_nir import import_from_nir

        graph = nir.read(path)
        meta = graph.metadata
        if meta.get("readout_node") != "lif":
            raise ValueError(
                f"{path}: snnTorch's NIR import has no LI node; export the readout as a LIF "
                "(play.py --export nir --nir_readout lif)"
            )
        readout = graph.nodes["li"]
        dt_steps = float(meta["dt"])
        if abs(dt_steps - SNNTORCH_DT) > 1e-12:
            raise ValueError(
                f"{path} was exported with dt = {dt_steps:g} s; snnTorch steps its LIF at "
                f"{SNNTORCH_DT:g} s, so export with dt={SNNTORCH_DT:g} for the same neuron updates"
            )
        spike_input = meta.get("encoder") == "lcc"
        if spike_input != (input_frames is not None):
            raise ValueError(
                f"{path} takes LCC spike frames: pass input_frames (functools.partial(lcc_input_frames, model))"
                if spike_input
                else f"{path} takes the observation itself (encoder 'direct'): input_frames is for LCC files"
            )
        with contextlib.redirect_stdout(io.StringIO()):  # snnTorch prints a warning per rescaled layer
            self.net = import_from_nir(graph).to(device)
        self._reset = snntorch.utils.reset
        self.steps, self.mean = int(meta["T_snn"]), meta["readout"] == "mean"
        self.scale = float(readout.r[0]) * SNNTORCH_DT / float(readout.tau[0])  # lam * R
        self.obs_groups, self.device, self.input_frames = list(obs_groups), torch.device(device), input_frames
        self.is_recurrent = False

    @torch.no_grad()
    def __call__(self, obs) -> torch.Tensor:
        """Actions for a batch of observations (the concatenated groups, raw: the graph or input_frames normalizes)."""
        x = torch.cat([obs[g] for g in self.obs_groups], dim=-1).to(self.device, torch.float32)
        # Direct: the same input at every step; LCC: the host's spike frame t at step t
        frames = [x] * self.steps if self.input_frames is None else self.input_frames(x).to(self.device)
        self._reset(self.net)  # every membrane back to 0: the policy keeps no state between decisions
        total, last = torch.zeros(()), None
        for frame in frames:
            self.net(frame)
            last = self.net.li.mem * self.scale
            total = total + last
        return total / self.steps if self.mean else last
