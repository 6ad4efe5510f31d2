"""The rsl-rl runner dict of a train config: what OnPolicyRunner, its Logger and PPO read."""

import inspect

import pytest
import torch
from rsl_rl.algorithms import PPO
from rsl_rl.models import MLPModel
from rsl_rl.modules.distribution import GaussianDistribution
from rsl_rl.utils import resolve_callable
from small_configs import SmallPPO, small_env

from grasp_gym.algorithms.graphed_ppo import GraphedPPO
from grasp_gym.envs.base.base_task_config import BaseTaskCfgPPO
from grasp_gym.rl.runner_cfg import RUNNER_KEYS, train_cfg_to_runner_dict


def test_runner_dict_matches_rsl_rl():
    d = train_cfg_to_runner_dict(BaseTaskCfgPPO())
    assert set(RUNNER_KEYS) | {"seed", "actor", "critic", "algorithm"} <= set(d)
    # keys OnPolicyRunner / Logger / construct_algorithm read
    for key in ("num_steps_per_env", "save_interval", "obs_groups", "logger", "check_for_nan", "torch_compile_mode"):
        assert key in d
    ppo_params = set(inspect.signature(PPO.__init__).parameters)
    ppo_params |= set(inspect.signature(GraphedPPO.__init__).parameters)
    ppo_params -= {"self", "actor", "critic", "storage", "device", "kwargs"}
    alg = dict(d["algorithm"])
    assert resolve_callable(alg.pop("class_name")) is GraphedPPO and set(alg) <= ppo_params
    assert alg["cuda_graph"] is True and alg["cuda_graph_act"] is False
    plain = BaseTaskCfgPPO()
    plain.algorithm.class_name = "PPO"  # rsl-rl's own class takes neither of GraphedPPO's graph flags
    plain_alg = train_cfg_to_runner_dict(plain)["algorithm"]
    assert "cuda_graph" not in plain_alg and "cuda_graph_act" not in plain_alg
    assert set(plain_alg) - {"class_name"} <= set(inspect.signature(PPO.__init__).parameters)
    plain.algorithm.bounds_loss_coef = 0.1  # a loss rsl-rl's PPO does not compute is refused, not dropped
    with pytest.raises(ValueError, match="bounds_loss_coef is GraphedPPO's; PPO has none"):
        train_cfg_to_runner_dict(plain)
    mlp_params = set(inspect.signature(MLPModel.__init__).parameters)
    for model in ("actor", "critic"):
        assert d[model]["class_name"] == "MLPModel"
        assert set(d[model]) - {"class_name"} <= mlp_params
    dist = dict(d["actor"]["distribution_cfg"])
    assert dist.pop("class_name") == "GaussianDistribution"
    assert set(dist) <= set(inspect.signature(GaussianDistribution.__init__).parameters)
    assert "runner_class_name" not in d and d["seed"] == 1


def test_runner_dict_builds_ppo():
    d = train_cfg_to_runner_dict(SmallPPO())
    d["multi_gpu"] = None  # set by OnPolicyRunner._configure_multi_gpu
    env = small_env()
    alg = PPO.construct_algorithm(env.get_observations(), env, d, "cpu")
    assert alg.learning_rate == 1e-3 and alg.num_mini_batches == 4


def test_std_range_reaches_the_actors_distribution():
    """train.actor.distribution_cfg.std_range clamps the learnt std: init_std 0.5 above a cap of 0.3 samples with
    0.3 on every dim, and a std grown past the cap (as entropy grows it) stays at the cap."""
    cfg = SmallPPO()
    cfg.actor.distribution_cfg.std_range = [1e-6, 0.3]
    d = train_cfg_to_runner_dict(cfg)
    d["multi_gpu"] = None
    env = small_env()
    alg = PPO.construct_algorithm(env.get_observations(), env, d, "cpu")
    with torch.no_grad():
        alg.actor(env.get_observations(), stochastic_output=True)
        assert alg.actor.output_std.flatten().tolist() == pytest.approx([0.3] * (env.num_envs * env.num_actions))
        alg.actor.distribution.std_param.fill_(4.5)
        alg.actor(env.get_observations(), stochastic_output=True)
        assert float(alg.actor.output_std.max()) == pytest.approx(0.3)
