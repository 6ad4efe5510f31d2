"""The card a measurement ran on: torch's name of it, and the slug that names the files of its results."""

from __future__ import annotations

import re

import torch


def card_name(device: str | None = None) -> str:
    """The GPU's name of device ('cuda:N'; None: the first GPU where there is one), or 'cpu'."""
    if device is None:
        device = "cuda:0" if torch.cuda.is_available() else "cpu"
    return torch.cuda.get_device_name(torch.device(device)) if str(device).startswith("cuda") else "cpu"


def card_slug(card: str) -> str:
    """'NVIDIA H100 80GB HBM3' -> 'h100-80gb-hbm3', 'NVIDIA H200' -> 'h200': lower case letters and digits in runs
    joined by '-' (no '_': file names split on it), the vendor left out."""
    return re.sub(r"[^a-z0-9]+", "-", card.lower().replace("nvidia", " ")).strip("-") or "cpu"
