"""Config variants (mjlab's per-task configs): a registered config that differs from another in a few fields is
that config with those fields set, not a subclass that repeats a section to change one value."""

from __future__ import annotations

from grasp_gym.config.fields import fresh_copy
from grasp_gym.config.overrides import set_field


def variant(cfg, changes: dict):
    """A fresh instance of cfg (a config class or instance) with changes {"section.field": value} set, each value
    checked against the field's type as --set checks it; an unknown path is a ValueError."""
    instance = fresh_copy(cfg)
    for dotted, value in changes.items():
        set_field(instance, dotted, value)
    return instance
