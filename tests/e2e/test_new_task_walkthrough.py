"""docs/new_task.md pasted by a user: its blocks alone, in fresh files, build the task and train it."""

import os
import shutil
import subprocess
import sys

from helpers import DOC, SOURCES, blocks_by_file, read
from helpers import WALKTHROUGH_TASK as TASK

from grasp_gym import GRASP_GYM_ROOT_DIR


def test_the_walkthrough_pasted_into_fresh_files_builds_and_trains(tmp_path):
    """A copy of the package without the example task; the doc's blocks, pasted in order into its files, make a task
    that scripts/train.py trains for one iteration (the copy, not the installed package, is imported)."""
    copy = tmp_path / "src"
    shutil.copytree(
        os.path.join(GRASP_GYM_ROOT_DIR, "grasp_gym"), copy / "grasp_gym", ignore=shutil.ignore_patterns("__pycache__")
    )
    os.symlink(os.path.join(GRASP_GYM_ROOT_DIR, "resources"), copy / "resources")  # the scene files
    for path in SOURCES[:2]:
        os.remove(copy / os.path.relpath(path, GRASP_GYM_ROOT_DIR))
    registry = copy / "grasp_gym" / "envs" / "franka" / "__init__.py"
    kept = [line for line in read(registry).splitlines() if "reach" not in line.lower()]
    registry.write_text("\n".join(kept) + "\n")
    for path, blocks in blocks_by_file(read(DOC)).items():
        with open(copy / path, "a") as f:
            f.write("\n\n".join(blocks))
    env = dict(os.environ, PYTHONPATH=str(copy), GRASP_GYM_LOG_DIR=str(tmp_path / "logs"))
    p = subprocess.run(
        [
            sys.executable,
            os.path.join(GRASP_GYM_ROOT_DIR, "scripts", "train.py"),
            f"--task={TASK}",
            "--sim_device=cpu",
            "--num_envs=4",
            "--max_iterations=1",
            "--set",
            "env.episode_length_s=0.3",
        ],
        env=env,
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert p.returncode == 0, p.stderr[-3000:]
    (run,) = os.listdir(tmp_path / "logs" / TASK)
    assert os.path.isfile(tmp_path / "logs" / TASK / run / "model_0.pt")
    where = subprocess.run(
        [sys.executable, "-c", "import grasp_gym.envs.franka.franka_reach as m; print(m.__file__)"],
        env=env,
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert where.stdout.strip() == str(copy / "grasp_gym" / "envs" / "franka" / "franka_reach.py")
