"""Grasp success on fixed held-out cube settings (docs/domain_randomization.md), and the share of the grasps that
survive a scripted lift (on a pick task: the policy's own lift and pick): the settings, and one checkpoint's row on one
setting's env."""

from __future__ import annotations

NOMINAL = {
    "domain_rand.enabled": True,
    "domain_rand.geom_friction": {},
    "domain_rand.body_mass": {},
    "domain_rand.box_size": {},
    "domain_rand.actuator_gain": {},
    "domain_rand.joint_damping": {},
    "domain_rand.action_delay": (0, 0),
    "noise.add_noise": False,
}
HALF_FRICTION = {"left_pad": (0.5, 0.5), "right_pad": (0.5, 0.5), "cube_geom": (0.5, 0.5)}
# the cube seen within +-5 mm, in every actor term made of its position (goal_delta: the pick tasks' goal - cube)
POSITION_NOISE = {
    "noise.add_noise": True,
    "noise.noise_scales.cube_pos": 0.005,
    "noise.noise_scales.delta": 0.005,
    "noise.noise_scales.goal_delta": 0.005,
}
SETTINGS = {
    "nominal": {},
    "edge_4cm": {"domain_rand.box_size": {"cube_geom": (0.04, 0.04)}},
    "edge_6cm": {"domain_rand.box_size": {"cube_geom": (0.06, 0.06)}},
    "mass_0.05kg": {"domain_rand.body_mass": {"cube": (0.05, 0.05)}},
    "mass_0.5kg": {"domain_rand.body_mass": {"cube": (0.5, 0.5)}},
    "friction_half": {"domain_rand.geom_friction": HALF_FRICTION},
    "noise_5mm": POSITION_NOISE,
    "all_at_once": {
        "domain_rand.box_size": {"cube_geom": (0.04, 0.04)},
        "domain_rand.body_mass": {"cube": (0.5, 0.5)},
        "domain_rand.geom_friction": HALF_FRICTION,
        **POSITION_NOISE,
    },
}
LIFT = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0]  # end-effector action: straight up, gripper closed


def setting_overrides(name: str, env_cfg) -> list:
    """The --set items of a held-out setting for env_cfg: the task's randomization replaced by the one fixed world,
    noise only on the observation terms the task has a noise scale for."""
    from grasp_gym.config import public_fields

    scales = public_fields(env_cfg.noise.noise_scales)
    items = {**NOMINAL, **SETTINGS[name]}
    kept = {k: v for k, v in items.items() if not k.startswith("noise.noise_scales.") or k.split(".")[-1] in scales}
    return [f"{k}={v!r}" for k, v in kept.items()]


def lift_after_grasp(env, policy):
    """The policy, except in worlds whose grasp has succeeded: there the scripted lift."""
    import torch

    lift = torch.tensor(LIFT, device=env.device)

    def act(obs):
        actions = policy(obs)
        return torch.where(env.grasp_success.unsqueeze(1), lift, actions)

    return act


def robustness_row(env, policy, checkpoint: str, setting: str, episodes: int) -> dict:
    """The row of checkpoint's policy on the env of setting: the grasps, their rate and Wilson interval, and the share
    of them that lifted the cube lift_height (None without a grasp). The lift is scripted after each grasp, except on
    a pick task (an env with pick_success), whose policy lifts the cube itself: there the row adds the pick rate and
    its interval, and the placed-and-static rate."""
    from grasp_gym.eval.evaluation import evaluate_policy

    picks = hasattr(env, "pick_success")
    result = evaluate_policy(env, policy if picks else lift_after_grasp(env, policy), episodes, progress=False)
    grasps = result["grasp_successes"]
    row = {"checkpoint": checkpoint, "setting": setting, "episodes": result["episodes"], "grasps": grasps}
    row |= {"grasp_rate": result["grasp_rate"], "grasp_ci": result["grasp_ci"]}
    row["lift_by"] = "policy" if picks else "scripted"
    row["lift_share"] = result["lift_successes"] / grasps if grasps else None
    if picks:
        row |= {"pick_rate": result["pick_rate"], "pick_ci": result["pick_ci"]}
        row["placed_static_rate"] = result["placed_static_rate"]
    return row
