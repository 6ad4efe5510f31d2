"""Activity probes: SNN r / r_step / r_mem and ANN r_in / r_out equal hand counts on constructed inputs."""

import pytest
import torch
from rsl_rl.models import MLPModel
from tensordict import TensorDict

from grasp_gym.modules.activity import ActivityProbe, measure_activity
from grasp_gym.modules.spiking import SpikingModel


def _obs(x: torch.Tensor) -> TensorDict:
    return TensorDict({"policy": x}, batch_size=[x.shape[0]])


def test_snn_probe_rates_equal_hand_counts():
    x = torch.tensor([[3.0, 0.5], [-1.6, 3.0]])
    model = SpikingModel(_obs(x), {"actor": ["policy"]}, "actor", 3, hidden_dims=[4], snn={"timesteps": 4})
    net = model.mlp
    with torch.no_grad():
        net.fc_in.weight.copy_(torch.tensor([[1.0, 0], [0, 1], [-1, 0], [0, 0]]))
        net.fc_in.bias.zero_()
        net.fc_out.weight.copy_(torch.tensor([[1.0, 0, 0, 0], [0, 0, 0, 1], [0, 1, 0, 0]]))
        net.fc_out.bias.zero_()
    # Currents: sample 0 → [3, 0.5, -3, 0], sample 1 → [-1.6, 3, 1.6, 0]; λ = 0.5, v_th = 1, T = 4.
    # I = 3 spikes every step (4), I = 1.6 spikes at t = 2, 4 (2), I ≤ 0.5 never.
    # Fired at least once: sample 0 → {0}, sample 1 → {1, 2}: r = 3 / 8; per step: (4 + 4 + 2) / 32.
    # Outputs: out 0 ← neuron 0 (sample 0 only), out 1 ← neuron 3 (never), out 2 ← neuron 1 (sample 1 only).
    rates = measure_activity(model, _obs(x))
    assert rates == pytest.approx({"r": 3 / 8, "r_step": 10 / 32, "r_mem": 2 / 6})


def test_ann_probe_rates_equal_hand_counts():
    x = torch.tensor([[1.0, -1.0, 0.0], [2.0, 3.0, -4.0]])
    model = MLPModel(_obs(x), {"actor": ["policy"]}, "actor", 2, hidden_dims=[3], activation="relu")
    with torch.no_grad():
        model.mlp[0].weight.copy_(-torch.eye(3))
        model.mlp[0].bias.zero_()
    # r_in: inputs > 0 → 1 + 2 of 6; r_out: relu(-x) > 0 ⇔ x < 0 → 1 + 1 of 6
    assert measure_activity(model, _obs(x)) == pytest.approx({"r_in": 3 / 6, "r_out": 2 / 6})


def test_probes_accumulate_and_leave_no_hooks():
    x = torch.randn(10, 5)
    model = SpikingModel(_obs(x), {"actor": ["policy"]}, "actor", 2, hidden_dims=[8])
    with ActivityProbe(model) as probe:
        model(_obs(x[:4]))
        model(_obs(x[4:]))
    assert probe.rates() == pytest.approx(measure_activity(model, _obs(x)))
    assert not model.mlp._forward_hooks and not model.mlp._forward_pre_hooks


def test_ann_probe_rejects_deep_mlp():
    x = torch.randn(4, 3)
    model = MLPModel(_obs(x), {"actor": ["policy"]}, "actor", 2, hidden_dims=[4, 4], activation="relu")
    with pytest.raises(ValueError, match="one hidden layer"):
        ActivityProbe(model)
