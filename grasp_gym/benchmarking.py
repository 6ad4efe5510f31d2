"""Measurements behind scripts/benchmark.py: warm-up excluded, median of repeats, synced clocks."""
from __future__ import annotations

import contextlib
import copy
import glob
import statistics
import time
from itertools import chain

import mujoco_warp as mjw
import torch
import warp as wp


def _sync(device) -> None:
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
            _sync(sim.torch_device)
            start = time.perf_counter()
            for _ in range(steps):
                launch()
            _sync(sim.torch_device)
            times.append(time.perf_counter() - start)
    return sim.num_worlds * k * steps / statistics.median(times)


def _time_steps(env, steps: int, repeats: int) -> float:
    """Median seconds of `steps` env.step calls with uniform random actions (after a warm-up)."""
    n, a = env.num_envs, env.num_actions
    for _ in range(10):  # warm-up: kernels, allocator, the step recording on CUDA
        env.step(2.0 * torch.rand(n, a, device=env.device) - 1.0)
    times = []
    for _ in range(repeats):
        _sync(env.device)
        start = time.perf_counter()
        for _ in range(steps):
            env.step(2.0 * torch.rand(n, a, device=env.device) - 1.0)
        _sync(env.device)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def measure_env_step(env, steps: int, repeats: int) -> dict:
    """env.step with uniform random actions: env-steps/s (all envs) and ms per step, as recorded graphs (where
    the env records its step) and eagerly."""
    n = env.num_envs
    t = _time_steps(env, steps, repeats)
    out = {"env_steps_per_s": n * steps / t, "env_step_ms": 1e3 * t / steps,
           "step_graph_launches": env._step_graph.num_launches if env._step_graph is not None else 0}
    with eager_steps(env):
        t = _time_steps(env, steps, repeats)
    out.update(env_steps_per_s_eager=n * steps / t, env_step_ms_eager=1e3 * t / steps)
    return out


def measure_fresh_step(env, steps: int, repeats: int) -> dict:
    """measure_env_step of a new env, plus the seconds its first 3 steps took (with sim.compile_env_step the
    compilation; on CUDA the recording)."""
    n, a = env.num_envs, env.num_actions
    _sync(env.device)
    start = time.perf_counter()
    for _ in range(3):
        env.step(2.0 * torch.rand(n, a, device=env.device) - 1.0)
    _sync(env.device)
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

    return {"steps": steps, "recorded": graph[3], **diff(eager, again, "eager_vs_eager"),
            **diff(eager, graph, "eager_vs_graph")}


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
            _sync(dev)
            start = time.perf_counter()
            for _ in range(steps):
                part()
            _sync(dev)
            out[name] = 1e3 * (time.perf_counter() - start) / steps
    return out


def _read_scalars(log_dir: str, tag: str) -> list:
    """Values of one TensorBoard scalar tag written by rsl-rl's logger."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    files = glob.glob(f"{log_dir}/events.out.tfevents.*")
    if not files:
        return []
    acc = EventAccumulator(log_dir, size_guidance={"scalars": 0})
    acc.Reload()
    return [e.value for e in acc.Scalars(tag)] if tag in acc.Tags()["scalars"] else []


def _make_runner(env, task: str, device: str, log_root, edit_cfg=None):
    """The task's rsl-rl runner on env (its train config, optionally changed by edit_cfg(train_cfg) first)."""
    from grasp_gym.utils.helpers import get_args
    from grasp_gym.utils.task_registry import task_registry

    args = get_args(argv=["--task", task, "--sim_device", device, "--rl_device", device])
    _, train_cfg = task_registry.get_cfgs(task)
    if edit_cfg is not None:
        edit_cfg(train_cfg)
    return task_registry.make_alg_runner(env, name=task, args=args, train_cfg=train_cfg, log_root=log_root)


def measure_training(env, task: str, iterations: int, log_root: str, device: str) -> dict:
    """OnPolicyRunner.learn for `iterations`: env-steps/s with collection/update split (from its own logs)."""
    if torch.device(device).type == "cuda":
        torch.cuda.reset_peak_memory_stats(device)
    env.reset()
    runner, train_cfg = _make_runner(env, task, device, log_root)
    runner.learn(num_learning_iterations=iterations)
    runner.logger.writer.flush()
    log_dir = runner.logger.log_dir
    collect = _read_scalars(log_dir, "Perf/collection_time")[2:]  # the first iterations compile and warm up
    learn = _read_scalars(log_dir, "Perf/learning_time")[2:]
    steps = env.num_envs * train_cfg.runner.num_steps_per_env
    out = {"iterations_timed": len(collect), "algorithm": train_cfg.algorithm.class_name}
    if collect:
        c, u = statistics.median(collect), statistics.median(learn)
        out.update(env_steps_per_s=steps / (c + u), collection_s=c, update_s=u, collection_share=c / (c + u))
    if torch.device(device).type == "cuda":
        out["peak_torch_mem_gib"] = torch.cuda.max_memory_allocated(device) / 2**30
        free, total = torch.cuda.mem_get_info(device)
        out["device_mem_used_gib"] = (total - free) / 2**30
    return out


def measure_update(env, task: str, device: str, repeats: int = 5) -> dict:
    """PPO's update alone (5 epochs x mini-batches over one rollout), median wall ms: rsl-rl's PPO (with the GPU's
    kernel time of one update, torch profiler, CUDA only), rsl-rl's PPO with half as many (twice as large)
    mini-batches, and GraphedPPO (with its recorded-vs-eager check)."""
    def rsl_rl_ppo(cfg):
        cfg.algorithm.class_name = "PPO"

    def halve_mini_batches(cfg):
        rsl_rl_ppo(cfg)
        cfg.algorithm.num_mini_batches = max(cfg.algorithm.num_mini_batches // 2, 1)

    def graphed(cfg):
        cfg.algorithm.class_name = "grasp_gym.algorithms.graphed_ppo:GraphedPPO"

    out = {}
    variants = (("update_ms", rsl_rl_ppo), ("update_ms_half_mini_batches", halve_mini_batches),
                ("update_ms_graphed", graphed))
    for key, edit in variants:
        runner, _ = _make_runner(env, task, device, None, edit)
        runner.learn(num_learning_iterations=3)  # compile, warm up, and leave one rollout in the storage
        times = []
        for _ in range(repeats):  # update() only resets the storage's write index: the same rollout every time
            _sync(device)
            start = time.perf_counter()
            runner.alg.update()
            _sync(device)
            times.append((time.perf_counter() - start) * 1e3)
        out[key] = statistics.median(times)
        if edit is rsl_rl_ppo and torch.device(device).type == "cuda":
            from torch.profiler import ProfilerActivity, profile

            with profile(activities=[ProfilerActivity.CUDA]) as prof:
                runner.alg.update()
                _sync(device)
            # kernels only, as the profiler's own total: CPU-side op rows repeat their kernels' time
            kernels = [e for e in prof.key_averages()
                       if e.device_type == torch.autograd.DeviceType.CUDA and not e.is_user_annotation]
            out["update_gpu_ms"] = sum(e.self_device_time_total for e in kernels) / 1e3
        if edit is graphed:
            out["graphed_vs_eager"] = _graphed_vs_eager(runner.alg)
    return out


def _graphed_vs_eager(alg) -> dict:
    """One GraphedPPO update replayed as CUDA graphs (on CUDA) and the same update from the same state launched
    eagerly: the largest parameter and loss differences (0 where the kernels are deterministic), next to the
    largest parameter change of the update itself for scale."""
    saved, recorded = copy.deepcopy(alg.save()), alg.cuda_graph
    runs = []
    for use_graph in (recorded, False):
        alg.load(copy.deepcopy(saved), None, strict=True)
        before = _flat_parameters(alg)
        alg.cuda_graph = use_graph
        torch.manual_seed(0)
        losses = alg.update()
        runs.append((losses, before, _flat_parameters(alg)))
    alg.cuda_graph = recorded
    (graph_losses, _, graph_params), (eager_losses, before, eager_params) = runs
    return {"recorded": recorded,
            "max_param_diff": float((graph_params - eager_params).abs().max()),
            "max_param_change": float((eager_params - before).abs().max()),
            "max_loss_rel_diff": max(abs(graph_losses[k] - eager_losses[k]) / max(abs(eager_losses[k]), 1e-12)
                                     for k in eager_losses)}


def _flat_parameters(alg) -> torch.Tensor:
    return torch.cat([p.detach().flatten() for p in chain(alg.actor.parameters(), alg.critic.parameters())])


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
    _sync(dev)
    return {
        "env_steps": iters * n,
        "seconds": time.perf_counter() - start,
        "nonfinite_worlds_reset": int(nonfinite.item()),
        "contact_overflow_world_steps": int(overflow.item()),
        "nan_observations": int(nan_obs.item()),
    }


def markdown_report(results: dict) -> str:
    """Markdown table of a benchmark results dict (scripts/benchmark.py's JSON)."""
    lines = [f"# grasp_gym benchmark — {results['card']} ({results['date']}, task {results['task']})", ""]
    if "argv" in results:
        lines += [f"`python scripts/benchmark.py {' '.join(results['argv'])}`", ""]
    head = ["num_envs", "physics steps/s", "env-steps/s", "env/ceiling", "SNN fwd ms (eager/compiled)",
            "ANN fwd ms", "PPO SNN env-steps/s", "PPO ANN env-steps/s"]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    fmt = lambda v, f="{:,.0f}": "–" if v is None else f.format(v)  # noqa: E731
    for r in results["runs"]:
        snn = f"{fmt(r.get('snn_forward_ms_eager'), '{:.3f}')} / {fmt(r.get('snn_forward_ms_compiled'), '{:.3f}')}"
        lines.append("| " + " | ".join([
            str(r["num_envs"]), fmt(r.get("physics_steps_per_s")), fmt(r.get("env_steps_per_s")),
            fmt(r.get("env_vs_ceiling"), "{:.0%}"), snn, fmt(r.get("ann_forward_ms"), "{:.3f}"),
            fmt(r.get("train_snn", {}).get("env_steps_per_s")), fmt(r.get("train_ann", {}).get("env_steps_per_s")),
        ]) + " |")
    lines.append("")
    for r in results["runs"]:
        for kind in ("train_snn", "train_ann"):
            t = r.get(kind)
            if t and "collection_s" in t:
                mem = f", peak torch memory {t['peak_torch_mem_gib']:.2f} GiB" if "peak_torch_mem_gib" in t else ""
                alg = f" ({t['algorithm'].rsplit(':', 1)[-1]})" if "algorithm" in t else ""
                lines.append(f"- {r['num_envs']} envs, {kind[6:].upper()} PPO iteration{alg}: collection "
                             f"{t['collection_s']:.3f} s + update {t['update_s']:.3f} s "
                             f"({t['collection_share']:.0%} collection){mem}")
        if "env_steps_per_s_eager" in r:
            how = " (sim.compile_env_step: compiled)" if r.get("step_compiled") else ""
            lines.append(f"- {r['num_envs']} envs, env.step{how} as {r['step_graph_launches']} graph launches "
                         f"{r['env_step_ms']:.2f} ms, eagerly {r['env_step_ms_eager']:.2f} ms "
                         f"({r['env_steps_per_s_eager']:,.0f} env-steps/s)")
        if "compile_flipped" in r:
            c = r["compile_flipped"]
            ratio = f", {c['env_vs_ceiling']:.0%} of the ceiling" if "env_vs_ceiling" in c else ""
            flag = str(c["compile_env_step"]).lower()
            lines.append(f"- {r['num_envs']} envs, env.step with sim.compile_env_step={flag}: {c['env_step_ms']:.2f} "
                         f"ms as {c['step_graph_launches']} graph launches ({c['env_steps_per_s']:,.0f} env-steps/s"
                         f"{ratio}), eagerly {c['env_step_ms_eager']:.2f} ms; first 3 steps {c['first_steps_s']:.1f} s")
        if "graph_agreement" in r:
            g = r["graph_agreement"]
            lines.append(f"- {r['num_envs']} envs, recorded vs eager step over {g['steps']} steps (same seed and "
                         f"actions; recorded: {g['recorded']}): max |obs diff| first 10 steps "
                         f"{g['eager_vs_graph_obs_max_diff_10']:.2e} "
                         f"(eager vs eager {g['eager_vs_eager_obs_max_diff_10']:.2e}), "
                         f"all steps {g['eager_vs_graph_obs_max_diff']:.2e} ({g['eager_vs_eager_obs_max_diff']:.2e}), "
                         f"done mismatches {g['eager_vs_graph_done_mismatches']} "
                         f"({g['eager_vs_eager_done_mismatches']})")
        if "step_parts_ms" in r:
            parts = ", ".join(f"{k} {v:.3f}" for k, v in r["step_parts_ms"].items())
            lines.append(f"- {r['num_envs']} envs, ms of each part of env.step run alone: {parts}")
        if "update" in r:
            u = r["update"]
            gpu = f" ({u['update_gpu_ms']:.1f} ms of it GPU kernels)" if "update_gpu_ms" in u else ""
            lines.append(f"- {r['num_envs']} envs, SNN PPO update alone {u['update_ms']:.1f} ms{gpu}; with half as "
                         f"many mini-batches {u['update_ms_half_mini_batches']:.1f} ms")
            if "update_ms_graphed" in u:
                g = u["graphed_vs_eager"]
                lines.append(f"- {r['num_envs']} envs, GraphedPPO update {u['update_ms_graphed']:.1f} ms (mini-batch "
                             f"step recorded: {g['recorded']}); recorded vs eager from one state: max |param diff| "
                             f"{g['max_param_diff']:.2e} "
                             f"(the update's own largest change {g['max_param_change']:.2e}), "
                             f"max relative loss diff {g['max_loss_rel_diff']:.2e}")
        if "soak" in r:
            s = r["soak"]
            lines.append(f"- soak at {r['num_envs']} envs: {s['env_steps']:,} env steps in {s['seconds']:.1f} s — "
                         f"non-finite worlds reset {s['nonfinite_worlds_reset']}, contact-overflow world-steps "
                         f"{s['contact_overflow_world_steps']}, NaN observations {s['nan_observations']}")
    return "\n".join(lines) + "\n"
