"""Which action dims keep a pick policy's arm from resting at the goal: play.py's evaluation (the same fixed
episodes, the policy's mean actions) with chosen dims of the action forced to 0 while the held cube is at its goal
(grasp flag set, within success.goal_tolerance). Takes play.py's flags plus --dims (0-2: the hand's position deltas,
3-5: its rotation deltas; "" = the policy as it is) and writes OUT/dims_off_<dims>.json. A probe kept with its
page, not a tool.
"""

import json
import os
import sys

import torch

# the env and the policy as play.py builds them, with the loader of the LCC page's failure probe
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "2026-12-25_cpu_lcc_resolution"))
from failures import env_and_policy  # noqa: E402

from grasp_gym.eval.evaluation import evaluate_policy, format_table  # noqa: E402


def main() -> None:
    """Evaluate the policy with --dims zeroed while the held cube is at its goal; print and write the result."""
    argv = sys.argv[1:]
    dims_text = ""
    if "--dims" in argv:
        i = argv.index("--dims")
        dims_text = argv[i + 1]
        del argv[i : i + 2]
    dims = [int(d) for d in dims_text.split(",") if d]
    args, env, policy, path = env_and_policy(argv)

    def held_policy(obs):
        actions = policy(obs)
        if dims:
            at_goal = env.geo.grasped & (env.goal_distance() < env.cfg.success.goal_tolerance)
            actions = actions.clone()
            actions[:, dims] = torch.where(at_goal[:, None], 0.0, actions[:, dims])
        return actions

    with torch.inference_mode():
        result = evaluate_policy(env, held_policy, args.episodes, progress=False)
    result["checkpoint"] = os.path.basename(path)
    result["zeroed_dims_at_goal"] = dims
    print(format_table(result))
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, f"dims_off_{dims_text.replace(',', '') or 'none'}.json"), "w") as f:
        json.dump(result, f, indent=1)


if __name__ == "__main__":
    main()
