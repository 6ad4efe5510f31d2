"""The seed sweep's statistics against values computed by hand: Wilson, the IQM's trimming convention, the stratified
bootstrap interval (zero width where nothing varies, strata kept apart, deterministic for a seed), the aggregate."""

import numpy as np
import pytest

from grasp_gym.lab.seed_stats import aggregate, iqm, stratified_bootstrap_iqm_ci, wilson_interval


def test_wilson_interval_is_the_evaluations_interval():
    assert wilson_interval(8, 10) == pytest.approx((0.4902, 0.9433), abs=1e-4)  # textbook value
    # 1000 episodes, none grasped: the upper bound is z^2 / (n + z^2)
    assert wilson_interval(0, 1000) == pytest.approx((0.0, 1.959964**2 / (1000 + 1.959964**2)))


@pytest.mark.parametrize(
    "values, expected",
    [
        (range(10), 4.5),  # int(2.5) = 2 cut at each end: mean(2, ..., 7)
        (range(8), 3.5),  # 2 cut at each end: mean(2, 3, 4, 5)
        ([9, 0, 4, 1, 3], (1 + 3 + 4) / 3),  # unsorted; int(1.25) = 1 cut at each end
        ([0.0, 1.0, 0.2], 0.4),  # n < 4: nothing is cut, the plain mean
        ([0.0, 0.0, 0.0, 0.9, 0.95, 0.97, 0.99, 1.0], (0.0 + 0.9 + 0.95 + 0.97) / 4),  # two failed seeds of eight
        ([[0.1, 0.8], [0.2, 0.9]], 0.5),  # (runs, tasks): pooled over both tasks, 1 cut at each end
    ],
)
def test_iqm_is_the_mean_of_the_middle_half(values, expected):
    assert iqm(values) == pytest.approx(expected)


def test_iqm_refuses_no_values_and_nan():
    with pytest.raises(ValueError, match="at least one finite value"):
        iqm([])
    with pytest.raises(ValueError, match="at least one finite value"):
        iqm([0.5, float("nan")])


def test_bootstrap_of_identical_values_has_zero_width():
    assert stratified_bootstrap_iqm_ci([0.93] * 10) == pytest.approx((0.93, 0.93))
    assert stratified_bootstrap_iqm_ci([0.4]) == pytest.approx((0.4, 0.4))  # one seed: nothing to resample


def test_bootstrap_of_two_values_spans_both():
    # n = 2 cuts nothing: a resample's IQM is its mean, 0, 0.5 or 1 with probabilities 1/4, 1/2, 1/4, so the 2.5 and
    # 97.5 % percentiles of 2000 resamples are 0 and 1 (another outcome would need under 50 of 2000 draws at 0)
    assert stratified_bootstrap_iqm_ci([0.0, 1.0]) == (0.0, 1.0)


def test_bootstrap_resamples_within_each_task_only():
    # two tasks whose own runs agree: every stratified resample is [0, 0, 1, 1], IQM 0.5, so the interval is a point;
    # resampling the four runs as one pool would mix them and give a wide interval
    strata = {"a": [0.0, 0.0], "b": [1.0, 1.0]}
    assert stratified_bootstrap_iqm_ci(strata) == pytest.approx((0.5, 0.5))
    assert stratified_bootstrap_iqm_ci(np.array([[0.0, 1.0], [0.0, 1.0]])) == pytest.approx((0.5, 0.5))
    lo, hi = stratified_bootstrap_iqm_ci([0.0, 0.0, 1.0, 1.0])
    assert lo <= 0.25 and hi >= 0.75


def test_bootstrap_is_deterministic_for_a_seed_and_contains_the_iqm():
    finals = [0.0, 0.0, 0.865, 0.863, 0.95, 0.97, 0.99, 0.5, 0.99, 1.0]
    first = stratified_bootstrap_iqm_ci(finals, seed=3)
    assert stratified_bootstrap_iqm_ci(finals, seed=3) == first
    assert stratified_bootstrap_iqm_ci(finals, seed=4) != first
    lo, hi = first
    assert 0.0 <= lo < iqm(finals) < hi <= 1.0
    # the same runs given as one task in every layout draw the same resamples
    assert stratified_bootstrap_iqm_ci(np.array(finals)[:, None], seed=3) == first
    assert stratified_bootstrap_iqm_ci({"franka_grasp_snn": finals}, seed=3) == first
    # a lower level (90 %) is a narrower interval
    lo90, hi90 = stratified_bootstrap_iqm_ci(finals, alpha=0.1, seed=3)
    assert lo <= lo90 and hi90 <= hi and (lo, hi) != (lo90, hi90)


@pytest.mark.parametrize(
    "kwargs, message",
    [({"reps": 0}, "reps must be a positive integer"), ({"alpha": 1.0}, "alpha must lie in")],
)
def test_bootstrap_refuses_bad_settings(kwargs, message):
    with pytest.raises(ValueError, match=message):
        stratified_bootstrap_iqm_ci([0.5, 0.6], **kwargs)


def test_aggregate_by_hand():
    runs = [
        {"final_success": f, "iterations_to": {"0.5": None, "0.9": i, "0.95": None}}
        for f, i in [(0.0, None), (0.95, 49), (0.9, 99), (0.5, None), (1.0, 49)]
    ]
    out = aggregate(runs)
    assert out["runs"] == 5 and out["seeds_at_0.9"] == 3  # 0.9 itself counts
    assert out["min"] == 0.0
    assert out["iqm"] == pytest.approx((0.5 + 0.9 + 0.95) / 3)  # sorted 0, .5, .9, .95, 1: one cut at each end
    assert out["iqm_ci95"] == list(stratified_bootstrap_iqm_ci([r["final_success"] for r in runs], reps=50_000))
    assert out["median_iteration_to_0.9"] == 99.0  # 49, 49, 99, never, never
    assert aggregate(runs[:4])["median_iteration_to_0.9"] is None  # 49, 99, never, never: the middle two
    assert aggregate(runs[1:3])["median_iteration_to_0.9"] == 74.0  # the mean of the two
    assert aggregate(runs, threshold=0.95)["seeds_at_0.95"] == 2
    assert "median_iteration_to_0.9" not in aggregate([{"final_success": 0.5}])


def test_aggregate_refuses_percentages_and_no_runs():
    with pytest.raises(ValueError, match="fractions in"):
        aggregate([{"final_success": 95.0}])
    with pytest.raises(ValueError, match="at least one run"):
        aggregate([])
