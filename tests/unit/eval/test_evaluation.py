"""evaluate_policy on a real CPU env: Wilson intervals, every episode counted once, the return split by term."""

import json
import re

import pytest
import torch
from helpers import make_cpu_env

from grasp_gym.eval.evaluation import evaluate_policy, wilson_interval

TASK = "franka_grasp_snn"


def test_evaluate_counts_each_episode_once_and_reads_flags_before_reset():
    env = make_cpu_env(4, TASK, **{"env.episode_length_s": 0.2})
    last = env.max_episode_length - 1
    zeros = torch.zeros(env.num_envs, env.num_actions)
    even = torch.arange(env.num_envs) % 2 == 0

    def policy(obs):
        # before each episode's last decision, mark the even worlds as grasped at decision 3; the env clears the
        # flags in the reset inside that same step, so only flags taken before the reset can count them
        mark = (env.episode_length_buf == last) & even
        env.grasp_success |= mark
        env.time_to_grasp[mark] = 3
        return zeros

    result = evaluate_policy(env, policy, num_episodes=10, progress=False)
    # quotas 3, 3, 2, 2: worlds 0 and 1 run three episodes, so the evaluation takes exactly 3 episode lengths
    assert result["episodes"] == 10 and result["steps"] == 3 * env.max_episode_length
    assert result["terminated"] == 0
    assert result["grasp_successes"] == 3 + 2 and result["lift_successes"] == 0  # worlds 0 and 2
    assert result["grasp_ci"] == pytest.approx(list(wilson_interval(5, 10)))
    assert result["mean_time_to_grasp_s"] == pytest.approx(3 * env.dt)
    assert not env.grasp_success.any()  # cleared by the env: reading it after step() would have counted 0
    json.dumps(result)  # JSON-serializable as returned


def test_evaluate_splits_the_return_into_its_reward_terms():
    env = make_cpu_env(4, TASK, **{"env.episode_length_s": 0.1})  # 5 decisions per episode
    zeros = torch.zeros(env.num_envs, env.num_actions)
    for _ in range(3):  # half an episode before the evaluation: its reset must not carry these sums over
        env.step(zeros)
    result = evaluate_policy(env, lambda obs: zeros, num_episodes=8, progress=False)
    terms = {k[len("mean_return_") :]: v for k, v in result.items() if k.startswith("mean_return_")}
    assert set(terms) == set(env.reward_scales)  # prox_align, grip_geom, task, pose, pose_penalty
    # the reward is the sum of its terms (only_positive_rewards is off), so the term returns add up to the return
    assert sum(terms.values()) == pytest.approx(result["mean_return"], rel=1e-5)
    assert terms["task"] == 0.0  # nothing is grasped: the gripper starts about 0.5 m from the cube (d_mid)
    assert terms["prox_align"] > 0.0 and terms["pose_penalty"] <= 0.0  # 1 - tanh(.) > 0; the penalty is minus a norm


def test_the_progress_bar_counts_decisions_and_episodes_as_they_end(capsys):
    env = make_cpu_env(2, TASK, **{"env.episode_length_s": 0.5})  # 25 decisions per episode
    zeros = torch.zeros(env.num_envs, env.num_actions)
    evaluate_policy(env, lambda obs: zeros, num_episodes=4, progress=True)  # two rounds of 2 episodes
    bar = capsys.readouterr().err
    first_end = bar.index("2/4 episodes ended")
    # decisions counted before any episode ended (tqdm redraws every 0.1 s; a round takes several of those)
    assert re.search(r"\| +([1-9]|1\d|2[0-4])/50 ", bar[:first_end])
    assert "4/4 episodes ended" in bar and "50/50" in bar
    assert "0/4 episodes" not in bar  # no count that looks stuck until the end
