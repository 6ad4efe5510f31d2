"""train_with_evaluations stops at the last threshold, unless told to train on (speedrun.py --keep_training)."""

import time

import pytest

import grasp_gym.lab.speedrun as speedrun

TASK = "franka_reach_snn"


@pytest.fixture(scope="module")
def runner_and_eval_env():
    import grasp_gym.envs  # noqa: F401  (registers the tasks)
    from grasp_gym.registry import task_registry

    env_cfg, train_cfg = task_registry.get_cfgs(TASK)
    env_cfg.env.num_envs, env_cfg.env.episode_length_s = 4, 0.3
    env = task_registry.make_env(TASK, env_cfg, "cpu")
    runner = task_registry.make_runner(env, train_cfg, None, "cpu")
    return runner, task_registry.make_env(TASK, env_cfg, "cpu")


@pytest.mark.parametrize("stop, iterations", [(True, 1), (False, 3)])
def test_a_reached_last_threshold_stops_training_only_when_asked(runner_and_eval_env, monkeypatch, stop, iterations):
    runner, eval_env = runner_and_eval_env
    monkeypatch.setattr(speedrun, "THRESHOLDS", (0.0,))  # every evaluation reaches it
    clock = speedrun.Clock(time.perf_counter(), "cpu")
    run = speedrun.train_with_evaluations(
        runner, eval_env, clock, "reach_rate", 1, 1e9, 3, 4, 0, 0.0, stop_at_last_threshold=stop
    )
    assert run["iterations"] == iterations and len(run["points"]) == iterations
    assert run["time_to"]["0"]["env_steps"] == 4 * runner.cfg["num_steps_per_env"]  # the first point reached it


@pytest.mark.parametrize(
    "chunk, iterations_left, seconds_left, s_per_iteration, expected",
    [
        (20, 100, 50.0, None, 20),  # no rate measured yet: a whole chunk
        (20, 7, 50.0, None, 7),  # the iterations left
        (20, 100, 50.0, 0.5, 20),  # 100 iterations would fit: a whole chunk
        (20, 100, 3.2, 0.5, 7),  # 6.4 iterations of time left: 7 reach it
        (20, 100, 0.1, 0.5, 1),  # never zero
    ],
)
def test_the_last_chunk_is_cut_to_the_time_left(chunk, iterations_left, seconds_left, s_per_iteration, expected):
    assert speedrun.next_chunk(chunk, iterations_left, seconds_left, s_per_iteration) == expected


def test_save_best_keeps_the_policy_of_the_first_best_evaluation(runner_and_eval_env, monkeypatch, tmp_path):
    import torch

    runner, eval_env = runner_and_eval_env
    rates, snapshots = iter([0.25, 0.75, 0.5, 0.75]), []

    def scripted_evaluation(env, runner, episodes, seed):  # success rates chosen so that the best is not the last
        snapshots.append({k: v.clone() for k, v in runner.alg.actor.state_dict().items()})
        return {"reach_rate": next(rates)}

    monkeypatch.setattr(speedrun, "evaluate_fixed", scripted_evaluation)
    best_path = str(tmp_path / "sub" / "run_best.pt")  # its folder does not exist yet
    clock = speedrun.Clock(time.perf_counter(), "cpu")
    run = speedrun.train_with_evaluations(
        runner, eval_env, clock, "reach_rate", 1, 1e9, 4, 4, 0, 0.0, stop_at_last_threshold=False, best_path=best_path
    )
    second = run["points"][1]["iteration"]  # 0.75 first, before the later 0.75
    assert run["best"] == {"iteration": second, "reach_rate": 0.75, "checkpoint": best_path}
    saved = torch.load(best_path, weights_only=True)
    assert saved["iter"] == second
    for key, value in snapshots[1].items():
        assert torch.equal(saved["actor_state_dict"][key], value)
    assert any(not torch.equal(snapshots[1][k], snapshots[3][k]) for k in snapshots[1])  # training moved on since


@pytest.mark.parametrize(
    "since_start, longest_evaluation, expected",
    [
        (40.0, 10.0, 100.0 - 40.0 - 2 * 10.0 - 5.0),  # two evaluations at the longest timed, 5 s to save
        (40.0, None, 100.0 - 40.0 - 2 * speedrun.FIRST_EVALUATION_GUESS_S - 5.0),  # none timed yet: the guess
        (99.0, 1.0, -6.0),  # past it: no more training
    ],
)
def test_the_deadline_keeps_two_evaluations_and_the_save(since_start, longest_evaluation, expected):
    assert speedrun.training_left_before(100.0, since_start, longest_evaluation) == pytest.approx(expected)


class ScriptedClock(speedrun.Clock):
    """A clock whose time since the start is read from a list: a slow start-up without waiting for one."""

    def __init__(self, seconds_since_start):
        super().__init__(time.perf_counter(), "cpu")
        self.readings = iter(seconds_since_start)

    def since_start(self) -> float:
        return next(self.readings)


@pytest.mark.parametrize("readings, iterations", [([0.0, 1000.0], 1), ([1000.0], 0)])
def test_a_deadline_ends_training_where_the_result_still_fits(runner_and_eval_env, readings, iterations):
    runner, eval_env = runner_and_eval_env
    clock = ScriptedClock(readings)  # 100 s deadline: 35 s of training left at 0 s, none at 1000 s
    run = speedrun.train_with_evaluations(
        runner, eval_env, clock, "reach_rate", 1, 1e9, 3, 4, 0, 0.0, stop_at_last_threshold=False, deadline_s=100.0
    )
    assert run["iterations"] == iterations and len(run["points"]) == iterations  # of max_iterations 3
