"""scripts/train.py end to end on the CPU: the run folder, its output, resume, Ctrl-C, errors."""

import json
import os
import re
import signal
import subprocess
import sys

from helpers import (
    NUM_ENVS,
    SHORT,
    STEPS_PER_ITERATION,
    TASK,
    load_ckpt,
    run_script,
)

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.lab.run_logs import read_scalars


def test_train_writes_checkpoint_and_configs(trained):
    files = set(os.listdir(trained))
    assert trained.endswith("_first") and re.match(r"\d{4}-\d\d-\d\d_\d\d-\d\d-\d\d_first$", os.path.basename(trained))
    assert {"model_0.pt", "model_1.pt", "env_cfg.yaml", "env_cfg.json", "train_cfg.yaml", "train_cfg.json"} <= files
    assert any(f.startswith("events.out.tfevents") for f in files)
    with open(os.path.join(trained, "env_cfg.json")) as f:
        env_cfg = json.load(f)
    assert env_cfg["env"]["num_envs"] == NUM_ENVS and env_cfg["env"]["episode_length_s"] == 0.5
    with open(os.path.join(trained, "train_cfg.json")) as f:
        assert json.load(f)["actor"]["class_name"] == "grasp_gym.modules.spiking:SpikingModel"
    ckpt = load_ckpt(os.path.join(trained, "model_1.pt"))
    assert ckpt["iter"] == 1
    assert ckpt["infos"]["env_state"]["common_step_counter"] == 2 * STEPS_PER_ITERATION
    assert ckpt["infos"]["env_state"] == {"common_step_counter": 2 * STEPS_PER_ITERATION}  # the curriculum's clock too


def test_train_output_is_short_and_says_what_to_run_next(first_run):
    p, run = first_run
    out = p.stdout + p.stderr
    assert not re.search(r"^Module .* load on device", out, re.M)  # warp's ~40 lines need --verbose
    assert "Could not find git repository" not in out  # rsl-rl's pip install is not a checkout
    assert "Warp CUDA warning" not in out  # warp's no-driver line: one line of ours says where it runs instead
    assert [line for line in p.stdout.splitlines() if "CPU" in line] == [
        "running on the CPU (no CUDA device): 1 torch thread (OMP_NUM_THREADS to change)"
    ]
    assert p.stdout.rstrip().splitlines()[-2:] == [
        f"[train] done: the policy is {run}/model_1.pt",
        f"[train] next, evaluate it: python scripts/play.py --task={TASK} --checkpoint_path={run}/model_1.pt "
        f"--set {SHORT}",
    ]


def test_resume_restores_iteration_counters_normalizer_and_optimizer(trained, resumed):
    with open(os.path.join(resumed, "resumed_from.txt")) as f:
        assert f.read().strip() == os.path.join(trained, "model_1.pt")
    # model_1.pt holds iterations 0 and 1: the resumed run runs iterations 2 and 3 and saves the last as model_3.pt,
    # so no checkpoint name of the parent is written again with other contents
    assert resumed.endswith("_resumed") and sorted(f for f in os.listdir(resumed) if f.endswith(".pt")) == [
        "model_3.pt"
    ]
    parent, child = load_ckpt(os.path.join(trained, "model_1.pt")), load_ckpt(os.path.join(resumed, "model_3.pt"))
    assert parent["iter"] == 1 and child["iter"] == 3
    # the counters continue from the parent's 48 steps instead of restarting at 0
    assert child["infos"]["env_state"]["common_step_counter"] == 4 * STEPS_PER_ITERATION
    # the curriculum runs on that counter: the resumed run's first logged step (counter 72 = 3 x the log interval of
    # 24) is step t = 71, where a restart at 0 would have logged t = 23
    assert read_scalars(resumed)["Curriculum/t"] == {2: 71.0, 3: 95.0}
    count = lambda c: int(c["actor_state_dict"]["obs_normalizer.count"])  # noqa: E731
    assert count(parent) == 2 * STEPS_PER_ITERATION * NUM_ENVS and count(child) == 2 * count(parent)
    adam_step = lambda c: float(c["optimizer_state_dict"]["state"][0]["step"])  # noqa: E731
    assert adam_step(child) == 2 * adam_step(parent) > 0


def test_ctrl_c_saves_a_checkpoint(tmp_path):
    env = dict(os.environ, GRASP_GYM_LOG_DIR=str(tmp_path), PYTHONUNBUFFERED="1")
    cmd = [
        sys.executable,
        os.path.join(GRASP_GYM_ROOT_DIR, "scripts", "train.py"),
        "--sim_device",
        "cpu",
        "--task",
        TASK,
        "--num_envs",
        "4",
        "--max_iterations",
        "1000",
        "--set",
        SHORT,
    ]
    # a shell that starts the suite in the background hands SIGINT down as ignored: give the child the default
    p = subprocess.Popen(
        cmd,
        env=env,
        cwd=GRASP_GYM_ROOT_DIR,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    try:
        for line in p.stdout:
            if "Learning iteration 1/1000" in line:  # iteration 0 is done and saved, iteration 1 runs
                break
        p.send_signal(signal.SIGINT)
        out, _ = p.communicate(timeout=120)
    finally:
        p.kill()
    assert p.returncode == 130, out[-2000:]
    # the last completed iteration is saved under its own number (the one running is not: it may be half done)
    match = re.search(r"\[train\] interrupted: saved (\S+model_(\d+)\.pt)", out)
    assert match and os.path.isfile(match.group(1)) and int(match.group(2)) >= 1
    assert load_ckpt(match.group(1))["iter"] == int(match.group(2))


def test_train_py_distributed_without_torchrun_exits_with_one_line(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("WORLD_SIZE", "RANK", "LOCAL_RANK")}
    p = run_script("train.py", "--distributed", "--task=franka_grasp_snn", log_dir=tmp_path, env=env)
    assert p.returncode == 2
    assert p.stderr.strip().splitlines()[-1].startswith("error: --distributed needs torchrun")
    assert os.listdir(tmp_path) == []  # nothing written
