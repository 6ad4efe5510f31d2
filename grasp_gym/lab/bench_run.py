"""A benchmark run (scripts/benchmark.py): the chosen sections for every env count, the JSON and Markdown page saved
after each measurement, so a killed run keeps what it measured."""

from __future__ import annotations

import datetime
import json
import os
import sys
import tempfile

import torch

from grasp_gym.lab.bench_env import (
    measure_env_step,
    measure_fresh_step,
    measure_graph_agreement,
    measure_raw_physics,
    measure_soak,
    measure_step_parts,
    task_env,
)
from grasp_gym.lab.bench_inference import ann_forward_ms, benchmark_forward
from grasp_gym.lab.bench_report import markdown_report
from grasp_gym.lab.bench_train import measure_training, measure_update
from grasp_gym.lab.card import card_name, card_slug
from grasp_gym.paths import log_root, refuse_existing

SECTIONS = ("physics", "env", "graph", "parts", "inference", "train", "update", "soak", "compile")


def complete_flags(args) -> None:
    """Fill in the defaults that depend on the device (a GPU's sizes, or the CPU's) and the output folder;
    ValueError for a flag that cannot be."""
    args.device = args.device or ("cuda:0" if torch.cuda.is_available() else "cpu")
    cuda = args.device.startswith("cuda")
    if cuda and not torch.cuda.is_available():
        raise ValueError(f"--device {args.device} requested but CUDA is not available")
    args.num_envs = args.num_envs or ([8192, 32768] if cuda else [8, 64, 256])
    if min(args.num_envs) < 1:
        raise ValueError("--num_envs must be positive")
    args.steps = args.steps or (200 if cuda else 10)
    args.train_iterations = args.train_iterations or (10 if cuda else 2)
    args.graph_steps = args.graph_steps or (100 if cuda else 5)
    args.soak = (10_000_000 if cuda else 2_000) if args.soak is None else args.soak
    unknown = set(args.sections.split(",")) - set(SECTIONS)
    if unknown:
        raise ValueError(f"unknown --sections {sorted(unknown)}")
    args.out = args.out or os.path.join(log_root(), "benchmarks")


def run_benchmark(args, argv: list | None = None) -> int:
    """Run args.sections for every env count of args (complete_flags'd), saving <date>_<card>.json and .md in
    args.out after each; 2 where a page of the same card and day exists (without --force), else 0."""
    sections = set(args.sections.split(","))
    card = card_name(args.device)
    results = {
        "card": card,
        "device": args.device,
        "date": datetime.date.today().isoformat(),
        "task": args.task,
        "torch": torch.__version__,
        "sections": sorted(sections),
        "argv": sys.argv[1:] if argv is None else list(argv),
        "runs": [],
    }
    stem = os.path.join(args.out, f"{results['date']}_{card_slug(card)}")
    try:
        refuse_existing([stem + ".json", stem + ".md"], args.force)
    except FileExistsError as err:
        print(f"benchmark.py: error: {err}", file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    for n in args.num_envs:
        row = {"num_envs": n}
        results["runs"].append(row)  # filled section by section and saved after each: a killed run keeps them
        _measure(args, sections, row, n, lambda: _save(stem, results))
        print(json.dumps(row, indent=1))
    _save(stem, results)
    print(markdown_report(results))
    print(f"wrote {stem}.json and {stem}.md")
    return 0


def _measure(args, sections: set, row: dict, n: int, save) -> None:
    """The sections of one env count into row, save() after each."""
    env = task_env(args.task, n, args.device)[0]
    decimation = env.cfg.sim.decimation
    row["step_compiled"] = default_compiled = env.step_compiled  # sim.compile_env_step "auto": on CUDA
    if "physics" in sections:
        row["physics_steps_per_s"] = measure_raw_physics(env.sim, args.steps, args.repeats)
        save()
    if "env" in sections:
        row.update(measure_env_step(env, args.steps, args.repeats))
        if "physics_steps_per_s" in row:
            row["env_vs_ceiling"] = row["env_steps_per_s"] / (row["physics_steps_per_s"] / decimation)
        save()
    if "graph" in sections and n == args.num_envs[0]:
        del env  # the check builds its own envs (same seed): free this one's memory meanwhile
        build = lambda capture: task_env(args.task, n, args.device, [f"sim.capture_env_step={str(capture).lower()}"])[0]  # noqa: E731
        row["graph_agreement"] = measure_graph_agreement(build, args.graph_steps)
        save()
        env = task_env(args.task, n, args.device)[0]
    if "parts" in sections:
        row["step_parts_ms"] = measure_step_parts(env, args.steps // 4 or 1)
        save()
    if "inference" in sections:
        snn = dict(input_dim=env.num_obs, output_dim=env.num_actions, hidden_dim=256, timesteps=8)
        row["snn_forward_ms_eager"] = benchmark_forward({**snn, "compile": False}, n, args.device)
        if args.device.startswith("cuda"):
            row["snn_forward_ms_compiled"] = benchmark_forward({**snn, "compile": True}, n, args.device)
        row["ann_forward_ms"] = ann_forward_ms(env.num_obs, env.num_actions, n, args.device)
        if "env_step_ms" in row:
            best = row.get("snn_forward_ms_compiled", row["snn_forward_ms_eager"])
            row["snn_inference_share"] = best / (row["env_step_ms"] + best)
        save()
    if "train" in sections:
        for kind, task in (("snn", args.task), ("ann", args.task.replace("_snn", "_ann"))):
            with tempfile.TemporaryDirectory() as tmp:
                row[f"train_{kind}"] = measure_training(env, task, args.train_iterations, tmp, args.device)
            save()
    if "update" in sections:
        row["update"] = measure_update(env, args.task, args.device)
        save()
    if "soak" in sections and args.soak > 0 and n == args.num_envs[0]:
        row["soak"] = measure_soak(env, args.soak)
        save()
    del env
    if args.device.startswith("cuda"):
        torch.cuda.empty_cache()
    if "compile" in sections:  # A/B: sim.compile_env_step flipped, its own env built after the other is freed
        flipped = not default_compiled
        env = task_env(args.task, n, args.device, [f"sim.compile_env_step={str(flipped).lower()}"])[0]
        other = row["compile_flipped"] = {
            "compile_env_step": flipped,
            **measure_fresh_step(env, args.steps, args.repeats),
        }
        if "physics_steps_per_s" in row:
            other["env_vs_ceiling"] = other["env_steps_per_s"] / (row["physics_steps_per_s"] / decimation)
        save()
        del env


def _save(stem: str, results: dict) -> None:
    """Write <stem>.json and <stem>.md with what has been measured so far."""
    with open(stem + ".json", "w") as f:
        json.dump(results, f, indent=1)
    with open(stem + ".md", "w") as f:
        f.write(markdown_report(results))
