"""torchrun bookkeeping without NCCL: rank -> device, rank-0-only run folders, argument errors."""

from types import SimpleNamespace

import pytest

from grasp_gym.rl.distributed import DistributedInfo, configure_distributed, read_torchrun_env


def _args(**kw):
    return SimpleNamespace(distributed=True, sim_device="cpu", rl_device="cpu", seed=None, **kw)


def test_each_rank_gets_its_gpu_and_seed():
    env = {"WORLD_SIZE": "4", "RANK": "3", "LOCAL_RANK": "1"}
    args = _args()
    info = configure_distributed(args, environ=env, cuda_count=2)
    assert info == DistributedInfo(4, 3, 1) and not info.is_main
    assert args.sim_device == args.rl_device == "cuda:1"
    assert env["NCCL_NVLS_ENABLE"] == "0"  # NVLink multicast stays off


def test_rank_zero_is_the_only_writer():
    assert DistributedInfo(2, 0, 0).is_main and not DistributedInfo(2, 1, 1).is_main
    assert configure_distributed(SimpleNamespace(distributed=False)) == DistributedInfo()


@pytest.mark.parametrize(
    "env, message",
    [
        ({}, "needs torchrun"),
        ({"WORLD_SIZE": "2", "RANK": "2", "LOCAL_RANK": "0"}, "inconsistent torchrun ranks"),
        ({"WORLD_SIZE": "two"}, "must be integers"),
    ],
)
def test_bad_torchrun_environments(env, message):
    with pytest.raises(ValueError, match=message):
        read_torchrun_env(env)


def test_local_rank_beyond_the_gpus_is_an_error():
    with pytest.raises(ValueError, match="has 0 CUDA device"):
        configure_distributed(_args(), environ={"WORLD_SIZE": "2", "RANK": "1", "LOCAL_RANK": "1"}, cuda_count=0)
