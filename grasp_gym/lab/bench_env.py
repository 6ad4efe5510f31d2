"""env.step measurements of scripts/benchmark.py: the env measured, physics ceiling, recorded and eager steps, step
parts, soak.

Every timing excludes a warm-up and reports the median of repeats between device syncs.
"""

from __future__ import annotations

import contextlib
import statistics
import time

import mujoco_warp as mjw
import torch
import warp as wp


def task_env(task: str, num_envs: int, device: str, overrides=()) -> tuple:
    """(env, train_cfg) of a registered task with num_envs worlds on device and the --set overrides
    ("section.field=value"), as benchmark.py and profile_step.py measure it."""
    import grasp_gym.envs  # noqa: F401  (registers the tasks)
    from grasp_gym.config.overrides import apply_overrides
    from grasp_gym.registry import task_registry

    env_cfg, train_cfg = task_registry.get_cfgs(task)
    env_cfg.env.num_envs = num_envs
    apply_overrides(env_cfg, train_cfg, list(overrides))
    return task_registry.make_env(task, env_cfg, device), train_cfg


def sync(device) -> None:
    """Wait for the device (CUDA) to finish its queued work; nothing on the CPU."""
    if torch.device(device).type == "cuda":
        torch.cuda.synchronize(device)


def measure_raw_physics(sim, steps: int, repeats: int) -> float:
    """Physics steps/s of sim (all worlds): decimation mjw.step calls per launch, one CUDA graph on GPU."""
    k = sim.decimation

    def run():
        for _ in range(k):
            mjw.step(sim.model, sim.data)

    with wp.ScopedDevice(sim.wp_device):
        if sim.is_cuda:
            with wp.ScopedStream(sim._stream):
                run()
                with wp.ScopedCapture() as cap:
                    run()
            graph = cap.graph
            launch = lambda: wp.capture_launch(graph, stream=sim._stream)  # noqa: E731
        else:
            launch = run
        launch()
        times = []
        for _ in range(repeats):
            sync(sim.torch_device)
            start = time.perf_counter()
            for _ in range(steps):
                launch()
            sync(sim.torch_device)
            times.append(time.perf_counter() - start)
    return sim.num_worlds * k * steps / statistics.median(times)


def _time_steps(env, steps: int, repeats: int) -> float:
    """Median seconds of `steps` env.step calls with uniform random actions (after a warm-up)."""
    n, a = env.num_envs, env.num_actions
    for _ in range(10):  # warm-up: kernels, allocator, the step recording on CUDA
        env.step(2.0 * torch.rand(n, a, device=env.device) - 1.0)
    times = []
    for _ in range(repeats):
        sync(env.device)
        start = time.perf_counter()
        for _ in range(steps):
            env.step(2.0 * torch.rand(n, a, device=env.device) - 1.0)
        sync(env.device)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def measure_env_step(env, steps: int, repeats: int) -> dict:
    """env.step with uniform random actions: env-steps/s (all envs) and ms per step, as recorded graphs (where
    the env records its step) and eagerly."""
    n = env.num_envs
    t = _time_steps(env, steps, repeats)
    out = {
        "env_steps_per_s": n * steps / t,
        "env_step_ms": 1e3 * t / steps,
        "step_graph_launches": env._step_graph.num_launches if env._step_graph is not None else 0,
    }
    with eager_steps(env):
        t = _time_steps(env, steps, repeats)
    out.update(env_steps_per_s_eager=n * steps / t, env_step_ms_eager=1e3 * t / steps)
    return out


def measure_fresh_step(env, steps: int, repeats: int) -> dict:
    """measure_env_step of a new env, plus the seconds its first 3 steps took (with sim.compile_env_step the
    compilation; on CUDA the recording)."""
    n, a = env.num_envs, env.num_actions
    sync(env.device)
    start = time.perf_counter()
    for _ in range(3):
        env.step(2.0 * torch.rand(n, a, device=env.device) - 1.0)
    sync(env.device)
    return {"first_steps_s": time.perf_counter() - start, **measure_env_step(env, steps, repeats)}


def measure_graph_agreement(build_env, steps: int, seed: int = 0) -> dict:
    """Same seed, same actions: the recorded step against eager steps, and eager against eager again.

    build_env(capture: bool) makes a fresh env. The eager-eager spread is the simulator's own (mujoco_warp orders
    contacts by atomics), the yardstick for the eager-recorded difference. Reports max |obs| / |reward| differences
    over the first 10 steps and over all `steps`, and how many done flags differ."""

    def rollout(capture: bool):
        torch.manual_seed(seed)
        env = build_env(capture)
        gen = torch.Generator(device=env.device).manual_seed(seed + 1)  # actions apart from the env's RNG
        obs, rew, done = [], [], []
        for _ in range(steps):
            a = 2.0 * torch.rand(env.num_envs, env.num_actions, device=env.device, generator=gen) - 1.0
            o, r, d, _ = env.step(a)
            obs.append(o["policy"].clone())
            rew.append(r.clone())
            done.append(d.clone())
        recorded = env._step_graph is not None
        del env
        return torch.stack(obs), torch.stack(rew), torch.stack(done), recorded

    eager = rollout(False)
    again = rollout(False)
    graph = rollout(True)

    def diff(x, y, prefix):
        early = min(10, steps)
        return {
            f"{prefix}_obs_max_diff_10": float((x[0][:early] - y[0][:early]).abs().max()),
            f"{prefix}_obs_max_diff": float((x[0] - y[0]).abs().max()),
            f"{prefix}_reward_max_diff": float((x[1] - y[1]).abs().max()),
            f"{prefix}_done_mismatches": int((x[2] != y[2]).sum()),
            # per step: where a difference starts and how it grows tells numeric drift from a replay error
            f"{prefix}_obs_max_diff_per_step": [float(v) for v in (x[0] - y[0]).abs().flatten(1).max(dim=1).values],
        }

    return {
        "steps": steps,
        "recorded": graph[3],
        **diff(eager, again, "eager_vs_eager"),
        **diff(eager, graph, "eager_vs_graph"),
    }


@contextlib.contextmanager
def eager_steps(env):
    """env.step with the graph replay switched off inside (the same Python launches as without a recording)."""
    env.capture_step_enabled = False
    try:
        yield env
    finally:
        env.capture_step_enabled = True


def _eager_step(env, actions) -> None:
    with eager_steps(env):
        env.step(actions)


def measure_step_parts(env, steps: int) -> dict:
    """ms of each piece of env.step, each run alone `steps` times between syncs (where the step's time goes).

    The pieces run on the live env, so its step and curriculum counters advance; use it for timing only."""
    n, a, dev = env.num_envs, env.num_actions, env.device
    actions = 2.0 * torch.rand(n, a, device=dev) - 1.0
    no_reset = torch.zeros(n, dtype=torch.bool, device=dev)
    parts = {
        "control": lambda: env._pre_physics_step(actions),
        "physics": env.sim.step,
        "derived": env._compute_derived,
        "curriculum": env._update_curriculum,
        "termination": env.check_termination,
        "reward": env.compute_reward,
        "reset_empty_mask": lambda: env.reset_envs(no_reset),
        "observations": env.compute_observations,
        "step": lambda: env.step(actions),  # the recorded graph chain where there is one (CUDA)
        "step_eager": lambda: _eager_step(env, actions),
    }
    out = {}
    with torch.inference_mode():
        for name, part in parts.items():
            for _ in range(3):
                part()
            sync(dev)
            start = time.perf_counter()
            for _ in range(steps):
                part()
            sync(dev)
            out[name] = 1e3 * (time.perf_counter() - start) / steps
    return out


def measure_soak(env, total_env_steps: int) -> dict:
    """Random actions at the clip limits with random gripper pauses: non-finite resets, overflows, NaN obs."""
    n, a, dev = env.num_envs, env.num_actions, env.device
    clip = env.cfg.control.clip_actions
    saved_interval = env.cfg.sim.overflow_check_interval
    env.cfg.sim.overflow_check_interval = 1 << 62  # count overflows here instead of raising mid-soak
    nonfinite = torch.zeros((), device=dev)
    overflow = torch.zeros((), device=dev)
    nan_obs = torch.zeros((), device=dev)
    actions = torch.zeros(n, a, device=dev)
    iters = max(total_env_steps // n, 1)
    start = time.perf_counter()
    try:
        for _ in range(iters):
            new = clip * torch.sign(torch.rand(n, a, device=dev) - 0.5)
            pause = torch.rand(n, device=dev) < 0.1  # hold the gripper command where it was
            new[:, -1] = torch.where(pause, actions[:, -1], new[:, -1])
            actions = new
            obs, _, _, _ = env.step(actions)
            nonfinite += env.nonfinite_buf.sum()
            overflow += env.sim.capacity_overflow().sum()
            nan_obs += (~torch.isfinite(obs["policy"])).any(dim=1).sum() + (~torch.isfinite(obs["critic"])).any(
                dim=1
            ).sum()
    finally:
        env.cfg.sim.overflow_check_interval = saved_interval
    sync(dev)
    return {
        "env_steps": iters * n,
        "seconds": time.perf_counter() - start,
        "nonfinite_worlds_reset": int(nonfinite.item()),
        "contact_overflow_world_steps": int(overflow.item()),
        "nan_observations": int(nan_obs.item()),
    }
