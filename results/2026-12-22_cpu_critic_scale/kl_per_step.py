"""Does a spiking actor's KL follow the step size as a smooth network's does? rsl-rl's adaptive schedule sets the
learning rate from the KL of each mini-batch step, so a KL that does not shrink with the step (spikes flipping at a
threshold) would pin a spiking actor's rate low. On the CPU, 64 worlds, seed 1: after k training iterations one more
rollout; (a) KL(rollout policy || policy) before any step (0 if nothing but the step moves the policy: rsl-rl 5's
observation normalizers learn after the update's epochs, not during the rollout), (b) the same with the normalizers
frozen over the rollout (a check), (c) KL after one Adam step of PPO's surrogate (unclipped) on the whole rollout at
lr 1e-5, 1e-4 and 1e-3, from the rollout's policy.

    python results/2026-12-22_cpu_critic_scale/kl_per_step.py franka_grasp_snn 30   # one JSON line
"""

import copy
import json
import sys

import torch

import grasp_gym.envs  # noqa: F401  (registers the tasks)
from grasp_gym.algorithms.diagnostics import network_output
from grasp_gym.registry import task_registry
from grasp_gym.seeding import set_seed


def kl_from_rollout(alg) -> float:
    """Mean KL(rollout policy || current policy) over the stored rollout."""
    obs = alg.storage.observations.flatten(0, 1)
    old = tuple(p.flatten(0, 1) for p in alg.storage.distribution_params)
    with torch.no_grad():
        alg.actor.distribution.update(network_output(alg.actor, alg.actor.get_latent(obs)))
        return float(alg.actor.get_kl_divergence(old, alg.actor.output_distribution_params).mean())


def rollout(runner, obs, freeze: bool):
    """One rollout into the storage as OnPolicyRunner.learn collects it; the normalizers frozen if asked."""
    alg = runner.alg
    for model in (alg.actor, alg.critic):
        model.obs_normalizer.train(not freeze)
    with torch.inference_mode():
        for _ in range(runner.cfg["num_steps_per_env"]):
            obs, rewards, dones, extras = runner.env.step(alg.act(obs))
            alg.process_env_step(obs, rewards, dones, extras)
        alg.compute_returns(obs)
    for model in (alg.actor, alg.critic):
        model.obs_normalizer.train(True)
    return obs


def main(task: str, k: int) -> dict:
    """The three measurements after k iterations of task."""
    torch.set_num_threads(1)
    env_cfg, train_cfg = task_registry.get_cfgs(task)
    env_cfg.env.num_envs = 64
    train_cfg.seed = set_seed(1)
    env = task_registry.make_env(task, env_cfg, "cpu")
    runner = task_registry.make_runner(env, train_cfg, None, "cpu", task=task)
    runner.learn(num_learning_iterations=k)
    alg = runner.alg
    obs = rollout(runner, env.get_observations(), freeze=False)
    out = {"task": task, "k": k, "lr_now": float(alg.lr_tensor), "kl_drift": kl_from_rollout(alg)}
    alg.storage.clear()
    rollout(runner, obs, freeze=True)
    out["kl_frozen"] = kl_from_rollout(alg)
    start = copy.deepcopy(alg.actor.state_dict())
    batch = alg.storage.observations.flatten(0, 1)
    actions = alg.storage.actions.flatten(0, 1)
    old_log_prob = alg.storage.actions_log_prob.flatten(0, 1).squeeze(-1)
    adv = alg.storage.advantages.flatten(0, 1).squeeze(-1)
    adv = (adv - adv.mean()) / (adv.std() + 1e-8)
    for lr in (1e-5, 1e-4, 1e-3):
        alg.actor.load_state_dict(start)
        optimizer = torch.optim.Adam(alg.actor.parameters(), lr=lr)
        alg.actor(batch, stochastic_output=True)
        ratio = torch.exp(alg.actor.get_output_log_prob(actions).reshape(-1) - old_log_prob)
        loss = -(ratio * adv).mean()
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        out[f"kl_step_{lr:.0e}"] = kl_from_rollout(alg)
    return out


if __name__ == "__main__":
    print(json.dumps(main(sys.argv[1], int(sys.argv[2]))))
