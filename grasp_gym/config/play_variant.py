"""The play variant of an env config (mjlab's *_PLAY configs): the settings a trained policy is evaluated with."""

from __future__ import annotations

from grasp_gym.config.fields import fresh_copy

PLAY_NUM_ENVS = 1000  # worlds of an evaluation on a GPU; on the CPU env.cpu_num_envs caps it (device_defaults.py)
# --set items of a training that its evaluation leaves out: the train config, and what evaluation_settings fixes
TRAINING_ONLY = ("train.", "domain_rand.ramp_", "init_state.pre_grasp.")


def evaluation_overrides(items) -> list:
    """The --set items of a training that apply to the evaluation of its policy (the task as trained)."""
    return [item for item in items if not item.startswith(TRAINING_ONLY)]


def evaluation_settings(env_cfg) -> None:
    """Set what every evaluation of a policy runs with: the step not compiled, domain randomization from its full
    ranges and no pre-grasp starts."""
    # an evaluation steps a few thousand times at most: ~0.5 ms saved a step does not repay ~25 s of compiling the
    # step on a fresh GPU (docs/performance.md)
    env_cfg.sim.compile_env_step = False
    # a ramp is for training: an evaluation draws from the task's full ranges
    env_cfg.domain_rand.ramp_from, env_cfg.domain_rand.ramp_steps = 1.0, 0
    # pre-grasp starts are a training aid: a policy is measured from the task's own start
    pre_grasp = getattr(env_cfg.init_state, "pre_grasp", None)
    if pre_grasp is not None:
        pre_grasp.share = 0.0


def play_variant(env_cfg):
    """A fresh copy of env_cfg as play.py evaluates it: PLAY_NUM_ENVS worlds and the evaluation settings. The
    command line applies on top of it, as on any registered config."""
    cfg = fresh_copy(env_cfg)
    cfg.env.num_envs = PLAY_NUM_ENVS
    evaluation_settings(cfg)
    return cfg
