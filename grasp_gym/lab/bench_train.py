"""PPO measurements of scripts/benchmark.py: the whole training loop and the update alone (rsl-rl's PPO and
GraphedPPO, with the recorded-vs-eager check of GraphedPPO)."""

from __future__ import annotations

import copy
import statistics
import time
from itertools import chain

import torch

from grasp_gym.lab.bench_env import sync
from grasp_gym.lab.run_logs import read_scalars
from grasp_gym.rl.run_folder import new_run_dir


def _make_runner(env, task: str, device: str, log_root: str | None, edit_cfg=None):
    """(runner, train_cfg) of the task on env, logging into a new run folder under log_root (None: no logs); the
    train config optionally changed by edit_cfg(train_cfg) first."""
    from grasp_gym.registry import task_registry

    _, train_cfg = task_registry.get_cfgs(task)
    if edit_cfg is not None:
        edit_cfg(train_cfg)
    log_dir = None if log_root is None else new_run_dir(log_root)
    return task_registry.make_runner(env, train_cfg, log_dir, device), train_cfg


def measure_training(env, task: str, iterations: int, log_root: str, device: str) -> dict:
    """OnPolicyRunner.learn for `iterations`: env-steps/s with collection/update split (from its own logs)."""
    if torch.device(device).type == "cuda":
        torch.cuda.reset_peak_memory_stats(device)
    env.reset()
    runner, train_cfg = _make_runner(env, task, device, log_root)
    runner.learn(num_learning_iterations=iterations)
    runner.logger.writer.flush()
    log_dir = runner.logger.log_dir
    scalars = read_scalars(log_dir)
    # the first iterations compile and warm up
    collect = [v for _, v in sorted(scalars.get("Perf/collection_time", {}).items())][2:]
    learn = [v for _, v in sorted(scalars.get("Perf/learning_time", {}).items())][2:]
    steps = env.num_envs * train_cfg.runner.num_steps_per_env
    out = {"iterations_timed": len(collect), "algorithm": train_cfg.algorithm.class_name}
    if collect:
        c, u = statistics.median(collect), statistics.median(learn)
        out.update(env_steps_per_s=steps / (c + u), collection_s=c, update_s=u, collection_share=c / (c + u))
    if torch.device(device).type == "cuda":
        out["peak_torch_mem_gib"] = torch.cuda.max_memory_allocated(device) / 2**30
        free, total = torch.cuda.mem_get_info(device)
        out["device_mem_used_gib"] = (total - free) / 2**30
    return out


def measure_update(env, task: str, device: str, repeats: int = 5) -> dict:
    """PPO's update alone (5 epochs x mini-batches over one rollout), median wall ms: rsl-rl's PPO (with the GPU's
    kernel time of one update, torch profiler, CUDA only), rsl-rl's PPO with half as many (twice as large)
    mini-batches, and GraphedPPO (with its recorded-vs-eager check)."""

    def rsl_rl_ppo(cfg):
        cfg.algorithm.class_name = "PPO"

    def halve_mini_batches(cfg):
        rsl_rl_ppo(cfg)
        cfg.algorithm.num_mini_batches = max(cfg.algorithm.num_mini_batches // 2, 1)

    def graphed(cfg):
        cfg.algorithm.class_name = "grasp_gym.algorithms.graphed_ppo:GraphedPPO"

    out = {}
    variants = (
        ("update_ms", rsl_rl_ppo),
        ("update_ms_half_mini_batches", halve_mini_batches),
        ("update_ms_graphed", graphed),
    )
    for key, edit in variants:
        runner, _ = _make_runner(env, task, device, None, edit)
        runner.learn(num_learning_iterations=3)  # compile, warm up, and leave one rollout in the storage
        times = []
        for _ in range(repeats):  # update() only resets the storage's write index: the same rollout every time
            sync(device)
            start = time.perf_counter()
            runner.alg.update()
            sync(device)
            times.append((time.perf_counter() - start) * 1e3)
        out[key] = statistics.median(times)
        if edit is rsl_rl_ppo and torch.device(device).type == "cuda":
            from torch.profiler import ProfilerActivity, profile

            with profile(activities=[ProfilerActivity.CUDA]) as prof:
                runner.alg.update()
                sync(device)
            # kernels only, as the profiler's own total: CPU-side op rows repeat their kernels' time
            kernels = [
                e
                for e in prof.key_averages()
                if e.device_type == torch.autograd.DeviceType.CUDA and not e.is_user_annotation
            ]
            out["update_gpu_ms"] = sum(e.self_device_time_total for e in kernels) / 1e3
        if edit is graphed:
            out["graphed_vs_eager"] = _graphed_vs_eager(runner.alg)
    return out


def _graphed_vs_eager(alg) -> dict:
    """One GraphedPPO update replayed as CUDA graphs (on CUDA) and the same update from the same state launched
    eagerly: the largest parameter and loss differences (0 where the kernels are deterministic), next to the
    largest parameter change of the update itself for scale."""
    saved, recorded = copy.deepcopy(alg.save()), alg.cuda_graph
    runs = []
    for use_graph in (recorded, False):
        alg.load(copy.deepcopy(saved), None, strict=True)
        before = _flat_parameters(alg)
        alg.cuda_graph = use_graph
        torch.manual_seed(0)
        losses = alg.update()
        runs.append((losses, before, _flat_parameters(alg)))
    alg.cuda_graph = recorded
    (graph_losses, _, graph_params), (eager_losses, before, eager_params) = runs
    return {
        "recorded": recorded,
        "max_param_diff": float((graph_params - eager_params).abs().max()),
        "max_param_change": float((eager_params - before).abs().max()),
        "max_loss_rel_diff": max(
            abs(graph_losses[k] - eager_losses[k]) / max(abs(eager_losses[k]), 1e-12) for k in eager_losses
        ),
    }


def _flat_parameters(alg) -> torch.Tensor:
    return torch.cat([p.detach().flatten() for p in chain(alg.actor.parameters(), alg.critic.parameters())])
