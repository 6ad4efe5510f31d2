"""torchrun integration: rank -> device and seed, rank-0-only logging; rsl-rl does the NCCL all-reduce itself."""

from __future__ import annotations

import os
from dataclasses import dataclass

import torch


@dataclass(frozen=True)
class DistributedInfo:
    """This process's place in a torchrun job (world_size 1 = not distributed)."""

    world_size: int = 1
    rank: int = 0
    local_rank: int = 0

    @property
    def is_main(self) -> bool:
        """Only rank 0 writes logs and checkpoints."""
        return self.rank == 0

    @property
    def device(self) -> str:
        """The GPU of this rank: cuda:LOCAL_RANK."""
        return f"cuda:{self.local_rank}"


def read_torchrun_env(environ=None) -> DistributedInfo:
    """WORLD_SIZE / RANK / LOCAL_RANK as torchrun sets them, validated."""
    environ = os.environ if environ is None else environ
    if "WORLD_SIZE" not in environ:
        raise ValueError(
            "--distributed needs torchrun (WORLD_SIZE is not set): "
            "torchrun --nproc_per_node=N scripts/train.py --task=... --distributed"
        )
    try:
        info = DistributedInfo(
            int(environ["WORLD_SIZE"]), int(environ.get("RANK", 0)), int(environ.get("LOCAL_RANK", 0))
        )
    except ValueError:
        raise ValueError("WORLD_SIZE, RANK and LOCAL_RANK must be integers") from None
    if info.world_size < 1 or not 0 <= info.rank < info.world_size or not 0 <= info.local_rank < info.world_size:
        raise ValueError(
            f"inconsistent torchrun ranks: WORLD_SIZE={info.world_size} RANK={info.rank} LOCAL_RANK={info.local_rank}"
        )
    return info


def configure_distributed(args, environ=None, cuda_count: int | None = None) -> DistributedInfo:
    """Apply a torchrun job to the parsed args: this rank's GPU for sim and rl; NVLS off. Returns the rank info
    (seed each rank with seeding.rank_seed(seed, info.rank), so the worlds differ across GPUs)."""
    if not getattr(args, "distributed", False):
        return DistributedInfo()
    info = read_torchrun_env(environ)
    count = torch.cuda.device_count() if cuda_count is None else cuda_count
    if info.local_rank >= count:
        raise ValueError(f"--distributed: LOCAL_RANK={info.local_rank} but this machine has {count} CUDA device(s)")
    args.sim_device = args.rl_device = info.device
    # NVLink multicast (NVLS) stays off: these machines forbid it, and gradient all-reduce does not need it
    (os.environ if environ is None else environ).setdefault("NCCL_NVLS_ENABLE", "0")
    return info
