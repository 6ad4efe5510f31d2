"""cpu_load_benchmark.py's flags, completed and checked before any training run is timed."""

import argparse
import os

import pytest

from grasp_gym.lab.bench_cpu_load import complete_flags


def _flags(**given):
    args = dict(task="franka_grasp_snn", iterations=10, busy=[0, 1], env=[], nice=None, label=None, out=None)
    return argparse.Namespace(**{**args, **given})


def test_env_items_become_a_dict_and_the_page_goes_under_the_log_root(tmp_path, monkeypatch):
    monkeypatch.setenv("GRASP_GYM_LOG_DIR", str(tmp_path))
    args = _flags(env=["OMP_NUM_THREADS=2", "EMPTY=", "X=a=b"])
    complete_flags(args)
    assert args.env == {"OMP_NUM_THREADS": "2", "EMPTY": "", "X": "a=b"}  # split at the first '='
    assert args.out == os.path.join(str(tmp_path), "benchmarks")
    given = _flags(out="benchmarks")
    complete_flags(given)
    assert given.out == "benchmarks"


@pytest.mark.parametrize(
    "given, message",
    [
        ({"iterations": 0}, "--iterations must be positive and --busy counts not negative"),
        ({"busy": [1, -1]}, "--iterations must be positive and --busy counts not negative"),
        ({"env": ["OMP_NUM_THREADS"]}, "--env takes KEY=VALUE, got ['OMP_NUM_THREADS']"),
        ({"env": ["=2"]}, "--env takes KEY=VALUE, got ['=2']"),
    ],
)
def test_bad_flags_are_refused(given, message):
    with pytest.raises(ValueError) as err:
        complete_flags(_flags(**given))
    assert str(err.value) == message
