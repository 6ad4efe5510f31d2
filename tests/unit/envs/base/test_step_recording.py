"""The bookkeeping that makes a recorded step safe to replay: which bindings a step changed, putting them back."""

import torch

from grasp_gym.envs.base import step_recording


class _Part:
    def __init__(self):
        self.buffer = torch.zeros(3)


class _Env:
    step_outputs = ("obs_buf", "curriculum.view")

    def __init__(self):
        self.obs_buf = torch.zeros(2)
        self.carried = torch.zeros(2)
        self.curriculum = _Part()


def test_rebound_names_env_and_part_attributes_and_new_ones():
    env = _Env()
    snap = step_recording.snapshot(env)
    carried, buffer = env.carried, env.curriculum.buffer
    env.carried += 1.0  # in place: not a rebinding
    env.curriculum.buffer.add_(1.0)
    env.obs_buf = torch.ones(2)  # a declared output
    env.curriculum.view = env.curriculum.buffer[:1]  # a new attribute of a part, declared
    env.stale = env.carried * 2  # a new attribute of the env, not declared
    rebound = step_recording.rebound_since(env, snap)
    assert sorted(rebound) == ["curriculum.view", "obs_buf", "stale"]
    assert step_recording.unexpected_rebinds(env, rebound) == ["stale"]
    assert env.carried is carried and env.curriculum.buffer is buffer


def test_restore_and_rebind_put_the_bindings_back():
    env = _Env()
    obs, part = env.obs_buf, env.curriculum
    snap = step_recording.snapshot(env)
    env.obs_buf = torch.ones(2)
    env.curriculum.view = torch.ones(1)
    outputs = step_recording.rebound_since(env, snap)
    step_recording.restore(env, snap)  # a failed recording: everything as before, the new attribute gone
    assert env.obs_buf is obs and env.curriculum is part and not hasattr(env.curriculum, "view")
    step_recording.rebind(env, outputs)  # after a replay: the static outputs again, dotted names into the part
    assert env.obs_buf is outputs["obs_buf"] and env.curriculum.view is outputs["curriculum.view"]
