"""LIF / N-LIF dynamics against hand recurrences, the surrogate gradient, the network readouts and the LCC encoder."""

import math

import pytest
import torch

from grasp_gym.modules.encoders import LatencyEncoder, lcc_encode, lcc_spike_times
from grasp_gym.modules.network import SpikingNetwork
from grasp_gym.modules.neurons import LIFNeurons, NLIFNeurons, SurrogateSpike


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
        LatencyEncoder(2, 5, low=[0.0, 0.0, 0.0], high=1.0)
