"""Where env.step's time goes (scripts/profile_step.py): the torch profiler over recorded steps, kernels per step,
the host's launches per step and the top kernels by GPU time."""

from __future__ import annotations

import os
import time

import torch
from torch.profiler import ProfilerActivity, profile

from grasp_gym.lab.bench_env import task_env


def complete_flags(args) -> None:
    """Fill in the device; ValueError for a flag that cannot be (an --out that exists without --force)."""
    args.device = args.device or ("cuda:0" if torch.cuda.is_available() else "cpu")
    if args.out and os.path.exists(args.out) and not args.force:
        raise ValueError(f"{args.out} exists: pass --force to replace it")
    if args.num_envs < 1 or args.steps < 1:
        raise ValueError("--num_envs and --steps must be positive")
    if args.device.startswith("cuda") and not torch.cuda.is_available():
        raise ValueError(f"--device {args.device} requested but CUDA is not available")


def is_warp_kernel(name: str) -> bool:
    """warp names its CUDA kernels <function>_<hash>_cuda_kernel_forward."""
    return "_cuda_kernel_forward" in name


# host-side calls that each put one piece of work on the GPU's queue (runtime and driver API names)
LAUNCH_CALLS = {
    "kernel": ("cudaLaunchKernel", "cuLaunchKernel", "cudaLaunchKernelExC", "cuLaunchKernelEx"),
    "graph": ("cudaGraphLaunch", "cuGraphLaunch"),
    "copy/fill": ("cudaMemcpyAsync", "cudaMemsetAsync", "cuMemcpyAsync", "cuMemsetD8Async", "cuMemsetD32Async"),
}


def launches_per_step(events, steps: int) -> dict:
    """{kind: host calls per step} of LAUNCH_CALLS among the profiler's averaged events."""
    counts = {e.key: e.count for e in events}
    return {kind: sum(counts.get(name, 0) for name in names) / steps for kind, names in LAUNCH_CALLS.items()}


def rollout_step(env, train_cfg, device: str):
    """One rollout step of the task's own PPO as rsl-rl's learn() runs it (act, env.step, storage write)."""
    from grasp_gym.registry import task_registry

    runner = task_registry.make_runner(env, train_cfg, None, device)
    alg, obs = runner.alg, [env.get_observations().to(device)]

    def step():
        with torch.inference_mode():
            if alg.storage.step >= alg.storage.num_transitions_per_env:
                alg.storage.clear()  # the update's place in a real iteration: a full storage starts over
            actions = alg.act(obs[0])
            obs[0], rewards, dones, extras = env.step(actions.to(env.device))
            alg.process_env_step(obs[0], rewards, dones, extras)

    return step


def profile_step(args) -> int:
    """Warm up, time and profile the step of args (complete_flags'd); print (and with --out write) the report."""
    env, train_cfg = task_env(args.task, args.num_envs, args.device, args.overrides)
    cuda = env.device.type == "cuda"
    sync = torch.cuda.synchronize if cuda else (lambda: None)

    def env_step():
        env.step(2.0 * torch.rand(env.num_envs, env.num_actions, device=env.device) - 1.0)

    step = rollout_step(env, train_cfg, args.device) if args.collection else env_step

    for _ in range(20):  # compilation, recording, lazy caches
        step()
    sync()
    start = time.perf_counter()
    for _ in range(50):
        step()
    sync()
    wall_ms = (time.perf_counter() - start) / 50 * 1e3
    activities = [ProfilerActivity.CPU] + ([ProfilerActivity.CUDA] if cuda else [])
    with profile(activities=activities) as prof:
        for _ in range(args.steps):
            step()
        sync()
    events = prof.key_averages()
    kernels = [e for e in events if e.self_device_time_total > 0]
    gpu_ms = sum(e.self_device_time_total for e in kernels) / 1e3 / args.steps
    warp_ms = sum(e.self_device_time_total for e in kernels if is_warp_kernel(e.key)) / 1e3 / args.steps
    count = sum(e.count for e in kernels) / args.steps
    warp_count = sum(e.count for e in kernels if is_warp_kernel(e.key)) / args.steps
    launches = launches_per_step(events, args.steps)
    what = "rollout step (act + env.step + storage)" if args.collection else "env.step"
    lines = [
        f"{args.num_envs} envs: wall {wall_ms:.3f} ms/step, GPU kernels {gpu_ms:.3f} ms/step, {count:.0f} kernels/step",
        f"warp kernels {warp_ms:.3f} ms/step ({warp_count:.0f} kernels), others (torch, inductor, copies) "
        f"{gpu_ms - warp_ms:.3f} ms/step ({count - warp_count:.0f} kernels); step compiled: {env.step_compiled}",
        f"host launches per {what}: {sum(launches.values()):.0f} = "
        + ", ".join(f"{n:.0f} {kind}" for kind, n in launches.items()),
        events.table(
            sort_by="self_device_time_total" if cuda else "self_cpu_time_total", row_limit=40, max_name_column_width=70
        ),
    ]
    report = "\n".join(lines)
    print(report)
    if args.out:
        with open(args.out, "w") as f:
            f.write(report + "\n")
    return 0
