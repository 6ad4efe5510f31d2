"""sim.compile_env_step: the torch.compile'd step gives the plain step's observations, rewards and resets."""

import torch
import torch._inductor.config as inductor_config
from helpers import make_cpu_env
from torch._dynamo.utils import counters

STEPS = 12


def _rollout(env, actions):
    out = []
    for i, a in enumerate(actions):
        torch.manual_seed(1000 + i)  # the same reset samples in both envs
        obs, rew, done, _ = env.step(a)
        out.append((obs["policy"].clone(), rew.clone(), done.clone()))
    return out


def test_compiled_step_matches_the_plain_step_through_resets():
    # 0.1 s episodes = 5 decisions of 0.02 s: every world times out and resets twice in 12 steps
    torch.manual_seed(0)
    plain = make_cpu_env(4, **{"env.episode_length_s": 0.1})
    torch.manual_seed(0)
    compiled = make_cpu_env(4, **{"env.episode_length_s": 0.1, "sim.compile_env_step": True})
    g = torch.Generator().manual_seed(3)
    actions = [2.0 * torch.rand(4, plain.num_actions, generator=g) - 1.0 for _ in range(STEPS)]
    assert compiled.step_compiled and "_device_step" in vars(compiled)  # the instance holds the compiled step
    expected = _rollout(plain, actions)
    graphs_before = counters["stats"]["unique_graphs"]
    with inductor_config.patch(fallback_random=True):  # inductor draws torch's random numbers (compiled lazily here)
        got = _rollout(compiled, actions)
    assert counters["stats"]["unique_graphs"] > graphs_before  # the step did run through torch.compile
    assert sum(int(d.sum()) for _, _, d in expected) == 8  # 4 worlds x time-outs at steps 5 and 10
    for (obs_e, rew_e, done_e), (obs_c, rew_c, done_c) in zip(expected, got):
        assert torch.equal(done_e, done_c)
        assert torch.allclose(obs_e, obs_c, atol=1e-4)
        assert torch.allclose(rew_e, rew_c, atol=1e-4)


def test_auto_leaves_the_cpu_step_eager(grasp_env):
    # the default "auto" compiles on CUDA only: on the CPU the step is the plain bound method
    assert grasp_env.cfg.sim.compile_env_step == "auto"
    assert not grasp_env.step_compiled and "_device_step" not in vars(grasp_env)
