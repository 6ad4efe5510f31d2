"""How much of a direct-input policy's grasping survives when it sees its inputs only as LCC does: each normalized
observation replaced by the centre of its latency-code bin (one spike time of T). A probe of the resolution
hypothesis for the LCC task's ~80 % ceiling, not a trained LCC policy (which could adapt to the bins).

    python results/2026-12-25_cpu_lcc_resolution/quantized_inputs.py CHECKPOINT [...] --episodes 128 --out FILE
"""

import argparse
import json

import torch
import torch.nn as nn

import grasp_gym.envs  # noqa: F401  (registers the tasks)
from grasp_gym.config.play_variant import evaluation_settings
from grasp_gym.eval.evaluation import evaluate_policy
from grasp_gym.modules.encoders import lcc_spike_times
from grasp_gym.registry import task_registry

TASK = "franka_grasp_snn"
# the actor's inputs: grip_pos 0-2, cube_pos 3-5, delta 6-8, yaw 9-10, tilt 11-12, fingers 13-14, grip_vel 15-17
DELTA = [6, 7, 8]
OTHERS = [i for i in range(18) if i not in DELTA]
# name -> (low, high, T, tanh scale or None, inputs left exact): min-max bins as the task's LCC, or tanh-companded
CODES = {
    "direct": None,
    "lcc_3std_T8": (-3.0, 3.0, 8, None, []),  # franka_grasp_snn_lcc's code
    "lcc_1.5std_T8": (-1.5, 1.5, 8, None, []),
    "lcc_1std_T8": (-1.0, 1.0, 8, None, []),  # bins as fine as tanh's at 0, everything beyond 1 std clipped
    "lcc_3std_T16": (-3.0, 3.0, 16, None, []),
    "tanh1_T8": (-1.0, 1.0, 8, 1.0, []),  # x̂ = (1 + tanh(x / 1)) / 2: bins 0.29 std wide at 0, nothing clipped
    "lcc_3std_T8_delta_exact": (-3.0, 3.0, 8, None, DELTA),  # which inputs' bins cost the grasps
    "lcc_3std_T8_only_delta": (-3.0, 3.0, 8, None, OTHERS),
}


class BinCentres(nn.Module):
    """The normalized observation as the decoder of its LCC spike time would see it: its bin's centre."""

    def __init__(self, low, high, timesteps, tanh_scale, exact):
        super().__init__()
        self.low, self.high, self.timesteps, self.tanh_scale, self.exact = low, high, timesteps, tanh_scale, exact

    def forward(self, x):
        squashed = x if self.tanh_scale is None else torch.tanh(x / self.tanh_scale)
        t = lcc_spike_times(squashed, torch.tensor(self.low), torch.tensor(self.high), self.timesteps).float()
        bins = self.timesteps - 1
        x_hat = torch.where(t >= bins, torch.zeros_like(t), 1.0 - (t + 0.5) / bins)  # t = T-1: x̂ = 0 (clipped)
        y = self.low + x_hat * (self.high - self.low)
        if self.tanh_scale is not None:
            y = self.tanh_scale * torch.atanh(y.clamp(-1 + 1e-6, 1 - 1e-6))
        y[:, self.exact] = x[:, self.exact]
        return y


def main():
    """Evaluate every checkpoint under every code; write the rows as JSON."""
    parser = argparse.ArgumentParser()
    parser.add_argument("checkpoints", nargs="+")
    parser.add_argument("--episodes", type=int, default=128)
    parser.add_argument("--out", required=True)
    parser.add_argument("--codes", nargs="+", default=list(CODES), choices=list(CODES))
    args = parser.parse_args()
    env_cfg, train_cfg = task_registry.get_cfgs(TASK, play=True)
    evaluation_settings(env_cfg)
    env_cfg.env.num_envs = min(args.episodes, 128)
    env = task_registry.make_env(TASK, env_cfg, "cpu")
    rows = []
    for checkpoint in args.checkpoints:
        for name in args.codes:
            code = CODES[name]
            runner = task_registry.make_runner(env, train_cfg, None, "cpu", task=TASK)
            runner.load(checkpoint, load_cfg={"actor": True}, map_location="cpu")
            actor = runner.alg.actor
            if code is not None:
                actor.obs_normalizer = nn.Sequential(actor.obs_normalizer, BinCentres(*code))
            policy = runner.get_inference_policy(device="cpu")
            torch.manual_seed(12345)  # the same episodes for every code
            result = evaluate_policy(env, policy, args.episodes, progress=False)
            row = {"checkpoint": checkpoint, "code": name, "grasp_rate": result["grasp_rate"]}
            row |= {"grasp_ci": result["grasp_ci"], "episodes": result["episodes"]}
            std = actor.obs_normalizer[0].std if code is not None else actor.obs_normalizer.std
            if code is not None and code[3] is None:
                row["bin_std"] = (code[1] - code[0]) / (code[2] - 1)  # the bin's width in stds of the input
            rows.append(row)
            print(f"{checkpoint} {name}: grasp {100 * row['grasp_rate']:.1f} % {row['grasp_ci']}", flush=True)
    stds = [float(s) for s in std.flatten()]  # the last checkpoint's normalizer: what one std is, per input
    with open(args.out, "w") as f:
        json.dump({"task": TASK, "episodes": args.episodes, "rows": rows, "last_obs_std": stds}, f, indent=1)


if __name__ == "__main__":
    main()
