"""The initial spiking networks of franka_grasp_snn, seeds 1-10, on the observations training feeds them at its start:
256 CPU worlds are driven for 100 decisions by seed 1's initial policy (the observation normalizers learning as in
a rollout), every tenth decision's observations are kept (2560 rows), and each seed's fresh actor and critic, with
those normalizers, are measured on them (algorithms/diagnostics.spiking_layer_stats). The weights are drawn as on
CUDA: the CPU generator right after set_seed(seed), before anything else draws from it.

    python results/2026-12-22_cpu_critic_scale/init_activity.py > init_activity.json
"""

import json

import torch

import grasp_gym.envs  # noqa: F401  (registers the tasks)
from grasp_gym.algorithms.diagnostics import spiking_layer_stats
from grasp_gym.registry import task_registry
from grasp_gym.seeding import set_seed

TASK = "franka_grasp_snn"


def fresh_runner(env, seed: int):
    """A runner of the task on env with the initial networks of seed."""
    _, train_cfg = task_registry.get_cfgs(TASK)
    set_seed(seed)
    return task_registry.make_runner(env, train_cfg, None, "cpu", task=TASK)


env_cfg, _ = task_registry.get_cfgs(TASK)
env_cfg.env.num_envs = 256
set_seed(0)
env = task_registry.make_env(TASK, env_cfg, "cpu")
env.reset()
driver = fresh_runner(env, 1)
obs, kept = env.get_observations(), []
with torch.no_grad():
    for t in range(100):
        obs, *_ = env.step(driver.alg.act(obs))
        driver.alg.storage.clear()
        if t % 10 == 9:
            kept.append(obs.clone())
kept = torch.cat(kept, 0)
normalizers = {
    "actor": driver.alg.actor.obs_normalizer.state_dict(),
    "critic": driver.alg.critic.obs_normalizer.state_dict(),
}
rows = {}
for seed in range(1, 11):
    runner = fresh_runner(env, seed)
    row = {}
    for name in ("actor", "critic"):
        model = getattr(runner.alg, name)
        model.obs_normalizer.load_state_dict(normalizers[name])
        model.eval()
        with torch.no_grad():
            stats = spiking_layer_stats(model.mlp, model.get_latent(kept))
        row.update({f"{name}/{k}": round(float(v), 4) for k, v in stats.items()})
    rows[seed] = row
print(json.dumps(rows, indent=1))
