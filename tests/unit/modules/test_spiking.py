"""LIF / N-LIF dynamics, surrogate gradient, LCC encoder, SpikingModel in a real rsl-rl PPO update, export."""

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
from grasp_gym.modules.encoders import LatencyEncoder, lcc_encode, lcc_spike_times
from grasp_gym.modules.network import SpikingNetwork
from grasp_gym.modules.neurons import LIFNeurons, NLIFNeurons, SurrogateSpike
from grasp_gym.modules.spiking import SpikingModel
from grasp_gym.registry import task_registry
from grasp_gym.rl.runner_cfg import train_cfg_to_runner_dict

SNN = "grasp_gym.modules.spiking:SpikingModel"


def _const(value: float, n: int = 1) -> torch.Tensor:
    """A constant current of shape [1, 1, n] (same at every step)."""
    return torch.full((1, 1, n), value)


def test_lif_trace_below_threshold_matches_hand_recurrence():
    lif = LIFNeurons(timesteps=5, lam=0.5, v_threshold=1.0)
    spikes, v = lif(_const(0.8), record=True)
    # v_t = v_{t-1} + 0.5 (-v_{t-1} + 0.8), never reaches 1
    assert torch.allclose(v.flatten(), torch.tensor([0.4, 0.6, 0.7, 0.75, 0.775]))
    assert torch.equal(spikes.flatten(), torch.zeros(5))


def test_lif_trace_with_spikes_hard_and_subtract_reset():
    hard = LIFNeurons(timesteps=6, lam=0.5, v_threshold=1.0, reset="hard")
    spikes, v = hard(_const(1.6), record=True)
    # 0.8, 1.2 (spike → 0), 0.8, 1.2 (spike), ...
    assert torch.allclose(v.flatten(), torch.tensor([0.8, 1.2, 0.8, 1.2, 0.8, 1.2]))
    assert torch.equal(spikes.flatten(), torch.tensor([0.0, 1, 0, 1, 0, 1]))
    sub = LIFNeurons(timesteps=6, lam=0.5, v_threshold=1.0, reset="subtract")
    spikes, v = sub(_const(1.6), record=True)
    # 0.8, 1.2 (spike → 0.2), 0.9, 1.25 (→ 0.25), 0.925, 1.2625
    assert torch.allclose(v.flatten(), torch.tensor([0.8, 1.2, 0.9, 1.25, 0.925, 1.2625]))
    assert torch.equal(spikes.flatten(), torch.tensor([0.0, 1, 0, 1, 0, 1]))


def test_lif_resistance_scales_current():
    lif = LIFNeurons(timesteps=2, lam=0.5, resistance=2.0, v_threshold=10.0)
    _, v = lif(_const(0.8), record=True)
    assert torch.allclose(v.flatten(), torch.tensor([0.8, 1.2]))


def test_nlif_trace_and_readouts():
    nlif = NLIFNeurons(lam=0.5)
    u = nlif(torch.ones(3, 1, 1))
    assert torch.allclose(u.flatten(), torch.tensor([0.5, 0.75, 0.875]))
    assert nlif.constant_gain(3, mean_readout=True) == pytest.approx((0.5 + 0.75 + 0.875) / 3)
    assert nlif.constant_gain(3, mean_readout=False) == pytest.approx(0.875)


def test_network_readout_mean_and_last():
    torch.manual_seed(0)
    x = torch.randn(5, 4)
    for readout in ("mean", "last"):
        net = SpikingNetwork(4, 3, hidden_dim=16, snn={"timesteps": 6, "readout": readout})
        _, membranes = net.trace(x)
        expected = membranes.mean(0) if readout == "mean" else membranes[-1]
        assert torch.allclose(net(x), expected)


def test_spikes_are_binary_and_fresh_rate_is_healthy():
    torch.manual_seed(0)
    x = torch.randn(2048, 18)
    for encoder in ("direct", "lcc"):
        net = SpikingNetwork(18, 7, hidden_dim=256, snn={"timesteps": 8, "encoder": encoder})
        spikes, _ = net.trace(x)
        assert set(spikes.unique().tolist()) <= {0.0, 1.0}
        rate = spikes.amax(0).mean().item()
        assert 0.1 < rate < 0.9, (encoder, rate)


def test_surrogate_equals_analytic_values():
    x = torch.tensor([-1.0, -0.25, 0.0, 0.5])
    expected = {
        # α/2 / (1 + (π α x / 2)^2) with α = 2 → 1 / (1 + (π x)^2)
        "atan": [1 / (1 + math.pi**2), 1 / (1 + math.pi**2 / 16), 1.0, 1 / (1 + math.pi**2 / 4)],
        # 1 / (1 + α|x|)^2 with α = 2
        "fast_sigmoid": [1 / 9, 1 / 2.25, 1.0, 1 / 4],
    }
    for kind, values in expected.items():
        xg = x.clone().requires_grad_(True)
        out = SurrogateSpike.apply(xg, kind, 2.0)
        assert torch.equal(out, torch.tensor([0.0, 0.0, 1.0, 1.0]))
        out.sum().backward()
        assert torch.allclose(xg.grad, torch.tensor(values))


def test_surrogate_gradient_reaches_input_weights():
    torch.manual_seed(0)
    for surrogate in ("atan", "fast_sigmoid"):
        net = SpikingNetwork(6, 2, hidden_dim=32, snn={"timesteps": 5, "surrogate": surrogate})
        net(torch.randn(64, 6)).pow(2).sum().backward()
        grad = net.fc_in.weight.grad
        assert torch.isfinite(grad).all() and grad.abs().sum() > 0


def test_lcc_spike_times_match_formula():
    torch.manual_seed(0)
    T = 8
    low, high = torch.full((5,), -1.0), torch.full((5,), 1.0)
    # x̂ = 0 → t = T-1, x̂ = 1 → t = 0, x̂ = 0.5 → ⌊3.5⌋ = 3, out-of-range values are clipped
    x = torch.tensor([[-1.0, 1.0, 0.0, 2.0, -5.0]])
    assert lcc_spike_times(x, low, high, T).tolist() == [[7, 0, 3, 0, 7]]
    x = torch.rand(100, 5) * 2 - 1
    x_hat = ((x.double() + 1) / 2).clamp(0, 1)
    assert torch.equal(lcc_spike_times(x, low, high, T), torch.floor((1 - x_hat) * (T - 1)).long())
    spikes = lcc_encode(x, low, high, T)
    assert spikes.shape == (T, 100, 5)
    assert torch.equal(spikes.sum(0), torch.ones(100, 5))
    assert torch.equal(spikes.argmax(0), lcc_spike_times(x, low, high, T))


def test_lcc_encoder_bounds_per_input():
    enc = LatencyEncoder(2, timesteps=5, low=[0.0, -2.0], high=[1.0, 2.0])
    spikes = enc(torch.tensor([[1.0, -2.0]]))
    assert spikes[:, 0, 0].tolist() == [1, 0, 0, 0, 0] and spikes[:, 0, 1].tolist() == [0, 0, 0, 0, 1]
    with pytest.raises(ValueError):
        LatencyEncoder(2, 5, low=[0.0, 0.0, 0.0])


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
    assert critic.low.tolist() == [-2.0] * 7 and critic.high.tolist() == [3.0] * 7  # the default upper bound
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


def test_the_snn_section_reaches_the_network_whole_and_unknown_settings_are_refused():
    obs = TensorDict({"policy": torch.randn(4, 5)}, batch_size=[4])
    snn = {"timesteps": 3, "lam": 0.25, "readout": "last", "encoder": "lcc", "encoder_low": -1.0}
    torch.manual_seed(3)
    model = SpikingModel(obs, {"actor": ["policy"]}, "actor", 2, hidden_dims=[16], snn=snn)
    net = model.mlp
    assert (net.timesteps, net.lif.lam, net.nlif.lam, net.mean_readout) == (3, 0.25, 0.25, False)
    assert net.encoder.low.tolist() == [-1.0] * 5 and net.encoder.high.tolist() == [3.0] * 5  # SnnCfg's default
    # MLPModel's own MLP, which the network replaces, draws nothing from the random stream: the network's initial
    # weights are those of the network built alone from the same seed
    torch.manual_seed(3)
    alone = SpikingNetwork(5, 2, 16, snn)
    assert torch.equal(net.fc_in.weight, alone.fc_in.weight) and torch.equal(net.fc_out.weight, alone.fc_out.weight)
    with pytest.raises(ValueError, match=r"unknown snn setting 'snn_timesteps'; the settings are: timesteps, lam"):
        SpikingModel(obs, {"actor": ["policy"]}, "actor", 2, hidden_dims=[16], snn={"snn_timesteps": 8})
