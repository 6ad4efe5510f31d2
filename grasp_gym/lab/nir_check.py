"""Our exported NIR policy run by an outside library (snnTorch), and its int8-weight variant, against the policy
itself: the action differences on recorded observations, and the closed-loop success of all three on the same
episodes."""

from __future__ import annotations

import os
from functools import partial

import torch

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.eval.evaluation import evaluate_policy
from grasp_gym.eval.snntorch_policy import SNNTORCH_DT, SnnTorchPolicy
from grasp_gym.modules.nir_export import export_nir, lcc_input_frames
from grasp_gym.modules.quantize import quantized_copy

PRETRAINED_SNN = [  # the three pretrained SNN + CRL policies: what scripts/nir_closed_loop.py checks by default
    os.path.join(GRASP_GYM_ROOT_DIR, "pretrained", f"franka_grasp_snn_seed{k}", "model_299.pt") for k in (1, 2, 3)
]


def record_observations(env, policy, count: int) -> torch.Tensor:
    """At least `count` actor observations ("policy" group) visited by the policy on env, [count, N0]."""
    rows, total = [], 0
    with torch.inference_mode():
        obs = env.reset()
        while total < count:
            rows.append(obs["policy"].clone())
            total += rows[-1].shape[0]
            obs, _, _, _ = env.step(policy(obs))
    return torch.cat(rows)[:count]


def action_difference(model, outside, observations: torch.Tensor, batch: int = 1024) -> dict:
    """Largest and mean |a_ours - a_outside| over the observations (our model's deterministic actions)."""
    diffs = []
    with torch.no_grad():
        for start in range(0, observations.shape[0], batch):
            x = observations[start : start + batch]
            obs = {"policy": x}
            ours = model.mlp(model.obs_normalizer(x))  # the deterministic mean of the Gaussian actor
            diffs.append((ours - outside(obs)).abs())
    d = torch.cat(diffs)
    return {
        "observations": int(observations.shape[0]),
        "max_abs_action_diff": float(d.max()),
        "mean_abs_action_diff": float(d.mean()),
    }


def export_for_snntorch(model, out_dir: str) -> str:
    """The actor as a NIR file snnTorch can run as it is: LIF readout, dt = snnTorch's step."""
    path = os.path.join(out_dir, "policy_lif_snntorch_dt.nir")
    export_nir(model, path, dt=SNNTORCH_DT, readout_node="lif", verbose=False)
    return path


def closed_loop(env, runner, model, out_dir: str, observations: int, episodes: int, seed: int) -> dict:
    """Export, load with snnTorch, compare on `observations` recorded observations and on `episodes` episodes
    (the same ones for both policies: the torch RNG is seeded before each evaluation)."""
    path = export_for_snntorch(model, out_dir)
    frames = partial(lcc_input_frames, model) if model.mlp.use_lcc else None  # LCC: the host makes the spikes
    outside = SnnTorchPolicy(path, obs_groups=model.obs_groups, device=env.device, input_frames=frames)
    ours = runner.get_inference_policy(device=env.device)
    torch.manual_seed(seed)
    recorded = record_observations(env, ours, observations)
    int8, report = quantized_copy(model, bits=8)
    result = {
        "nir_file": path,
        **action_difference(model, outside, recorded),
        "int8_weights": report,
        "int8_max_abs_action_diff": action_difference(model, int8_as_outside(int8), recorded)["max_abs_action_diff"],
    }
    for name, policy in (("ours", ours), ("snntorch", outside), ("int8", int8)):
        torch.manual_seed(seed)
        run = evaluate_policy(env, policy, episodes, progress=False)
        result[name] = {k: run[k] for k in run if k.endswith(("_rate", "_ci", "_successes")) or k == "episodes"}
    for name in ("snntorch", "int8"):
        result[f"{name}_grasp_diff_points"] = 100.0 * (result[name]["grasp_rate"] - result["ours"]["grasp_rate"])
    return result


def int8_as_outside(int8_model):
    """The int8 copy called like an outside policy (a dict of raw actor observations -> actions)."""
    return lambda obs: int8_model.mlp(int8_model.obs_normalizer(obs["policy"]))
