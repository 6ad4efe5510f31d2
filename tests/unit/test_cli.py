"""The scripts' command line: flags, the configs it changes (once, in order), devices, the checkpoint it names."""

import os

import pytest
import torch
from small_configs import ChildCfg, SmallPPO

from grasp_gym.cli import (
    apply_args,
    checkpoint_to_load,
    parse_args,
    parse_device,
    parse_flags,
    parse_modes,
    run_command,
)


def cpu_args(*argv):
    """Parsed command line on the CPU device."""
    return parse_args(argv=["--sim_device", "cpu", *argv])


def test_flags_and_extra_flags(capsys):
    args = parse_args(
        [{"name": "--video", "action": "store_true", "help": "record"}],
        argv=[
            "--sim_device",
            "cpu",
            "--num_envs",
            "32",
            "--set",
            "sim.dt=0.01",
            "--set",
            "train.seed=3",
            "--video",
            "--resume",
            "--load_run",
            "-1",
            "--checkpoint",
            "50",
        ],
    )
    assert args.task == "franka_grasp_snn" and args.num_envs == 32 and args.video and args.resume
    assert args.overrides == ["sim.dt=0.01", "train.seed=3"] and args.rl_device == "cpu"
    for bad in (["--num_envs", "0"], ["--sim_device", "tpu"], ["--set", "nonsense"]):
        with pytest.raises(SystemExit) as exc:
            parse_args(argv=bad)
        assert exc.value.code == 2
    assert "--sim_device" in capsys.readouterr().err  # argparse-style one-line error names the flag


def _at_most(args):
    """A check of parse_flags: fills in a default, refuses a value."""
    args.size = 4 if args.size is None else args.size
    if args.size > 10:
        raise ValueError(f"--size {args.size} is more than 10")


def test_a_scripts_own_flags_and_modes_with_their_check(capsys):
    flags = [{"name": "--size", "type": int, "default": None}, {"name": "--out", "default": "x"}]
    args = parse_flags(flags, ["--out", "y"], check=_at_most)
    assert (args.size, args.out) == (4, "y") and not hasattr(args, "task")  # only its own flags
    modes = {"grow": ("make it bigger", flags), "show": ("print it", [{"name": "--wide", "action": "store_true"}])}
    assert parse_modes(modes, ["show", "--wide"]).wide and parse_modes(modes, ["grow"], check=_at_most).size == 4
    for call in (
        lambda: parse_flags(flags, ["--size", "11"], check=_at_most),
        lambda: parse_modes(modes, ["show", "--size", "3"]),
    ):
        with pytest.raises(SystemExit) as exc:
            call()
        assert exc.value.code == 2
    errors = capsys.readouterr().err.splitlines()
    assert len(errors) == 2 and "error: --size 11 is more than 10 (see --help)" in errors[0]
    assert "unrecognized arguments: --size 3" in errors[1]


def _fails_with(error):
    """A script's body that meets bad input: raises error."""

    def body(args):
        raise error

    return body


def test_a_scripts_body_meets_bad_input_with_one_line_and_exit_2(capsys):
    ran = []
    assert run_command(ran.append, "args") == 0 and ran == ["args"]
    assert run_command(_fails_with(ValueError("--chunk must be positive")), None) == 2
    assert run_command(_fails_with(FileNotFoundError("no checkpoint file a.pt")), None) == 2
    # a KeyError's message as it was written, not its repr in quotes
    assert run_command(_fails_with(KeyError("the scene has no geom named 'pad'")), None) == 2
    assert run_command(_fails_with(ImportError("no module named snntorch")), None, also=(ImportError,)) == 2
    assert capsys.readouterr().err.splitlines() == [
        "error: --chunk must be positive",
        "error: no checkpoint file a.pt",
        "error: the scene has no geom named 'pad'",
        "error: no module named snntorch",
    ]
    with pytest.raises(ImportError):  # not bad input unless the script says so: a traceback
        run_command(_fails_with(ImportError("no module named snntorch")), None)


def test_apply_args_sets_every_field_once():
    env_cfg, train_cfg = ChildCfg(), SmallPPO()
    args = cpu_args(
        "--num_envs",
        "5",
        "--seed",
        "11",
        "--max_iterations",
        "3",
        "--experiment_name",
        "x",
        "--run_name",
        "r",
        "--resume",
        "--load_run",
        "run_a",
        "--checkpoint",
        "20",
        "--set",
        "rewards.task.scale=4.0",
        "--set",
        "env.num_envs=6",
    )
    apply_args(args, env_cfg, train_cfg)
    assert env_cfg.env.num_envs == 6  # --set comes after the flags
    assert env_cfg.rewards.task.scale == 4.0
    r = train_cfg.runner
    assert (train_cfg.seed, r.max_iterations, r.experiment_name, r.run_name) == (11, 3, "x", "r")
    assert (r.resume, r.load_run, r.checkpoint) == (True, "run_a", 20)
    train_cfg.runner.resume = True
    apply_args(cpu_args("--load_run", "-1"), ChildCfg(), train_cfg)
    assert train_cfg.runner.load_run == -1 and train_cfg.runner.resume is True  # no --resume keeps the cfg's


def test_cpu_sizes_unless_a_flag_names_them(capsys):
    env_cfg, train_cfg = ChildCfg(), SmallPPO()
    apply_args(cpu_args(), env_cfg, train_cfg)
    assert env_cfg.env.num_envs == ChildCfg().env.cpu_num_envs == 64
    assert train_cfg.runner.max_iterations == SmallPPO().runner.cpu_max_iterations == 30
    why = "sim_device is cpu" if torch.cuda.is_available() else "no CUDA device"
    assert capsys.readouterr().out.splitlines() == [
        f"running on the CPU ({why}): 64 envs (--num_envs to change), 30 iterations (--max_iterations to change), "
        "1 torch thread (OMP_NUM_THREADS to change)"
    ]
    apply_args(cpu_args(), ChildCfg(), SmallPPO(), trains=False)  # play, say: no iterations to speak of
    assert capsys.readouterr().out.splitlines() == [
        f"running on the CPU ({why}): 64 envs (--num_envs to change), 1 torch thread (OMP_NUM_THREADS to change)"
    ]
    env_cfg, train_cfg = ChildCfg(), SmallPPO()
    apply_args(cpu_args("--num_envs", "100", "--max_iterations", "40"), env_cfg, train_cfg)
    assert env_cfg.env.num_envs == 100 and train_cfg.runner.max_iterations == 40


def test_bad_numbers_fail_when_applied():
    with pytest.raises(ValueError, match=r"rewards\.task\.scale = nan: config numbers must be finite"):
        apply_args(cpu_args("--set", "rewards.task.scale=nan"), ChildCfg(), SmallPPO())


def test_parse_device():
    assert parse_device("cpu") == "cpu" and parse_device(" CPU ") == "cpu"
    for bad in ("gpu", "cuda:x", "cuda:-1", ""):
        with pytest.raises(ValueError, match="invalid device"):
            parse_device(bad)
    if not torch.cuda.is_available():
        with pytest.raises(ValueError, match="CUDA is not available"):
            parse_device("cuda:0")


def test_the_checkpoint_to_load(tmp_path, monkeypatch):
    monkeypatch.setenv("GRASP_GYM_LOG_DIR", str(tmp_path))
    run = tmp_path / "unit" / "2024-01-01_00-00-00"
    run.mkdir(parents=True)
    for it in (0, 5):
        (run / f"model_{it}.pt").write_bytes(b"")
    train_cfg = SmallPPO()
    assert checkpoint_to_load(cpu_args(), train_cfg) == str(run / "model_5.pt")
    train_cfg.runner.checkpoint = 0
    assert checkpoint_to_load(cpu_args(), train_cfg) == str(run / "model_0.pt")
    elsewhere = os.path.join("some", "where", "policy.pt")  # any name and place, made absolute
    assert checkpoint_to_load(cpu_args("--checkpoint_path", elsewhere), train_cfg) == os.path.abspath(elsewhere)
