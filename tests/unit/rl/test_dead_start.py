"""The dead-start verdict from diagnostics records written by hand."""

from grasp_gym.rl.dead_start import CHECK_ITERATION, dead_start_verdict


def _history(rates: list[float], every: int = 5) -> list[dict]:
    return [{"iteration": every * i, "Success/grasp": r, "rew_task": 0.0} for i, r in enumerate(rates)]


def test_no_verdict_before_the_check_iteration_or_without_a_grasp_metric():
    assert dead_start_verdict(_history([0.0] * 20)) is None  # iterations 0..95
    assert dead_start_verdict([{"iteration": 200, "rew_reach": 1.0}]) is None


def test_a_run_that_never_grasped_is_a_dead_start_at_iteration_100():
    verdict = dead_start_verdict(_history([0.0] * 19 + [0.01, 0.0, 0.9]))  # 0.01 at 95, 0 at 100, 0.9 too late
    assert verdict["dead_start"] and verdict["iteration"] == CHECK_ITERATION == 100
    assert verdict["best_grasp_rate"] == 0.01 and "dead start" in verdict["message"]


def test_a_run_that_grasps_before_the_check_is_not():
    verdict = dead_start_verdict(_history([0.0] * 10 + [0.05] + [0.0] * 10))
    assert not verdict["dead_start"] and verdict["best_grasp_rate"] == 0.05
