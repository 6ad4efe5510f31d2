"""experiment.py run: the kernel-compiling warm-up before the measured runs, and what a failing one leaves behind."""
import os
import subprocess
import sys

from grasp_gym import GRASP_GYM_ROOT_DIR


def test_failed_warm_up_stops_the_experiment_with_one_line(tmp_path):
    results, logs = tmp_path / "results", tmp_path / "logs"
    cmd = [sys.executable, os.path.join(GRASP_GYM_ROOT_DIR, "scripts", "experiment.py"), "run", "--tasks",
           "franka_grasp_snn", "--max_iterations", "1", "--set", "env.nope=1", "--results_dir", str(results)]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300,
                       env=dict(os.environ, GRASP_GYM_LOG_DIR=str(logs)))
    assert p.returncode == 1
    (line,) = [x for x in p.stderr.splitlines() if x.startswith("error:")]
    assert "warm-up training of franka_grasp_snn exited 2" in line and "unknown config path 'env.nope'" in line
    assert os.listdir(results) == [] and not logs.exists()  # no training started, no run folder written
