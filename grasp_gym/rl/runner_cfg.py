"""The rsl-rl-lib 5 OnPolicyRunner dict of a train config (the runner section flattened, one sub-dict per model)."""

from __future__ import annotations

from rsl_rl.utils import resolve_callable

from grasp_gym.algorithms.graphed_ppo import GraphedPPO
from grasp_gym.config.fields import class_to_dict

# Top-level keys of the rsl-rl-lib 5 OnPolicyRunner dict (the runner section is flattened into these).
RUNNER_KEYS = (
    "num_steps_per_env",
    "save_interval",
    "obs_groups",
    "logger",
    "check_for_nan",
    "torch_compile_mode",
    "experiment_name",
    "run_name",
    "resume",
    "load_run",
    "checkpoint",
    "max_iterations",
)

# GraphedPPO arguments that rsl-rl's PPO does not take
GRAPHED_PPO_KEYS = (
    "cuda_graph",
    "cuda_graph_act",
    "critic_learning_rate",
    "diagnostics_interval",
    "bounds_loss_coef",
    "bounds_soft_bound",
)


def train_cfg_to_runner_dict(train_cfg) -> dict:
    """The rsl-rl-lib 5 OnPolicyRunner dict: runner fields at top level, seed, and one sub-dict per model section."""
    cfg = class_to_dict(train_cfg)
    runner = cfg.pop("runner", {})
    missing = [k for k in RUNNER_KEYS if k not in runner]
    if missing:
        raise ValueError(f"train config runner section lacks {', '.join(missing)}")
    for section in ("actor", "critic", "algorithm"):
        if not isinstance(cfg.get(section), dict) or "class_name" not in cfg[section]:
            raise ValueError(f"train config needs a '{section}' section with a class_name")
    cfg.pop("runner_class_name", None)  # read by the registry, not by rsl-rl
    _drop_graphed_ppo_keys_unless_graphed(cfg["algorithm"])
    out = dict(runner)
    out["seed"] = cfg.pop("seed", None)
    out.update(cfg)  # actor, critic, algorithm (and any further section, e.g. a student/teacher pair)
    return out


def _drop_graphed_ppo_keys_unless_graphed(algorithm: dict) -> None:
    """GraphedPPO's own arguments (GRAPHED_PPO_KEYS) are left out when class_name names another class (e.g. rsl-rl's
    "PPO")."""
    keys = [k for k in GRAPHED_PPO_KEYS if k in algorithm]
    if not keys:
        return
    try:
        cls = resolve_callable(algorithm["class_name"])
    except (ImportError, AttributeError, ValueError):
        return  # the runner reports the unknown class itself
    if not (isinstance(cls, type) and issubclass(cls, GraphedPPO)):
        if algorithm.get("bounds_loss_coef"):
            raise ValueError(
                f"algorithm.bounds_loss_coef is GraphedPPO's; {algorithm['class_name']} has none: set it to 0"
            )
        for key in keys:
            algorithm.pop(key)
