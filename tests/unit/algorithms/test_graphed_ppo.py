"""GraphedPPO's sync-free update against rsl-rl's own PPO.update on the same rollout (CPU: the eager path).

Both algorithms get deep copies of one spiking actor/critic and the same stored rollout, then update under the same
RNG seed: rsl-rl's mini-batch permutation is the first draw of both, so the parameters, losses and learning rate
must agree to float rounding.
"""

import copy

import pytest
import torch
from ppo_pair import NUM_ACTIONS, NUM_ENVS, STEPS, ppo_pair, rollout_obs
from rsl_rl.algorithms import PPO
from rsl_rl.modules import EmpiricalNormalization
from rsl_rl.modules.distribution import BetaDistribution, GaussianDistribution
from rsl_rl.storage import RolloutStorage
from tensordict import TensorDict

from grasp_gym.algorithms.act_graph import sample
from grasp_gym.algorithms.graphed_ppo import GraphedPPO
from grasp_gym.algorithms.mini_batch_step import bound_loss
from grasp_gym.modules.spiking import SpikingModel


def _update_both(reference, graphed):
    torch.manual_seed(7)
    ref_losses = reference.update()
    torch.manual_seed(7)
    losses = graphed.update()
    return ref_losses, losses


@pytest.mark.parametrize("model,desired_kl", [("snn", 0.01), ("snn", 1e-7), ("ann", 0.01)])
def test_update_matches_rsl_rl(model, desired_kl):
    reference, graphed = ppo_pair(model, num_learning_epochs=2, num_mini_batches=2, desired_kl=desired_kl)
    ref_losses, losses = _update_both(reference, graphed)
    assert losses.keys() == ref_losses.keys() == {"value", "surrogate", "entropy"}
    for key in losses:
        assert losses[key] == pytest.approx(ref_losses[key], rel=1e-4, abs=1e-6)
    assert graphed.learning_rate == pytest.approx(reference.learning_rate, rel=1e-6)
    if desired_kl == 1e-7:
        # mini-batch 1 sees the rollout's own parameters (KL exactly 0: lr kept); the other three have KL > 2e-7,
        # so lr is divided by 1.5 three times: 1e-3 / 3.375
        assert graphed.learning_rate == pytest.approx(1e-3 / 1.5**3, rel=1e-6)
    ref_state, state = reference.save(), graphed.save()
    for name in ("actor_state_dict", "critic_state_dict"):
        for key, value in ref_state[name].items():
            torch.testing.assert_close(state[name][key], value, rtol=1e-4, atol=1e-6)
    changed = any(
        not torch.equal(a, b)
        for a, b in zip(ref_state["actor_state_dict"].values(), ppo_pair(model)[0].save()["actor_state_dict"].values())
    )
    assert changed  # the update moved the parameters (the comparison above is not between untouched copies)
    assert graphed.storage.step == 0  # storage cleared, as rsl-rl does


def test_prepare_update_runs_the_step_ahead_and_changes_nothing_training_computes():
    _, plain = ppo_pair(num_learning_epochs=2, num_mini_batches=2)
    _, prepared = ppo_pair(prepare=True, num_learning_epochs=2, num_mini_batches=2)
    # the warm-up ran before the rollout: the buffers hold a mini-batch (32 envs x 6 steps / 2) and Adam has its
    # (zeroed) state, which only a step creates
    assert prepared._static["actions"].shape == (96, NUM_ACTIONS)
    assert len(prepared.optimizer.state) == len(list(prepared.optimizer.param_groups[0]["params"]))
    assert all(float(state["step"]) == 0 for state in prepared.optimizer.state.values())
    plain_losses, prepared_losses = _update_both(plain, prepared)
    assert prepared_losses == plain_losses
    assert float(prepared.lr_tensor) == float(plain.lr_tensor)
    ours, theirs = prepared.save(), plain.save()
    for name in ("actor_state_dict", "critic_state_dict"):
        for key, value in theirs[name].items():
            assert torch.equal(ours[name][key], value), key
    for ours_state, their_state in zip(
        ours["optimizer_state_dict"]["state"].values(), theirs["optimizer_state_dict"]["state"].values()
    ):
        for key in their_state:
            assert torch.equal(ours_state[key], their_state[key]), key


def test_value_clip_flag_matches_rsl_rl_both_ways():
    # the task default is use_clipped_value_loss=False, rsl-rl's is True: both branches must match rsl-rl. A large
    # fixed step moves the values by more than the 0.2 clip within the update, so the branches really differ there
    value_losses = {}
    for clipped in (True, False):
        reference, graphed = ppo_pair(
            num_learning_epochs=3,
            num_mini_batches=2,
            learning_rate=0.05,
            schedule="fixed",
            use_clipped_value_loss=clipped,
        )
        ref_losses, losses = _update_both(reference, graphed)
        assert losses == pytest.approx(ref_losses, rel=1e-5)
        value_losses[clipped] = losses["value"]
    # the clipped loss takes the larger of the clipped and plain errors per sample (measured 2.61 against 1.88)
    assert value_losses[True] > 1.2 * value_losses[False]


def test_features_outside_the_step_run_rsl_rl_update():
    # per-mini-batch advantage normalization is not in the graphed step: rsl-rl's own update runs, same result
    reference, graphed = ppo_pair(num_learning_epochs=2, num_mini_batches=2, normalize_advantage_per_mini_batch=True)
    ref_losses, losses = _update_both(reference, graphed)
    assert losses == pytest.approx(ref_losses, rel=1e-5)
    assert graphed.learning_rate == pytest.approx(reference.learning_rate, rel=1e-6)
    assert graphed.optimizer.param_groups[0]["lr"] is graphed.lr_tensor  # back to the device lr afterwards
    assert float(graphed.lr_tensor) == pytest.approx(reference.learning_rate, rel=1e-6)


def test_checkpoint_round_trip_with_plain_ppo():
    reference, graphed = ppo_pair(num_learning_epochs=1, num_mini_batches=2)
    _update_both(reference, graphed)
    saved = graphed.save()
    assert all(isinstance(g["lr"], float) for g in saved["optimizer_state_dict"]["param_groups"])
    plain, fresh = ppo_pair(num_learning_epochs=1, num_mini_batches=2)
    plain.load(copy.deepcopy(saved), None, strict=True)  # rsl-rl's PPO reads a GraphedPPO checkpoint
    assert plain.learning_rate == pytest.approx(graphed.learning_rate)
    fresh.load(reference.save(), None, strict=True)  # and GraphedPPO a plain one: its lr stays a tensor
    assert fresh.learning_rate == pytest.approx(reference.learning_rate)
    assert fresh.optimizer.param_groups[0]["lr"] is fresh.lr_tensor


def test_other_optimizers_are_refused():
    with pytest.raises(ValueError, match="optimizer must be 'adam'"):
        ppo_pair(optimizer="sgd")


def _models():
    torch.manual_seed(0)
    obs = rollout_obs(torch.Generator().manual_seed(1))
    groups = {"actor": ["policy"], "critic": ["critic"]}
    dist = {"class_name": "GaussianDistribution", "init_std": 0.5}
    actor = SpikingModel(obs, groups, "actor", NUM_ACTIONS, obs_normalization=True, distribution_cfg=dist)
    return obs, actor, SpikingModel(obs, groups, "critic", 1, obs_normalization=True)


def test_act_from_static_buffers_stores_what_rsl_rl_act_stores():
    obs, actor, critic = _models()
    algs = []
    for cls, kwargs in ((PPO, {}), (GraphedPPO, {"cuda_graph_act": True})):
        storage = RolloutStorage("rl", NUM_ENVS, STEPS, obs, [NUM_ACTIONS], "cpu")
        algs.append(cls(copy.deepcopy(actor), copy.deepcopy(critic), storage, device="cpu", **kwargs))
    reference, graphed = algs
    gen = torch.Generator().manual_seed(2)
    graphed.prepare_act(rollout_obs(gen))  # speedrun's warm-up: on the CPU one act, nothing to record, nothing stored
    assert (graphed._act_graph.calls, graphed._act_graph.graph, graphed.storage.step) == (1, None, 0)
    graphed._act_graph.calls = 0
    returned = []
    for step in range(STEPS):
        step_obs = rollout_obs(gen)
        rewards, dones = torch.randn(NUM_ENVS, generator=gen), torch.rand(NUM_ENVS, generator=gen) < 0.1
        time_outs = (torch.rand(NUM_ENVS, generator=gen) < 0.2).float()  # bootstrapping reads the stored values
        for alg in algs:
            torch.manual_seed(100 + step)  # the same action noise for both
            with torch.inference_mode():
                actions = alg.act(step_obs)
                alg.process_env_step(step_obs, rewards, dones, {"time_outs": time_outs})
            if alg is graphed:
                returned.append(actions)
    assert graphed._act_graph.calls == STEPS
    assert all(a is graphed._act_graph.out["actions"] for a in returned)  # one buffer, overwritten every step
    ref, ours = reference.storage, graphed.storage
    for name in ("actions", "values", "actions_log_prob", "rewards", "dones"):
        assert torch.equal(getattr(ours, name), getattr(ref, name)), name
    for mine, theirs in zip(ours.distribution_params, ref.distribution_params):
        assert torch.equal(mine, theirs)
    assert torch.equal(ours.observations["policy"], ref.observations["policy"])
    assert not torch.equal(ours.actions[0], ours.actions[1])  # the storage copied each step's buffer
    with torch.inference_mode():  # other observation groups than the recorded ones: one-line error
        with pytest.raises(ValueError, match="the recorded act reads"):
            graphed.act(TensorDict({"policy": torch.zeros(NUM_ENVS, 18)}, batch_size=[NUM_ENVS]))
    graphed.act(rollout_obs(gen))  # outside the rollout's inference mode: rsl-rl's own act, not the buffers
    assert graphed._act_graph.calls == STEPS


@pytest.mark.parametrize("fallback", [False, True])
def test_the_graphs_keep_reading_the_normalizer_std_after_an_update(fallback):
    # EmpiricalNormalization.update assigns a new _std tensor; a recorded graph reads the old one, so it is copied
    # back into that one, in GraphedPPO's update and in rsl-rl's (the fallback)
    _, graphed = ppo_pair(num_learning_epochs=1, num_mini_batches=2, normalize_advantage_per_mini_batch=fallback)
    recorded = [(m, m._std) for m, _ in graphed._normalizer_std]
    assert len(recorded) == 2  # the actor's and the critic's
    before = [std.clone() for _, std in recorded]
    graphed.update()
    for (module, std), old in zip(recorded, before):
        assert module._std is std
        assert not torch.equal(std, old)  # the rollout moved the statistics
        torch.testing.assert_close(std, torch.sqrt(module._var))


def test_a_value_normalizer_that_comes_with_a_checkpoint_is_kept_for_the_graphs_too():
    # a critic built without value normalization loads a checkpoint saved with it (SpikingModel.load_state_dict
    # makes the normalizer then): its std must stay the tensor the graphs read, like those built with the model
    _, graphed = ppo_pair(num_learning_epochs=1, num_mini_batches=2)
    assert graphed.critic.value_normalizer is None
    saved = graphed.save()
    normalizer = EmpiricalNormalization(1)
    normalizer.update(torch.tensor([[100.0], [300.0]]))
    saved["critic_state_dict"].update({f"value_normalizer.{k}": v for k, v in normalizer.state_dict().items()})
    graphed.load(saved, None, strict=True)
    module = graphed.critic.value_normalizer
    std = module._std
    graphed.update()  # the rollout's returns move the statistics, and EmpiricalNormalization.update rebinds _std
    assert module._std is std
    torch.testing.assert_close(std, torch.sqrt(module._var))


def test_the_recordable_sample_draws_what_rsl_rl_s_sample_draws():
    # torch.normal checks std >= 0 on the host, which CUDA-graph capture refuses; act_graph.sample skips only that
    for distribution in (GaussianDistribution(NUM_ACTIONS, init_std=0.7), BetaDistribution(NUM_ACTIONS)):
        input_dim = distribution.input_dim  # rsl-rl's Beta: [2, NUM_ACTIONS] (alpha and beta)
        distribution.update(torch.randn(NUM_ENVS, *(input_dim if isinstance(input_dim, list) else [input_dim])))
        draws = []
        for draw in (type(distribution).sample, sample):
            torch.manual_seed(5)
            draws.append(draw(distribution))
        assert torch.equal(draws[0], draws[1]) and draws[1].shape == (NUM_ENVS, NUM_ACTIONS)
        assert not torch.equal(sample(distribution), sample(distribution))  # each draw is new noise


def test_bound_loss_by_hand():
    mean = torch.tensor([[0.5, 1.2, -1.5], [1.0, -0.9, 3.0]])
    # beyond 1.0: 0.2 and 0.5 in the first row, 2.0 in the second: (0.04 + 0.25 + 4.0) / 2 rows
    assert bound_loss(mean, 1.0).item() == pytest.approx(2.145)
    assert bound_loss(mean, 3.0).item() == 0.0


def _gripper_mean_after_update(**alg_cfg) -> float:
    """The ANN actor's gripper mean, pushed to +3 (far past the clip at 1) before one update, after it."""
    _, graphed = ppo_pair("ann", num_learning_epochs=2, num_mini_batches=2, **alg_cfg)
    with torch.no_grad():
        graphed.actor.mlp[-1].bias[NUM_ACTIONS - 1] += 3.0
    torch.manual_seed(7)
    graphed.update()
    obs = rollout_obs(torch.Generator().manual_seed(1))
    with torch.no_grad():
        graphed.actor.distribution.update(graphed.actor.mlp(graphed.actor.get_latent(obs)))
        return graphed.actor.output_distribution_params[0][:, NUM_ACTIONS - 1].mean().item()


def test_the_bound_loss_pulls_a_mean_past_the_clip_back():
    plain = _gripper_mean_after_update()
    bounded = _gripper_mean_after_update(bounds_loss_coef=1.0)
    # Adam's first steps move each parameter by about its learning rate (1e-3) per mini-batch step, in the sign of
    # its gradient: the bound loss's gradient on the gripper's bias is 2 (mean - 1) ~ 4, far above the surrogate's
    assert bounded < plain - 1e-3


def test_the_bound_loss_is_refused_where_rsl_rl_s_update_would_run():
    with pytest.raises(ValueError, match="bounds_loss_coef is part of GraphedPPO's own step"):
        ppo_pair(normalize_advantage_per_mini_batch=True, bounds_loss_coef=0.1)
    with pytest.raises(ValueError, match="bounds_loss_coef must be >= 0"):
        ppo_pair(bounds_loss_coef=-1.0)
