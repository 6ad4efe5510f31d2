"""A policy's gripper command before the clip to +-1 (+1 fully open), over one episode of 32 CPU worlds from the
task's own start, and the actor's learned std per action. Run on the policies of this folder:

    python results/2026-12-22_h100_pre_grasp/gripper_command.py results/2026-12-22_h100_pre_grasp/pg6_300/*.pt
"""

import sys

import torch

from grasp_gym.cli import configs_for, parse_args
from grasp_gym.registry import task_registry
from grasp_gym.seeding import set_seed

TASK, GRIPPER = "franka_grasp_snn", 6  # the ee action's last entry


def main(path: str) -> None:
    """Print the std and the gripper command at four decisions of one episode for the checkpoint at path."""
    args = parse_args(argv=[f"--task={TASK}", "--headless", "--num_envs=32", "--sim_device=cpu", "--rl_device=cpu"])
    env_cfg, train_cfg = configs_for(args, play=True)
    set_seed(1)
    env = task_registry.make_env(TASK, env_cfg, "cpu", True)
    train_cfg.runner.resume = False
    runner = task_registry.make_runner(env, train_cfg, None, "cpu", task=TASK)
    runner.load(path, map_location="cpu")
    std = [p.detach() for name, p in runner.alg.actor.named_parameters() if "std" in name]
    print(f"{path}\n  actor std per action: {[round(v, 3) for v in std[0].tolist()] if std else 'none'}")
    policy = runner.get_inference_policy(device=env.device)
    obs = env.get_observations()
    with torch.inference_mode():
        for decision in range(201):
            action = policy(obs)
            if decision in (20, 50, 100, 200):
                g = action[:, GRIPPER]
                spread = f"min {g.min():+.2f}, max {g.max():+.2f}"
                print(f"  decision {decision}: gripper command mean {g.mean():+.2f} ({spread})")
            obs, *_ = env.step(action)


if __name__ == "__main__":
    for checkpoint in sys.argv[1:]:
        main(checkpoint)
