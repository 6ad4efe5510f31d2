"""evaluate_policy: deterministic roll-outs on a VecEnv -> success rates with Wilson 95 % intervals, returns, times."""

from __future__ import annotations

import math
import time

import torch
from tqdm import tqdm

from grasp_gym.eval.wilson import wilson_interval


def episode_quotas(num_episodes: int, num_envs: int, device) -> torch.Tensor:
    """Episodes each world contributes (sums to num_episodes, differ by at most one)."""
    base, extra = divmod(int(num_episodes), int(num_envs))
    quota = torch.full((num_envs,), base, dtype=torch.long, device=device)
    quota[:extra] += 1
    return quota


def _rate_name(flag: str) -> str:
    """'grasp_success' -> 'grasp' (the prefix of the grasp_rate / grasp_ci keys)."""
    return flag[: -len("_success")] if flag.endswith("_success") else flag


def evaluate_policy(env, policy, num_episodes: int, progress: bool = True) -> dict:
    """Run policy (obs TensorDict -> actions, called as is: pass a deterministic one) until num_episodes end.

    All worlds are reset together; world i contributes its first quota_i episodes (episode_quotas), so every
    episode is counted exactly once and a world whose episodes end early (terminations) is not over-represented.
    Success flags are the env's per-env values at the step where dones is True, read from extras["final"]
    (a dict of per-env tensors the env fills before it clears them on reset): every bool "<x>_success" becomes
    <x>_rate / <x>_ci (Wilson 95 %), "time_to_<x>" (decisions, -1 = never) becomes mean_time_to_<x>_s over the
    episodes where it happened, and "return_<term>" (a reward term's episode sum) becomes mean_return_<term>.
    Returns a JSON-serializable dict.
    """
    if int(num_episodes) < 1:
        raise ValueError(f"num_episodes must be a positive integer, got {num_episodes}")
    n, dev = env.num_envs, env.device
    quota = episode_quotas(num_episodes, n, dev)
    count = torch.zeros(n, dtype=torch.long, device=dev)
    ret = torch.zeros(n, device=dev)
    length = torch.zeros(n, dtype=torch.long, device=dev)  # decisions of each world's running episode
    sums = {
        "return": torch.zeros((), device=dev),
        "return_sq": torch.zeros((), device=dev),
        "terminated": torch.zeros((), device=dev),
    }
    flag_sums: dict[str, torch.Tensor] = {}
    time_sums: dict[str, list[torch.Tensor]] = {}  # name -> [sum of decisions, episodes where it happened]
    # every episode ends by the time-out, so this many steps always suffice; more means the env never ends
    max_steps = int(quota.max()) * int(env.max_episode_length) + 1
    recurrent = bool(getattr(policy, "is_recurrent", False))

    start, steps, done_total, shown = time.perf_counter(), 0, 0, 0
    # the bar counts decisions, so it moves from the first step; the episodes all end together at the time-out,
    # so their count is shown only once some have ended ("0/64 episodes" until the end looked stuck)
    bar = tqdm(
        total=int(quota.max()) * int(env.max_episode_length),
        desc="evaluate",
        unit="decision",
        disable=not progress,
        leave=False,
    )
    with torch.inference_mode():
        obs = env.reset()
        while done_total < num_episodes:
            if steps >= max_steps:
                raise RuntimeError(
                    f"{done_total}/{num_episodes} episodes ended after {steps} steps; "
                    f"max_episode_length is {env.max_episode_length}"
                )
            actions = policy(obs)
            obs, rewards, dones, extras = env.step(actions)
            steps += 1
            done = dones.bool()
            ret += rewards
            take = done & (count < quota)  # episodes ending now that are still inside their world's quota
            takef = take.float()
            sums["return"] += (ret * takef).sum()
            sums["return_sq"] += (ret * ret * takef).sum()
            length += 1
            # counted by length, not by extras["time_outs"]: a task may mark terminations as time-outs to
            # have PPO bootstrap them (env.bootstrap_terminations)
            sums["terminated"] += (take & (length < env.max_episode_length)).float().sum()
            for name, value in extras.get("final", {}).items():
                if value.dtype == torch.bool:
                    flag_sums.setdefault(name, torch.zeros((), device=dev))
                    flag_sums[name] += (value & take).float().sum()
                elif name.startswith("return_"):
                    acc = sums.setdefault(f"mean_{name}", torch.zeros((), device=dev))
                    acc += (value * takef).sum()
                elif name.startswith("time_to_"):
                    hit = take & (value >= 0)
                    acc = time_sums.setdefault(name, [torch.zeros((), device=dev), torch.zeros((), device=dev)])
                    acc[0] += (value.float() * hit.float()).sum()
                    acc[1] += hit.float().sum()
            count += done.long()
            ret.masked_fill_(done, 0.0)
            length.masked_fill_(done, 0)
            if recurrent:
                policy.reset(dones)
            done_total = int(torch.minimum(count, quota).sum())  # one host sync per step, for the stop
            bar.update(1)
            if done_total != shown:
                shown = done_total
                bar.set_postfix_str(f"{done_total}/{num_episodes} episodes ended")
    bar.close()
    wall = time.perf_counter() - start
    return _summary(env, int(num_episodes), sums, flag_sums, time_sums, steps, wall)


def _summary(env, episodes: int, sums: dict, flag_sums: dict, time_sums: dict, steps: int, wall: float) -> dict:
    """The result dict of evaluate_policy from the device-side sums."""
    mean = float(sums["return"]) / episodes
    var = max(float(sums["return_sq"]) / episodes - mean * mean, 0.0)
    out = {
        "episodes": episodes,
        "num_envs": int(env.num_envs),
        "episode_length_s": float(env.max_episode_length * env.dt),
        "mean_return": mean,
        "std_return": math.sqrt(var),
        "terminated": int(round(float(sums["terminated"]))),  # ended before the time-out (e.g. cube fell)
    }
    for key in sorted(k for k in sums if k.startswith("mean_return_")):  # the return, term by term
        out[key] = float(sums[key]) / episodes
    for name, total in flag_sums.items():
        k, key = int(round(float(total))), _rate_name(name)
        out[f"{key}_successes"] = k
        out[f"{key}_rate"] = k / episodes
        out[f"{key}_ci"] = list(wilson_interval(k, episodes))
    for name, (total, hits) in time_sums.items():
        h = int(round(float(hits)))
        out[f"mean_{name}_s"] = float(total) / h * float(env.dt) if h else None
    out.update({"steps": steps, "wall_s": wall, "episodes_per_s": episodes / wall if wall > 0 else None})
    return out


def format_table(result: dict) -> str:
    """The evaluation result as a small text table (rates in %, 95 % Wilson intervals, times in s)."""
    rows = [("episodes", f"{result['episodes']}")]
    for key in sorted(k[: -len("_rate")] for k in result if k.endswith("_rate")):
        lo, hi = result[f"{key}_ci"]
        rows.append(
            (
                f"{key} success rate",
                f"{100 * result[f'{key}_rate']:6.2f} %   [95 % CI {100 * lo:6.2f} – {100 * hi:6.2f} %]",
            )
        )
    rows.append(("mean episode return", f"{result['mean_return']:.3f} ± {result['std_return']:.3f} (std)"))
    for key in sorted(k for k in result if k.startswith("mean_return_")):
        rows.append((f"  of it {key[len('mean_return_') :]}", f"{result[key]:.3f}"))
    for key in sorted(k for k in result if k.startswith("mean_time_to_")):
        value = result[key]
        label = key[len("mean_") : -len("_s")].replace("_", " ")
        rows.append((f"mean {label}", "n/a (no successes)" if value is None else f"{value:.3f} s (successful eps.)"))
    rows.append(("terminated early", f"{result['terminated']}"))
    if result.get("episodes_per_s"):
        rows.append(("speed", f"{result['episodes_per_s']:.1f} episodes/s ({result['num_envs']} envs)"))
    width = max(len(r[0]) for r in rows)
    line = "-" * (width + 48)
    return "\n".join([line] + [f"{name:<{width}}  {value}" for name, value in rows] + [line])
