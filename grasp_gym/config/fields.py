"""Field reflection of config objects: which attributes are fields or sections, nested dicts, fresh copies."""

from __future__ import annotations

import copy
import inspect

from grasp_gym.config.base_config import BaseConfig

_SCALARS = (bool, int, float, str, bytes, list, tuple, dict, set, type(None))


def is_section(value) -> bool:
    """True for a nested config section (a class or a plain object), False for a field value."""
    if inspect.isclass(value):
        return True
    return not isinstance(value, _SCALARS) and hasattr(value, "__dict__") and not callable(value)


def field_names(obj) -> list[str]:
    """Public non-method attribute names of a config class or instance, base-class fields first."""
    mro = obj.__mro__ if inspect.isclass(obj) else type(obj).__mro__
    names: dict[str, None] = {}
    for klass in reversed(mro):
        if klass is not object:
            names.update(dict.fromkeys(vars(klass)))
    if not inspect.isclass(obj):
        names.update(dict.fromkeys(vars(obj)))
    out = []
    for name in names:
        if name.startswith("_"):
            continue
        static = inspect.getattr_static(obj, name)
        if isinstance(static, (staticmethod, classmethod, property)) or inspect.isroutine(getattr(obj, name)):
            continue
        out.append(name)
    return out


def class_to_dict(obj) -> dict:
    """Nested dict of a config class or instance (private names and methods skipped, values deep-copied)."""
    if not is_section(obj):
        return obj
    result = {}
    for name in field_names(obj):
        value = getattr(obj, name)
        if is_section(value):
            result[name] = class_to_dict(value)
        elif isinstance(value, (list, tuple)):
            result[name] = type(value)(class_to_dict(v) if is_section(v) else copy.deepcopy(v) for v in value)
        else:
            result[name] = copy.deepcopy(value)
    return result


def type_name(value) -> str:
    """Short type name of value for error messages."""
    return "None" if value is None else type(value).__name__


def is_tristate(default) -> bool:
    """A switch whose default is "auto" takes "auto", True or False (e.g. sim.compile_env_step)."""
    return isinstance(default, str) and default == "auto"


def coerce(path: str, default, value):
    """Return value checked against the type of default (int promoted to float); ValueError when it doesn't fit."""
    ok = True
    if default is None:
        pass
    elif is_tristate(default):
        ok = value == "auto" or isinstance(value, bool)
    elif isinstance(default, bool):
        ok = isinstance(value, bool)
    elif isinstance(default, int):
        ok = isinstance(value, int) and not isinstance(value, bool)
    elif isinstance(default, float):
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
        value = float(value) if ok else value
    elif isinstance(default, (list, tuple)):
        ok = isinstance(value, (list, tuple))
        value = type(default)(value) if ok else value
    elif isinstance(default, dict):
        ok = isinstance(value, dict)
    else:
        ok = isinstance(value, type(default))
    if not ok:
        expected = "list or tuple" if isinstance(default, (list, tuple)) else type_name(default)
        if isinstance(default, float):
            expected = "float (or int)"
        if is_tristate(default):
            expected = "'auto', true or false"
        raise ValueError(f"wrong type for '{path}': expected {expected}, got {type_name(value)} ({value!r})")
    return value


def update_class_from_dict(obj, data: dict, strict: bool = True, _path: str = "") -> None:
    """Set the fields of config obj from a nested dict; with strict, unknown names and wrong types raise ValueError."""
    fields = field_names(obj)
    for name, value in data.items():
        path = f"{_path}{name}"
        if name not in fields:
            if strict:
                raise ValueError(f"unknown config field '{path}'; valid fields here: {', '.join(sorted(fields))}")
            setattr(obj, name, value)
            continue
        current = getattr(obj, name)
        if is_section(current):
            if not isinstance(value, dict):
                raise ValueError(f"'{path}' is a config section: expected dict, got {type_name(value)}")
            update_class_from_dict(current, value, strict, _path=f"{path}.")
        else:
            setattr(obj, name, coerce(path, current, value) if strict else value)


def _own_mutables(cfg) -> None:
    """Give cfg (recursively) its own copies of list/dict/set fields, which live on the class and are shared."""
    for name in field_names(cfg):
        value = getattr(cfg, name)
        if is_section(value) and not inspect.isclass(value):
            _own_mutables(value)
        elif isinstance(value, (list, dict, set)):
            setattr(cfg, name, copy.deepcopy(value))


def fresh_copy(cfg):
    """A new config instance of a config class, or a deep copy of an instance, with its own mutable fields."""
    if inspect.isclass(cfg):
        instance = cfg()
        if not isinstance(instance, BaseConfig):
            BaseConfig.init_member_classes(instance)
    else:
        instance = copy.deepcopy(cfg)
    _own_mutables(instance)
    return instance


def to_plain(value):
    """value made of yaml/json-safe types only (tuples -> lists, unknown objects -> str)."""
    if isinstance(value, dict):
        return {str(k): to_plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, set)):
        return [to_plain(v) for v in value]
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    return str(value)
