"""Seeding: one call seeds python, numpy and torch; each rank of a multi-GPU job gets its own seed."""

from __future__ import annotations

import os
import random

import numpy as np
import torch


def set_seed(seed: int) -> int:
    """Seed python, numpy and torch (seed -1 draws a random one); returns the seed used."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise ValueError(f"seed must be an integer, got {seed!r}")
    seed = int(seed)
    if seed == -1:
        seed = random.SystemRandom().randint(0, 2**31 - 1)
    print(f"Setting seed: {seed}")
    random.seed(seed)
    np.random.seed(seed % 2**32)
    torch.manual_seed(seed)
    os.environ["PYTHONHASHSEED"] = str(seed)
    if torch.cuda.is_available():
        torch.cuda.manual_seed_all(seed)
    return seed


def rank_seed(seed: int, rank: int) -> int:
    """A different, reproducible seed per rank (seed -1 stays random on every rank)."""
    return seed if seed == -1 else seed + rank
