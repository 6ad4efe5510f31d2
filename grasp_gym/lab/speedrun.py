"""Time to a working policy: train a task alone, evaluate it every few seconds of training on a fixed set of
deterministic episodes (outside the timed training), and report when it first reached 50 / 90 / 95 % success,
in seconds of training and from process start, with the start-up broken down."""

from __future__ import annotations

import math
import os
import time

import torch

from grasp_gym.eval.evaluation import evaluate_policy
from grasp_gym.lab.run_logs import first_reaching

THRESHOLDS = (0.5, 0.9, 0.95)
FIRST_EVALUATION_GUESS_S = 30.0  # what a deadline keeps for an evaluation before one was timed (8-12 s on an H100)


class Clock:
    """Wall-clock phases from a start time (the process's, or the script's first line), synced with the device."""

    def __init__(self, start: float, device: str) -> None:
        self.start, self.device, self.phases = start, device, {}
        self._mark = start

    def sync(self) -> None:
        """Wait for the device's queued work (CUDA)."""
        if str(self.device).startswith("cuda"):
            torch.cuda.synchronize(self.device)

    def lap(self, name: str, sync: bool = True) -> float:
        """Close the phase `name` (seconds since the previous lap) and return its length; sync=False for phases
        before the device is touched (the first sync creates the CUDA context)."""
        if sync:
            self.sync()
        now = time.perf_counter()
        self.phases[name] = now - self._mark
        self._mark = now
        return self.phases[name]

    def since_start(self) -> float:
        """Seconds since the start."""
        return time.perf_counter() - self.start


def warm_up_env(env, steps: int = 3) -> None:
    """A few steps with zero actions: the step's torch.compile and, on CUDA, its recording as graphs happen here
    (state is reset afterwards), so the training iterations time training alone."""
    with torch.inference_mode():
        zeros = torch.zeros(env.num_envs, env.num_actions, device=env.device)
        for _ in range(steps):
            env.step(zeros)
        env.reset()


def evaluate_fixed(eval_env, runner, episodes: int, seed: int) -> dict:
    """The runner's deterministic policy on the same `episodes` episodes every call: the torch RNG is forked and
    seeded for the evaluation's resets, so training draws what it would have drawn without it."""
    devices = [eval_env.device] if eval_env.device.type == "cuda" else []
    with torch.random.fork_rng(devices=devices):
        torch.manual_seed(seed)
        policy = runner.get_inference_policy(device=eval_env.device)
        result = evaluate_policy(eval_env, policy, episodes, progress=False)
    runner.alg.train_mode()
    return result


def next_chunk(chunk: int, iterations_left: int, seconds_left: float, s_per_iteration: float | None) -> int:
    """Iterations of the next chunk: `chunk`, cut to the iterations left and to those that reach the seconds left
    at the last chunk's rate, so a run ends less than an iteration past max_train_s instead of up to a chunk."""
    n = min(chunk, iterations_left)
    if s_per_iteration:
        n = min(n, max(1, math.ceil(seconds_left / s_per_iteration)))
    return n


def training_left_before(deadline_s: float, since_start_s: float, longest_evaluation_s: float | None) -> float:
    """Seconds of training that still let a run write its result by deadline_s from its start: what is left, less
    two evaluations (the one after the chunk and the final one) at the longest timed so far, and 5 s to save."""
    evaluation = FIRST_EVALUATION_GUESS_S if longest_evaluation_s is None else longest_evaluation_s
    return deadline_s - since_start_s - 2 * evaluation - 5.0


def train_with_evaluations(
    runner,
    eval_env,
    clock: Clock,
    metric: str,
    iterations_per_chunk: int,
    max_train_s: float,
    max_iterations: int,
    episodes: int,
    eval_seed: int,
    startup_s: float,
    stop_at_last_threshold: bool = True,
    best_path: str | None = None,
    deadline_s: float | None = None,
) -> dict:
    """Learn in chunks of iterations; after each, evaluate (untimed). Stops once the last threshold is reached
    (unless stop_at_last_threshold is False), or at max_train_s of training, or max_iterations. Returns the points
    and the time to each threshold, in seconds of training and from process start (startup_s + training: the
    evaluations are not counted). With best_path, the policy of the best evaluation so far (the first of equals) is
    saved there after that evaluation, untimed, and "best" names its iteration and success. With deadline_s
    (seconds from the clock's start) training also ends where the evaluations and the save still fit before it, so
    a run whose start-up took longer than planned trains less instead of being killed with nothing written."""
    steps_per_iteration = runner.env.num_envs * runner.cfg["num_steps_per_env"]
    points, train_s, done_iterations, rate, best, longest_evaluation = [], 0.0, 0, None, None, None
    while done_iterations < max_iterations and train_s < max_train_s:
        seconds_left = max_train_s - train_s
        if deadline_s is not None:
            seconds_left = min(seconds_left, training_left_before(deadline_s, clock.since_start(), longest_evaluation))
            if seconds_left <= 0:
                break
        chunk = next_chunk(iterations_per_chunk, max_iterations - done_iterations, seconds_left, rate)
        clock.sync()
        start = time.perf_counter()
        runner.learn(num_learning_iterations=chunk, init_at_random_ep_len=done_iterations == 0)
        clock.sync()
        elapsed = time.perf_counter() - start
        train_s += elapsed
        rate = elapsed / chunk
        done_iterations += chunk
        evaluation_start = time.perf_counter()
        result = evaluate_fixed(eval_env, runner, episodes, eval_seed)
        longest_evaluation = max(longest_evaluation or 0.0, time.perf_counter() - evaluation_start)
        point = {
            "iteration": runner.current_learning_iteration,
            "env_steps": done_iterations * steps_per_iteration,
            "train_s": train_s,
            "process_s": startup_s + train_s,
            # every success rate, not only the timed one: a pick run that never grasps shows it
            **{k: v for k, v in result.items() if k.endswith("_rate")},
        }
        dr = getattr(runner.env, "domain_rand", None)
        if dr is not None and dr.ramping:  # how much of its randomization training had reached
            point["dr_strength"] = float(dr.strength)
        points.append(point)
        if best_path is not None and (best is None or point[metric] > best[metric]):
            os.makedirs(os.path.dirname(best_path) or ".", exist_ok=True)
            runner.save(best_path)
            best = {"iteration": point["iteration"], metric: point[metric], "checkpoint": best_path}
        others = ", ".join(f"{k} {100 * v:.1f} %" for k, v in point.items() if k.endswith("_rate") and k != metric)
        others += f", dr_strength {point['dr_strength']:.2f}" if "dr_strength" in point else ""
        print(
            f"[speedrun] it {point['iteration']}: {metric} {100 * point[metric]:.1f} % after {train_s:.1f} s of "
            f"training ({point['process_s']:.1f} s from start, evaluations excluded); {others}",
            flush=True,
        )
        if stop_at_last_threshold and result[metric] >= THRESHOLDS[-1]:
            break
    reached = {}
    for threshold in THRESHOLDS:
        hit = first_reaching(points, metric, threshold, window=1)  # the first evaluation at or above it
        reached[f"{int(round(100 * threshold))}"] = (
            None if hit is None else {k: hit[k] for k in ("iteration", "env_steps", "train_s", "process_s")}
        )
    return {"points": points, "time_to": reached, "train_s": train_s, "iterations": done_iterations, "best": best}


def markdown_table(results: list) -> str:
    """One row per speedrun result (scripts/speedrun.py's JSON): time to each threshold, final success, start-up."""

    def cell(r, key):
        hit = r["time_to"].get(key)
        return "not reached" if hit is None else f"{hit['train_s']:.0f} s ({hit['process_s']:.0f} s)"

    head = [
        "task",
        "seed",
        "card",
        *[f"{k} %: training (from start)" for k in ("50", "90", "95")],
        "final success",
        "start-up s",
        "env-steps/s",
    ]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in results:
        lines.append(
            "| "
            + " | ".join(
                [
                    r["task"],
                    str(r["seed"]),
                    r["card"],
                    cell(r, "50"),
                    cell(r, "90"),
                    cell(r, "95"),
                    f"{100 * r['final'][r['metric']]:.1f} %",
                    f"{r['startup_s']:.1f}",
                    f"{r['env_steps_per_s']:,.0f}",
                ]
            )
            + " |"
        )
    return "\n".join(lines) + "\n"
