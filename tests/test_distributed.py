"""torchrun bookkeeping without NCCL: rank -> device and seed, rank-0-only run folders, argument errors."""
import os
import subprocess
import sys
from types import SimpleNamespace

import pytest

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.utils.distributed import DistributedInfo, configure_distributed, rank_seed, read_torchrun_env


def _args(**kw):
    return SimpleNamespace(distributed=True, sim_device="cpu", rl_device="cpu", seed=None, **kw)


def test_each_rank_gets_its_gpu_and_seed():
    env = {"WORLD_SIZE": "4", "RANK": "3", "LOCAL_RANK": "1"}
    args = _args()
    info = configure_distributed(args, environ=env, cuda_count=2)
    assert info == DistributedInfo(4, 3, 1) and not info.is_main
    assert args.sim_device == args.rl_device == "cuda:1"
    assert args.rank_seed_offset == 3 and rank_seed(7, 3) == 10 and rank_seed(-1, 3) == -1
    assert env["NCCL_NVLS_ENABLE"] == "0"  # NVLink multicast stays off


def test_rank_zero_is_the_only_writer():
    assert DistributedInfo(2, 0, 0).is_main and not DistributedInfo(2, 1, 1).is_main
    assert configure_distributed(SimpleNamespace(distributed=False)) == DistributedInfo()


@pytest.mark.parametrize("env, message", [
    ({}, "needs torchrun"),
    ({"WORLD_SIZE": "2", "RANK": "2", "LOCAL_RANK": "0"}, "inconsistent torchrun ranks"),
    ({"WORLD_SIZE": "two"}, "must be integers"),
])
def test_bad_torchrun_environments(env, message):
    with pytest.raises(ValueError, match=message):
        read_torchrun_env(env)


def test_local_rank_beyond_the_gpus_is_an_error():
    with pytest.raises(ValueError, match="has 0 CUDA device"):
        configure_distributed(_args(), environ={"WORLD_SIZE": "2", "RANK": "1", "LOCAL_RANK": "1"}, cuda_count=0)


def test_train_py_distributed_without_torchrun_exits_with_one_line(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("WORLD_SIZE", "RANK", "LOCAL_RANK")}
    env["GRASP_GYM_LOG_DIR"] = str(tmp_path)
    p = subprocess.run([sys.executable, os.path.join(GRASP_GYM_ROOT_DIR, "scripts", "train.py"), "--distributed",
                        "--task=franka_grasp_snn"], env=env, capture_output=True, text=True, timeout=300)
    assert p.returncode == 2
    assert p.stderr.strip().splitlines()[-1].startswith("error: --distributed needs torchrun")
    assert os.listdir(tmp_path) == []  # nothing written
