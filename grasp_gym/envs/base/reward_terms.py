"""Reward terms with their parameters: each section of cfg.rewards is one term (mjlab's RewardTerm(func, weight,
params)), found by name as in legged_gym: its `scale`, and its other fields the keyword arguments of the task's
_reward_<name> method."""

from __future__ import annotations

import functools
import inspect

from grasp_gym.config.base_config import public_fields
from grasp_gym.config.fields import is_section


def term_sections(rewards_cfg) -> dict:
    """name -> section of every reward term in a rewards config, in name order (the order the terms are summed)."""
    terms = {k: v for k, v in public_fields(rewards_cfg).items() if is_section(v)}
    unscaled = [k for k, v in terms.items() if not hasattr(v, "scale")]
    if unscaled:
        raise ValueError(f"rewards.{unscaled[0]} is a reward term section without a scale field")
    return terms


def bind_reward_terms(task, rewards_cfg) -> tuple[dict, dict, list]:
    """(scales, functions, switched_off) of the task's reward terms: name -> float scale and name -> a callable
    returning the term per env, for every term with a non-zero scale; the names of those with scale 0, which are
    neither computed nor logged. A term's method must take exactly the section's parameters."""
    scales, functions, switched_off = {}, {}, []
    for name, section in term_sections(rewards_cfg).items():
        if section.scale == 0:
            switched_off.append(name)
            continue
        method = getattr(task, f"_reward_{name}", None)
        if method is None:
            raise AttributeError(f"rewards.{name}.scale is non-zero but {type(task).__name__} has no _reward_{name}")
        params = {k: v for k, v in public_fields(section).items() if k != "scale"}
        try:
            inspect.signature(method).bind(**params)
        except TypeError as err:
            taken = ", ".join(inspect.signature(method).parameters) or "no parameters"
            raise ValueError(
                f"rewards.{name} has the fields {sorted(params) or 'none'} but {type(task).__name__}._reward_{name} "
                f"takes {taken} ({err})"
            ) from None
        scales[name] = float(section.scale)
        functions[name] = functools.partial(method, **params) if params else method
    return scales, functions, switched_off
