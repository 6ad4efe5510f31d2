"""Training diagnostics: a spiking layer's rates on weights set by hand, the critic's explained variance, and
GraphedPPO measuring them on a real update without changing what it trains."""

import copy

import pytest
import torch
from ppo_pair import NUM_ACTIONS, ppo_pair

from grasp_gym.algorithms.diagnostics import explained_variance, sample_index, spiking_layer_stats
from grasp_gym.modules.network import SpikingNetwork


def _hand_set_network() -> SpikingNetwork:
    """3 LIF neurons driven by their biases alone (zero input weights): constant currents 3.0, 0.0 and 1.6."""
    net = SpikingNetwork(2, 1, hidden_dim=3, snn={"timesteps": 4, "lam": 0.5, "v_threshold": 1.0, "compile": False})
    with torch.no_grad():
        net.fc_in.weight.zero_()
        net.fc_in.bias.copy_(torch.tensor([3.0, 0.0, 1.6]))
    return net


def test_spiking_layer_stats_of_hand_set_currents():
    stats = {k: float(v) for k, v in spiking_layer_stats(_hand_set_network(), torch.randn(5, 2)).items()}
    # v = 0.5 v + 0.5 I from 0, hard reset: I = 3 gives v = 1.5 and a spike at every step (saturated); I = 0 never
    # spikes (silent); I = 1.6 gives 0.8, 1.2 (spike), 0.8, 1.2 (spike): 2 of 4 steps
    assert stats["firing_rate"] == pytest.approx((4 + 0 + 2) / 12)
    assert stats["silent"] == pytest.approx(1 / 3)
    assert stats["saturated"] == pytest.approx(1 / 3)
    # pre-reset membranes of each of the 5 samples: 1.5 x 4, 0 x 4, 0.8 / 1.2 twice each
    membranes = torch.tensor([1.5] * 4 + [0.0] * 4 + [0.8, 1.2, 0.8, 1.2]).repeat(5)
    assert stats["membrane_mean"] == pytest.approx(float(membranes.mean()))
    assert stats["membrane_std"] == pytest.approx(float(membranes.std()), rel=1e-5)


def test_explained_variance_by_hand():
    returns = torch.tensor([1.0, 2.0, 3.0, 4.0])
    assert float(explained_variance(returns, returns)) == pytest.approx(1.0)
    assert float(explained_variance(returns, torch.full((4,), 2.5))) == pytest.approx(0.0)
    # residuals -3, -1, 1, 3: variance 20/3 against 5/3
    assert float(explained_variance(returns, returns.flip(0))) == pytest.approx(1.0 - 4.0)


def test_sample_index_is_an_even_stride_without_random_draws():
    state = torch.random.get_rng_state()
    assert sample_index(10, 4).tolist() == [0, 2, 4, 6]
    assert sample_index(3, 4).tolist() == [0, 1, 2]
    assert torch.equal(torch.random.get_rng_state(), state)


def test_graphed_ppo_measures_every_interval_and_trains_the_same_as_without():
    _, measured = ppo_pair(num_learning_epochs=2, num_mini_batches=2, diagnostics_interval=1)
    _, plain = ppo_pair(num_learning_epochs=2, num_mini_batches=2, diagnostics_interval=0)
    torch.manual_seed(7)
    measured_losses = measured.update()
    torch.manual_seed(7)
    plain_losses = plain.update()
    assert measured_losses == plain_losses
    for name in ("actor_state_dict", "critic_state_dict"):
        ours, theirs = measured.save()[name], plain.save()[name]
        for key in theirs:
            assert torch.equal(ours[key], theirs[key]), key
    record = measured.take_diagnostics()
    assert measured.take_diagnostics() is None and plain.take_diagnostics() is None  # each is read once
    for net in ("actor", "critic"):
        assert 0.0 < float(record[f"{net}/firing_rate"]) < 1.0
    assert float(record["actor/update_kl"]) > 0.0  # the update moved the policy
    assert [float(record[f"actor/action_std_{i}"]) for i in range(NUM_ACTIONS)] == pytest.approx(
        measured.actor.distribution.std_param.tolist()
    )
    assert float(record["actor/learning_rate"]) == pytest.approx(measured.learning_rate)
    st = measured.storage
    assert float(record["critic/return_mean"]) == pytest.approx(float(st.returns.mean()))
    # the mean reward a decision over 1 - gamma (the stored rewards include the time-outs' bootstrap, as PPO's do)
    assert float(record["critic/reward_horizon_value"]) == pytest.approx(
        float(st.rewards.mean()) / (1 - measured.gamma)
    )


def test_diagnostics_interval_counts_updates():
    _, alg = ppo_pair(num_learning_epochs=1, num_mini_batches=1, diagnostics_interval=2)
    saved = copy.deepcopy(alg.storage)
    measured = []
    for _ in range(3):
        alg.storage = copy.deepcopy(saved)  # the same stored rollout each time
        alg.update()
        measured.append(alg.take_diagnostics() is not None)
    assert measured == [True, False, True]


def test_critic_learning_rate_stays_fixed_while_the_actor_s_adapts():
    # desired_kl 1e-7: the KL rule lowers the actor's rate three times in four mini-batches (test_graphed_ppo)
    _, alg = ppo_pair(num_learning_epochs=2, num_mini_batches=2, desired_kl=1e-7, critic_learning_rate=3e-4)
    groups = alg.optimizer.param_groups
    assert [len(g["params"]) for g in groups] == [len(list(alg.actor.parameters())), len(list(alg.critic.parameters()))]
    alg.update()
    assert float(groups[0]["lr"]) == pytest.approx(1e-3 / 1.5**3) and float(groups[1]["lr"]) == pytest.approx(3e-4)
    _, fresh = ppo_pair(critic_learning_rate=1e-2)
    fresh.load(alg.save(), None, strict=True)  # the checkpoint carries both rates
    assert [float(g["lr"]) for g in fresh.optimizer.param_groups] == pytest.approx([1e-3 / 1.5**3, 3e-4])
    assert fresh.optimizer.param_groups[1]["lr"] is fresh.critic_lr_tensor
