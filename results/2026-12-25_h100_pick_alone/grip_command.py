"""The gripper command while both pads touch the cube (one episode per env, real simulator, env and policy as
grasp_gym/cli/play.py builds them, from the task's own start): per episode the median gripper action over the
decisions with both pads on the cube (-1 closes fully), how far the grip rose along the cube in the 20 decisions
after the pads first both touched (a slip) and the cube's rise then, the longest grasp streak and whether the grasp
succeeded; over all decisions with both pads on the cube, the share the grasp flag does not count, and the opening
and the cube's rise there.
Takes play.py's flags. Writes OUT/grip_command.json. A probe kept with its page, not a tool.
"""

import json
import os
import statistics
import sys

import torch

# the env, the policy and the per-decision records of the LCC page's failure probe
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "2026-12-25_cpu_lcc_resolution"))
from failures import env_and_policy, record  # noqa: E402

AFTER = 20  # decisions after the first touch of both pads


def per_episode(rec: dict, hold_steps: int) -> list:
    """Per env: the median gripper action over its decisions with both pads touching, their count, the grip's rise
    relative to the cube centre and the cube's rise over AFTER decisions from the first touch, the longest grasp
    streak and whether it reached hold_steps."""
    both = (rec["left"] > 0.5) & (rec["right"] > 0.5)
    rows = []
    for i in range(both.shape[1]):
        touching = rec["agrip"][both[:, i], i]
        streak = int(torch.nan_to_num(rec["streak"][:, i], nan=0).max())
        first = int(both[:, i].float().argmax()) if touching.numel() else None
        later = None if first is None else min(first + AFTER, both.shape[0] - 1)
        slip = None if first is None else float(rec["height"][later, i] - rec["height"][first, i])
        rise = None if first is None else float(rec["rise"][later, i] - rec["rise"][first, i])
        rows.append(
            {
                "decisions_touching": int(touching.numel()),
                "median_agrip_touching": float(touching.median()) if touching.numel() else None,
                "grip_rise_along_cube": slip,
                "cube_rise": rise,
                "max_streak": streak,
                "grasp_success": streak >= hold_steps,
            }
        )
    return rows


def touching_not_grasped(rec: dict) -> dict:
    """Over all decisions with both pads on the cube: the share the grasp flag does not count, and at those the
    finger opening (m, median), the share with the cube more than 2 cm above its rest and its rise (m, median)."""
    both = (rec["left"] > 0.5) & (rec["right"] > 0.5)
    missed = both & (rec["grasped"] < 0.5)
    if not missed.any():
        return {"touching_decisions": int(both.sum()), "touching_not_grasped_share": 0.0 if both.any() else None}
    return {
        "touching_decisions": int(both.sum()),
        "touching_not_grasped_share": float(missed.sum() / both.sum()),
        "opening_there_median": float(rec["opening"][missed].median()),
        "risen_2cm_there_share": float((rec["rise"][missed] > 0.02).float().mean()),
        "rise_there_median": float(rec["rise"][missed].median()),
    }


def summary(rows: list) -> dict:
    """Medians over the successful and the failed episodes that touched the cube."""
    out = {"episodes": len(rows), "grasp_successes": sum(r["grasp_success"] for r in rows)}
    for name, keep in (("successes", True), ("failures", False)):
        kept = [r for r in rows if r["grasp_success"] == keep and r["decisions_touching"]]
        out[f"{name}_touching"] = len(kept)
        for key in ("median_agrip_touching", "grip_rise_along_cube", "cube_rise"):
            values = [r[key] for r in kept if r[key] is not None and r[key] == r[key]]  # NaN: the episode had ended
            out[f"{name}_{key}"] = statistics.median(values) if values else None
    return out


def main() -> None:
    """Play one episode per world and print and write the gripper command while touching."""
    args, env, policy, path = env_and_policy(sys.argv[1:])
    rec, _, _ = record(env, policy)
    rows = per_episode(rec, env.cfg.success.hold_steps)
    result = {**summary(rows), **touching_not_grasped(rec)}
    print(json.dumps(result, indent=1))
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "grip_command.json"), "w") as f:
        json.dump({"checkpoint": os.path.basename(path), "summary": result, "episodes": rows}, f, indent=1)


if __name__ == "__main__":
    main()
