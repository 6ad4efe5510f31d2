"""The domain-randomization ramp on the CPU: draws start at the scene's values and widen only while episodes succeed,
the env moves the ramp with the episodes it resets, the noise follows it, its state survives a checkpoint, and bad
settings are one-line errors."""

import copy

import pytest
import torch
from helpers import make_cpu_env

from grasp_gym.envs.base.domain_rand import DomainRandomizer

TASK = "franka_grasp_snn_dr"
NUM_ENVS = 4


@pytest.fixture(scope="module")
def dr_env():
    return make_cpu_env(NUM_ENVS, task=TASK, **{"domain_rand.ramp_from": 1.0, "domain_rand.ramp_steps": 0})


def ramp_randomizer(env, **changes):
    cfg = copy.deepcopy(env.cfg.domain_rand)
    for k, v in {"ramp_from": 0.0, "ramp_steps": 4, "ramp_success": 0.5, **changes}.items():
        setattr(cfg, k, v)
    return DomainRandomizer(cfg, env.sim, NUM_ENVS, 7, torch.device("cpu"))


def test_the_ramp_starts_at_the_model_and_grows_only_while_episodes_succeed(dr_env):
    ramp, everyone = ramp_randomizer(dr_env), torch.ones(NUM_ENVS, dtype=torch.bool)
    ramp.resample(everyone)  # s = 0: every world gets the scene's cube, frictions, gains and no delay
    assert ramp.values["body_mass"][:, 0].tolist() == pytest.approx([0.1] * NUM_ENVS)
    assert ramp.values["box_size"][:, 0].tolist() == pytest.approx([0.05] * NUM_ENVS)
    assert ramp.values["geom_friction"].eq(1.0).all() and ramp.delay.eq(0).all()
    # 3 of 4 finished episodes succeed: mean = 0.75 (1 - (3/4)^4) = 0.5127 >= 0.5, so s grows by 1/4
    ramp.advance_ramp(everyone, {"grasp_success": torch.tensor([True, True, True, False])})
    assert float(ramp.success_mean) == pytest.approx(0.75 * (1 - 0.75**4))
    assert float(ramp.strength) == pytest.approx(0.25)
    ramp.resample(everyone)  # each draw lies a quarter of the way from the scene's value to the full draw
    mass = ramp.values["body_mass"][:, 0]
    assert bool(((mass >= 0.1 + 0.25 * (0.03 - 0.1) - 1e-6) & (mass <= 0.1 + 0.25 * (0.6 - 0.1) + 1e-6)).all())
    assert not torch.allclose(mass, torch.full_like(mass, 0.1))
    # no success: the mean falls to 0.5127 (3/4)^4 = 0.162 and s holds; unfinished worlds move nothing
    ramp.advance_ramp(everyone, {"grasp_success": torch.zeros(NUM_ENVS, dtype=torch.bool)})
    ramp.advance_ramp(torch.zeros(NUM_ENVS, dtype=torch.bool), {"grasp_success": everyone})
    assert float(ramp.success_mean) == pytest.approx(0.75 * (1 - 0.75**4) * 0.75**4)
    assert float(ramp.strength) == pytest.approx(0.25)
    for _ in range(5):  # every episode succeeds: s climbs by 1/4 a step and stops at 1
        ramp.advance_ramp(everyone, {"grasp_success": everyone})
    assert float(ramp.strength) == 1.0
    state = ramp.state_dict()["ramp"]
    fresh = ramp_randomizer(dr_env)
    fresh.load_state_dict({"ramp": state})
    assert float(fresh.strength) == 1.0 and float(fresh.success_mean) == pytest.approx(float(ramp.success_mean))
    dr_env.reset()  # the fixture's own draws back in the model


def test_the_env_moves_the_ramp_with_the_episodes_it_resets(dr_env):
    env, ramp = dr_env, ramp_randomizer(dr_env, ramp_success=0.0)
    own, env.domain_rand = env.domain_rand, ramp
    try:
        env.grasp_success.copy_(torch.tensor([True, False, False, False]))
        env.reset_envs(torch.tensor([True, True, False, False]))  # one of the two finished episodes succeeded
        assert float(ramp.success_mean) == pytest.approx(0.5 * (1 - 0.75**2))
        assert float(ramp.strength) == pytest.approx(0.25)
        assert not env.grasp_success.any()  # the outcome was read before the reset cleared it
    finally:
        env.domain_rand = own
        env.reset()


def test_the_ramp_scales_the_observation_noise():
    env = make_cpu_env(2, task=TASK, **{"domain_rand.ramp_from": 0.0})
    assert env.obs_builder.noise_gain is env.domain_rand.strength
    obs = env.compute_observations()
    width = obs["policy"].shape[1]  # the critic starts with the policy's terms, without noise
    assert torch.equal(obs["policy"], obs["critic"][:, :width])
    env.domain_rand.strength.fill_(1.0)
    obs = env.compute_observations()
    assert not torch.equal(obs["policy"], obs["critic"][:, :width])


@pytest.mark.parametrize(
    "changes, message",
    [
        ({"ramp_from": 1.5}, r"domain_rand\.ramp_from must be in \[0, 1\], got 1\.5"),
        ({"ramp_steps": -1}, r"domain_rand\.ramp_steps must be a non-negative integer, got -1"),
        ({"ramp_success": -0.1}, r"domain_rand\.ramp_success must be in \[0, 1\]"),
    ],
)
def test_bad_ramp_settings_are_one_line_errors(dr_env, changes, message):
    with pytest.raises(ValueError, match=message):
        ramp_randomizer(dr_env, **changes)


def test_an_unknown_ramp_metric_names_the_task_outcomes(dr_env):
    ramp = ramp_randomizer(dr_env, ramp_metric="pick_success")
    with pytest.raises(ValueError, match=r"'pick_success' is not an episode outcome .*grasp_success"):
        ramp.advance_ramp(torch.ones(NUM_ENVS, dtype=torch.bool), dr_env._episode_outcome())


def test_the_dr_task_ramps_in_training_and_evaluations_draw_its_full_ranges(dr_env):
    import grasp_gym.envs  # noqa: F401
    from grasp_gym.registry import task_registry

    cfg = task_registry.get_cfgs(TASK)[0].domain_rand
    training = DomainRandomizer(cfg, dr_env.sim, NUM_ENVS, 7, torch.device("cpu"))
    assert training.ramping and float(training.strength) == 0.0
    cfg = task_registry.get_cfgs(TASK, play=True)[0].domain_rand  # the play variant: the full ranges
    evaluation = DomainRandomizer(cfg, dr_env.sim, NUM_ENVS, 7, torch.device("cpu"))
    assert not evaluation.ramping and evaluation.log() == {}
    evaluation.resample(torch.ones(NUM_ENVS, dtype=torch.bool))  # anywhere in the task's range, not at the scene's
    low, high = cfg.body_mass["cube"]
    mass = evaluation.values["body_mass"][:, 0]
    assert bool(((mass >= low) & (mass <= high)).all()) and not torch.allclose(mass, torch.full_like(mass, 0.1))
    dr_env.reset()
