"""Grasp success on fixed held-out cube settings, and the share of the grasps that survive a scripted lift.

    python scripts/robustness.py --task franka_grasp_snn_dr --checkpoints FILE [FILE ...] [--episodes 1000]

Each setting is one fixed world (docs/domain_randomization.md): the task's own randomization is replaced by it, the
other parameters stay the scene's. Once a world's grasp has held for success.hold_steps decisions, the policy is
replaced by a lift (gripper closed, hand straight up): the episode's lift flag then says whether the cube rose
success.lift_height with the grasp. Writes robustness.json under $GRASP_GYM_LOG_DIR/robustness/, or --out; an
existing result is replaced only with --force.
"""

import json
import os
import sys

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
POSITION_NOISE = {"noise.add_noise": True, "noise.noise_scales.cube_pos": 0.005, "noise.noise_scales.delta": 0.005}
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


def lift_after_grasp(env, policy):
    """The policy, except in worlds whose grasp has succeeded: there the scripted lift."""
    import torch

    lift = torch.tensor(LIFT, device=env.device)

    def act(obs):
        actions = policy(obs)
        return torch.where(env.grasp_success.unsqueeze(1), lift, actions)

    return act


def evaluate_settings(args) -> list:
    """One env per setting; every checkpoint evaluated on each. Returns one row per (checkpoint, setting)."""
    from grasp_gym import cli
    from grasp_gym.config import apply_overrides
    from grasp_gym.config.play_variant import evaluation_settings
    from grasp_gym.eval.evaluation import evaluate_policy
    from grasp_gym.registry import task_registry

    rows = []
    for name in args.settings:
        env_cfg, train_cfg = cli.configs_for(args, trains=False)
        overrides = {**NOMINAL, **SETTINGS[name]}
        apply_overrides(env_cfg, None, [f"{k}={v!r}" for k, v in overrides.items()])
        evaluation_settings(env_cfg)
        env = task_registry.make_env(args.task, env_cfg, args.sim_device)
        for checkpoint in args.checkpoints:
            runner = task_registry.make_runner(env, train_cfg, None, args.rl_device, task=args.task)
            runner.load(checkpoint, load_cfg={"actor": True}, map_location=args.rl_device)
            policy = lift_after_grasp(env, runner.get_inference_policy(device=args.rl_device))
            result = evaluate_policy(env, policy, args.episodes, progress=False)
            grasps = result["grasp_successes"]
            row = {"checkpoint": checkpoint, "setting": name, "episodes": result["episodes"], "grasps": grasps}
            row |= {"grasp_rate": result["grasp_rate"], "grasp_ci": result["grasp_ci"]}
            row["lift_share"] = result["lift_successes"] / grasps if grasps else None
            rows.append(row)
            share = "-" if row["lift_share"] is None else f"{100 * row['lift_share']:.1f} %"
            print(f"[robustness] {name}: {checkpoint}: grasp {100 * row['grasp_rate']:.1f} %, lift {share}", flush=True)
    return rows


def main(argv=None) -> int:
    """Parse, evaluate, write the JSON and print the table; returns the exit code."""
    from grasp_gym import cli
    from grasp_gym.paths import log_root, refuse_existing

    args = cli.parse_args(
        [
            {"name": "--checkpoints", "nargs": "+", "required": True, "help": "policies to evaluate"},
            {"name": "--episodes", "type": cli.positive_int, "default": 1000, "help": "episodes per setting"},
            {"name": "--settings", "nargs": "+", "default": list(SETTINGS), "help": "held-out settings to run"},
            {"name": "--out", "default": None, "help": "folder of the result (default <log root>/robustness)"},
            {"name": "--force", "action": "store_true", "help": "replace an existing result"},
        ],
        argv,
    )
    try:
        unknown = [s for s in args.settings if s not in SETTINGS]
        if unknown:
            raise ValueError(f"unknown setting {unknown[0]!r}; available: {', '.join(SETTINGS)}")
        missing = [c for c in args.checkpoints if not os.path.isfile(c)]
        if missing:
            raise FileNotFoundError(f"no checkpoint file {missing[0]}")
        out_dir = args.out or os.path.join(log_root(), "robustness")
        path = os.path.join(out_dir, "robustness.json")
        refuse_existing([path], args.force)
        rows = evaluate_settings(args)
    except (ValueError, KeyError, FileNotFoundError, OSError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    os.makedirs(out_dir, exist_ok=True)
    with open(path, "w") as f:
        json.dump({"task": args.task, "device": args.sim_device, "episodes": args.episodes, "rows": rows}, f, indent=1)
    print(f"[robustness] wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
