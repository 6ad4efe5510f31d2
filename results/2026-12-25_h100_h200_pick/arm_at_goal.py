"""How fast a pick policy's arm moves while it holds the cube at the goal (one episode per world, real simulator,
env and policy as grasp_gym/cli/play.py builds them, from the task's own start): over every decision with the held
cube within success.goal_tolerance of the goal, the fastest arm joint's speed and which joint it is. Takes
play.py's flags. Writes OUT/arm_at_goal.json. A probe kept with its page, not a tool.
"""

import collections
import json
import os
import statistics
import sys

import torch

# the env and the policy as play.py builds them, with the loader of the LCC page's failure probe
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "2026-12-25_cpu_lcc_resolution"))
from failures import env_and_policy  # noqa: E402


def main() -> None:
    """Play one episode per world and print and write the arm's speeds at the goal."""
    args, env, policy, path = env_and_policy(sys.argv[1:])
    speeds, fastest = [], collections.Counter()
    with torch.inference_mode():
        obs = env.reset()
        alive = torch.ones(env.num_envs, dtype=torch.bool, device=env.device)
        for _ in range(int(env.max_episode_length) - 1):
            obs, _, dones, _ = env.step(policy(obs))
            alive &= ~dones.bool()  # an env that ended was reset: what it shows now is its next episode
            placed = (env.goal_distance() < env.cfg.success.goal_tolerance) & env.geo.grasped & alive
            joint_speed = env.sim.qvel[:, env.arm_vadr].abs()
            speeds += joint_speed.amax(dim=-1)[placed].tolist()
            fastest.update(f"joint{j + 1}" for j in joint_speed.argmax(dim=-1)[placed].tolist())
    deciles = statistics.quantiles(speeds, n=10)
    result = {
        "checkpoint": os.path.basename(path),
        "placed_decisions": len(speeds),
        "fastest_joint_speed_rad_s": {"10%": deciles[0], "50%": statistics.median(speeds), "90%": deciles[-1]},
        "share_at_rest": sum(s < env.cfg.success.static_joint_speed for s in speeds) / len(speeds),
        "fastest_joint_counts": dict(fastest.most_common()),
    }
    print(json.dumps(result, indent=1))
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "arm_at_goal.json"), "w") as f:
        json.dump(result, f, indent=1)


if __name__ == "__main__":
    main()
