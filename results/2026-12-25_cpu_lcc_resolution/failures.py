"""Classify the failing episodes of a grasp policy (one episode per env, real simulator, env and policy as
grasp_gym/cli/play.py builds them): where the gripper is, how open, contacts, grasp streaks, cube motion.
Takes play.py's flags and, as play.py does, plays from the task's own start. Writes OUT/failures.json.
A probe kept with its page, not a tool: the 2026-12-24 ANN seed-6 numbers came from the same code.
"""

import json
import os
import statistics
import sys

import torch

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from play import PLAY_PARAMETERS  # noqa: E402  (scripts/play.py's flags)

from grasp_gym import cli  # noqa: E402
from grasp_gym.cli import checkpoint_to_load  # noqa: E402
from grasp_gym.cli.play import play_configs  # noqa: E402
from grasp_gym.registry import task_registry  # noqa: E402
from grasp_gym.seeding import set_seed  # noqa: E402

LAST = 100  # the decisions an episode's end state is averaged over
END_STATE = ["d_mid", "d_align", "height", "opening", "cube_moved", "eps_xy", "nu_z", "agrip", "grip_to_start"]


def record(env, policy) -> tuple:
    """Step every world through one episode; returns the per-decision records [T, n] (NaN once a world's episode
    has ended) and the decision each episode ended at (T: the time-out)."""
    n, steps = env.num_envs, int(env.max_episode_length) - 1
    rec = {}
    with torch.inference_mode():
        obs = env.reset()
        cube0 = env.geo.cube_pos.clone()
        alive = torch.ones(n, dtype=torch.bool)
        ended_at = torch.full((n,), steps)
        for t in range(steps):
            actions = policy(obs)
            obs, _, dones, _ = env.step(actions)
            done = dones.bool().cpu()
            ended_at[alive & done] = t
            alive &= ~done
            g = env.geo
            values = {
                "d_mid": g.d_mid,
                "d_align": g.d_align,
                "height": g.z_mid - g.z_cube,
                "opening": g.opening,
                "left": g.left_contact.float(),
                "right": g.right_contact.float(),
                "grasped": g.grasped.float(),
                "cube_moved": torch.linalg.norm(g.cube_pos - cube0, dim=-1),
                "streak": env.grasp_streak.float(),
                "eps_xy": g.eps_xy,
                "nu_z": g.nu_z,
                "agrip": actions[:, 6].clamp(-1, 1),
                "rise": g.cube_pos[:, 2] - env.world_cube_rest_z(),
                "grip_to_start": torch.linalg.norm(g.grip_pos[:, :2] - cube0[:, :2], dim=-1),
            }
            for key, value in values.items():
                value = value.float().cpu().clone()
                value[~alive] = float("nan")
                rec.setdefault(key, torch.full((steps, n), float("nan")))[t] = value
    return rec, ended_at, steps


def classify(row: dict, width: float) -> str:
    """The failure's class from its end state (opening below width - 8 mm counts as closed)."""
    closed = row["opening"] < width - 0.008
    if row["terminated"]:
        return "cube knocked off the table (episode terminated)"
    if row["ever_grasped"]:
        return "grasped briefly, streak < hold_steps"
    if row["d_align"] > 0.02:
        return "beside the cube (d_align > 2 cm)" + (", fingers closed" if closed else ", fingers open")
    if row["height"] > 0.015:
        return "hovering above (pads > 1.5 cm over cube centre)" + (", closed" if closed else ", open")
    if closed:
        return "closed early / without the cube between pads"
    return "at the cube, open, no grasp"


def failure_rows(rec, ended_at, steps, success, width) -> list:
    """One row per failed episode: its end state, contacts, streak and class."""
    end = {k: torch.nanmean(rec[k][-LAST:], 0) for k in END_STATE}
    max_streak = torch.nan_to_num(rec["streak"], nan=0).max(0).values
    rows = []
    for i in torch.nonzero(~success).flatten().tolist():
        left, right = torch.nan_to_num(rec["left"][:, i]), torch.nan_to_num(rec["right"][:, i])
        row = {k: float(end[k][i]) for k in END_STATE}
        row |= {
            "env": i,
            "terminated": bool(ended_at[i] < steps),
            "ended_at": int(ended_at[i]),
            "max_streak": int(max_streak[i]),
            "ever_any_contact": bool(torch.maximum(left, right).max() > 0),
            "ever_both_contact": bool((left * right).max() > 0),
            "ever_grasped": bool(torch.nan_to_num(rec["grasped"][:, i]).max() > 0),
            "min_d_mid": float(torch.nan_to_num(rec["d_mid"][:, i], nan=9).min()),
            "last_contact": float(torch.nanmean(torch.maximum(rec["left"][-LAST:, i], rec["right"][-LAST:, i]))),
        }
        row["class"] = classify(row, width)
        rows.append(row)
    return rows


def env_and_policy(argv: list) -> tuple:
    """play.py's flags -> (args, env, inference policy, checkpoint path), built as play.py builds them."""
    args = cli.parse_args(PLAY_PARAMETERS, argv)
    env_cfg, train_cfg = play_configs(args)
    path = checkpoint_to_load(args, train_cfg)
    set_seed(train_cfg.seed)
    env = task_registry.make_env(args.task, env_cfg, args.sim_device, True)
    train_cfg.runner.resume = False
    runner = task_registry.make_runner(env, train_cfg, None, args.rl_device, task=args.task)
    runner.load(path, map_location=str(args.rl_device))
    return args, env, runner.get_inference_policy(device=env.device), path


def main() -> None:
    """Play one episode per world, classify the failures, print them and write OUT/failures.json."""
    args, env, policy, _ = env_and_policy(sys.argv[1:])
    rec, ended_at, steps = record(env, policy)
    # a success is a streak of hold_steps grasped decisions, as the env's grasp_success records it
    success = torch.nan_to_num(rec["streak"], nan=0).max(0).values >= env.cfg.success.hold_steps
    rows = failure_rows(rec, ended_at, steps, success, float(2 * env.cube_half))
    classes = {}
    for row in rows:
        classes[row["class"]] = classes.get(row["class"], 0) + 1
    n = env.num_envs
    print(f"episodes {n}, grasp successes {int(success.sum())} ({100 * float(success.float().mean()):.1f} %)")
    print("failure classes:", json.dumps(classes, indent=1))
    for row in rows:
        print(" | ".join(f"{k} {row[k]:.3f}" if isinstance(row[k], float) else f"{k} {row[k]}" for k in row))
    ok = success & (ended_at == steps)
    end = {k: float(torch.nanmean(torch.nanmean(rec[k][-LAST:], 0)[ok])) for k in ("d_align", "height", "opening")}
    print("successful episodes, last decisions:", {k: round(v, 3) for k, v in end.items()})
    beside = [r for r in rows if r["class"].startswith("beside")]
    if beside:
        keys = ("d_align", "cube_moved", "grip_to_start", "min_d_mid", "height", "opening")
        print("beside, medians:", {k: round(statistics.median(r[k] for r in beside), 3) for k in keys})
    document = {"episodes": n, "successes": int(success.sum()), "classes": classes, "failures": rows}
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "failures.json"), "w") as f:
        json.dump(document, f, indent=1)


if __name__ == "__main__":
    main()
