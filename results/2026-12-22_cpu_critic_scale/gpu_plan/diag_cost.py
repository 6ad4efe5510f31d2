"""What one diagnostics measurement costs against a training iteration (issue 50 asks for at most 2 %), on the card
alone: franka_grasp_snn at its default 8192 worlds, its GraphedPPO update timed with the measurement off and on
(alternating, the same stored rollout every time), and a whole iteration (rollout + update) with it off.

    python3 diag_cost.py [--repeats 10] [--iterations 8] [--device cuda:0] [--num_envs N]
"""

import argparse
import json
import statistics
import time

import torch

import grasp_gym.envs  # noqa: F401  (registers the tasks)
from grasp_gym.lab.bench_env import sync
from grasp_gym.registry import task_registry
from grasp_gym.seeding import set_seed

p = argparse.ArgumentParser()
p.add_argument("--repeats", type=int, default=10)
p.add_argument("--iterations", type=int, default=8)
p.add_argument("--device", default="cuda:0")
p.add_argument("--num_envs", type=int, default=None)
args = p.parse_args()

env_cfg, train_cfg = task_registry.get_cfgs("franka_grasp_snn")
if args.num_envs:
    env_cfg.env.num_envs = args.num_envs
set_seed(1)
env = task_registry.make_env("franka_grasp_snn", env_cfg, args.device)
runner = task_registry.make_runner(env, train_cfg, None, args.device, task="franka_grasp_snn")
alg = runner.alg
alg.diagnostics_interval = 0
runner.learn(num_learning_iterations=3)  # compile, record the graphs, leave one rollout in the storage
times = {0: [], 1: []}
for _ in range(args.repeats):
    for interval in (0, 1):
        alg.diagnostics_interval = interval
        sync(args.device)
        start = time.perf_counter()
        alg.update()
        sync(args.device)
        times[interval].append(time.perf_counter() - start)
        alg.take_diagnostics()
alg.diagnostics_interval = 0
sync(args.device)
start = time.perf_counter()
runner.learn(num_learning_iterations=args.iterations)
sync(args.device)
iteration_s = (time.perf_counter() - start) / args.iterations
off, on = statistics.median(times[0]), statistics.median(times[1])
out = {
    "card": torch.cuda.get_device_name() if args.device.startswith("cuda") else "cpu",
    "num_envs": env.num_envs,
    "update_s_off": off,
    "update_s_on": on,
    "iteration_s": iteration_s,
    "cost_share_each_iteration": (on - off) / iteration_s,
    "cost_share_every_5": (on - off) / iteration_s / 5,
}
print(json.dumps(out, indent=1))
