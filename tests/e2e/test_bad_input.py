"""Bad input to train.py and play.py: one line on stderr, exit 2, nothing created, changed or removed."""

import os
import re

import pytest
import torch
from helpers import (
    SHORT,
    TASK,
    run_script,
    run_scripts,
    snapshot,
)

from grasp_gym import GRASP_GYM_ROOT_DIR

ANN_CHECKPOINT = os.path.join(GRASP_GYM_ROOT_DIR, "pretrained", "franka_grasp_ann_seed1", "model_299.pt")
BAD_INPUT = [
    ("train.py", ["--task", "no_such_task"], r"unknown task 'no_such_task'; registered tasks: .*franka_grasp_snn"),
    ("play.py", ["--task", "no_such_task"], r"unknown task 'no_such_task'; registered tasks: .*franka_grasp_snn"),
    ("train.py", ["--num_envs", "0"], r"--num_envs: must be a positive integer, got 0"),
    ("play.py", ["--num_envs", "-3"], r"--num_envs: must be a positive integer, got -3"),
    ("train.py", ["--set", "env.no_such_field=1"], r"'env' has no field 'no_such_field'"),
    ("play.py", ["--set", "env.no_such_field=1"], r"'env' has no field 'no_such_field'"),
    ("train.py", ["--set", "rewards.task.scale=nan"], r"rewards\.task\.scale = nan: config numbers must be finite"),
    ("train.py", ["--set", "rewards.task.scale=1e999"], r"rewards\.task\.scale = inf: config numbers must be"),
    ("train.py", ["--set", "sim.dt=-0.01"], r"sim\.dt = -0\.01: must be > 0 and <= 0\.1"),
    (
        "train.py",
        ["--task", "franka_grasp_snn_dr", "--set", "domain_rand.body_mass={'cube': (0.5, 0.1)}"],
        r"domain_rand\.body_mass\['cube'\]: low 0\.5 > high 0\.1",
    ),
    ("play.py", ["--set", "train.algorithm.gamma=2"], r"train\.algorithm\.gamma = 2\.0: must be > 0 and <= 1"),
    ("train.py", ["--resume", "--experiment_name", "nothing_here"], r"no runs in \S*nothing_here"),
    ("play.py", ["--experiment_name", "nothing_here"], r"no runs in \S*nothing_here"),
    ("play.py", ["--load_run", "no_such_run"], r"run 'no_such_run' not found: no folder \S*no_such_run"),
    ("play.py", ["--checkpoint", "999"], r"no model_999\.pt in \S*_resumed \(saved iterations: 3\)"),
    ("play.py", ["--export", "jit,bogus"], r"unknown export format 'bogus'; available: jit, onnx"),
    ("train.py", ["--checkpoint_path", "{bad}/corrupt.pt"], r"cannot read \S*corrupt\.pt: not a torch checkpoint"),
    ("play.py", ["--checkpoint_path", "{bad}/corrupt.pt"], r"cannot read \S*corrupt\.pt: not a torch checkpoint"),
    ("train.py", ["--checkpoint_path", "{bad}/no_such.pt"], r"no checkpoint file \S*no_such\.pt"),
    (
        "train.py",
        ["--checkpoint_path", "{bad}/weights.pt"],
        r"weights\.pt is not an rsl-rl policy checkpoint: it has "
        r"no actor_state_dict, critic_state_dict",
    ),
    # an ANN checkpoint for the SNN task: its layers do not fit the spiking models, and the error says whose it is
    (
        "train.py",
        ["--checkpoint_path", ANN_CHECKPOINT],
        r"model_299\.pt does not fit the models of this task \(franka_grasp_snn\): trained on franka_grasp_ann "
        r"\(its run\.yaml\); actor: 4 keys missing from the file \(mlp\.fc_in\.bias, .*\), 4 keys not in this model "
        r"\(mlp\.0\.bias, mlp\.0\.weight, mlp\.2\.bias and 1 more\); critic: ",
    ),
    ("play.py", ["--checkpoint_path", ANN_CHECKPOINT], r"model_299\.pt does not fit the models of this task \(franka"),
]


BAD_IDS = [f"{s}:{' '.join(a)}" for s, a, _ in BAD_INPUT]


@pytest.fixture(scope="module")
def bad_runs(log_dir, resumed, tmp_path_factory):
    """Run every BAD_INPUT case (forked from one interpreter: they are mostly imports) against the log folder of the
    runs above; returns (id -> CompletedProcess, whether the log folder stayed the same)."""
    bad = tmp_path_factory.mktemp("bad_checkpoints")
    (bad / "corrupt.pt").write_bytes(b"not a checkpoint" * 64)
    torch.save({"weight": torch.zeros(3)}, bad / "weights.pt")  # a torch file, but no policy
    before = snapshot(log_dir)

    cases = [
        (script, ["--task", TASK, "--num_envs", "2", "--set", SHORT, *[a.replace("{bad}", str(bad)) for a in args]])
        for script, args, _ in BAD_INPUT
    ]
    results = dict(zip(BAD_IDS, run_scripts(cases, log_dir)))
    return results, snapshot(log_dir) == before


@pytest.mark.parametrize("case", range(len(BAD_INPUT)), ids=BAD_IDS)
def test_bad_input_fails_with_one_line_and_touches_nothing(bad_runs, case):
    results, untouched = bad_runs
    p, pattern = results[BAD_IDS[case]], BAD_INPUT[case][2]
    errors = [line for line in p.stderr.splitlines() if "error:" in line]
    assert p.returncode == 2 and len(errors) == 1, p.stderr[-2000:]
    assert re.search(pattern, errors[0]), errors[0]
    assert untouched  # no bad input created, changed or removed a file under the log folder


def test_unwritable_log_dir_fails_with_one_line(tmp_path):
    blocker = tmp_path / "not_a_folder"
    blocker.write_text("keep me\n")
    p = run_script("train.py", "--task", TASK, "--num_envs", "2", "--max_iterations", "1", log_dir=blocker / "logs")
    errors = [line for line in p.stderr.splitlines() if "error:" in line]
    assert p.returncode == 2 and len(errors) == 1, p.stderr[-2000:]
    assert re.search(r"cannot create log directory \S*not_a_folder/logs/franka_grasp_snn/", errors[0])
    assert blocker.read_text() == "keep me\n" and os.listdir(tmp_path) == ["not_a_folder"]
