"""Fill a Warp kernel cache with the CUDA binaries a task's env needs, on a machine without a GPU.

A fresh GPU machine spends 128-144 s of a pick run's start-up compiling Warp kernels (env_build, H100/H200,
results/2026-12-25_h100_h200_pick/), out of a session's 1800 s of device time. Here the env is built on the CPU, as
the GPU run builds it (WarpSim compiles every step and reset kernel at build). Each time a Warp module loads for the
CPU, the same module, in the same state, is compiled with NVRTC for sm_ARCH, with the block size a CUDA launch
would use. Both formats are built: Warp loads PTX where the driver is at least as new as its NVRTC (13.4 in
warp-lang 1.20.1) and CUBIN where it is older. The GPU machine then finds them in its cache (WARP_CACHE_PATH=DIR),
where the module hashes match. Kernels that only CUDA code paths launch are not covered; they compile there as
before. Whether the GPU machine finds them is measured there: speedrun.py's env_build phase (128-144 s cold; 11.0 s
with this cache on a fresh H200 on 2026-12-25, results/2026-12-25_h200_pick_std_cap/).

    python results/2026-12-22_h100_seeds/next_gpu/cuda_kernel_cache.py --out DIR [--arch 90] TASK...
    (on the GPU machine: export WARP_CACHE_PATH=DIR before the run)

Uses Warp's private Module._compile (pinned warp-lang in constraints.txt). A tool kept with the GPU plan.
"""

import argparse
import os
import sys
import time

import torch
import warp as wp
from warp._src import context as wpc

REPO = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..")


def _cuda_block_dim(block_dim) -> int:
    """The block size a CUDA launch resolves the requested one to (warp's default 256)."""
    return 256 if block_dim is None or int(block_dim) <= 0 else int(block_dim)


def patch_loads(arch: int, counts: dict) -> None:
    """Make every CPU module load also compile that module for CUDA sm_arch, as CUBIN and as PTX (a machine whose
    GPUs are all sm_arch compiles its PTX for sm_arch too: Runtime.default_ptx_arch)."""
    requested = []  # the block sizes asked for by the launches under way, outermost first

    def recording(launch):
        """launch, recording the block size it was asked for before the CPU resolves it to 1 (launch_tiled
        resolves it itself, then calls launch: the outer request wins)."""

        def recorded(*args, **kwargs):
            requested.append(kwargs.get("block_dim"))
            try:
                return launch(*args, **kwargs)
            finally:
                requested.pop()

        return recorded

    load = wpc.Module.load

    def load_and_compile(self, device, block_dim=None, *args, **kwargs):
        out = load(self, device, block_dim, *args, **kwargs)
        if wpc.runtime.get_device(device).is_cpu:
            # a launch's module loads at the block size CUDA resolves the request to; any other load at the
            # module's own
            bd = _cuda_block_dim(requested[0] if requested else self.options.get("block_dim"))
            options = self.resolve_options(wp.config, block_dim=bd)
            module_dir = os.path.join(wp.config.kernel_cache_dir, self.get_module_identifier(block_dim=bd))
            for use_ptx in (False, True):
                if self._compile(None, module_dir, output_arch=arch, use_ptx=use_ptx, options=options):
                    counts["compiled"] += 1
                else:
                    counts["cached"] += 1
        return out

    wpc.launch = wp.launch = recording(wpc.launch)
    wpc.launch_tiled = wp.launch_tiled = recording(wpc.launch_tiled)
    wpc.Module.load = load_and_compile


def main() -> int:
    """Build each task's env on the CPU with the loads patched; drop the CPU objects; print what was written."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("tasks", nargs="+")
    parser.add_argument("--out", required=True, help="the cache folder (WARP_CACHE_PATH on the GPU machine)")
    parser.add_argument("--arch", type=int, default=90, help="compute capability (90: H100, H200)")
    parser.add_argument("--num_envs", type=int, default=8)
    args = parser.parse_args()
    if os.path.exists(args.out) and os.listdir(args.out):
        print(f"error: {args.out} is not empty: choose a new folder", file=sys.stderr)
        return 2
    wp.config.kernel_cache_dir = args.out
    wp.config.quiet = True
    wp.init()
    counts = {"compiled": 0, "cached": 0}
    patch_loads(args.arch, counts)

    sys.path.insert(0, REPO)
    import grasp_gym.envs  # noqa: F401  (registers the tasks)
    from grasp_gym.registry import task_registry

    for task in args.tasks:
        start = time.perf_counter()
        env_cfg, _ = task_registry.get_cfgs(task)
        env_cfg.env.num_envs = args.num_envs
        env = task_registry.make_env(task, env_cfg, "cpu", True)
        env.reset()
        for _ in range(5):  # the step path beyond WarpSim's own warm-up (contacts, sensors, resets of done worlds)
            env.step(torch.zeros(env.num_envs, env.num_actions, device=env.device))
        del env
        print(f"[cache] {task}: {time.perf_counter() - start:.0f} s, binaries so far {counts}")
    # the CPU objects are of no use to the GPU machine
    for root, _, files in os.walk(args.out):
        for name in files:
            if name.endswith(".o"):
                os.remove(os.path.join(root, name))
    size = sum(os.path.getsize(os.path.join(r, f)) for r, _, fs in os.walk(args.out) for f in fs)
    modules = len(os.listdir(os.path.join(args.out, wp.config.version)))
    print(f"[cache] {args.out}: {modules} module folders, {size / 2**20:.1f} MiB, warp {wp.config.version}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
