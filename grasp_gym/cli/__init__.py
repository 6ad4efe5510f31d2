"""The scripts' command line: one parser (legged_gym's flags plus --set), applied to a task's configs once.

    args = parse_args(EXTRA_FLAGS, argv)          # argparse only: nothing heavy imported yet
    args = parse_flags(FLAGS, argv, check=fill)   # a script's own flags only (benchmark.py; parse_modes: experiment.py)
    env_cfg, train_cfg = configs_for(args)        # the task's configs with the command line applied, checked
    env_cfg, train_cfg = configs_for(args, play=True)   # the same, from the task's play env config
    return run_command(body, args)                # bad input: one line on stderr, exit 2

The bodies of the scripts that run a task from this command line are the package's modules, one a script
(cli/train.py, cli/play.py, cli/speedrun.py, cli/robustness.py, cli/nir_closed_loop.py); the other scripts' are
lab/'s and eval/'s. Library code never builds a command line: it takes configs (grasp_gym/registry.py).
"""

from __future__ import annotations

import argparse
import os
import re
import sys

import torch

from grasp_gym.config.checks import check_numbers
from grasp_gym.config.device_defaults import fit_to_device
from grasp_gym.config.overrides import apply_overrides, split_override
from grasp_gym.cpu_threads import threads_note


class OneLineParser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr (exit 2) instead of the usage block."""

    def error(self, message):
        """Print one line and exit 2."""
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def _int_at_least(low: int, text: str, kind: str) -> int:
    """text as an integer >= low, else argparse's ArgumentTypeError saying it must be a <kind> integer."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a {kind} integer, got {text!r}") from None
    if value < low:
        raise argparse.ArgumentTypeError(f"must be a {kind} integer, got {value}")
    return value


def positive_int(text: str) -> int:
    """argparse type: an integer >= 1."""
    return _int_at_least(1, text, "positive")


def non_negative_int(text: str) -> int:
    """argparse type: an integer >= 0."""
    return _int_at_least(0, text, "non-negative")


def parse_device(device: str) -> str:
    """Validate 'cpu' | 'cuda' | 'cuda:N' and return it normalized ('cuda' -> 'cuda:0')."""
    text = str(device).strip().lower()
    if text == "cpu":
        return "cpu"
    match = re.fullmatch(r"cuda(?::(\d+))?", text)
    if match is None:
        raise ValueError(f"invalid device {device!r}: expected 'cpu', 'cuda' or 'cuda:N'")
    if not torch.cuda.is_available():
        raise ValueError(
            f"device {device!r} requested but CUDA is not available (torch.cuda.is_available() is False); use 'cpu'"
        )
    index = int(match.group(1) or 0)
    if index >= torch.cuda.device_count():
        raise ValueError(f"device {device!r} requested but only {torch.cuda.device_count()} CUDA device(s) exist")
    return f"cuda:{index}"


def default_device() -> str:
    """'cuda:0' when CUDA is available, else 'cpu'."""
    return "cuda:0" if torch.cuda.is_available() else "cpu"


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


def parse_args(extra: list[dict] | None = None, argv: list[str] | None = None) -> argparse.Namespace:
    """Parse the common flags plus extra ones ({"name": "--flag", **add_argument kwargs}); argv None = sys.argv."""
    parser = OneLineParser(
        description="grasp_gym",
        epilog="Runs live in $GRASP_GYM_LOG_DIR/<experiment_name>/"
        "<date>_<run_name>/ (GRASP_GYM_LOG_DIR defaults to the repo's logs/).",
    )
    parser.add_argument("--task", type=str, default="franka_grasp_snn", help="registered task name")
    parser.add_argument("--num_envs", type=positive_int, default=None, help="number of parallel envs")
    parser.add_argument("--seed", type=int, default=None, help="random seed (-1 = random)")
    parser.add_argument("--max_iterations", type=positive_int, default=None, help="PPO iterations to run")
    parser.add_argument(
        "--headless",
        action="store_true",
        default=False,
        help="no window (without it a viewer shows one env live; where no display is, the run says so and goes on)",
    )
    parser.add_argument(
        "--viewer_env", type=non_negative_int, default=None, metavar="N", help="the env the viewer shows (default 0)"
    )
    parser.add_argument("--sim_device", type=_device_arg, default=default_device(), help="cpu | cuda | cuda:N")
    parser.add_argument("--rl_device", type=_device_arg, default=None, help="policy device (default: sim_device)")
    parser.add_argument("--experiment_name", type=str, default=None, help="log folder under logs/")
    parser.add_argument("--run_name", type=str, default=None, help="suffix of the run folder")
    parser.add_argument("--resume", action="store_true", default=False, help="resume from a checkpoint")
    parser.add_argument("--load_run", type=str, default=None, help="run folder to load (-1 = latest)")
    parser.add_argument("--checkpoint", type=int, default=None, help="checkpoint iteration (-1 = latest)")
    parser.add_argument(
        "--checkpoint_path",
        type=str,
        default=None,
        metavar="FILE",
        help="a checkpoint file of any name and place (in place of --load_run/--checkpoint); train.py resumes from it",
    )
    parser.add_argument(
        "--verbose", action="store_true", default=False, help="also print warp's per-module compile/load lines"
    )
    parser.add_argument(
        "--set",
        dest="overrides",
        action="append",
        type=_override_arg,
        default=[],
        metavar="SECTION.FIELD=VALUE",
        help="override a config field (train.* for the train cfg)",
    )
    _add_flags(parser, extra or [])
    args = parser.parse_args(argv)
    if args.rl_device is None:
        args.rl_device = args.sim_device  # one device unless asked otherwise
    return args


def _add_flags(parser: argparse.ArgumentParser, flags: list[dict]) -> None:
    """Add flags ({"name": "--flag", **add_argument kwargs}) to parser."""
    for param in flags:
        parser.add_argument(param["name"], **{k: v for k, v in param.items() if k != "name"})


def _parsed(parser: OneLineParser, argv, check) -> argparse.Namespace:
    """parser's Namespace of argv; check(args) may fill in defaults and raise ValueError, the parser's error."""
    args = parser.parse_args(argv)
    if check is not None:
        try:
            check(args)
        except ValueError as err:
            parser.error(str(err))
    return args


def parse_flags(flags: list[dict], argv: list[str] | None = None, description: str = "", check=None):
    """Parse only the given flags (a script whose flags are not a task run's, e.g. benchmark.py); check(args), if
    given, completes and checks them: its ValueError is a one-line error, exit 2."""
    parser = OneLineParser(description=description)
    _add_flags(parser, flags)
    return _parsed(parser, argv, check)


def parse_modes(modes: dict, argv: list[str] | None = None, description: str = "", check=None):
    """Parse a mode and its flags, {mode: (help, flags)} (experiment.py run / report / sweep / ...): the mode in
    args.mode; check(args) as for parse_flags."""
    parser = OneLineParser(description=description)
    sub = parser.add_subparsers(dest="mode", required=True)
    for mode, (text, flags) in modes.items():
        _add_flags(sub.add_parser(mode, help=text), flags)
    return _parsed(parser, argv, check)


def apply_args(args: argparse.Namespace, env_cfg, train_cfg, trains: bool = True) -> None:
    """Apply the command line to the configs, in this order: the CPU sizes (where no size flag is given), the
    flags, the --set overrides, then the number checks (ValueError naming the field). On the CPU one line says so,
    with the CPU sizes taken (the iterations only where the script trains) and torch's thread count."""
    capped = fit_to_device(
        None if args.num_envs else env_cfg, None if args.max_iterations else train_cfg, args.sim_device
    )
    if str(args.sim_device).startswith("cpu"):
        why = "sim_device is cpu" if torch.cuda.is_available() else "no CUDA device"
        said = [size for size in capped if trains or "iterations" not in size] + [threads_note(args.sim_device)]
        print(f"running on the CPU ({why}): {', '.join(said)}")
    if args.num_envs is not None:
        env_cfg.env.num_envs = args.num_envs
    if getattr(args, "viewer_env", None) is not None:
        env_cfg.viewer.env_id = args.viewer_env
    if args.seed is not None:
        train_cfg.seed = args.seed
    runner = train_cfg.runner
    if args.max_iterations is not None:
        runner.max_iterations = args.max_iterations
    for name in ("experiment_name", "run_name", "checkpoint"):
        if getattr(args, name) is not None:
            setattr(runner, name, getattr(args, name))
    if args.load_run is not None:
        runner.load_run = -1 if str(args.load_run) == "-1" else args.load_run
    if args.resume:
        runner.resume = True
    apply_overrides(env_cfg, train_cfg, args.overrides)
    check_numbers(env_cfg, train_cfg)  # a NaN scale or a negative dt fails here, before anything is built


def configs_for(args: argparse.Namespace, trains: bool = True, play: bool = False) -> tuple:
    """(env_cfg, train_cfg) of args.task with the command line applied (trains: the script trains, so its CPU line
    names the iterations; play: the task's play env config, which evaluates); also shows or hides warp's info lines."""
    import grasp_gym.envs  # noqa: F401  (registers the tasks)
    from grasp_gym.registry import task_registry
    from grasp_gym.sim import set_warp_verbose

    set_warp_verbose(args.verbose)
    env_cfg, train_cfg = task_registry.get_cfgs(args.task, play=play)
    apply_args(args, env_cfg, train_cfg, trains and not play)
    return env_cfg, train_cfg


def checkpoint_to_load(args: argparse.Namespace, train_cfg) -> str:
    """--checkpoint_path, else the checkpoint named by train.runner.load_run / .checkpoint (-1 = the latest run /
    the highest iteration) under <log root>/<experiment_name>; FileNotFoundError saying where it looked."""
    from grasp_gym.paths import log_root
    from grasp_gym.rl.checkpoints import find_checkpoint

    if args.checkpoint_path:
        return os.path.abspath(args.checkpoint_path)
    runner = train_cfg.runner
    return find_checkpoint(os.path.join(log_root(), runner.experiment_name), runner.load_run, runner.checkpoint)


COMMAND_ERRORS = (ValueError, KeyError, OSError)  # bad input: a wrong flag, field, checkpoint or file (CheckpointError
# is a ValueError, FileNotFoundError and FileExistsError are OSErrors)


def run_command(body, args: argparse.Namespace, also: tuple = ()) -> int:
    """body(args) as a script runs it: 0, or for bad input (COMMAND_ERRORS, and the errors in also) one line on
    stderr, error: <message>, and 2."""
    try:
        body(args)
    except COMMAND_ERRORS + also as err:
        message = err.args[0] if isinstance(err, KeyError) and err.args else err
        print(f"error: {message}", file=sys.stderr)
        return 2
    return 0
