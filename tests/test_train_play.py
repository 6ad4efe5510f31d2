"""scripts/train.py and scripts/play.py end to end on the CPU.

Covers the run folder, resume, success table, MP4, exports, checkpoints from elsewhere and errors.
"""
import json
import math
import os
import re
import signal
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import pytest
import torch

from conftest import make_cpu_env
from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.utils.evaluation import Z_95, evaluate_policy, wilson_interval

TASK = "franka_grasp_snn"  # the spiking actor-critic trains (checked in test_train_writes_checkpoint_and_configs)
EXPERIMENT = "franka_grasp_snn"
NUM_ENVS = 16
SHORT = "env.episode_length_s=0.5"  # 25 decisions per episode keeps every run short
STEPS_PER_ITERATION = 24  # runner.num_steps_per_env


def run_script(script, *args, log_dir, timeout=300):
    """Run scripts/<script> on the CPU in a subprocess with GRASP_GYM_LOG_DIR=log_dir; returns CompletedProcess."""
    env = dict(os.environ, GRASP_GYM_LOG_DIR=str(log_dir), PYTHONUNBUFFERED="1")
    cmd = [sys.executable, os.path.join(GRASP_GYM_ROOT_DIR, "scripts", script), "--sim_device", "cpu", *args]
    return subprocess.run(cmd, env=env, cwd=GRASP_GYM_ROOT_DIR, capture_output=True, text=True, timeout=timeout)


def snapshot(root):
    """path -> (size, mtime_ns) of every file under root."""
    out = {}
    for folder, _, files in os.walk(root):
        for name in files:
            st = os.stat(os.path.join(folder, name))
            out[os.path.join(folder, name)] = (st.st_size, st.st_mtime_ns)
    return out


def run_dirs(log_dir):
    """Run folders of the experiment, oldest first."""
    root = os.path.join(log_dir, EXPERIMENT)
    return [os.path.join(root, d) for d in sorted(os.listdir(root))]


def load_ckpt(path):
    """A checkpoint dict as rsl-rl saved it (tensors and plain containers only)."""
    return torch.load(path, weights_only=True, map_location="cpu")


@pytest.fixture(scope="module")
def log_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("logs")


@pytest.fixture(scope="module")
def first_run(log_dir):
    """A 2-iteration training run; returns (process, its folder)."""
    p = run_script("train.py", "--task", TASK, "--num_envs", str(NUM_ENVS), "--max_iterations", "2",
                   "--run_name", "first", "--set", SHORT, log_dir=log_dir)
    assert p.returncode == 0, p.stderr[-3000:]
    (run,) = run_dirs(log_dir)
    return p, run


@pytest.fixture(scope="module")
def trained(first_run):
    """The folder of the 2-iteration training run."""
    return first_run[1]


@pytest.fixture(scope="module")
def resumed(log_dir, trained):
    """A 2-iteration run resumed from the latest checkpoint; returns its folder."""
    before = snapshot(trained)
    p = run_script("train.py", "--task", TASK, "--num_envs", str(NUM_ENVS), "--max_iterations", "2", "--resume",
                   "--run_name", "resumed", "--set", SHORT, log_dir=log_dir)
    assert p.returncode == 0, p.stderr[-3000:]
    assert snapshot(trained) == before  # the parent run is left as it was
    runs = run_dirs(log_dir)
    assert len(runs) == 2 and runs[0] == trained
    return runs[1]


@pytest.fixture(scope="module")
def played(log_dir, resumed):
    """play.py on the latest run with video (2 worlds) and the default exports; returns (process, run folder)."""
    p = run_script("play.py", "--task", TASK, "--num_envs", str(NUM_ENVS), "--episodes", "16", "--set", SHORT,
                   "--video", "--video_envs", "2", "--export", "--geometry", log_dir=log_dir)
    assert p.returncode == 0, p.stderr[-3000:]
    return p, resumed


# ------------------------------------------------------------------------------------------------ train / resume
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
    assert ckpt["infos"]["env_state"]["curriculum"]["t"] == 2 * STEPS_PER_ITERATION


def test_train_output_is_short_and_says_what_to_run_next(first_run):
    p, run = first_run
    out = p.stdout + p.stderr
    assert not re.search(r"^Module .* load on device", out, re.M)  # warp's ~40 lines need --verbose
    assert "Could not find git repository" not in out  # rsl-rl's pip install is not a checkout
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
    assert resumed.endswith("_resumed") and sorted(f for f in os.listdir(resumed) if f.endswith(".pt")) == \
        ["model_3.pt"]
    parent, child = load_ckpt(os.path.join(trained, "model_1.pt")), load_ckpt(os.path.join(resumed, "model_3.pt"))
    assert parent["iter"] == 1 and child["iter"] == 3
    # the counters continue from the parent's 48 steps instead of restarting at 0
    assert child["infos"]["env_state"]["common_step_counter"] == 4 * STEPS_PER_ITERATION
    assert child["infos"]["env_state"]["curriculum"]["t"] == 4 * STEPS_PER_ITERATION
    count = lambda c: int(c["actor_state_dict"]["obs_normalizer.count"])  # noqa: E731
    assert count(parent) == 2 * STEPS_PER_ITERATION * NUM_ENVS and count(child) == 2 * count(parent)
    adam_step = lambda c: float(c["optimizer_state_dict"]["state"][0]["step"])  # noqa: E731
    assert adam_step(child) == 2 * adam_step(parent) > 0


def test_ctrl_c_saves_a_checkpoint(tmp_path):
    env = dict(os.environ, GRASP_GYM_LOG_DIR=str(tmp_path), PYTHONUNBUFFERED="1")
    cmd = [sys.executable, os.path.join(GRASP_GYM_ROOT_DIR, "scripts", "train.py"), "--sim_device", "cpu",
           "--task", TASK, "--num_envs", "4", "--max_iterations", "1000", "--set", SHORT]
    # a shell that starts the suite in the background hands SIGINT down as ignored: give the child the default
    p = subprocess.Popen(cmd, env=env, cwd=GRASP_GYM_ROOT_DIR, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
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


# ------------------------------------------------------------------------------------------------ play
def test_play_prints_success_table_and_writes_eval_json(played):
    p, run = played
    out = p.stdout
    for label in ("grasp success rate", "lift success rate", "mean episode return", "mean time to grasp"):
        assert label in out
    assert re.search(r"grasp success rate\s+\d+\.\d\d %\s+\[95 % CI\s+\d+\.\d\d – \s*\d+\.\d\d %\]", out)
    # the progress bars; the evaluation's counts decisions (25 per episode), so it moves from the first step
    assert re.search(r"evaluate: .*\| *\d+/25 ", p.stderr) and "video" in p.stderr
    with open(os.path.join(run, "eval_model_3_16ep.json")) as f:  # one file per checkpoint and episode count
        result = json.load(f)
    assert result["checkpoint"] == os.path.join(run, "model_3.pt") and result["iteration"] == 3
    assert result["episodes"] == 16 and result["num_envs"] == NUM_ENVS and result["episode_length_s"] == 0.5
    assert result["steps"] == 25  # one episode per world: every world's first episode ends by its time-out
    for key in ("grasp", "lift"):
        k = result[f"{key}_successes"]
        assert result[f"{key}_rate"] == k / 16
        assert result[f"{key}_ci"] == pytest.approx(list(wilson_interval(k, 16)))
    assert result["lift_successes"] <= result["grasp_successes"]  # lifted implies grasped
    assert math.isfinite(result["mean_return"]) and result["episodes_per_s"] > 0


def test_play_geometry_traces_the_episode_up_to_its_time_out(played):
    p, run = played
    with open(os.path.join(run, "geometry_model_3.json")) as f:
        trace = json.load(f)
    # 25-decision episodes: decisions 1..24 are traced, the 25th is the time-out that resets every world
    assert [r["decision"] for r in trace["rows"]] == list(range(1, 25))
    assert trace["checkpoint"] == os.path.join(run, "model_3.pt") and trace["num_envs"] == NUM_ENVS
    assert "| decision | alive | d_mid |" in p.stdout and "| 24 |" in p.stdout


def test_play_video_has_one_frame_per_decision(played):
    import imageio.v2 as imageio

    p, run = played
    path = os.path.join(run, "play_model_3.mp4")
    assert os.path.getsize(path) > 1000 and not any(".partial" in f for f in os.listdir(run))
    reader = imageio.get_reader(path, format="FFMPEG")
    frames = [frame for frame in reader]
    reader.close()
    assert len(frames) == 25  # --video_steps defaults to one episode of 0.5 s at 50 Hz
    assert frames[0].shape == (480, 2 * 640, 3)  # two worlds side by side
    assert frames[0].std() > 5 and abs(frames[0][:, :640].astype(float) - frames[0][:, 640:]).mean() > 0.5
    assert "MUJOCO_GL=" in p.stdout


def test_play_exports_reproduce_the_policy(played):
    import onnx

    import grasp_gym.envs  # noqa: F401  (registers the tasks; importing task_registry first is circular)
    from grasp_gym.utils.helpers import get_args
    from grasp_gym.utils.task_registry import task_registry

    _, run = played
    exported = os.path.join(run, "exported", "model_3")
    assert sorted(os.listdir(exported)) == ["policy.onnx", "policy.pt"]  # ONNX weights embedded, no .data file
    jit_path, onnx_path = os.path.join(exported, "policy.pt"), os.path.join(exported, "policy.onnx")
    env = make_cpu_env(4, TASK, **{"env.episode_length_s": 0.5})
    runner, _ = task_registry.make_alg_runner(env, TASK, args=get_args(argv=["--sim_device", "cpu"]), log_root=None)
    runner.load(os.path.join(run, "model_3.pt"))
    policy = runner.get_inference_policy(device="cpu")
    obs_rows, ref_rows = [], []
    with torch.inference_mode():
        obs = env.reset()
        for _ in range(3):  # a few steps, so the observations are not all reset states
            actions = policy(obs)
            obs_rows.append(obs["policy"].clone())
            ref_rows.append(actions.clone())
            obs, _, _, _ = env.step(actions)
    x, ref = torch.cat(obs_rows), torch.cat(ref_rows)
    assert ref.abs().max() > 1e-3 and not torch.allclose(ref[0], ref[-1])
    jit = torch.jit.load(jit_path)
    torch.testing.assert_close(jit(x), ref, atol=1e-5, rtol=1e-5)
    onnx.checker.check_model(onnx_path)
    try:
        import onnxruntime

        session = onnxruntime.InferenceSession(onnx_path)
        run_onnx = lambda row: session.run(None, {"obs": row})[0]  # noqa: E731
    except ImportError:  # onnx's own reference interpreter runs the graph when onnxruntime is absent
        from onnx.reference import ReferenceEvaluator

        evaluator = ReferenceEvaluator(onnx.load(onnx_path))
        run_onnx = lambda row: evaluator.run(None, {"obs": row})[0]  # noqa: E731
    out = torch.cat([torch.as_tensor(run_onnx(x[i:i + 1].numpy())) for i in range(len(x))])  # batch 1 graph
    torch.testing.assert_close(out, ref, atol=1e-5, rtol=1e-5)


def test_play_curve_evaluates_every_checkpoint_oldest_first(log_dir, trained, played):
    # --load_run takes a run folder relative to the working directory too (here the repository root)
    p = run_script("play.py", "--task", TASK, "--num_envs", "4", "--episodes", "4", "--set", SHORT, "--load_run",
                   os.path.relpath(trained, GRASP_GYM_ROOT_DIR), "--curve", "--no_progress", log_dir=log_dir)
    assert p.returncode == 0, p.stderr[-3000:]
    with open(os.path.join(trained, "eval_curve_model_1_4ep.json")) as f:
        curve = json.load(f)
    points = curve["points"]
    assert curve["episodes_per_point"] == 4 and [pt["iteration"] for pt in points] == [0, 1]
    assert [os.path.basename(pt["checkpoint"]) for pt in points if "checkpoint" in pt] == ["model_1.pt"]
    for pt in points:
        assert pt["episodes"] == 4 and pt["grasp_rate"] == pt["grasp_successes"] / 4
    with open(os.path.join(trained, "eval_model_1_4ep.json")) as f:  # the final point is the run's evaluation
        assert json.load(f) == points[-1]


# ------------------------------------------------------------------------------------------------ nothing lost
def test_an_evaluation_is_never_replaced_without_force(log_dir, trained, played):
    """The CPU default evaluates one episode per env (64, under a minute); a second identical call refuses to
    replace its file, --force replaces it."""
    play = lambda *extra: run_script("play.py", "--task", TASK, "--set", SHORT, "--checkpoint_path",  # noqa: E731
                                     os.path.join(trained, "model_1.pt"), "--no_progress", *extra, log_dir=log_dir)
    p = play()
    assert p.returncode == 0, p.stderr[-3000:]
    assert "evaluating 64 episodes (the CPU default: one episode per env; --episodes to change)" in p.stdout
    path = os.path.join(trained, "eval_model_1_64ep.json")
    before = os.stat(path).st_mtime_ns
    again = play()
    (error,) = [line for line in again.stderr.splitlines() if "error:" in line]
    assert again.returncode == 2 and f"{path} exists: pass --force to replace it" in error
    assert os.stat(path).st_mtime_ns == before
    assert play("--force").returncode == 0 and os.stat(path).st_mtime_ns > before


def test_export_and_video_without_an_evaluation(log_dir, trained):
    before = set(os.listdir(trained))
    p = run_script("play.py", "--task", TASK, "--num_envs", "2", "--set", SHORT, "--checkpoint_path",
                   os.path.join(trained, "model_0.pt"), "--no_eval", "--export", "jit", "--video", "--video_steps", "3",
                   "--no_progress", log_dir=log_dir)
    assert p.returncode == 0, p.stderr[-3000:]
    assert "evaluating" not in p.stdout
    assert set(os.listdir(trained)) - before == {"play_model_0.mp4", "exported"}  # no eval_*.json
    assert os.listdir(os.path.join(trained, "exported")) == ["model_0"]


def test_a_gpu_checkpoint_from_elsewhere_plays_and_resumes_on_the_cpu(tmp_path):
    """pretrained/ holds checkpoints trained on an H100 (capturable CUDA Adam): both work on the CPU, and playing
    writes under the log root, never into the tracked folder."""
    checkpoint = os.path.join("pretrained", "franka_grasp_snn_seed3", "model_299.pt")
    tracked = snapshot(os.path.join(GRASP_GYM_ROOT_DIR, "pretrained"))
    p = run_script("play.py", "--task", TASK, "--num_envs", "2", "--episodes", "2", "--set", SHORT,
                   "--checkpoint_path", checkpoint, "--no_progress", log_dir=tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    with open(tmp_path / "play" / "pretrained_franka_grasp_snn_seed3" / "eval_model_299_2ep.json") as f:
        assert json.load(f)["iteration"] == 299
    p = run_script("train.py", "--task", TASK, "--num_envs", "4", "--max_iterations", "1", "--set", SHORT,
                   "--checkpoint_path", checkpoint, log_dir=tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    (run,) = run_dirs(tmp_path)
    parent, child = load_ckpt(os.path.join(GRASP_GYM_ROOT_DIR, checkpoint)), load_ckpt(os.path.join(run, "model_300.pt"))
    assert child["iter"] == 300 and "Learning iteration 300/301" in p.stdout
    updates = 5 * 4  # num_learning_epochs x num_mini_batches of the one iteration
    steps = lambda c: float(c["optimizer_state_dict"]["state"][0]["step"])  # noqa: E731
    assert steps(child) == steps(parent) + updates  # Adam's state came along, moved to the CPU
    assert snapshot(os.path.join(GRASP_GYM_ROOT_DIR, "pretrained")) == tracked


def test_a_pickled_payload_in_a_checkpoint_never_runs(tmp_path):
    marker = tmp_path / "payload_ran"
    evil = tmp_path / "model_7.pt"
    torch.save({"actor_state_dict": _Payload(f"touch {marker}"), "iter": 7}, evil)
    for script in ("play.py", "train.py"):
        p = run_script(script, "--task", TASK, "--num_envs", "2", "--checkpoint_path", str(evil),
                       log_dir=tmp_path / "logs")
        errors = [line for line in p.stderr.splitlines() if "error:" in line]
        assert p.returncode == 2 and len(errors) == 1, p.stderr[-2000:]
        assert f"refused {evil}: it holds a pickled object (posix.system)" in errors[0]
        assert not marker.exists()
    assert not (tmp_path / "logs").exists()  # the failed resume left no run folder


class _Payload:
    """Unpickling this calls os.system(command): what a checkpoint from an untrusted source can hold."""

    def __init__(self, command):
        self.command = command

    def __reduce__(self):
        return os.system, (self.command,)


# ------------------------------------------------------------------------------------------------ evaluation
def test_wilson_interval():
    n = 16
    assert wilson_interval(0, n) == pytest.approx((0.0, Z_95**2 / (n + Z_95**2)))  # closed form at k = 0
    assert wilson_interval(8, 10) == pytest.approx((0.4902, 0.9433), abs=1e-4)  # textbook value
    lo, hi = wilson_interval(3, 20)
    assert wilson_interval(17, 20) == pytest.approx((1 - hi, 1 - lo))  # symmetric in k <-> n - k
    assert wilson_interval(0, 0) == (0.0, 1.0)


def test_evaluate_counts_each_episode_once_and_reads_flags_before_reset():
    env = make_cpu_env(4, TASK, **{"env.episode_length_s": 0.2})
    last = env.max_episode_length - 1
    zeros = torch.zeros(env.num_envs, env.num_actions)
    even = torch.arange(env.num_envs) % 2 == 0

    def policy(obs):
        # before each episode's last decision, mark the even worlds as grasped at decision 3; the env clears the
        # flags in the reset inside that same step, so only flags taken before the reset can count them
        mark = (env.episode_length_buf == last) & even
        env.grasp_success |= mark
        env.time_to_grasp[mark] = 3
        return zeros

    result = evaluate_policy(env, policy, num_episodes=10, progress=False)
    # quotas 3, 3, 2, 2: worlds 0 and 1 run three episodes, so the evaluation takes exactly 3 episode lengths
    assert result["episodes"] == 10 and result["steps"] == 3 * env.max_episode_length
    assert result["terminated"] == 0
    assert result["grasp_successes"] == 3 + 2 and result["lift_successes"] == 0  # worlds 0 and 2
    assert result["grasp_ci"] == pytest.approx(list(wilson_interval(5, 10)))
    assert result["mean_time_to_grasp_s"] == pytest.approx(3 * env.dt)
    assert not env.grasp_success.any()  # cleared by the env: reading it after step() would have counted 0
    json.dumps(result)  # JSON-serializable as returned


def test_evaluate_splits_the_return_into_its_reward_terms():
    env = make_cpu_env(4, TASK, **{"env.episode_length_s": 0.1})  # 5 decisions per episode
    zeros = torch.zeros(env.num_envs, env.num_actions)
    for _ in range(3):  # half an episode before the evaluation: its reset must not carry these sums over
        env.step(zeros)
    result = evaluate_policy(env, lambda obs: zeros, num_episodes=8, progress=False)
    terms = {k[len("mean_return_"):]: v for k, v in result.items() if k.startswith("mean_return_")}
    assert set(terms) == set(env.reward_scales)  # prox_align, grip_geom, task, pose, pose_penalty
    # the reward is the sum of its terms (only_positive_rewards is off), so the term returns add up to the return
    assert sum(terms.values()) == pytest.approx(result["mean_return"], rel=1e-5)
    assert terms["task"] == 0.0  # nothing is grasped: the gripper starts about 0.5 m from the cube (d_mid)
    assert terms["prox_align"] > 0.0 and terms["pose_penalty"] <= 0.0  # 1 - tanh(.) > 0; the penalty is minus a norm


# ------------------------------------------------------------------------------------------------ bad input
ANN_CHECKPOINT = os.path.join(GRASP_GYM_ROOT_DIR, "pretrained", "franka_grasp_ann_seed1", "model_299.pt")
BAD_INPUT = [
    ("train.py", ["--task", "no_such_task"], r"unknown task 'no_such_task'; registered tasks: .*franka_grasp_snn"),
    ("play.py", ["--task", "no_such_task"], r"unknown task 'no_such_task'; registered tasks: .*franka_grasp_snn"),
    ("train.py", ["--num_envs", "0"], r"--num_envs: must be a positive integer, got 0"),
    ("play.py", ["--num_envs", "-3"], r"--num_envs: must be a positive integer, got -3"),
    ("train.py", ["--set", "env.no_such_field=1"], r"'env' has no field 'no_such_field'"),
    ("play.py", ["--set", "env.no_such_field=1"], r"'env' has no field 'no_such_field'"),
    ("train.py", ["--set", "rewards.scales.task=nan"], r"rewards\.scales\.task = nan: config numbers must be finite"),
    ("train.py", ["--set", "rewards.scales.task=1e999"], r"rewards\.scales\.task = inf: config numbers must be"),
    ("train.py", ["--set", "sim.dt=-0.01"], r"sim\.dt = -0\.01: must be > 0 and <= 0\.1"),
    ("play.py", ["--set", "train.algorithm.gamma=2"], r"train\.algorithm\.gamma = 2\.0: must be > 0 and <= 1"),
    ("train.py", ["--resume", "--experiment_name", "nothing_here"], r"no runs in \S*nothing_here"),
    ("play.py", ["--experiment_name", "nothing_here"], r"no runs in \S*nothing_here"),
    ("play.py", ["--load_run", "no_such_run"], r"run 'no_such_run' not found: no folder \S*no_such_run"),
    ("play.py", ["--checkpoint", "999"], r"no model_999\.pt in \S*_resumed \(saved iterations: 3\)"),
    ("play.py", ["--export", "jit,bogus"], r"unknown export format 'bogus'; available: jit, onnx"),
    ("train.py", ["--checkpoint_path", "{bad}/corrupt.pt"], r"cannot read \S*corrupt\.pt: not a torch checkpoint"),
    ("play.py", ["--checkpoint_path", "{bad}/corrupt.pt"], r"cannot read \S*corrupt\.pt: not a torch checkpoint"),
    ("train.py", ["--checkpoint_path", "{bad}/no_such.pt"], r"no checkpoint file \S*no_such\.pt"),
    ("train.py", ["--checkpoint_path", "{bad}/weights.pt"], r"weights\.pt is not an rsl-rl policy checkpoint: it has "
                                                            r"no actor_state_dict, critic_state_dict"),
    # an ANN checkpoint for the SNN task: its layers do not fit the spiking models
    ("train.py", ["--checkpoint_path", ANN_CHECKPOINT], r"model_299\.pt does not fit the models of this task \("),
    ("play.py", ["--checkpoint_path", ANN_CHECKPOINT], r"model_299\.pt does not fit the models of this task \("),
]


BAD_IDS = [f"{s}:{' '.join(a)}" for s, a, _ in BAD_INPUT]


@pytest.fixture(scope="module")
def bad_runs(log_dir, resumed, tmp_path_factory):
    """Run every BAD_INPUT case (4 at a time: they are mostly imports) against the log folder of the runs above;
    returns (id -> CompletedProcess, whether the log folder stayed the same)."""
    bad = tmp_path_factory.mktemp("bad_checkpoints")
    (bad / "corrupt.pt").write_bytes(b"not a checkpoint" * 64)
    torch.save({"weight": torch.zeros(3)}, bad / "weights.pt")  # a torch file, but no policy
    before = snapshot(log_dir)

    def run(case):
        args = [a.replace("{bad}", str(bad)) for a in case[1]]
        return run_script(case[0], "--task", TASK, "--num_envs", "2", "--set", SHORT, *args, log_dir=log_dir)

    with ThreadPoolExecutor(max_workers=4) as pool:
        results = dict(zip(BAD_IDS, pool.map(run, BAD_INPUT)))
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
    p = run_script("train.py", "--task", TASK, "--num_envs", "2", "--max_iterations", "1",
                   log_dir=blocker / "logs")
    errors = [line for line in p.stderr.splitlines() if "error:" in line]
    assert p.returncode == 2 and len(errors) == 1, p.stderr[-2000:]
    assert re.search(r"cannot create log directory \S*not_a_folder/logs/franka_grasp_snn/", errors[0])
    assert blocker.read_text() == "keep me\n" and os.listdir(tmp_path) == ["not_a_folder"]


def test_learn_flushes_the_tensorboard_writer_after_its_last_scalar(tmp_path, monkeypatch):
    """A SummaryWriter writes from a thread and flushes every 10 s; a process that exits right after learn() (the
    training subprocesses of experiment.py) must not lose the last scalars, so learn() flushes at its end."""
    from torch.utils.tensorboard import SummaryWriter

    import grasp_gym.envs  # noqa: F401  (registers the tasks)
    from grasp_gym.utils.helpers import get_args
    from grasp_gym.utils.run_logs import read_scalars
    from grasp_gym.utils.task_registry import task_registry

    calls = []
    for name in ("add_scalar", "flush"):
        original = getattr(SummaryWriter, name)

        def spy(self, *a, _name=name, _original=original, **k):
            calls.append(_name)
            return _original(self, *a, **k)

        monkeypatch.setattr(SummaryWriter, name, spy)
    args = get_args(argv=["--task", TASK, "--num_envs", "4", "--sim_device", "cpu", "--max_iterations", "2",
                          "--set", SHORT])
    env, _ = task_registry.make_env(name=TASK, args=args)
    runner, _ = task_registry.make_alg_runner(env=env, name=TASK, args=args, log_root=str(tmp_path))
    runner.learn(num_learning_iterations=2)
    assert "add_scalar" in calls and calls[-1] == "flush"
    assert sorted(read_scalars(runner.logger.log_dir)["Perf/collection_time"]) == [0, 1]
