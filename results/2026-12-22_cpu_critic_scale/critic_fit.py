"""How fast a fresh critic fits the grasp task's real returns under PPO's optimizer: the spiking critic, the spiking
critic with value normalization, and the ReLU critic of the ANN baseline.

1. Roll the committed SNN + CRL policy (pretrained/franka_grasp_snn_seed3, 99.8 % grasp) deterministically on the
   CPU: 64 worlds x 500 decisions of franka_grasp_snn, the critic's observations and rewards kept.
2. Targets: the discounted return (gamma 0.99) to the episode's end, where the checkpoint's own critic bootstraps
   the time-out (as PPO does), for every decision.
3. Fit each fresh critic as one PPO update does, again and again: Adam at 1e-3, 5 epochs x 4 mini-batches of the
   data per "iteration", gradients clipped at norm 1; after each iteration record the mean prediction, the share
   of the targets' variance the critic explains with its bias (1 - MSE / Var) and without it (explained variance).

    python results/2026-12-22_cpu_critic_scale/critic_fit.py results/2026-12-22_cpu_critic_scale/summary.json \
        --iterations 60   # as run (every 2nd decision: 16 000 targets)
"""

import argparse
import json
import os
import time

import torch
import torch.nn as nn
from tensordict import TensorDict

import grasp_gym.envs  # noqa: F401  (registers the tasks)
from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.registry import task_registry
from grasp_gym.seeding import set_seed

TASK = "franka_grasp_snn"
CHECKPOINT = os.path.join(GRASP_GYM_ROOT_DIR, "pretrained", "franka_grasp_snn_seed3", "model_299.pt")


def rollout(num_envs: int, steps: int) -> tuple[torch.Tensor, torch.Tensor]:
    """Critic observations [N, D] and their bootstrapped discounted returns [N, 1] of one deterministic rollout."""
    env_cfg, train_cfg = task_registry.get_cfgs(TASK)
    env_cfg.env.num_envs = num_envs
    env = task_registry.make_env(TASK, env_cfg, "cpu")
    runner = task_registry.make_runner(env, train_cfg, None, "cpu")
    runner.load(CHECKPOINT)
    policy, critic = runner.get_inference_policy(device="cpu"), runner.alg.critic
    obs = env.get_observations()
    keep, rewards, dones, time_outs, values = [], [], [], [], []
    with torch.inference_mode():
        for _ in range(steps):
            keep.append(obs["critic"].clone())
            values.append(critic(obs).squeeze(-1))
            obs, rew, done, extras = env.step(policy(obs))
            rewards.append(rew.clone())
            dones.append(done.clone().bool())
            time_outs.append(extras["time_outs"].clone().bool())
        last_value = critic(obs).squeeze(-1)
    # backwards: a time-out adds gamma V(s_t) as rsl-rl's PPO does (the reset hides the state it stopped in), a
    # termination ends the sum, the rollout's end bootstraps with the value of the state reached
    gamma, ret, returns = 0.99, last_value, []
    for t in reversed(range(steps)):
        ret = rewards[t] + gamma * torch.where(dones[t], values[t] * time_outs[t], ret)
        returns.append(ret)
    returns.reverse()
    return torch.cat(keep), torch.cat(returns).unsqueeze(-1)


def make_critic(kind: str, obs_dim: int, data: torch.Tensor) -> nn.Module:
    """A fresh critic of the task's config: spiking (with or without value normalization) or the ReLU MLP."""
    from rsl_rl.models import MLPModel

    from grasp_gym.modules.spiking import SpikingModel

    td = TensorDict({"critic": data[:8]}, batch_size=[8])
    groups = {"critic": ["critic"]}
    if kind == "ann":
        model = MLPModel(td, groups, "critic", 1, hidden_dims=[256], activation="relu", obs_normalization=True)
    else:
        model = SpikingModel(
            td,
            groups,
            "critic",
            1,
            hidden_dims=[256],
            obs_normalization=True,
            compile=False,
            value_normalization=kind == "snn_vn",
        )
    model.update_normalization(TensorDict({"critic": data}, batch_size=[data.shape[0]]))  # a settled normalizer
    return model


def fit(kind: str, obs: torch.Tensor, returns: torch.Tensor, iterations: int, seed: int) -> list[dict]:
    """PPO-style updates of a fresh critic on (obs, returns); one record per iteration."""
    torch.manual_seed(seed)
    critic = make_critic(kind, obs.shape[1], obs)
    if kind == "snn_vn":
        critic.update_value_normalization(returns)  # GraphedPPO does this before every update
    opt = torch.optim.Adam(critic.parameters(), lr=1e-3)
    n = obs.shape[0]
    var = returns.var()
    records = []
    for it in range(iterations):
        perm = torch.randperm(n)
        for _ in range(5):
            for part in perm.chunk(4):
                batch = TensorDict({"critic": obs[part]}, batch_size=[len(part)])
                loss = (critic(batch) - returns[part]).pow(2).mean()
                opt.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(critic.parameters(), 1.0)
                opt.step()
        with torch.no_grad():
            pred = critic(TensorDict({"critic": obs}, batch_size=[n]))
            err = returns - pred
            records.append(
                {
                    "iteration": it,
                    "mean_prediction": float(pred.mean()),
                    "explained_with_bias": float(1 - err.pow(2).mean() / var),
                    "explained_variance": float(1 - err.var() / var),
                }
            )
    return records


def main() -> None:
    """Roll out, fit the three critics, write the records."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out")
    p.add_argument("--iterations", type=int, default=100)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--num_envs", type=int, default=64)
    p.add_argument("--steps", type=int, default=500)
    p.add_argument("--every", type=int, default=2, help="keep every k-th decision of each world (2: 16 000 of 32 000)")
    args = p.parse_args()
    set_seed(args.seed)
    t0 = time.time()
    obs, returns = rollout(args.num_envs, args.steps)
    obs, returns = obs[:: args.every], returns[:: args.every]
    print(
        f"rollout: {obs.shape[0]} decisions, return mean {returns.mean():.1f} std {returns.std():.1f} "
        f"({time.time() - t0:.0f} s)",
        flush=True,
    )
    out = {
        "checkpoint": os.path.relpath(CHECKPOINT, GRASP_GYM_ROOT_DIR),
        "decisions": obs.shape[0],
        "return_mean": float(returns.mean()),
        "return_std": float(returns.std()),
        "fits": {},
    }
    for kind in ("snn", "snn_vn", "ann"):
        t0 = time.time()
        out["fits"][kind] = fit(kind, obs, returns, args.iterations, args.seed)
        last = out["fits"][kind][-1]
        print(
            f"{kind}: after {args.iterations} iterations mean {last['mean_prediction']:.1f}, explained with bias "
            f"{last['explained_with_bias']:.3f}, explained variance {last['explained_variance']:.3f} "
            f"({time.time() - t0:.0f} s)",
            flush=True,
        )
    with open(args.out, "w") as f:
        json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
