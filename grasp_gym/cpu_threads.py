"""Torch's threads for a run on the CPU: one, unless OMP_NUM_THREADS says otherwise.

torch runs a CPU op on an OpenMP team of one thread per core, and MKL's GEMMs likewise; a team's threads spin at
every barrier. When another process holds a core, one team thread waits for a time slice while the others spin, so
each of the thousands of small parallel regions of a PPO update (the SNN's GEMMs over its time steps, forward and
backward) costs a scheduler slice: on 2 cores with one taken, the update went from 0.4 s to 20-60 s (issue 51).
The CPU path steps small batches (64 envs; warp's CPU kernels run on the calling thread anyway), where a second
thread buys little when idle and costs that collapse under load. OMP_NUM_THREADS, where set, is the user's choice.
"""

from __future__ import annotations

import os

import torch


def use_cpu_threads(device) -> int | None:
    """On a CPU device, one torch thread unless OMP_NUM_THREADS is set (then torch's own count, from it); returns
    the count in use, or None on another device (nothing changed)."""
    if torch.device(device).type != "cpu":
        return None
    if not os.environ.get("OMP_NUM_THREADS", "").strip():
        torch.set_num_threads(1)
    return torch.get_num_threads()


def threads_note(device) -> str:
    """'1 torch thread (OMP_NUM_THREADS to change)' after use_cpu_threads(device), for the CPU line of a script."""
    count = use_cpu_threads(device)
    return f"{count} torch thread{'s' if count != 1 else ''} (OMP_NUM_THREADS to change)"
