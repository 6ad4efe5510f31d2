"""How far a pick policy's misses are from their goals (one episode per env, real simulator, env and policy as
grasp_gym/cli/play.py builds them, from the task's own start): per episode the goal's height, the closest the held
cube came to it and where it ends (distance, and cube - goal). Takes play.py's flags. Writes OUT/pick_misses.json.
A probe kept with its page, not a tool.
"""

import json
import os
import statistics
import sys

import torch

# the env and the policy as play.py builds them, with the loader of the LCC page's failure probe
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "2026-12-25_cpu_lcc_resolution"))
from failures import env_and_policy  # noqa: E402

HEIGHT_BINS = [(0.05, 0.12), (0.12, 0.19), (0.19, 0.26), (0.26, 0.30)]  # m: the goal's height above the table top


def play_one_episode(env, policy) -> dict:
    """Per env: the goal height above the table, the least goal distance while grasped, the final distance, the
    share of decisions grasped, and pick success as the env records it."""
    n, steps = env.num_envs, int(env.max_episode_length) - 1
    with torch.inference_mode():
        obs = env.reset()
        goal_height = (env.goal_pos[:, 2] - env.table_top).cpu()
        alive = torch.ones(n, dtype=torch.bool, device=env.device)
        least = torch.full((n,), float("inf"), device=env.device)
        final = torch.zeros(n, device=env.device)
        final_offset = torch.zeros(n, 3, device=env.device)  # cube - goal at the last decision alive
        grasped = torch.zeros(n, device=env.device)
        picked = torch.zeros(n, dtype=torch.bool, device=env.device)
        for _ in range(steps):
            obs, _, dones, _ = env.step(policy(obs))
            alive &= ~dones.bool()  # an env that ended was reset: what it shows now is its next episode
            d = env.goal_distance()
            held = env.geo.grasped & alive
            least = torch.where(held, torch.minimum(least, d), least)
            final = torch.where(alive, d, final)
            final_offset = torch.where(alive[:, None], env.geo.cube_pos - env.goal_pos, final_offset)
            grasped += held.float()
            picked |= env.pick_success & alive
    return {
        "goal_height": goal_height.tolist(),
        "least_held_distance": least.cpu().tolist(),
        "final_distance": final.cpu().tolist(),
        "final_cube_minus_goal": final_offset.cpu().tolist(),
        "grasped_share": (grasped / steps).cpu().tolist(),
        "picked": picked.cpu().tolist(),
    }


def summary(episodes: dict, tolerance: float) -> dict:
    """Pick rate per goal-height bin and the misses' least distances (medians, and the share within 2 x tol)."""
    rows = list(zip(*(episodes[k] for k in ("goal_height", "least_held_distance", "final_distance", "picked"))))
    by_height = {}
    for low, high in HEIGHT_BINS:
        inside = [r for r in rows if low <= r[0] < high or (high == HEIGHT_BINS[-1][1] and r[0] == high)]
        by_height[f"{100 * low:.0f}-{100 * high:.0f} cm"] = {
            "episodes": len(inside),
            "picked": sum(r[3] for r in inside),
        }
    misses = [r for r in rows if not r[3]]
    least = [r[1] for r in misses if r[1] != float("inf")]
    return {
        "episodes": len(rows),
        "picked": sum(r[3] for r in rows),
        "by_goal_height": by_height,
        "misses": len(misses),
        "misses_never_held": len(misses) - len(least),
        "misses_median_least_distance_m": statistics.median(least) if least else None,
        "misses_median_final_distance_m": statistics.median(r[2] for r in misses) if misses else None,
        "misses_within_2x_tolerance": sum(d < 2 * tolerance for d in least),
    }


def main() -> None:
    """Play one episode per world and print and write where the misses are."""
    args, env, policy, path = env_and_policy(sys.argv[1:])
    episodes = play_one_episode(env, policy)
    result = summary(episodes, env.cfg.success.goal_tolerance)
    print(json.dumps(result, indent=1))
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "pick_misses.json"), "w") as f:
        json.dump({"checkpoint": os.path.basename(path), "summary": result, "episodes": episodes}, f, indent=1)


if __name__ == "__main__":
    main()
