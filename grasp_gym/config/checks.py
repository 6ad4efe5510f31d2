"""Number checks of a finished config: every number finite, and the fields that have a sensible range inside it.

A NaN reward scale or a negative time step would otherwise train without a word (the env turns a non-finite
reward term into 0); these checks turn them into a one-line ValueError before anything is built.
"""

from __future__ import annotations

import math
import operator

# dotted path (train config paths start with "train.") -> (comparison, bound); every listed comparison must hold.
# Fields a task does not have are skipped.
RANGES = {
    "env.num_envs": [(">=", 1)],
    "env.episode_length_s": [(">", 0)],
    "env.log_interval": [(">=", 1)],
    "sim.dt": [(">", 0), ("<=", 0.1)],
    "sim.decimation": [(">=", 1)],
    "sim.iterations": [(">=", 1)],
    "sim.ls_iterations": [(">=", 1)],
    "sim.nconmax": [(">=", 1)],
    "sim.njmax": [(">=", 1)],
    "sim.overflow_check_interval": [(">=", 1)],
    "control.clip_actions": [(">", 0)],
    "init_state.joint_noise": [(">=", 0)],
    "normalization.clip_observations": [(">", 0)],
    "noise.noise_level": [(">=", 0)],
    "success.hold_steps": [(">=", 1)],
    "rewards.grip_geom.close_radius": [(">=", 0)],
    "rewards.grip_geom.open_ramp": [(">=", 0)],
    "viewer.env_id": [(">=", 0)],
    "train.seed": [(">=", -1)],
    "train.runner.num_steps_per_env": [(">=", 1)],
    "train.runner.max_iterations": [(">=", 1)],
    "train.runner.cpu_max_iterations": [(">=", 1)],
    "train.runner.save_interval": [(">=", 1)],
    "train.algorithm.learning_rate": [(">", 0), ("<=", 1)],
    "train.algorithm.gamma": [(">", 0), ("<=", 1)],
    "train.algorithm.lam": [(">=", 0), ("<=", 1)],
    "train.algorithm.clip_param": [(">", 0)],
    "train.algorithm.num_learning_epochs": [(">=", 1)],
    "train.algorithm.num_mini_batches": [(">=", 1)],
    "train.algorithm.value_loss_coef": [(">=", 0)],
    "train.algorithm.entropy_coef": [(">=", 0)],
    "train.algorithm.max_grad_norm": [(">", 0)],
    "train.algorithm.desired_kl": [(">", 0)],
    "train.actor.distribution_cfg.init_std": [(">", 0)],
    "train.actor.snn.timesteps": [(">=", 1)],
    "train.critic.snn.timesteps": [(">=", 1)],
}
# dotted path -> the least its lower end may be: the field is a [low, high] pair with low < high
PAIRS = {
    "train.actor.distribution_cfg.std_range": 0.0,
}
_COMPARE = {">": operator.gt, ">=": operator.ge, "<": operator.lt, "<=": operator.le}


def _walk(value, path: str):
    """(path, number) for every int/float inside value (config sections, dicts, lists), bools left out."""
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return
    if isinstance(value, (int, float)):
        yield path, value
    elif isinstance(value, dict):
        for key, item in value.items():
            yield from _walk(item, f"{path}.{key}" if path else str(key))
    elif isinstance(value, (list, tuple)):
        for i, item in enumerate(value):
            yield from _walk(item, f"{path}[{i}]")
    elif hasattr(value, "__dict__") and not callable(value):
        for key in dir(value):
            if not key.startswith("_") and not callable(getattr(value, key)):
                yield from _walk(getattr(value, key), f"{path}.{key}" if path else key)


def _lookup(env_cfg, train_cfg, path: str):
    """The value at a dotted RANGES or PAIRS path, or None where the config (or that config) has no such field."""
    node, parts = (train_cfg, path.split(".")[1:]) if path.startswith("train.") else (env_cfg, path.split("."))
    for part in parts:
        if node is None:
            return None
        node = node.get(part) if isinstance(node, dict) else getattr(node, part, None)
    return node


def check_numbers(env_cfg=None, train_cfg=None) -> None:
    """ValueError (one line, naming the field) for a non-finite number anywhere in the configs, or a number outside
    its range in RANGES, or a PAIRS field that is not an ordered pair; either config may be None."""
    for root, cfg in (("", env_cfg), ("train", train_cfg)):
        if cfg is None:
            continue
        for path, number in _walk(cfg, root):
            if not math.isfinite(number):
                raise ValueError(f"{path} = {number}: config numbers must be finite")
    for path, rules in RANGES.items():
        value = _lookup(env_cfg, train_cfg, path)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            continue
        for op, bound in rules:
            if not _COMPARE[op](value, bound):
                wanted = " and ".join(f"{o} {b}" for o, b in rules)
                raise ValueError(f"{path} = {value}: must be {wanted}")
    for path, least in PAIRS.items():
        value = _lookup(env_cfg, train_cfg, path)
        if value is None:
            continue
        if not (isinstance(value, (list, tuple)) and len(value) == 2 and least <= value[0] < value[1]):
            raise ValueError(f"{path} = {value}: must be [low, high] with {least} <= low < high")
