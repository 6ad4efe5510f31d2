"""Config, argument, seeding, device and checkpoint helpers (legged_gym's helpers, written for rsl-rl-lib 5)."""
from __future__ import annotations

import argparse
import ast
import copy
import inspect
import os
import random
import re

import numpy as np
import torch

from grasp_gym.config.checks import check_numbers

_SCALARS = (bool, int, float, str, bytes, list, tuple, dict, set, type(None))

# Top-level keys of the rsl-rl-lib 5 OnPolicyRunner dict (the runner section is flattened into these).
RUNNER_KEYS = (
    "num_steps_per_env", "save_interval", "obs_groups", "logger", "check_for_nan", "torch_compile_mode",
    "experiment_name", "run_name", "resume", "load_run", "checkpoint", "max_iterations",
)


# ----------------------------------------------------------------------------------------------- config objects
def _is_section(value) -> bool:
    """True for a nested config section (a class or a plain object), False for a field value."""
    if inspect.isclass(value):
        return True
    return not isinstance(value, _SCALARS) and hasattr(value, "__dict__") and not callable(value)


def _fields(obj) -> list[str]:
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
    if not _is_section(obj):
        return obj
    result = {}
    for name in _fields(obj):
        value = getattr(obj, name)
        if _is_section(value):
            result[name] = class_to_dict(value)
        elif isinstance(value, (list, tuple)):
            result[name] = type(value)(class_to_dict(v) if _is_section(v) else copy.deepcopy(v) for v in value)
        else:
            result[name] = copy.deepcopy(value)
    return result


def _type_name(value) -> str:
    """Short type name of value for error messages."""
    return "None" if value is None else type(value).__name__


def _is_tristate(default) -> bool:
    """A switch whose default is "auto" takes "auto", True or False (e.g. sim.compile_env_step)."""
    return isinstance(default, str) and default == "auto"


def _coerce(path: str, default, value):
    """Return value checked against the type of default (int promoted to float); ValueError when it doesn't fit."""
    ok = True
    if default is None:
        pass
    elif _is_tristate(default):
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
        expected = "list or tuple" if isinstance(default, (list, tuple)) else _type_name(default)
        if isinstance(default, float):
            expected = "float (or int)"
        if _is_tristate(default):
            expected = "'auto', true or false"
        raise ValueError(f"wrong type for '{path}': expected {expected}, got {_type_name(value)} ({value!r})")
    return value


def update_class_from_dict(obj, data: dict, strict: bool = True, _path: str = "") -> None:
    """Set the fields of config obj from a nested dict; with strict, unknown names and wrong types raise ValueError."""
    fields = _fields(obj)
    for name, value in data.items():
        path = f"{_path}{name}"
        if name not in fields:
            if strict:
                raise ValueError(f"unknown config field '{path}'; valid fields here: {', '.join(sorted(fields))}")
            setattr(obj, name, value)
            continue
        current = getattr(obj, name)
        if _is_section(current):
            if not isinstance(value, dict):
                raise ValueError(f"'{path}' is a config section: expected dict, got {_type_name(value)}")
            update_class_from_dict(current, value, strict, _path=f"{path}.")
        else:
            setattr(obj, name, _coerce(path, current, value) if strict else value)


# ----------------------------------------------------------------------------------------------- --set overrides
def _parse_value(path: str, raw: str, default):
    """Parse the text of one override as a Python literal, following the default's type."""
    text = raw.strip()
    if (isinstance(default, bool) or _is_tristate(default)) and text in ("true", "false"):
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
        raise ValueError(f"cannot parse value {raw!r} for '{path}' as a Python literal (quote strings: '\"...\"')")
    keeps_bool = _is_tristate(default) and isinstance(value, bool)
    if isinstance(default, str) and not isinstance(value, str) and not keeps_bool:
        return raw  # e.g. run_name=2024 stays the text the user typed
    return value


def _apply_one(cfg, root: str, dotted: str, raw: str) -> None:
    """Apply one 'a.b.c' = raw override to cfg (a config object; dict fields are walked by key)."""
    parts = dotted.split(".")
    node, where = cfg, root.rstrip(".") or "config"
    for i, part in enumerate(parts):
        full = root + ".".join(parts[: i + 1])
        keys = list(node.keys()) if isinstance(node, dict) else _fields(node)
        if part not in keys:
            raise ValueError(f"unknown config path '{root}{dotted}': '{where}' has no field '{part}'; "
                             f"valid fields: {', '.join(sorted(map(str, keys)))}")
        child = node[part] if isinstance(node, dict) else getattr(node, part)
        if i == len(parts) - 1:
            if _is_section(child):
                raise ValueError(f"'{full}' is a config section, not a field; set one of: "
                                 f"{', '.join(sorted(_fields(child)))}")
            value = _coerce(full, child, _parse_value(full, raw, child))
            if isinstance(node, dict):
                node[part] = value
            else:
                setattr(node, part, value)
        elif not (_is_section(child) or isinstance(child, dict)):
            raise ValueError(f"unknown config path '{root}{dotted}': '{full}' is a {_type_name(child)} field, "
                             "not a section")
        node, where = child, full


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
                _apply_one(train_cfg, "train.", key[len("train."):], raw)
        elif env_cfg is not None:
            _apply_one(env_cfg, "", key, raw)


# ----------------------------------------------------------------------------------------------- devices and seeds
def parse_device(device: str) -> str:
    """Validate 'cpu' | 'cuda' | 'cuda:N' and return it normalized ('cuda' -> 'cuda:0')."""
    text = str(device).strip().lower()
    if text == "cpu":
        return "cpu"
    match = re.fullmatch(r"cuda(?::(\d+))?", text)
    if match is None:
        raise ValueError(f"invalid device {device!r}: expected 'cpu', 'cuda' or 'cuda:N'")
    if not torch.cuda.is_available():
        raise ValueError(f"device {device!r} requested but CUDA is not available (torch.cuda.is_available() is "
                         "False); use 'cpu'")
    index = int(match.group(1) or 0)
    if index >= torch.cuda.device_count():
        raise ValueError(f"device {device!r} requested but only {torch.cuda.device_count()} CUDA device(s) exist")
    return f"cuda:{index}"


def default_device() -> str:
    """'cuda:0' when CUDA is available, else 'cpu'."""
    return "cuda:0" if torch.cuda.is_available() else "cpu"


def set_seed(seed: int) -> int:
    """Seed python, numpy and torch (seed -1 draws a random one); returns the seed used."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise ValueError(f"seed must be an integer, got {seed!r}")
    seed = int(seed)
    if seed == -1:
        seed = random.SystemRandom().randint(0, 2**31 - 1)
    print(f"Setting seed: {seed}")
    random.seed(seed)
    np.random.seed(seed % 2**32)
    torch.manual_seed(seed)
    os.environ["PYTHONHASHSEED"] = str(seed)
    if torch.cuda.is_available():
        torch.cuda.manual_seed_all(seed)
    return seed


# ----------------------------------------------------------------------------------------------- command line
class _OneLineParser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr (exit 2) instead of the usage block."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def _positive_int(text: str) -> int:
    """argparse type: an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {value}")
    return value


def _device_arg(text: str) -> str:
    """argparse type: a device accepted by parse_device."""
    try:
        return parse_device(text)
    except ValueError as err:
        raise argparse.ArgumentTypeError(str(err)) from None


def _override_arg(text: str) -> str:
    """argparse type: a well-formed section.field=value item."""
    try:
        split_override(text)
    except ValueError as err:
        raise argparse.ArgumentTypeError(str(err)) from None
    return text


def get_args(custom_parameters: list[dict] | None = None, argv: list[str] | None = None) -> argparse.Namespace:
    """Parse the legged_gym-style command line (argv None = sys.argv) plus custom_parameters and --set overrides."""
    parser = _OneLineParser(description="grasp_gym", epilog="Runs live in $GRASP_GYM_LOG_DIR/<experiment_name>/"
                            "<date>_<run_name>/ (GRASP_GYM_LOG_DIR defaults to the repo's logs/).")
    parser.add_argument("--task", type=str, default="franka_grasp_snn", help="registered task name")
    parser.add_argument("--num_envs", type=_positive_int, default=None, help="number of parallel envs")
    parser.add_argument("--seed", type=int, default=None, help="random seed (-1 = random)")
    parser.add_argument("--max_iterations", type=_positive_int, default=None, help="PPO iterations to run")
    parser.add_argument("--headless", action="store_true", default=False, help="no viewer")
    parser.add_argument("--sim_device", type=_device_arg, default=default_device(), help="cpu | cuda | cuda:N")
    parser.add_argument("--rl_device", type=_device_arg, default=None, help="policy device (default: sim_device)")
    parser.add_argument("--experiment_name", type=str, default=None, help="log folder under logs/")
    parser.add_argument("--run_name", type=str, default=None, help="suffix of the run folder")
    parser.add_argument("--resume", action="store_true", default=False, help="resume from a checkpoint")
    parser.add_argument("--load_run", type=str, default=None, help="run folder to load (-1 = latest)")
    parser.add_argument("--checkpoint", type=int, default=None, help="checkpoint iteration (-1 = latest)")
    parser.add_argument("--checkpoint_path", type=str, default=None, metavar="FILE",
                        help="a checkpoint file of any name and place (in place of --load_run/--checkpoint); "
                             "train.py resumes from it")
    parser.add_argument("--verbose", action="store_true", default=False,
                        help="also print warp's per-module compile/load lines")
    parser.add_argument("--set", dest="overrides", action="append", type=_override_arg, default=[],
                        metavar="SECTION.FIELD=VALUE", help="override a config field (train.* for the train cfg)")
    for param in custom_parameters or []:
        if "name" not in param:
            raise ValueError(f"custom parameter without 'name': {param!r}")
        kwargs = {k: v for k, v in param.items() if k != "name"}
        parser.add_argument(param["name"], **kwargs)
    args = parser.parse_args(argv)
    if args.rl_device is None:
        args.rl_device = args.sim_device  # one device unless asked otherwise
    return args


def update_cfg_from_args(env_cfg, train_cfg, args):
    """Apply command-line args to the configs (either may be None); returns (env_cfg, train_cfg)."""
    if args is None:
        return env_cfg, train_cfg
    num_envs = getattr(args, "num_envs", None)
    if num_envs is not None and (isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1):
        raise ValueError(f"--num_envs must be a positive integer, got {num_envs}")
    max_iterations = getattr(args, "max_iterations", None)
    if max_iterations is not None and (not isinstance(max_iterations, int) or max_iterations < 1):
        raise ValueError(f"--max_iterations must be a positive integer, got {max_iterations}")
    if env_cfg is not None:
        if num_envs is not None:
            env_cfg.env.num_envs = num_envs
        elif str(getattr(args, "sim_device", "")).startswith("cpu") and hasattr(env_cfg.env, "cpu_num_envs"):
            env_cfg.env.num_envs = min(env_cfg.env.num_envs, env_cfg.env.cpu_num_envs)
            why = "sim_device is cpu" if torch.cuda.is_available() else "No CUDA device"
            print(f"{why}: running on the CPU with {env_cfg.env.num_envs} envs (use --num_envs to change)")
    if train_cfg is not None:
        if getattr(args, "seed", None) is not None:
            train_cfg.seed = args.seed
        runner = train_cfg.runner
        if max_iterations is not None:
            runner.max_iterations = max_iterations
        elif str(getattr(args, "sim_device", "")).startswith("cpu") and getattr(runner, "cpu_max_iterations", None):
            runner.max_iterations = min(runner.max_iterations, runner.cpu_max_iterations)  # train.py says so
        for name in ("experiment_name", "run_name", "checkpoint"):
            if getattr(args, name, None) is not None:
                setattr(runner, name, getattr(args, name))
        if getattr(args, "checkpoint_path", None):
            runner.resume_path = args.checkpoint_path
        if getattr(args, "resume", False):
            runner.resume = True
        load_run = getattr(args, "load_run", None)
        if load_run is not None:
            runner.load_run = -1 if str(load_run) == "-1" else load_run
    apply_overrides(env_cfg, train_cfg, getattr(args, "overrides", None))
    check_numbers(env_cfg, train_cfg)  # a NaN scale or a negative dt fails here, before anything is built
    return env_cfg, train_cfg


# ----------------------------------------------------------------------------------------------- rsl-rl dict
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
    _drop_cuda_graph_unless_graphed(cfg["algorithm"])
    out = dict(runner)
    out["seed"] = cfg.pop("seed", None)
    out.update(cfg)  # actor, critic, algorithm (and any further section, e.g. a student/teacher pair)
    return out


def _drop_cuda_graph_unless_graphed(algorithm: dict) -> None:
    """`cuda_graph` is a GraphedPPO argument: left out when class_name names another class (e.g. rsl-rl's "PPO")."""
    if "cuda_graph" not in algorithm:
        return
    from rsl_rl.utils import resolve_callable

    from grasp_gym.algorithms.graphed_ppo import GraphedPPO

    try:
        cls = resolve_callable(algorithm["class_name"])
    except (ImportError, AttributeError, ValueError):
        return  # the runner reports the unknown class itself
    if not (isinstance(cls, type) and issubclass(cls, GraphedPPO)):
        algorithm.pop("cuda_graph")

