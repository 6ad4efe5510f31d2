"""Throughput of grasp_gym: raw physics ceiling, env.step, policy inference, PPO loop, memory, soak.

python scripts/benchmark.py                      # CUDA if present: 8192 and 32768 envs
python scripts/benchmark.py --device cpu         # 8, 64, 256 envs on the CPU
Writes <date>_<card>.json and .md (the card a slug of torch.cuda.get_device_name(), e.g. h100-80gb-hbm3, or "cpu")
under $GRASP_GYM_LOG_DIR/benchmarks/ (default: the repo's logs/), or into --out (benchmarks/ to publish); a page of the
same card and day is replaced only with --force.
"""

import argparse
import datetime
import json
import os
import sys
import tempfile

import torch

import grasp_gym.envs  # noqa: F401  (registers the tasks)
from grasp_gym.config.overrides import apply_overrides
from grasp_gym.lab.bench_env import (
    measure_env_step,
    measure_fresh_step,
    measure_graph_agreement,
    measure_raw_physics,
    measure_soak,
    measure_step_parts,
)
from grasp_gym.lab.bench_inference import ann_forward_ms, benchmark_forward
from grasp_gym.lab.bench_report import markdown_report
from grasp_gym.lab.bench_train import measure_training, measure_update
from grasp_gym.paths import log_root, refuse_existing
from grasp_gym.registry import task_registry

SECTIONS = ("physics", "env", "graph", "parts", "inference", "train", "update", "soak", "compile")


def parse_args(argv=None):
    """Command-line flags of the benchmark."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--device", default="cuda:0" if torch.cuda.is_available() else "cpu")
    p.add_argument("--num_envs", type=int, nargs="+", default=None, help="env counts (default by device)")
    p.add_argument("--task", default="franka_grasp_snn")
    p.add_argument("--steps", type=int, default=None, help="timed env steps per measurement")
    p.add_argument("--repeats", type=int, default=3, help="repeats per measurement (median reported)")
    p.add_argument("--train_iterations", type=int, default=None, help="PPO iterations timed per model")
    p.add_argument("--soak", type=int, default=None, help="env steps of the soak test (0 = skip)")
    p.add_argument("--graph_steps", type=int, default=None, help="steps of the recorded-vs-eager check")
    p.add_argument("--sections", default=",".join(SECTIONS))
    p.add_argument("--out", default=None, help="folder of the JSON and Markdown (default <log root>/benchmarks)")
    p.add_argument("--force", action="store_true", help="replace the page of the same card and day")
    args = p.parse_args(argv)
    args.out = args.out or os.path.join(log_root(), "benchmarks")
    cuda = args.device.startswith("cuda")
    if cuda and not torch.cuda.is_available():
        p.error(f"--device {args.device} requested but CUDA is not available")
    args.num_envs = args.num_envs or ([8192, 32768] if cuda else [8, 64, 256])
    if min(args.num_envs) < 1:
        p.error("--num_envs must be positive")
    args.steps = args.steps or (200 if cuda else 10)
    args.train_iterations = args.train_iterations or (10 if cuda else 2)
    args.graph_steps = args.graph_steps or (100 if cuda else 5)
    args.soak = (10_000_000 if cuda else 2_000) if args.soak is None else args.soak
    unknown = set(args.sections.split(",")) - set(SECTIONS)
    if unknown:
        p.error(f"unknown --sections {sorted(unknown)}")
    return args


def make_env(task, num_envs, device, overrides=()):
    """A registered task's env with num_envs worlds on device, and its train config."""
    env_cfg, train_cfg = task_registry.get_cfgs(task)
    env_cfg.env.num_envs = num_envs
    apply_overrides(env_cfg, train_cfg, list(overrides))
    return task_registry.make_env(task, env_cfg, device), train_cfg


def card_slug(card: str) -> str:
    """'NVIDIA H100 80GB HBM3' -> 'h100-80gb-hbm3' (the card part of a benchmark page's name)."""
    words = card.lower().replace("nvidia", " ").split()
    return "-".join("".join(c for c in w if c.isalnum()) for w in words) or "cpu"


def card_name(device: str) -> str:
    """GPU name from torch (or 'cpu')."""
    return torch.cuda.get_device_name(torch.device(device)) if device.startswith("cuda") else "cpu"


def main(argv=None) -> int:
    """Run the chosen sections for every env count, saving the JSON and Markdown after each; returns the exit code."""
    args = parse_args(argv)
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
        env, train_cfg = make_env(args.task, n, args.device)
        decimation = env.cfg.sim.decimation
        row["step_compiled"] = default_compiled = env.step_compiled  # sim.compile_env_step "auto": on CUDA
        if "physics" in sections:
            row["physics_steps_per_s"] = measure_raw_physics(env.sim, args.steps, args.repeats)
            _save(stem, results)
        if "env" in sections:
            row.update(measure_env_step(env, args.steps, args.repeats))
            if "physics_steps_per_s" in row:
                row["env_vs_ceiling"] = row["env_steps_per_s"] / (row["physics_steps_per_s"] / decimation)
            _save(stem, results)
        if "graph" in sections and n == args.num_envs[0]:
            del env  # the check builds its own envs (same seed): free this one's memory meanwhile
            build = lambda capture, n=n: make_env(
                args.task,
                n,
                args.device,  # noqa: E731
                [f"sim.capture_env_step={str(capture).lower()}"],
            )[0]
            row["graph_agreement"] = measure_graph_agreement(build, args.graph_steps)
            _save(stem, results)
            env, train_cfg = make_env(args.task, n, args.device)
        if "parts" in sections:
            row["step_parts_ms"] = measure_step_parts(env, args.steps // 4 or 1)
            _save(stem, results)
        if "inference" in sections:
            snn = dict(input_dim=env.num_obs, output_dim=env.num_actions, hidden_dim=256, timesteps=8)
            row["snn_forward_ms_eager"] = benchmark_forward({**snn, "compile": False}, n, args.device)
            if args.device.startswith("cuda"):
                row["snn_forward_ms_compiled"] = benchmark_forward({**snn, "compile": True}, n, args.device)
            row["ann_forward_ms"] = ann_forward_ms(env.num_obs, env.num_actions, n, args.device)
            if "env_step_ms" in row:
                best = row.get("snn_forward_ms_compiled", row["snn_forward_ms_eager"])
                row["snn_inference_share"] = best / (row["env_step_ms"] + best)
            _save(stem, results)
        if "train" in sections:
            for kind, task in (("snn", args.task), ("ann", args.task.replace("_snn", "_ann"))):
                with tempfile.TemporaryDirectory() as tmp:
                    row[f"train_{kind}"] = measure_training(env, task, args.train_iterations, tmp, args.device)
                _save(stem, results)
        if "update" in sections:
            row["update"] = measure_update(env, args.task, args.device)
            _save(stem, results)
        if "soak" in sections and args.soak > 0 and n == args.num_envs[0]:
            row["soak"] = measure_soak(env, args.soak)
            _save(stem, results)
        del env
        if args.device.startswith("cuda"):
            torch.cuda.empty_cache()
        if "compile" in sections:  # A/B: sim.compile_env_step flipped, its own env built after the other is freed
            flipped = not default_compiled
            env = make_env(args.task, n, args.device, [f"sim.compile_env_step={str(flipped).lower()}"])[0]
            other = row["compile_flipped"] = {
                "compile_env_step": flipped,
                **measure_fresh_step(env, args.steps, args.repeats),
            }
            if "physics_steps_per_s" in row:
                other["env_vs_ceiling"] = other["env_steps_per_s"] / (row["physics_steps_per_s"] / decimation)
            _save(stem, results)
            del env
        print(json.dumps(row, indent=1))
    _save(stem, results)
    print(markdown_report(results))
    print(f"wrote {stem}.json and {stem}.md")
    return 0


def _save(stem: str, results: dict) -> None:
    """Write <stem>.json and <stem>.md with what has been measured so far."""
    with open(stem + ".json", "w") as f:
        json.dump(results, f, indent=1)
    with open(stem + ".md", "w") as f:
        f.write(markdown_report(results))


if __name__ == "__main__":
    sys.exit(main())
