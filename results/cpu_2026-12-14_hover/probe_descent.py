"""Does descending pay for a hovering policy?  Its deterministic action with a constant downward bias on a_z.

    python results/cpu_2026-12-14_hover/probe_descent.py TASK CHECKPOINT OUT.json [--biases 0 -0.1 ...]

For each bias b the policy's z command becomes a_z + b (a_z = -1 moves the IK target 5 cm down a decision, so the
policy's own feedback settles lower as b falls). Each bias gets play.py's evaluation (64 episodes on 64 CPU envs,
curriculum weights restored from the checkpoint, as in training) and one episode of play.py --geometry's trace,
once with the deterministic action (as play.py) and once with the training-time noise: a + std * N(0, 1), std the
policy's learned per-action std, torch seed 0 for every bias. A third rollout compares, at decision 200, the
critic's value V(s) with the discounted return that followed, G = sum_k gamma^k r_k up to the decision before the
time-out plus gamma^n V there (as PPO bootstraps a time-out), both averaged over the envs still in their episode.
"""
import argparse
import json

import torch

import grasp_gym.envs  # noqa: F401  (registers the tasks)
from grasp_gym.utils.evaluation import evaluate_policy
from grasp_gym.utils.geometry_trace import trace_geometry
from grasp_gym.utils.helpers import get_args, update_cfg_from_args
from grasp_gym.utils.task_registry import task_registry

Z_ACTION = 2  # ee mode: dpos (3), daxis-angle (3), gripper (1)
VALUE_AT = 200  # decision at which the critic's value is compared with the return that followed


def value_and_return(env, critic, act, gamma: float) -> dict:
    """Mean critic value at decision VALUE_AT and the mean discounted return after it (one episode from a reset)."""
    last = int(env.max_episode_length) - 1
    with torch.inference_mode():
        obs = env.reset()
        alive = torch.ones(env.num_envs, dtype=torch.bool, device=env.device)
        ret = torch.zeros(env.num_envs, device=env.device)
        for decision in range(1, last + 1):
            if decision == VALUE_AT:
                value_at = critic(obs).squeeze(-1)
            obs, rew, dones, _ = env.step(act(obs))
            if decision >= VALUE_AT:
                ret += gamma ** (decision - VALUE_AT) * rew
            alive &= ~dones.bool()
        ret += gamma ** (last + 1 - VALUE_AT) * critic(obs).squeeze(-1)
    return {"value": float(value_at[alive].mean()), "return": float(ret[alive].mean()), "alive": int(alive.sum())}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("task")
    parser.add_argument("checkpoint")
    parser.add_argument("out")
    parser.add_argument("--biases", type=float, nargs="+", default=[0.0, -0.1, -0.2, -0.3, -0.5])
    parser.add_argument("--envs", type=int, default=64)
    cli = parser.parse_args()
    args = get_args([], argv=[f"--task={cli.task}", "--num_envs", str(cli.envs), "--sim_device", "cpu", "--headless"])
    env_cfg, train_cfg = task_registry.get_cfgs(cli.task)
    args.resume = False
    update_cfg_from_args(None, train_cfg, args)
    env_cfg.sim.compile_env_step = False
    env, _ = task_registry.make_env(name=cli.task, args=args, env_cfg=env_cfg)
    runner, _ = task_registry.make_alg_runner(env=env, name=cli.task, args=args, log_root=None)
    runner.load(cli.checkpoint, map_location="cpu")
    policy = runner.get_inference_policy(device=env.device)
    std = runner.alg.actor.distribution.std_param.detach().abs()  # GaussianDistribution, std_type "scalar"
    out = []
    for noisy, bias in [(n, b) for n in (False, True) for b in cli.biases]:
        def biased(obs, b=bias, noisy=noisy):
            a = policy(obs).clone()
            if noisy:
                a += std * torch.randn_like(a)
            a[:, Z_ACTION] += b
            return a

        torch.manual_seed(0)
        result = evaluate_policy(env, biased, cli.envs, progress=False)
        last = trace_geometry(env, biased)["rows"][-1]
        vg = value_and_return(env, runner.alg.critic, biased, runner.alg.gamma)
        out.append({"bias": bias, "noise": noisy, "evaluation": result, "trace_last_decision": last,
                    f"value_vs_return_at_{VALUE_AT}": vg})
        terms = {k[len("mean_return_"):]: round(v) for k, v in result.items() if k.startswith("mean_return_")}
        print(f"{'noisy' if noisy else 'deterministic'} bias {bias:+.2f}: return {result['mean_return']:.0f} {terms} grasp {100 * result['grasp_rate']:.1f} % "
              f"terminated {result['terminated']} | height {last['mean']['height']:.3f} m, contact "
              f"{last['mean']['contact']:.2f}, cube moved {last['mean']['cube_moved']:.3f} m, alive {last['alive']} | "
              f"V {vg['value']:.1f} G {vg['return']:.1f}",
              flush=True)
    with open(cli.out, "w") as f:
        json.dump({"task": cli.task, "checkpoint": cli.checkpoint, "action_std": std.tolist(), "runs": out}, f,
                  indent=1)


if __name__ == "__main__":
    main()
