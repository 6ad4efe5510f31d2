"""Every test under tests/e2e/ runs scripts in subprocesses or trains for real: marked e2e (-m 'not e2e' skips)."""

import pathlib

import pytest
from helpers import NUM_ENVS, SHORT, TASK, run_dirs, run_script, snapshot

E2E = pathlib.Path(__file__).parent


def pytest_collection_modifyitems(config, items):
    """Mark the tests of this folder e2e."""
    for item in items:
        if E2E in pathlib.Path(str(item.fspath)).parents:
            item.add_marker(pytest.mark.e2e)


@pytest.fixture(scope="session")
def log_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("logs")


@pytest.fixture(scope="session")
def first_run(log_dir):
    """A 2-iteration training run; returns (process, its folder)."""
    p = run_script(
        "train.py",
        "--task",
        TASK,
        "--num_envs",
        str(NUM_ENVS),
        "--max_iterations",
        "2",
        "--run_name",
        "first",
        "--set",
        SHORT,
        "--set",
        "domain_rand.ramp_from=1.0",  # a ramp setting (here the default): training's, so the closing play line drops it
        log_dir=log_dir,
    )
    assert p.returncode == 0, p.stderr[-3000:]
    (run,) = run_dirs(log_dir)
    return p, run


@pytest.fixture(scope="session")
def trained(first_run):
    """The folder of the 2-iteration training run."""
    return first_run[1]


@pytest.fixture(scope="session")
def resumed(log_dir, trained):
    """A 2-iteration run resumed from the latest checkpoint; returns its folder."""
    before = snapshot(trained)
    p = run_script(
        "train.py",
        "--task",
        TASK,
        "--num_envs",
        str(NUM_ENVS),
        "--max_iterations",
        "2",
        "--resume",
        "--run_name",
        "resumed",
        "--set",
        SHORT,
        log_dir=log_dir,
    )
    assert p.returncode == 0, p.stderr[-3000:]
    assert snapshot(trained) == before  # the parent run is left as it was
    runs = run_dirs(log_dir)
    assert len(runs) == 2 and runs[0] == trained
    return runs[1]


@pytest.fixture(scope="session")
def played(log_dir, resumed):
    """play.py on the latest run with video (2 worlds) and the default exports; returns (process, run folder)."""
    p = run_script(
        "play.py",
        "--task",
        TASK,
        "--num_envs",
        str(NUM_ENVS),
        "--episodes",
        "16",
        "--set",
        SHORT,
        "--video",
        "--video_envs",
        "2",
        "--export",
        "--geometry",
        log_dir=log_dir,
    )
    assert p.returncode == 0, p.stderr[-3000:]
    return p, resumed
