"""Inference timing of scripts/benchmark.py: the spiking network's forward and the ANN baseline's, synced."""

from __future__ import annotations

import statistics
import time

import torch
import torch.nn as nn
from rsl_rl.models import MLPModel
from rsl_rl.modules import MLP

from grasp_gym.modules.network import SpikingNetwork


def median_forward_ms(fn, x: torch.Tensor, repeats: int = 100, warmup: int = 20) -> float:
    """Median ms of fn(x) under torch.inference_mode (rsl-rl's rollout), synced, warm-up excluded."""
    is_cuda = x.device.type == "cuda"
    times = []
    with torch.inference_mode():
        for i in range(warmup + repeats):
            if is_cuda:
                torch.cuda.synchronize(x.device)
            start = time.perf_counter()
            fn(x)
            if is_cuda:
                torch.cuda.synchronize(x.device)
            if i >= warmup:
                times.append((time.perf_counter() - start) * 1e3)
    return statistics.median(times)


def benchmark_forward(
    model_or_kwargs: nn.Module | dict | None = None,
    batch: int = 8192,
    device: str | torch.device = "cuda",
    repeats: int = 100,
    warmup: int = 20,
) -> float:
    """Median ms per inference forward of the network (normalizer + SNN/MLP).

    model_or_kwargs: an MLPModel/SpikingModel, a SpikingNetwork, or a dict of input_dim, output_dim, hidden_dim
    (defaults N0=18, N2=7, N1=256) and SnnCfg settings (default T=8)."""
    if model_or_kwargs is None or isinstance(model_or_kwargs, dict):
        snn = {"timesteps": 8, **(model_or_kwargs or {})}
        dims = [snn.pop(name, default) for name, default in (("input_dim", 18), ("output_dim", 7), ("hidden_dim", 256))]
        model_or_kwargs = SpikingNetwork(*dims, snn=snn)
    model = model_or_kwargs.to(device)
    if isinstance(model, MLPModel):
        input_dim = model.obs_dim

        def fn(x: torch.Tensor) -> torch.Tensor:
            return model.mlp(model.obs_normalizer(x))

    else:
        input_dim, fn = model.input_dim, model
    return median_forward_ms(fn, torch.randn(batch, input_dim, device=device), repeats, warmup)


def ann_forward_ms(num_obs: int, num_actions: int, batch: int, device: str) -> float:
    """Median ms per forward of the ANN baseline (num_obs-256-num_actions ReLU MLP of rsl-rl)."""
    mlp = MLP(num_obs, num_actions, [256], "relu").to(device)
    return median_forward_ms(mlp, torch.randn(batch, num_obs, device=device), repeats=50, warmup=10)
