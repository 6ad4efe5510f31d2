"""--set overrides: 'section.field=value' items parsed as Python literals and applied to configs, type-checked."""

from __future__ import annotations

import ast

from grasp_gym.config.fields import coerce, field_names, is_section, is_tristate, type_name


def _parse_value(path: str, raw: str, default):
    """Parse the text of one override as a Python literal, following the default's type."""
    text = raw.strip()
    if (isinstance(default, bool) or is_tristate(default)) and text in ("true", "false"):
        return text == "true"
    try:
        value = ast.literal_eval(text)
    except (ValueError, SyntaxError):
        if isinstance(default, str):
            return raw
        if isinstance(default, float):
            try:
                return float(text)  # inf, nan
            except ValueError:
                pass
        raise ValueError(
            f"cannot parse value {raw!r} for '{path}' as a Python literal (quote strings: '\"...\"')"
        ) from None
    keeps_bool = is_tristate(default) and isinstance(value, bool)
    if isinstance(default, str) and not isinstance(value, str) and not keeps_bool:
        return raw  # e.g. run_name=2024 stays the text the user typed
    return value


def _locate(cfg, root: str, dotted: str) -> tuple:
    """(the section or dict holding the field 'a.b.c' of cfg, its name, its current value, its full path);
    ValueError naming what is wrong with a path that is no field."""
    parts = dotted.split(".")
    node, where = cfg, root.rstrip(".") or "config"
    for i, part in enumerate(parts):
        full = root + ".".join(parts[: i + 1])
        keys = list(node.keys()) if isinstance(node, dict) else field_names(node)
        if part not in keys:
            raise ValueError(
                f"unknown config path '{root}{dotted}': '{where}' has no field '{part}'; "
                f"valid fields: {', '.join(sorted(map(str, keys)))}"
            )
        child = node[part] if isinstance(node, dict) else getattr(node, part)
        if i == len(parts) - 1:
            if is_section(child):
                raise ValueError(
                    f"'{full}' is a config section, not a field; set one of: {', '.join(sorted(field_names(child)))}"
                )
            return node, part, child, full
        if not (is_section(child) or isinstance(child, dict)):
            raise ValueError(
                f"unknown config path '{root}{dotted}': '{full}' is a {type_name(child)} field, not a section"
            )
        node, where = child, full


def _assign(node, name: str, value) -> None:
    """Set field name of a section (or key of a dict field) to value."""
    if isinstance(node, dict):
        node[name] = value
    else:
        setattr(node, name, value)


def set_field(cfg, dotted: str, value, root: str = "") -> None:
    """Set the field 'a.b.c' of config cfg to value, checked against the field's type (int promoted to float);
    ValueError for an unknown path or a value that does not fit."""
    node, name, current, full = _locate(cfg, root, dotted)
    _assign(node, name, coerce(full, current, value))


def _apply_one(cfg, root: str, dotted: str, raw: str) -> None:
    """Apply one 'a.b.c' = raw override to cfg (a config object; dict fields are walked by key)."""
    node, name, current, full = _locate(cfg, root, dotted)
    _assign(node, name, coerce(full, current, _parse_value(full, raw, current)))


def split_override(item: str) -> tuple[str, str]:
    """Split 'section.field=value' into ('section.field', 'value'); ValueError on a malformed item."""
    key, sep, value = item.partition("=")
    key = key.strip()
    if not sep or not key or any(not p for p in key.split(".")):
        raise ValueError(f"--set expects section.field=value, got {item!r}")
    return key, value


def apply_overrides(env_cfg, train_cfg, overrides: list[str] | None) -> None:
    """Apply --set overrides: 'train.'-prefixed paths go to train_cfg, the others to env_cfg (None cfgs skipped)."""
    for item in overrides or []:
        key, raw = split_override(item)
        if key.startswith("train."):
            if train_cfg is not None:
                _apply_one(train_cfg, "train.", key[len("train.") :], raw)
        elif env_cfg is not None:
            _apply_one(env_cfg, "", key, raw)
