"""TaskRegistry: task name -> (task class, env config, train config); builds envs and rsl-rl runners from them."""
from __future__ import annotations

import copy
import inspect
import json
import os
from datetime import datetime

import yaml
from rsl_rl.utils import resolve_callable

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.paths import log_root as default_log_root
from grasp_gym.rl.checkpoints import find_checkpoint
from grasp_gym.utils.helpers import (
    _fields,
    _is_section,
    class_to_dict,
    get_args,
    parse_device,
    set_seed,
    train_cfg_to_runner_dict,
    update_cfg_from_args,
)


def _own_mutables(cfg) -> None:
    """Give cfg (recursively) its own copies of list/dict/set fields, which live on the class and are shared."""
    for name in _fields(cfg):
        value = getattr(cfg, name)
        if _is_section(value) and not inspect.isclass(value):
            _own_mutables(value)
        elif isinstance(value, (list, dict, set)):
            setattr(cfg, name, copy.deepcopy(value))


def _fresh(cfg):
    """A new config instance from a registered config class or instance."""
    # imported here: grasp_gym.envs (the package of base_config) imports this module to register its tasks, so a
    # module-level import would make "from grasp_gym.utils.task_registry import ..." fail as a first import
    from grasp_gym.envs.base.base_config import BaseConfig

    if inspect.isclass(cfg):
        instance = cfg()
        if not isinstance(instance, BaseConfig):
            BaseConfig.init_member_classes(instance)
    else:
        instance = copy.deepcopy(cfg)
    _own_mutables(instance)
    return instance


def _plain(value):
    """value made of yaml/json-safe types only (tuples -> lists, unknown objects -> str)."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, set)):
        return [_plain(v) for v in value]
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    return str(value)


def _default_args():
    """Parsed defaults of the command line, for programmatic use without sys.argv."""
    return get_args(argv=[])


class TaskRegistry:
    """Registry of task names with their task class and config classes (legged_gym's task_registry)."""

    def __init__(self) -> None:
        self.task_classes: dict[str, type] = {}
        self.env_cfgs: dict[str, object] = {}
        self.train_cfgs: dict[str, object] = {}
        self.last_seed: int | None = None  # the seed make_env used (resolves train_cfg.seed = -1 in the logs)

    def register(self, name: str, task_class: type, env_cfg, train_cfg) -> None:
        """Register a task name; the configs may be classes or instances."""
        if not isinstance(name, str) or not name:
            raise ValueError(f"task name must be a non-empty string, got {name!r}")
        if not inspect.isclass(task_class):
            raise ValueError(f"task_class for '{name}' must be a class, got {task_class!r}")
        entry = (task_class, env_cfg, train_cfg)
        if name in self.task_classes and entry != self._entry(name):
            raise ValueError(f"task '{name}' is already registered with other classes")
        self.task_classes[name], self.env_cfgs[name], self.train_cfgs[name] = entry

    def _entry(self, name: str) -> tuple:
        """The registered (task_class, env_cfg, train_cfg) of name."""
        return self.task_classes[name], self.env_cfgs[name], self.train_cfgs[name]

    @property
    def task_names(self) -> list[str]:
        """Registered task names, sorted."""
        return sorted(self.task_classes)

    def _check_name(self, name: str) -> None:
        """ValueError listing the registered names when name is unknown."""
        if name not in self.task_classes:
            names = ", ".join(self.task_names) or "none (import grasp_gym.envs to register the built-in tasks)"
            raise ValueError(f"unknown task '{name}'; registered tasks: {names}")

    def get_task_class(self, name: str) -> type:
        """The task class registered under name."""
        self._check_name(name)
        return self.task_classes[name]

    def get_cfgs(self, name: str) -> tuple:
        """Fresh (env_cfg, train_cfg) instances of the task name."""
        self._check_name(name)
        return _fresh(self.env_cfgs[name]), _fresh(self.train_cfgs[name])

    def make_env(self, name: str | None = None, args=None, env_cfg=None) -> tuple:
        """Create the env of task name (default args.task) with args applied; returns (env, env_cfg)."""
        args = _default_args() if args is None else args
        name = name or args.task
        task_class = self.get_task_class(name)
        default_env_cfg, train_cfg = self.get_cfgs(name)
        env_cfg = default_env_cfg if env_cfg is None else env_cfg
        # the train cfg goes through the args too: its seed is the env seed, and a bad --set train.* fails early
        env_cfg, train_cfg = update_cfg_from_args(env_cfg, train_cfg, args)
        from grasp_gym.utils.distributed import rank_seed

        # under torchrun each rank gets its own seed (config seed + rank), so worlds differ across GPUs
        self.last_seed = set_seed(rank_seed(train_cfg.seed, getattr(args, "rank_seed_offset", 0)))
        env = task_class(cfg=env_cfg, sim_device=parse_device(args.sim_device), headless=args.headless)
        return env, env_cfg

    def make_alg_runner(self, env, name: str | None = None, args=None, train_cfg=None, log_root="default") -> tuple:
        """Build the rsl-rl runner for env (log_root None = no logs, "default" = paths.log_root()/<experiment>,
        i.e. $GRASP_GYM_LOG_DIR or the repo's logs/); returns (runner, train_cfg)."""
        args = _default_args() if args is None else args
        if train_cfg is None:
            name = name or args.task
            _, train_cfg = self.get_cfgs(name)
        _, train_cfg = update_cfg_from_args(None, train_cfg, args)
        if train_cfg.seed == -1 and self.last_seed is not None:
            train_cfg.seed = self.last_seed  # record the seed actually drawn
        runner_cfg = train_cfg.runner
        experiment_root = os.path.join(default_log_root(), runner_cfg.experiment_name)
        if log_root is None:
            log_dir = None
        else:
            root = experiment_root if log_root == "default" else str(log_root)
            stamp = datetime.now().strftime("%Y-%m-%d_%H-%M-%S")
            log_dir = os.path.join(root, f"{stamp}_{runner_cfg.run_name}" if runner_cfg.run_name else stamp)
            base, suffix = log_dir, 1
            while os.path.exists(log_dir):  # two runs started in the same second
                log_dir, suffix = f"{base}-{suffix}", suffix + 1
            if log_root != "default":
                experiment_root = root
        # find and load the checkpoint before writing anything, so a missing, unsafe or unfitting one leaves no
        # empty run folder behind
        resume_path = None
        if runner_cfg.resume:
            resume_path = runner_cfg.resume_path or find_checkpoint(experiment_root, runner_cfg.load_run,
                                                                    runner_cfg.checkpoint)
            runner_cfg.resume_path = resume_path
        runner_class = resolve_callable(train_cfg.runner_class_name)
        runner = runner_class(env, train_cfg_to_runner_dict(train_cfg), log_dir, device=parse_device(args.rl_device))
        if hasattr(runner, "add_git_repo_to_log"):
            runner.add_git_repo_to_log(GRASP_GYM_ROOT_DIR)  # the run's git diff covers our code too
        if resume_path is not None:
            print(f"Loading model from: {resume_path}")
            runner.load(resume_path, map_location=parse_device(args.rl_device))
            print(f"Resuming after iteration {runner.current_learning_iteration}")
        if log_dir is not None:
            self._write_run_dir(log_dir, env, train_cfg, resume_path)
        return runner, train_cfg

    @staticmethod
    def _write_run_dir(log_dir: str, env, train_cfg, resume_path: str | None) -> None:
        """Create log_dir and write env/train configs (yaml + json) and resumed_from.txt; one-line OSError if not."""
        try:
            os.makedirs(log_dir, exist_ok=False)
        except OSError as err:
            raise type(err)(f"cannot create log directory {log_dir}: {err.strerror or err}") from None
        env_cfg = getattr(env, "cfg", None)
        files = {"train_cfg": _plain(class_to_dict(train_cfg))}
        if env_cfg is not None:
            files["env_cfg"] = _plain(env_cfg if isinstance(env_cfg, dict) else class_to_dict(env_cfg))
        try:
            for stem, data in files.items():
                with open(os.path.join(log_dir, f"{stem}.yaml"), "w") as f:
                    yaml.safe_dump(data, f, sort_keys=False)
                with open(os.path.join(log_dir, f"{stem}.json"), "w") as f:
                    json.dump(data, f, indent=2)
            if resume_path is not None:
                with open(os.path.join(log_dir, "resumed_from.txt"), "w") as f:
                    f.write(resume_path + "\n")
        except OSError as err:
            raise type(err)(f"cannot write the run config to {log_dir}: {err.strerror or err}") from None


task_registry = TaskRegistry()
