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
"""

from __future__ import annotations

import contextlib
import io

import torch

SNNTORCH_DT = 1e-4  # s: the step snnTorch's NIR import assumes for every LIF


class SnnTorchPolicy:
    """obs TensorDict -> actions, computed by snnTorch from a NIR file (states reset at every decision)."""

    def __init__(self, path: str, obs_groups=("policy",), device: str | torch.device = "cpu") -> None:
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
        with contextlib.redirect_stdout(io.StringIO()):  # snnTorch prints a warning per rescaled layer
            self.net = import_from_nir(graph).to(device)
        self._reset = snntorch.utils.reset
        self.steps, self.mean = int(meta["T_snn"]), meta["readout"] == "mean"
        self.scale = float(readout.r[0]) * SNNTORCH_DT / float(readout.tau[0])  # lam * R
        self.obs_groups, self.device = list(obs_groups), torch.device(device)
        self.is_recurrent = False

    @torch.no_grad()
    def __call__(self, obs) -> torch.Tensor:
        """Actions for a batch of observations (the concatenated groups, raw: the graph normalizes them)."""
        x = torch.cat([obs[g] for g in self.obs_groups], dim=-1).to(self.device, torch.float32)
        self._reset(self.net)  # every membrane back to 0: the policy keeps no state between decisions
        total, last = torch.zeros(()), None
        for _ in range(self.steps):
            self.net(x)
            last = self.net.li.mem * self.scale
            total = total + last
        return total / self.steps if self.mean else last
