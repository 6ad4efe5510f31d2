"""The card's name and the slug that names the benchmark, speedrun and seed-sweep files."""

import pytest
import torch

from grasp_gym.lab.card import card_name, card_slug


@pytest.mark.parametrize(
    "card, slug",
    [
        ("NVIDIA H100 80GB HBM3", "h100-80gb-hbm3"),  # the published pages' names (benchmarks/, results/)
        ("NVIDIA H200", "h200"),
        ("cpu", "cpu"),
        ("NVIDIA A100-SXM4-80GB", "a100-sxm4-80gb"),
        ("NVIDIA GeForce RTX 4090 (Laptop)", "geforce-rtx-4090-laptop"),
    ],
)
def test_the_slug_is_letters_and_digits_joined_by_dashes(card, slug):
    assert card_slug(card) == slug and "_" not in card_slug(card)


def test_the_cpu_is_named_cpu():
    assert card_name("cpu") == "cpu"
    assert card_name() == (torch.cuda.get_device_name(0) if torch.cuda.is_available() else "cpu")
