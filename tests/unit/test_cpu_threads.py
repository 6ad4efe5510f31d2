"""A run on the CPU holds torch to one thread (OpenMP teams collapse when another process takes a core, issue 51),
unless OMP_NUM_THREADS says otherwise; the speed this buys is benchmarks' business (scripts/cpu_load_benchmark.py)."""

import os
import subprocess
import sys

import torch
from helpers import make_cpu_env

from grasp_gym.cpu_threads import threads_note, use_cpu_threads


def test_a_cpu_env_holds_torch_to_one_thread():
    torch.set_num_threads(2)
    make_cpu_env(1)
    assert torch.get_num_threads() == 1


def test_other_devices_are_left_alone():
    torch.set_num_threads(2)
    try:
        assert use_cpu_threads("cuda:0") is None
        assert torch.get_num_threads() == 2
    finally:
        torch.set_num_threads(1)


def test_omp_num_threads_is_the_users_choice():
    code = "from grasp_gym.cpu_threads import threads_note; print(threads_note('cpu'))"
    env = {**os.environ, "OMP_NUM_THREADS": "2"}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
    assert out.strip() == "2 torch threads (OMP_NUM_THREADS to change)"
    assert threads_note("cpu") == "1 torch thread (OMP_NUM_THREADS to change)"
