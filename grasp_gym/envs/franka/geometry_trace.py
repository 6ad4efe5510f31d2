"""Where a policy takes the gripper: the grasp geometry of one episode, decision by decision (play.py --geometry).

Success rates say *that* a policy fails; this says *where* it stops, e.g. hovering above the cube with the fingers
open (results/2026-12-14_cpu_hover/README.md). Every world is reset, the policy runs for one episode, and each
decision records the mean and std over the worlds still in that first episode of the quantities below (a world whose
episode ended early, e.g. because the cube fell, drops out: "alive" counts those left).
"""

import torch

# name -> (unit, what it is), all read from the env's GraspGeometry after each decision
GEOMETRY_FIELDS = {
    "d_mid": ("m", "distance of the fingertip midpoint from the cube centre"),
    "d_align": ("m", "horizontal distance of the grip site from the cube centre"),
    "height": ("m", "fingertip midpoint above the cube centre"),
    "opening": ("m", "finger opening"),
    "nu_z": ("", "|z of the gripper axis|: 1 = pointing straight down"),
    "eps_xy": ("", "|sin 2 yaw_rel|: 0 = fingers square to the cube faces"),
    "contact": ("", "fraction with either pad touching the cube"),
    "grasped": ("", "fraction grasped (both pads, squeezing, opening near the cube width)"),
    "cube_moved": ("m", "distance the cube moved since the episode began"),
}


def _fields(geo, cube_start: torch.Tensor) -> dict:
    return {
        "d_mid": geo.d_mid,
        "d_align": geo.d_align,
        "height": geo.z_mid - geo.z_cube,
        "opening": geo.opening,
        "nu_z": geo.nu_z,
        "eps_xy": geo.eps_xy,
        "contact": (geo.left_contact | geo.right_contact).float(),
        "grasped": geo.grasped.float(),
        "cube_moved": torch.linalg.norm(geo.cube_pos - cube_start, dim=-1),
    }


def trace_geometry(env, policy, num_decisions: int | None = None) -> dict:
    """Run policy (obs -> actions, deterministic) for num_decisions (default: one episode, up to the decision
    before the time-out resets every world) and return {"rows": [{"decision", "alive", "mean", "std"}], ...}."""
    if getattr(env, "geo", None) is None:
        raise ValueError(f"{type(env).__name__} has no grasp geometry (env.geo) to trace")
    last = int(env.max_episode_length) - 1
    steps = last if num_decisions is None else int(num_decisions)
    if not 1 <= steps <= last:
        raise ValueError(f"num_decisions must be in 1..{last} (one episode), got {num_decisions}")
    rows = []
    with torch.inference_mode():
        obs = env.reset()
        cube_start = env.geo.cube_pos.clone()
        alive = torch.ones(env.num_envs, dtype=torch.bool, device=env.device)
        for decision in range(1, steps + 1):
            obs, _, dones, _ = env.step(policy(obs))
            alive &= ~dones.bool()
            n = int(alive.sum())
            if n == 0:
                break
            row = {"decision": decision, "alive": n, "mean": {}, "std": {}}
            for name, value in _fields(env.geo, cube_start).items():
                v = value[alive].float()
                row["mean"][name] = float(v.mean())
                row["std"][name] = float(v.std()) if n > 1 else 0.0
            rows.append(row)
    return {
        "num_envs": int(env.num_envs),
        "dt": float(env.dt),
        "fields": {k: {"unit": u, "doc": d} for k, (u, d) in GEOMETRY_FIELDS.items()},
        "rows": rows,
    }


def format_trace(trace: dict, every: int = 50) -> str:
    """Markdown table of the mean of each field every `every` decisions and at the last one."""
    rows = trace["rows"]
    if not rows:
        return "(no decision traced)"
    names = list(GEOMETRY_FIELDS)
    picked = [r for r in rows if r["decision"] % every == 0]
    if picked[-1:] != rows[-1:]:
        picked.append(rows[-1])
    lines = ["| decision | alive | " + " | ".join(names) + " |", "|---" * (len(names) + 2) + "|"]
    for r in picked:
        lines.append(f"| {r['decision']} | {r['alive']} | " + " | ".join(f"{r['mean'][k]:.3f}" for k in names) + " |")
    return "\n".join(lines)
