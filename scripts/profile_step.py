"""Where env.step's time goes: torch profiler over recorded steps, kernels per step and the top kernels by GPU time.

python scripts/profile_step.py                                        # franka_grasp_snn, 8192 envs on cuda:0
python scripts/profile_step.py --set sim.compile_env_step=false       # the step without torch.compile
python scripts/profile_step.py --collection                           # a rollout step of PPO's collection
Prints (and with --out writes) one summary line (wall ms per step, summed GPU kernel ms per step, kernels per step,
warp's share), the host's launches per step (kernels, graph replays, copies and fills: what a CUDA graph over the
whole step would turn into one) and the profiler's table. Random actions, as benchmark.py's env section; with
--collection the task's own PPO instead: the actor's act, env.step and the storage write, as rsl-rl's rollout.
"""

import argparse
import os
import sys
import time

import torch
from torch.profiler import ProfilerActivity, profile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from benchmark import make_env  # noqa: E402  (the benchmark's env builder)


def parse_args(argv=None):
    """Command-line flags of the profile."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--task", default="franka_grasp_snn")
    p.add_argument("--num_envs", type=int, default=8192)
    p.add_argument("--device", default="cuda:0" if torch.cuda.is_available() else "cpu")
    p.add_argument("--steps", type=int, default=50, help="profiled steps (after 20 warm-up steps and 50 timed ones)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="SECTION.FIELD=VALUE")
    p.add_argument("--collection", action="store_true", help="profile rollout steps: act + env.step + storage write")
    p.add_argument("--out", default=None, help="also write the report to this file")
    p.add_argument("--force", action="store_true", help="replace --out if it exists")
    args = p.parse_args(argv)
    if args.out and os.path.exists(args.out) and not args.force:
        p.error(f"{args.out} exists: pass --force to replace it")
    if args.num_envs < 1 or args.steps < 1:
        p.error("--num_envs and --steps must be positive")
    if args.device.startswith("cuda") and not torch.cuda.is_available():
        p.error(f"--device {args.device} requested but CUDA is not available")
    return args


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


def main(argv=None) -> int:
    """Warm up, time and profile the step; print (and with --out write) the report."""
    args = parse_args(argv)
    env, train_cfg = make_env(args.task, args.num_envs, args.device, args.overrides)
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


if __name__ == "__main__":
    sys.exit(main())
