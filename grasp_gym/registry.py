"""TaskRegistry: task name -> (task class, env config, train config, play env config), and the env and rsl-rl runner
built from them.

The registry takes finished configs and a device; it never reads a command line (grasp_gym/cli/ does that once,
for the scripts). A library user writes::

    env_cfg, train_cfg = task_registry.get_cfgs("franka_grasp_snn")   # play=True: the env config play evaluates
    env_cfg.env.num_envs = 16
    train_cfg.seed = set_seed(train_cfg.seed)
    env = task_registry.make_env("franka_grasp_snn", env_cfg, device="cpu")
    runner = task_registry.make_runner(env, train_cfg, log_dir=None, device="cpu")
"""

from __future__ import annotations

import inspect

from rsl_rl.utils import resolve_callable

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.config.fields import fresh_copy
from grasp_gym.config.play_variant import play_variant
from grasp_gym.cpu_threads import use_cpu_threads
from grasp_gym.rl.run_folder import write_run_folder
from grasp_gym.rl.runner_cfg import train_cfg_to_runner_dict


class TaskRegistry:
    """Registry of task names with their task class and configs (legged_gym's task_registry, mjlab's play configs)."""

    def __init__(self) -> None:
        self.task_classes: dict[str, type] = {}
        self.env_cfgs: dict[str, object] = {}
        self.train_cfgs: dict[str, object] = {}
        self.play_env_cfgs: dict[str, object] = {}

    def register(self, name: str, task_class: type, env_cfg, train_cfg, play_env_cfg=None) -> None:
        """Register a task name; the configs may be classes or instances. play_env_cfg is the env config that play
        evaluates with (default: play_variant(env_cfg)). A train config whose runner.experiment_name is None logs
        under the task's name."""
        if not isinstance(name, str) or not name:
            raise ValueError(f"task name must be a non-empty string, got {name!r}")
        if not inspect.isclass(task_class):
            raise ValueError(f"task_class for '{name}' must be a class, got {task_class!r}")
        if name in self.task_classes and (task_class, env_cfg, train_cfg) != self._entry(name):
            raise ValueError(f"task '{name}' is already registered with other classes")
        self.task_classes[name], self.env_cfgs[name], self.train_cfgs[name] = task_class, env_cfg, train_cfg
        self.play_env_cfgs[name] = play_variant(env_cfg) if play_env_cfg is None else play_env_cfg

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

    def get_cfgs(self, name: str, play: bool = False) -> tuple:
        """Fresh (env_cfg, train_cfg) instances of the task name; play: its play env config. The train config's
        runner.experiment_name is the task's name where the config leaves it None."""
        self._check_name(name)
        env_cfg = fresh_copy((self.play_env_cfgs if play else self.env_cfgs)[name])
        train_cfg = fresh_copy(self.train_cfgs[name])
        if train_cfg.runner.experiment_name is None:
            train_cfg.runner.experiment_name = name
        return env_cfg, train_cfg

    def make_env(self, name: str, env_cfg=None, device: str = "cpu", headless: bool = True):
        """The env of task name with env_cfg (default: the registered one) on device ('cpu' or 'cuda:N'); on the CPU
        torch is held to one thread (grasp_gym/cpu_threads.py: more collapse when another process takes a core)."""
        task_class = self.get_task_class(name)
        use_cpu_threads(device)
        env_cfg = self.get_cfgs(name)[0] if env_cfg is None else env_cfg
        return task_class(cfg=env_cfg, sim_device=device, headless=headless)

    @staticmethod
    def make_runner(env, train_cfg, log_dir: str | None = None, device: str = "cpu", task: str | None = None):
        """The rsl-rl runner of train_cfg for env, on device; log_dir (a new folder) receives the configs and the
        checkpoints, None writes nothing. task (the registered name) is saved in its checkpoints and named when one
        of another task does not fit.

        With train_cfg.runner.resume, the checkpoint train_cfg.runner.resume_path is loaded before anything is
        written, so a missing, unsafe or unfitting one (CheckpointError) leaves no run folder behind."""
        runner_cfg = train_cfg.runner
        resume_path = runner_cfg.resume_path if runner_cfg.resume else None
        if runner_cfg.resume and not resume_path:
            raise ValueError("train.runner.resume is set but no checkpoint (train.runner.resume_path) is given")
        runner_class = resolve_callable(train_cfg.runner_class_name)
        runner = runner_class(env, train_cfg_to_runner_dict(train_cfg), log_dir, device=device)
        if hasattr(runner, "task_name"):
            runner.task_name = task
        if hasattr(runner, "add_git_repo_to_log"):
            runner.add_git_repo_to_log(GRASP_GYM_ROOT_DIR)  # the run's git diff covers our code too
        if resume_path is not None:
            print(f"Loading model from: {resume_path}")
            runner.load(resume_path, map_location=device)
            print(f"Resuming after iteration {runner.current_learning_iteration}")
        if log_dir is not None:
            write_run_folder(log_dir, getattr(env, "cfg", None), train_cfg, resume_path)
        return runner


task_registry = TaskRegistry()
