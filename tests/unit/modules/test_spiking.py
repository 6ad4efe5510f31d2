"""SpikingModel in a real rsl-rl PPO update, its exports, value normalization and the snn config section."""

import math
import types

import onnx
import pytest
import torch
from onnx.reference import ReferenceEvaluator
from rsl_rl.algorithms import PPO
from rsl_rl.env import VecEnv
from rsl_rl.runners import OnPolicyRunner
from tensordict import TensorDict

from grasp_gym.config import apply_overrides
from grasp_gym.envs.franka.franka_grasp_config import FrankaGraspCfg
from grasp_gym.modules.network import SpikingNetwork
from grasp_gym.modules.spiking import SpikingModel
from grasp_gym.registry import task_registry
from grasp_gym.rl.runner_cfg import train_cfg_to_runner_dict

SNN = "grasp_gym.modules.spiking:SpikingModel"


class _RandomEnv(VecEnv):
    """Minimal VecEnv: random observations and rewards, episodes end at random."""

    def __init__(self, num_envs: int = 16, num_actions: int = 3) -> None:
        self.num_envs, self.num_actions = num_envs, num_actions
        self.max_episode_length = 10
        self.episode_length_buf = torch.zeros(num_envs, dtype=torch.long)
        self.device, self.cfg = "cpu", {}

    def get_observations(self) -> TensorDict:
        n = self.num_envs
        return TensorDict({"policy": torch.randn(n, 5), "critic": torch.randn(n, 7)}, batch_size=[n])

    def step(self, actions):
        dones = (torch.rand(self.num_envs) < 0.1).long()
        return self.get_observations(), torch.randn(self.num_envs), dones, {"time_outs": torch.zeros(self.num_envs)}


def _train_cfg(encoder: str = "direct") -> dict:
    settings = {"timesteps": 5, "encoder": encoder}
    snn = {"class_name": SNN, "hidden_dims": [32], "obs_normalization": True, "snn": settings}
    return {
        "algorithm": {"class_name": "PPO", "num_learning_epochs": 2, "num_mini_batches": 2, "schedule": "fixed"},
        "actor": {**snn, "activation": "relu", "distribution_cfg": {"class_name": "GaussianDistribution"}},
        "critic": dict(snn),
        "obs_groups": {"actor": ["policy"], "critic": ["critic"]},
        "num_steps_per_env": 8,
        "multi_gpu": None,
    }


def _rollout_and_update(alg: PPO, env: _RandomEnv, steps: int) -> dict:
    obs = env.get_observations()
    with torch.inference_mode():
        for _ in range(steps):
            obs, rewards, dones, extras = env.step(alg.act(obs))
            alg.process_env_step(obs, rewards, dones, extras)
        alg.compute_returns(obs)
    return alg.update()


def test_lcc_bounds_set_on_the_command_line_reach_both_encoders():
    train_cfg = task_registry.get_cfgs("franka_grasp_snn_lcc")[1]
    overrides = ["actor.snn.encoder_low=-1.5", "actor.snn.encoder_high=1", "critic.snn.encoder_low=-2"]
    overrides += ["actor.hidden_dims=[8]", "critic.hidden_dims=[8]"]  # small networks: the bounds are width-free
    apply_overrides(FrankaGraspCfg(), train_cfg, ["train." + item for item in overrides])
    cfg = train_cfg_to_runner_dict(train_cfg)
    cfg.update(obs_groups={"actor": ["policy"], "critic": ["critic"]}, multi_gpu=None)
    env = _RandomEnv()
    alg = PPO.construct_algorithm(env.get_observations(), env, cfg, "cpu")
    actor, critic = alg.actor.snn.encoder, alg.critic.snn.encoder
    assert actor.low.tolist() == [-1.5] * 5 and actor.high.tolist() == [1.0] * 5
    assert critic.low.tolist() == [-2.0] * 7 and critic.high.tolist() == [1.5] * 7  # the default upper bound
    # 0.25 lies 1.75 / 2.5 of the way up the actor's range: spike time floor((1 - 0.7) * 7) = 2
    assert actor(torch.full((1, 5), 0.25))[:, 0, 0].tolist() == [0, 0, 1, 0, 0, 0, 0, 0]


@pytest.mark.parametrize("encoder", ["direct", "lcc"])
def test_ppo_update_changes_spiking_actor_and_critic(encoder):
    torch.manual_seed(0)
    env = _RandomEnv()
    cfg = _train_cfg(encoder)
    alg = PPO.construct_algorithm(env.get_observations(), env, cfg, "cpu")
    assert isinstance(alg.actor, SpikingModel) and isinstance(alg.critic, SpikingModel)
    models = (("a", alg.actor), ("c", alg.critic))
    before = {name: [p.detach().clone() for p in m.mlp.parameters()] for name, m in models}
    losses = _rollout_and_update(alg, env, cfg["num_steps_per_env"])
    assert all(math.isfinite(v) for v in losses.values()), losses
    for name, model in models:
        after = list(model.mlp.parameters())
        assert all(not torch.equal(b, a) for b, a in zip(before[name], after)), name
        assert model.obs_normalizer.count > 0  # normalization statistics were updated as in MLPModel


@pytest.mark.parametrize("encoder", ["direct", "lcc"])
def test_runner_exports_reproduce_deterministic_actions(tmp_path, encoder):
    torch.manual_seed(0)
    env = _RandomEnv()
    alg = PPO.construct_algorithm(env.get_observations(), env, _train_cfg(encoder), "cpu")
    _rollout_and_update(alg, env, 8)  # non-trivial normalizer statistics
    runner = types.SimpleNamespace(alg=alg)  # the export methods only touch runner.alg
    OnPolicyRunner.export_policy_to_jit(runner, str(tmp_path))
    OnPolicyRunner.export_policy_to_onnx(runner, str(tmp_path))
    obs = env.get_observations()
    policy = torch.jit.load(str(tmp_path / "policy.pt"))
    with torch.no_grad():
        assert torch.allclose(policy(obs["policy"]), alg.actor(obs), atol=1e-6)
    onnx.checker.check_model(onnx.load(str(tmp_path / "policy.onnx")))
    # rsl-rl exports with a batch-1 dummy input; the pure-Python ONNX reference runtime checks the values
    session = ReferenceEvaluator(str(tmp_path / "policy.onnx"))
    (onnx_actions,) = session.run(None, {"obs": obs["policy"][:1].numpy()})
    with torch.no_grad():
        assert torch.allclose(torch.from_numpy(onnx_actions), alg.actor(obs)[:1], atol=1e-5)


def test_init_mlp_weights_hook_for_heteroscedastic_std():
    obs = TensorDict({"policy": torch.randn(8, 5)}, batch_size=[8])
    dist = {"class_name": "HeteroscedasticGaussianDistribution", "init_std": 0.3}
    model = SpikingModel(obs, {"actor": ["policy"]}, "actor", 3, hidden_dims=[16], distribution_cfg=dist)
    model(obs, stochastic_output=True)
    assert torch.allclose(model.output_std, torch.full((8, 3), 0.3))


def test_rejects_more_than_one_hidden_layer():
    obs = TensorDict({"policy": torch.randn(8, 5)}, batch_size=[8])
    with pytest.raises(ValueError, match="one entry"):
        SpikingModel(obs, {"actor": ["policy"]}, "actor", 3, hidden_dims=[16, 16])


ONNX_CALLS = {  # rsl-rl-lib 5.5.2's runner calls as_onnx(), 5.5.1's as_onnx(verbose)
    "5.5.2": (lambda model: model.as_onnx(), False),
    "5.5.1": (lambda model: model.as_onnx(False), False),
    "keyword": (lambda model: model.as_onnx(verbose=True), True),
}


@pytest.mark.parametrize("call", ONNX_CALLS)
def test_as_onnx_takes_the_call_of_either_rsl_rl_release(call):
    export, verbose = ONNX_CALLS[call]
    obs = TensorDict({"policy": torch.randn(4, 5)}, batch_size=[4])
    model = SpikingModel(
        obs,
        {"actor": ["policy"]},
        "actor",
        3,
        hidden_dims=[16],
        distribution_cfg={"class_name": "GaussianDistribution"},
    )
    exportable = export(model)
    assert exportable.verbose is verbose and exportable.input_names == ["obs"]
    (dummy,) = exportable.get_dummy_inputs()
    with torch.no_grad():
        assert torch.allclose(exportable(dummy), model(TensorDict({"policy": dummy}, batch_size=[1])), atol=1e-6)


def test_value_normalized_critic_outputs_returns_units_and_exports_them():
    torch.manual_seed(0)
    obs = TensorDict({"critic": torch.randn(64, 5)}, batch_size=[64])
    critic = SpikingModel(obs, {"critic": ["critic"]}, "critic", 1, hidden_dims=[16], value_normalization=True)
    raw = critic.mlp(critic.get_latent(obs)).detach()
    assert torch.equal(critic(obs).detach(), raw * (1.0 + 0.01))  # fresh statistics: mean 0, std 1 (+ eps 0.01)
    returns = torch.tensor([[100.0], [200.0], [300.0], [400.0]])
    critic.update_value_normalization(returns)
    # one batch into fresh statistics: its own mean 250 and (population) std sqrt(12500) = 111.8
    std = 12500.0**0.5
    value = critic(obs).detach()
    torch.testing.assert_close(value, raw * (std + 0.01) + 250.0)
    torch.testing.assert_close(critic.as_jit()(obs["critic"]).detach(), value)
    with pytest.raises(ValueError, match="for a critic"):
        SpikingModel(
            obs,
            {"critic": ["critic"]},
            "critic",
            1,
            value_normalization=True,
            distribution_cfg={"class_name": "GaussianDistribution"},
        )


def test_a_critic_loads_with_the_value_normalization_its_checkpoint_had():
    torch.manual_seed(0)
    obs = TensorDict({"critic": torch.randn(8, 5)}, batch_size=[8])
    plain = SpikingModel(obs, {"critic": ["critic"]}, "critic", 1, hidden_dims=[16])
    normalized = SpikingModel(obs, {"critic": ["critic"]}, "critic", 1, hidden_dims=[16], value_normalization=True)
    normalized.update_value_normalization(torch.tensor([[100.0], [300.0]]))  # mean 200, std 100
    saved_normalized = {k: v.clone() for k, v in normalized.state_dict().items()}
    # a checkpoint without it (saved before it was the default) into a critic configured with it: switched off
    normalized.load_state_dict(plain.state_dict())
    assert normalized.value_normalizer is None
    assert torch.equal(normalized(obs), plain(obs))
    # and the other way round: the saved statistics come back, the value in return units again
    plain.load_state_dict(saved_normalized)
    raw = plain.mlp(plain.get_latent(obs)).detach()
    torch.testing.assert_close(plain(obs).detach(), raw * (100.0 + 0.01) + 200.0)


def test_an_lcc_policy_plays_with_the_bounds_it_was_trained_with():
    """A checkpoint of the +-3 default of before is encoded at +-3 by a model built at today's +-1.5: the bounds
    are buffers in its state dict."""
    obs = TensorDict({"policy": torch.tensor([[2.0, -1.0, 0.0]])}, batch_size=[1])
    old = SpikingModel(
        obs,
        {"actor": ["policy"]},
        "actor",
        2,
        hidden_dims=[8],
        snn={"encoder": "lcc", "encoder_low": -3.0, "encoder_high": 3.0},
    )
    today = SpikingModel(obs, {"actor": ["policy"]}, "actor", 2, hidden_dims=[8], snn={"encoder": "lcc"})
    x = torch.tensor([[2.0, -1.0, 0.0]])
    # T = 8: at +-1.5, 2 clips to 1 (time 0), -1 lies 1/6 up (floor(5/6 * 7) = 5), 0 halfway (3)
    assert today.mlp.encoder(x).argmax(0).tolist() == [[0, 5, 3]]
    today.load_state_dict(old.state_dict())
    # at +-3: 2 lies 5/6 up (floor(1/6 * 7) = 1), -1 1/3 up (floor(2/3 * 7) = 4), 0 halfway (3)
    assert today.mlp.encoder(x).argmax(0).tolist() == [[1, 4, 3]]


def test_the_snn_section_reaches_the_network_whole_and_unknown_settings_are_refused():
    obs = TensorDict({"policy": torch.randn(4, 5)}, batch_size=[4])
    snn = {"timesteps": 3, "lam": 0.25, "readout": "last", "encoder": "lcc", "encoder_low": -1.0}
    torch.manual_seed(3)
    model = SpikingModel(obs, {"actor": ["policy"]}, "actor", 2, hidden_dims=[16], snn=snn)
    net = model.mlp
    assert (net.timesteps, net.lif.lam, net.nlif.lam, net.mean_readout) == (3, 0.25, 0.25, False)
    assert net.encoder.low.tolist() == [-1.0] * 5 and net.encoder.high.tolist() == [1.5] * 5  # SnnCfg's default
    # MLPModel's own MLP, which the network replaces, draws nothing from the random stream: the network's initial
    # weights are those of the network built alone from the same seed
    torch.manual_seed(3)
    alone = SpikingNetwork(5, 2, 16, snn)
    assert torch.equal(net.fc_in.weight, alone.fc_in.weight) and torch.equal(net.fc_out.weight, alone.fc_out.weight)
    with pytest.raises(ValueError, match=r"unknown snn setting 'snn_timesteps'; the settings are: timesteps, lam"):
        SpikingModel(obs, {"actor": ["policy"]}, "actor", 2, hidden_dims=[16], snn={"snn_timesteps": 8})
