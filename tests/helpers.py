"""Helpers shared by the tests: small CPU envs of the registered tasks, scripted states, script runs."""

from __future__ import annotations

import os
import re
import subprocess

import numpy as np
import script_server

from grasp_gym import GRASP_GYM_ROOT_DIR


def make_cpu_env(num_envs=8, task="franka_grasp_snn", **overrides):
    """Build a registered task on the CPU with num_envs worlds; overrides are 'section.field' -> value. Every reset
    is the task's own start unless overrides ask for pre-grasp starts (a training default the tests of the task's
    physics and evaluation must not meet at random: test_pre_grasp.py tests them)."""
    import grasp_gym.envs  # noqa: F401  (registers the tasks)
    from grasp_gym.config import apply_overrides
    from grasp_gym.registry import task_registry

    env_cfg, _ = task_registry.get_cfgs(task)
    env_cfg.env.num_envs = num_envs
    if hasattr(env_cfg.init_state, "pre_grasp"):
        env_cfg.init_state.pre_grasp.share = 0.0
    apply_overrides(env_cfg, None, [f"{k}={v!r}" for k, v in overrides.items()])
    return task_registry.make_env(task, env_cfg, "cpu")


def knock_cube_off(env, world: int) -> None:
    """Put world's cube beyond the table's far edge and below its top: the next step ends its episode (a fall)."""
    import torch

    c = env.cube_qadr
    qpos = env.sim.qpos.clone()
    qpos[world, c : c + 3] = torch.tensor([1.2, 0.0, -0.3], device=qpos.device)
    env.sim.set_state(qpos)


def place_cube(env, pos, yaw=0.0):
    """Put every world's cube at pos (m) with yaw (rad), at rest, and recompute kinematics and geometry."""
    import math

    import torch

    c = env.cube_qadr
    qpos, qvel = env.sim.qpos.clone(), env.sim.qvel.clone()
    qpos[:, c : c + 3] = torch.as_tensor(pos, dtype=torch.float)
    qpos[:, c + 3 : c + 7] = torch.tensor([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])
    qvel[:, env.cube_vadr : env.cube_vadr + 6] = 0.0
    env.sim.set_state(qpos, qvel)
    env._compute_derived()


def closing_axis_yaw(env) -> float:
    """Yaw (rad) of world 0's finger closing axis (the grip site's y axis): a cube at this yaw is square to the pads."""
    import torch

    y_axis = env.sim.site_rotation(env.site_ids["grip_site"])[0, :, 1]
    return float(torch.atan2(y_axis[1], y_axis[0]))


def ee_action_towards(env, target, grip):
    """Proportional end-effector command towards target (m) with a gripper command in [-1, 1]."""
    import torch

    a = torch.zeros(env.num_envs, 7)
    a[:, 0:3] = torch.clamp((target - env.geo.grip_pos) / env.cfg.control.pos_scale, -1.0, 1.0)
    a[:, 6] = grip
    return a


def grasp_script(cube, lift: float = 0.10) -> list:
    """The scripted grasp of a cube at rest below the grip site: (target m, gripper command, decisions) phases of
    hovering above it, descending open, closing, and lifting by `lift`."""
    import torch

    return [
        (cube + torch.tensor([0, 0, 0.12]), 1.0, 60),
        (cube, 1.0, 60),
        (cube, -1.0, 25),
        (cube + torch.tensor([0, 0, lift]), -1.0, 50),
    ]


def display_env(display):
    """os.environ for a child that opens windows on display (the xvfb fixture's), without this process's offscreen
    GL choice."""
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM", "WAYLAND_DISPLAY")}
    env["DISPLAY"] = display
    return env


def run_script(script, *args, log_dir, timeout=300, device="cpu", env=None):
    """Run scripts/<script> with GRASP_GYM_LOG_DIR=log_dir (train.py and play.py on device) as a process of its
    own (see run_scripts); returns the CompletedProcess."""
    return run_scripts([(script, args)], log_dir, timeout=timeout, device=device, env=env)[0]


def run_scripts(cases, log_dir, timeout=600, device="cpu", parallel=2, env=None):
    """Run [(script, args), ...], `parallel` at a time, each as a process of its own with its own state, exit code
    and captured stdout / stderr: a child forked from one server process per test session, which has the scripts
    and the stack imported (a fresh interpreter spends 13 s on them on a 2-core CPU). `env` replaces os.environ
    (GRASP_GYM_LOG_DIR=log_dir is set either way, unless log_dir is None); without it the scripts see no display,
    so they open no window (display_env gives one). Returns one CompletedProcess per case."""
    if env is None:
        env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    environ = dict(env, PYTHONUNBUFFERED="1")
    if log_dir is not None:
        environ["GRASP_GYM_LOG_DIR"] = str(log_dir)
    argvs = [
        [script, *(["--sim_device", device] if script in ("train.py", "play.py") else []), *map(str, args)]
        for script, args in cases
    ]
    request = {"cases": argvs, "env": environ, "timeout": timeout, "parallel": parallel}
    reply = script_server.ask(request)
    if reply["timed_out"]:
        raise subprocess.TimeoutExpired(reply["timed_out"], timeout)
    return [subprocess.CompletedProcess(argv, *result) for argv, result in zip(argvs, reply["results"])]


def snapshot(root):
    """path -> (size, mtime_ns) of every file under root."""
    out = {}
    for folder, _, files in os.walk(root):
        for name in files:
            st = os.stat(os.path.join(folder, name))
            out[os.path.join(folder, name)] = (st.st_size, st.st_mtime_ns)
    return out


# ------------------------------------------------------------------------------ the short runs the e2e tests share
TASK = "franka_grasp_snn"  # the spiking actor-critic trains (checked in test_train_writes_checkpoint_and_configs)
EXPERIMENT = "franka_grasp_snn"
NUM_ENVS = 16
SHORT = "env.episode_length_s=0.5"  # 25 decisions per episode keeps every run short
STEPS_PER_ITERATION = 24  # runner.num_steps_per_env


def run_dirs(log_dir):
    """Run folders of the experiment, oldest first."""
    root = os.path.join(log_dir, EXPERIMENT)
    return [os.path.join(root, d) for d in sorted(os.listdir(root))]


def load_ckpt(path):
    """A checkpoint dict as rsl-rl saved it (tensors and plain containers only)."""
    import torch

    return torch.load(path, weights_only=True, map_location="cpu")


# ------------------------------------------------------------------------------ docs/new_task.md, for its two tests
DOC = os.path.join(GRASP_GYM_ROOT_DIR, "docs", "new_task.md")
WALKTHROUGH_TASK = "franka_reach_snn"  # the example task docs/new_task.md builds
SOURCES = [
    os.path.join(GRASP_GYM_ROOT_DIR, "grasp_gym", "envs", *p)
    for p in [("franka", "franka_reach.py"), ("franka", "franka_reach_config.py"), ("franka", "__init__.py")]
]


def read(path):
    """The text of a file."""
    with open(path) as f:
        return f.read()


def blocks_by_file(text):
    """The fenced ```python blocks of the walk-through grouped by the `File: <path>` line before them, in order."""
    out, current = {}, None
    for marker, block in re.findall(r"^File: `([^`]+)`$|^```python\n(.*?)^```", text, flags=re.S | re.M):
        if marker:
            current = marker
        else:
            assert current is not None, f"a python block before any File: line:\n{block}"
            out.setdefault(current, []).append(block)
    return out


# ------------------------------------------------------------------------------ a NIR interpreter, for the NIR tests
def nir_chain(graph) -> list[str]:
    """Node names from 'input' along the edges (nir.read returns nodes sorted by name)."""
    succ = dict(graph.edges)
    names = ["input"]
    while names[-1] in succ:
        names.append(succ[names[-1]])
    return names


def simulate_nir(graph, x: np.ndarray, steps: int, dt: float) -> dict[str, np.ndarray]:
    """Independent interpreter from NIR's published equations, forward Euler at dt; returns per-node traces [T, B, n].

    x: the Input, [B, n] held constant over the steps, or one frame per step [steps, B, n] (spike input).
    LIF/LI: tau dv/dt = (v_leak − v) + r I  →  v += dt/tau (v_leak − v + r I); LIF spikes z = (v > v_threshold),
    then v = v_reset where z. I: dv/dt = r I → v += dt r I. Affine: W x + b. Nodes run in edge order each step
    (a chain, no delays); all states start at 0. Also records the LIF pre-reset membrane as '<name>.v'.
    """
    import nir

    frames = x if x.ndim == 3 else [x] * steps
    assert len(frames) == steps, f"{len(frames)} input frames for {steps} steps"
    chain = nir_chain(graph)
    state = {n: 0.0 for n in chain}
    trace = {n: [] for n in chain}
    pre = {}
    for frame in frames:
        y = None
        for name in chain:
            node = graph.nodes[name]
            if isinstance(node, nir.Input):
                y = frame
            elif isinstance(node, nir.Affine):
                y = y @ node.weight.astype(np.float64).T + node.bias
            elif isinstance(node, (nir.LIF, nir.LI)):
                v = state[name] + dt / node.tau * (node.v_leak - state[name] + node.r * y)
                if isinstance(node, nir.LIF):
                    pre.setdefault(name + ".v", []).append(v)
                    z = (v > node.v_threshold).astype(np.float64)
                    v = np.where(z > 0, node.v_reset, v)
                    y = z
                else:
                    y = v
                state[name] = v
            elif isinstance(node, nir.I):
                state[name] = state[name] + dt * node.r * y
                y = state[name]
            elif isinstance(node, nir.Output):
                pass
            else:
                raise AssertionError(f"unexpected node {type(node).__name__}")
            trace[name].append(y)
    out = {n: np.stack(v) for n, v in trace.items()}
    out.update({n: np.stack(v) for n, v in pre.items()})
    return out


def nir_actions(graph, inputs) -> tuple[np.ndarray, dict]:
    """Run the graph for T_snn steps on inputs (observations [B, n], or spike frames [T_snn, B, n]) and apply the
    readout rule from its metadata."""
    meta = graph.metadata
    traces = simulate_nir(graph, inputs.double().numpy(), int(meta["T_snn"]), float(meta["dt"]))
    out = traces["output"]
    actions = out.mean(0) if meta["readout"] == "mean" and not meta["readout_in_graph"] else out[-1]
    return actions, traces


# ------------------------------------------------------------------------------ speedrun results, for the seed sweep
def speedrun_result(seed, rates, successes, episodes=1000, chunk=50, s_per_iteration=0.5, **extra):
    """A speedrun JSON as scripts/speedrun.py writes it (the keys the sweep reads): an evaluation after every chunk
    of iterations with the grasp rates given, the first point at or above each threshold, and a final evaluation of
    `successes` of `episodes`."""
    points = [
        {
            "iteration": (i + 1) * chunk - 1,
            "env_steps": (i + 1) * chunk * 4096 * 24,
            "train_s": (i + 1) * chunk * s_per_iteration,
            "process_s": 60.0 + (i + 1) * chunk * s_per_iteration,
            "grasp_rate": rate,
            "lift_rate": rate / 2,
        }
        for i, rate in enumerate(rates)
    ]
    time_to = {}
    for key, threshold in (("50", 0.5), ("90", 0.9), ("95", 0.95)):
        hit = next((p for p in points if p["grasp_rate"] >= threshold), None)
        time_to[key] = None if hit is None else {k: hit[k] for k in ("iteration", "env_steps", "train_s", "process_s")}
    return {
        "task": "franka_grasp_snn",
        "seed": seed,
        "card": "NVIDIA H200",
        "device": "cuda:0",
        "metric": "grasp_rate",
        "num_envs": 4096,
        "overrides": [],
        "points": points,
        "time_to": time_to,
        "train_s": points[-1]["train_s"],
        "iterations": len(rates) * chunk,
        "final": {"episodes": episodes, "grasp_successes": successes, "grasp_rate": successes / episodes},
        **extra,
    }
