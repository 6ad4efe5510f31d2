"""The sweep's process pool on real child processes (small Python programs, no training): at most `parallel` at once,
each with its log and exit code; the result JSON of each seed found, and a failed seed named with its log's last
line."""

import json
import os
import sys
import time

import pytest
from helpers import speedrun_result

from grasp_gym.lab.seed_sweep import result_written_since, run_parallel, speedrun_results, sweep_speedruns


def _python(code):
    return [sys.executable, "-c", code]


def test_at_most_parallel_runs_at_once_each_with_its_log_and_exit_code(tmp_path):
    # each child logs when it starts and ends; with 2 at a time the third starts after one of the first two ended
    code = "import sys, time; print('start', time.time(), flush=True); time.sleep(1.5); print('end', time.time()); "
    commands = {seed: _python(code + f"sys.exit({seed % 2})") for seed in (1, 2, 3)}
    assert run_parallel(commands, 2, str(tmp_path)) == {1: 1, 2: 0, 3: 1}
    spans = {}
    for seed in commands:
        lines = (tmp_path / f"seed{seed}.log").read_text().split()
        spans[seed] = (float(lines[1]), float(lines[3]))
    assert spans[3][0] >= min(spans[1][1], spans[2][1])
    assert spans[2][0] < spans[1][1]  # the first two did run side by side


def test_the_newest_result_of_the_task_and_seed_written_since_the_start(tmp_path):
    since = time.time()
    old = tmp_path / "2026-12-20_h200_franka_grasp_snn_seed3.json"
    old.write_text(json.dumps(speedrun_result(3, [0.5], 500)))
    os.utime(old, (since - 60, since - 60))  # from before the sweep
    # a longer task's name ending in the same words is not this task's result
    other = {**speedrun_result(3, [0.5], 500), "task": "my_franka_grasp_snn"}
    (tmp_path / "2026-12-21_h200_my_franka_grasp_snn_seed3.json").write_text(json.dumps(other))
    assert result_written_since(str(tmp_path), "franka_grasp_snn", 3, since) is None
    new = tmp_path / "2026-12-21_h200_franka_grasp_snn_seed3.json"
    new.write_text(json.dumps(speedrun_result(3, [0.5], 500)))
    assert result_written_since(str(tmp_path), "franka_grasp_snn", 3, since) == str(new)
    assert result_written_since(str(tmp_path), "franka_grasp_snn", 13, since) is None  # seed13 is not seed3 either
    assert [os.path.basename(p) for p in speedrun_results(str(tmp_path), "franka_grasp_snn", [3, 4])] == [
        old.name,
        new.name,
    ]


def test_sweep_speedruns_returns_each_seeds_result_or_names_the_failed_seeds(tmp_path):
    def writes_result(seed):
        path = str(tmp_path / f"2026-12-21_h200_franka_grasp_snn_seed{seed}.json")
        return _python(f"import json; json.dump({speedrun_result(seed, [0.9], 900)!r}, open({path!r}, 'w'))")

    found = sweep_speedruns({1: writes_result(1), 2: writes_result(2)}, str(tmp_path), "franka_grasp_snn", 2)
    assert found == {s: str(tmp_path / f"2026-12-21_h200_franka_grasp_snn_seed{s}.json") for s in (1, 2)}
    commands = {
        1: writes_result(1),
        2: _python("import sys; print('step 3'); sys.exit('error: CUDA out of memory')"),
        3: _python("print('trained, wrote nothing')"),
    }
    with pytest.raises(RuntimeError) as err:
        sweep_speedruns(commands, str(tmp_path), "franka_grasp_snn", 3)
    message = str(err.value)
    assert "seed 2 exited 1: error: CUDA out of memory (log " in message
    assert "seed 3 exited 0: trained, wrote nothing" in message and "seed 1" not in message
