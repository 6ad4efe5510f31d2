"""Speedrun results -> a seed sweep's runs and document: every field by hand, and the mixes that are refused."""

import json

import pytest
from helpers import speedrun_result

from grasp_gym.eval.wilson import wilson_interval
from grasp_gym.lab.seed_report import load_speedruns, markdown_table, run_summary, seeds_document

# seed 5 of issue 50's table: 0.4 / 19.6 / 62.7 / 78.5 / 80.9 % at iterations 49 ... 249, then 86.5 % final
SEED5 = [0.004, 0.196, 0.627, 0.785, 0.809, 0.87]


def _loaded(tmp_path, *results):
    paths = []
    for i, result in enumerate(results):
        paths.append(tmp_path / f"run{i}.json")
        paths[-1].write_text(json.dumps(result))
    return load_speedruns([str(p) for p in paths])


def test_a_run_by_hand(tmp_path):
    (result,) = _loaded(tmp_path, speedrun_result(5, SEED5, successes=865))
    run = run_summary(result)
    assert run["seed"] == 5 and run["final_success"] == 0.865 and run["episodes"] == 1000
    assert run["wilson_95"] == pytest.approx(list(wilson_interval(865, 1000)))
    assert run["iterations"] == 300
    # 50 % first at the third evaluation: iteration 149, after 150 iterations x 0.5 s of training
    assert run["time_to"] == {"0.5": 75.0, "0.9": None, "0.95": None}
    assert run["iterations_to"] == {"0.5": 149, "0.9": None, "0.95": None}
    assert run["warning"] is None and run["speedrun"] == "run0.json"


def test_the_early_warning_is_copied_and_successes_fall_back_to_the_rate(tmp_path):
    verdict = {"dead_start": True, "iteration": 99, "why": "actor silent"}
    result = speedrun_result(6, [0.0, 0.0], successes=0, early_warning=verdict)
    del result["final"]["grasp_successes"]  # a result without the count: rate x episodes
    result["final"]["grasp_rate"], result["final"]["episodes"] = 0.25, 8
    (loaded,) = _loaded(tmp_path, result)
    run = run_summary(loaded)
    assert run["warning"] == verdict and run["wilson_95"] == pytest.approx(list(wilson_interval(2, 8)))
    table = markdown_table(seeds_document([loaded], commit="abc123"))
    as_json = '{"dead_start": true, "iteration": 99, "why": "actor silent"}'  # a verdict without a message
    assert f"| 25.0 % | 7.1–59.1 % | 100 | — / — / — | {as_json} |" in table
    loaded["early_warning"]["message"] = "dead start: by iteration 100 at most 0.0 % of training episodes grasped"
    table = markdown_table(seeds_document([loaded], commit="abc123"))
    assert "| — / — / — | dead start: by iteration 100 at most 0.0 % of training episodes grasped |" in table


def test_the_document_sorts_seeds_and_aggregates_them(tmp_path):
    results = _loaded(
        tmp_path,
        speedrun_result(7, [0.007, 0.443, 0.851, 0.761, 0.855, 0.95], successes=963),
        speedrun_result(4, [0.001, 0.003, 0.0, 0.0, 0.0, 0.0], successes=0),
        speedrun_result(5, SEED5, successes=865),
    )
    doc = seeds_document(results, commit="abc123", concurrent_runs=3)
    assert [r["seed"] for r in doc["runs"]] == [4, 5, 7]
    assert doc["task"] == "franka_grasp_snn" and doc["card"] == "NVIDIA H200" and doc["metric"] == "grasp_rate"
    assert doc["commit"] == "abc123"  # the checkout's: the speedruns name none
    assert doc["overrides"] == [] and doc["num_envs"] == 4096 and doc["concurrent_runs"] == 3
    agg = doc["aggregate"]
    assert agg["runs"] == 3 and agg["seeds_at_0.9"] == 1 and agg["min"] == 0.0
    assert agg["iqm"] == pytest.approx((0.0 + 0.865 + 0.963) / 3)  # three runs: nothing is trimmed
    assert agg["median_iteration_to_0.9"] is None  # only seed 7 reached 90 % (at iteration 299)
    table = markdown_table(doc)
    assert "| 4 | 0.0 % | 0.0–0.4 % | 300 | — / — / — | — |" in table
    assert "| 300 | 75 s / 150 s / 150 s | — |" in table  # seed 7: 85.1 % at iteration 149, 95 % at 299
    assert "1 of 3 seeds ≥ 90 %, min 0.0 %, IQM 60.9 %" in table


def test_the_speedruns_commit_wins_over_the_checkouts(tmp_path):
    results = _loaded(tmp_path, speedrun_result(1, [1.0], 1000, commit="f00d"), speedrun_result(2, [1.0], 1000))
    assert seeds_document(results, commit="abc123")["commit"] == "f00d"
    mixed = _loaded(
        tmp_path, speedrun_result(1, [1.0], 1000, commit="f00d"), speedrun_result(2, [1.0], 1000, commit="beef")
    )
    with pytest.raises(ValueError, match="different commits"):
        seeds_document(mixed, commit=None)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"card": "NVIDIA H100 80GB HBM3"}, "differ in card: 'NVIDIA H200'"),
        ({"task": "franka_grasp_ann"}, "differ in task"),
        ({"overrides": ["rewards.task.scale=2.0"]}, "differ in overrides"),
        ({"num_envs": 1024}, "differ in num_envs"),
        ({"seed": 1}, r"a seed appears twice: \[1, 1\]"),
    ],
)
def test_runs_of_different_recipes_are_not_one_sweep(tmp_path, change, message):
    results = _loaded(tmp_path, speedrun_result(1, [0.5], 500), {**speedrun_result(2, [0.5], 500), **change})
    with pytest.raises(ValueError, match=message):
        seeds_document(results, commit=None)


def test_files_that_are_not_speedrun_results_are_named(tmp_path):
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(ValueError, match="bad.json is not JSON"):
        load_speedruns([str(tmp_path / "bad.json")])
    (tmp_path / "eval.json").write_text(json.dumps({"episodes": 1000, "grasp_rate": 0.5}))
    with pytest.raises(ValueError, match="eval.json is not a speedrun result: no task, seed, card, metric"):
        load_speedruns([str(tmp_path / "eval.json")])
    result = speedrun_result(1, [0.5], 500)
    del result["final"]["episodes"]
    (tmp_path / "old.json").write_text(json.dumps(result))
    with pytest.raises(ValueError, match="old.json: its final evaluation has no grasp_rate or no episodes"):
        load_speedruns([str(tmp_path / "old.json")])
