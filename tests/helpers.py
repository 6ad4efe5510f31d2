"""Helpers shared by the tests: small CPU envs of the registered tasks, scripted states, script runs."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import traceback

import numpy as np

from grasp_gym import GRASP_GYM_ROOT_DIR


def make_cpu_env(num_envs=8, task="franka_grasp_snn", **overrides):
    """Build a registered task on the CPU with num_envs worlds; overrides are 'section.field' -> value."""
    import grasp_gym.envs  # noqa: F401  (registers the tasks)
    from grasp_gym.config import apply_overrides
    from grasp_gym.registry import task_registry

    env_cfg, _ = task_registry.get_cfgs(task)
    env_cfg.env.num_envs = num_envs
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


def run_script(script, *args, log_dir, timeout=300, device="cpu", env=None):
    """Run scripts/<script> with GRASP_GYM_LOG_DIR=log_dir (train.py and play.py on device) as a process of its
    own (see run_scripts); returns the CompletedProcess."""
    return run_scripts([(script, args)], log_dir, timeout=timeout, device=device, env=env)[0]


def run_scripts(cases, log_dir, timeout=600, device="cpu", parallel=2, env=None):
    """Run [(script, args), ...], `parallel` at a time, each as a process of its own with its own state, exit code
    and captured stdout / stderr: a child forked from one server process per test session, which has the scripts
    and the stack imported (a fresh interpreter spends 13 s on them on a 2-core CPU). `env` replaces os.environ
    (GRASP_GYM_LOG_DIR=log_dir is set either way, unless log_dir is None). Returns one CompletedProcess per case."""
    environ = dict(os.environ if env is None else env, PYTHONUNBUFFERED="1")
    if log_dir is not None:
        environ["GRASP_GYM_LOG_DIR"] = str(log_dir)
    argvs = [[script, *_device_flag(script, device), *map(str, args)] for script, args in cases]
    request = {"cases": argvs, "env": environ, "timeout": timeout, "parallel": parallel}
    with _SERVER_LOCK:
        reply = _ScriptServer.shared().ask(request)
    if reply["timed_out"]:
        raise subprocess.TimeoutExpired(reply["timed_out"], timeout)
    return [subprocess.CompletedProcess(argv, *result) for argv, result in zip(argvs, reply["results"])]


def _device_flag(script, device):
    return ["--sim_device", device] if script in ("train.py", "play.py") else []


_SERVER_LOCK = threading.Lock()


class _ScriptServer:
    """The session's fork server: `python tests/helpers.py` reading one JSON request per line on stdin and writing
    one JSON reply per line to a pipe of its own (the imports may print on its stdout)."""

    _shared = None

    @classmethod
    def shared(cls):
        if cls._shared is None or cls._shared.process.poll() is not None:
            cls._shared = cls()
        return cls._shared

    def __init__(self):
        read_end, write_end = os.pipe()
        self.log = tempfile.TemporaryFile(mode="w+")
        self.process = subprocess.Popen(
            [sys.executable, __file__, str(write_end)],
            stdin=subprocess.PIPE,
            stdout=self.log,
            stderr=self.log,
            cwd=GRASP_GYM_ROOT_DIR,
            pass_fds=[write_end],
            text=True,
        )
        os.close(write_end)
        self.replies = os.fdopen(read_end)

    def ask(self, request):
        self.process.stdin.write(json.dumps(request) + "\n")
        self.process.stdin.flush()
        line = self.replies.readline()
        if not line:
            self.log.seek(0)
            raise RuntimeError(f"the script server died: {self.log.read()[-3000:]}")
        return json.loads(line)


def _serve(reply_fd):
    """The server's loop; returns (an exit code) only in a forked child, which then exits as a script would."""
    import importlib.util
    import signal
    import time

    import rsl_rl.runners  # noqa: F401  (the heavy imports every script makes, done once here)

    import grasp_gym.envs  # noqa: F401
    from grasp_gym.registry import task_registry  # noqa: F401

    mains, replies = {}, os.fdopen(reply_fd, "w")
    for line in sys.stdin:
        request = json.loads(line)
        cases, results, running, timed_out = request["cases"], {}, {}, None
        deadline = time.monotonic() + request["timeout"]
        tmp = tempfile.mkdtemp()
        for script, *_ in cases:
            if script not in mains:
                spec = importlib.util.spec_from_file_location(f"script_{script[:-3]}", f"scripts/{script}")
                module = importlib.util.module_from_spec(spec)
                spec.loader.exec_module(module)
                mains[script] = module.main
        pending = list(enumerate(cases))
        while (pending or running) and timed_out is None:
            while pending and len(running) < request["parallel"]:
                i, (script, *args) = pending.pop(0)
                sys.stdout.flush()
                sys.stderr.flush()
                pid = os.fork()
                if pid == 0:
                    replies.close()
                    return _run_child(mains[script], script, args, request["env"], os.path.join(tmp, str(i)))
                running[pid] = i
            pid, status = os.waitpid(-1, os.WNOHANG)
            if pid in running:
                i = running.pop(pid)
                results[i] = [os.waitstatus_to_exitcode(status), *_read_outputs(os.path.join(tmp, str(i)))]
            elif time.monotonic() > deadline:
                timed_out = " ".join(cases[next(iter(running.values()))])
                for pid in running:
                    os.killpg(pid, signal.SIGKILL)
                    os.waitpid(pid, 0)
            else:
                time.sleep(0.02)
        shutil.rmtree(tmp)
        replies.write(json.dumps({"results": [results[i] for i in sorted(results)], "timed_out": timed_out}) + "\n")
        replies.flush()
    return None


def _run_child(main, script, args, environ, prefix):
    """In the forked child: its own process group, environment, stdin and output files; runs the script's main."""
    os.setpgid(0, 0)
    os.environ.clear()
    os.environ.update(environ)
    for fd, name, flags in (
        (0, os.devnull, os.O_RDONLY),
        (1, prefix + ".out", os.O_WRONLY | os.O_CREAT),
        (2, prefix + ".err", os.O_WRONLY | os.O_CREAT),
    ):
        target = os.open(name, flags)
        os.dup2(target, fd)
        os.close(target)
    sys.argv = [script, *args]
    try:
        return main(args)
    except SystemExit as exit_:  # argparse's errors, sys.exit(message)
        if isinstance(exit_.code, str):
            print(exit_.code, file=sys.stderr)
        return exit_.code if isinstance(exit_.code, int) else int(exit_.code is not None)
    except BaseException:
        traceback.print_exc()
        return 1


def _read_outputs(prefix):
    outputs = []
    for name in (".out", ".err"):
        with open(prefix + name, errors="replace") as f:
            outputs.append(f.read())
    return outputs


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
    for p in [("franka", "franka_reach.py"), ("franka", "franka_reach_config.py"), ("__init__.py",)]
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


if __name__ == "__main__":  # the script server of run_scripts
    sys.exit(_serve(int(sys.argv[1])))
