"""Seeding: the same seed gives the same draws; -1 draws a seed; each rank its own."""

from grasp_gym.seeding import rank_seed, set_seed


def test_set_seed_repeats_draws_and_draws_one_for_minus_one():
    import torch

    assert set_seed(5) == 5
    a = torch.rand(3)
    set_seed(5)
    assert torch.equal(a, torch.rand(3))
    assert set_seed(-1) >= 0


def test_rank_seed():
    assert rank_seed(7, 3) == 10 and rank_seed(7, 0) == 7 and rank_seed(-1, 3) == -1
