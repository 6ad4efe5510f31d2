"""The paper's 2x2 comparison's runs (scripts/experiment.py run): train every task x seed with train.py, a few at a
time on the device, after a kernel-compiling warm-up; collect each run's scalars, configs and final checkpoint;
evaluate them with play.py; measure the energy of an SNN and ANN pair with energy.py."""

from __future__ import annotations

import glob
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.config.play_variant import evaluation_overrides
from grasp_gym.lab.card import card_name
from grasp_gym.lab.provenance import git_commit
from grasp_gym.lab.run_logs import scalar_rows, write_csv
from grasp_gym.paths import log_root
from grasp_gym.rl.checkpoints import model_iterations

SCRIPTS = os.path.join(GRASP_GYM_ROOT_DIR, "scripts")
PAPER_TASKS = ["franka_grasp_snn", "franka_grasp_ann", "franka_grasp_snn_vanilla", "franka_grasp_ann_vanilla"]


def _experiment_name(task):
    from grasp_gym.registry import task_registry

    return task_registry.get_cfgs(task)[1].runner.experiment_name


def _train_command(args, task, seed, run_name, max_iterations=None):
    iterations = args.max_iterations if max_iterations is None else max_iterations
    cmd = [
        sys.executable,
        os.path.join(SCRIPTS, "train.py"),
        f"--task={task}",
        f"--seed={seed}",
        f"--run_name={run_name}",
        f"--max_iterations={iterations}",
        "--headless",
    ]
    if args.num_envs:
        cmd.append(f"--num_envs={args.num_envs}")
    for item in args.overrides:
        cmd += ["--set", item]
    return cmd


def _default_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def warm_up(args) -> None:
    """Train every task for one iteration into a throwaway log folder before the measured runs.

    Warp compiles the scene's kernels on first use (minutes on a fresh GPU machine) and caches them on disk; done
    here once, that time is not spent inside every run's --max_seconds (on 2026-12-13 it was, and the SNN runs,
    slower to start, reached fewer iterations than the ANN runs beside them). The first task goes alone (it compiles
    the shared warp kernels); the others follow args.parallel at once, each compiling its own network (with only the
    ANN task warmed up, an SNN run's first iteration took 31 s on 2026-12-13, the ANN runs' about 1 s)."""
    start = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        env = {**os.environ, "GRASP_GYM_LOG_DIR": tmp}
        first, rest = args.tasks[:1], args.tasks[1:]
        for batch in [first] + [rest[i : i + args.parallel] for i in range(0, len(rest), args.parallel)]:
            procs = [
                (
                    task,
                    subprocess.Popen(
                        _train_command(args, task, args.seeds[0], "warmup", max_iterations=1),
                        env=env,
                        stdout=subprocess.DEVNULL,
                        stderr=subprocess.PIPE,
                        text=True,
                    ),
                )
                for task in batch
            ]
            for task, proc in procs:
                _, err = proc.communicate()
                if proc.returncode != 0:
                    for _, other in procs:
                        other.kill()
                        other.wait()
                    tail = err.strip().splitlines()[-1:] or ["(no output)"]
                    raise RuntimeError(f"warm-up training of {task} exited {proc.returncode}: {tail[0]}")
    print(f"[experiment] warm-up (kernel compilation, {len(args.tasks)} tasks) took {time.time() - start:.0f} s")


def train_all(args, stamp):
    """Launch the training runs, at most args.parallel at once; Ctrl-C each after max_seconds."""
    jobs = [(task, seed) for seed in args.seeds for task in args.tasks]
    running, done = [], []
    while jobs or running:
        while jobs and len(running) < args.parallel:
            task, seed = jobs.pop(0)
            run_name = f"exp{stamp}_seed{seed}"
            log = open(os.path.join(args.out, f"train_{task}_seed{seed}.log"), "w")
            # SIGINT at the default even where this script runs in the background (a shell hands it down ignored):
            # max_seconds stops a run with it
            proc = subprocess.Popen(
                _train_command(args, task, seed, run_name),
                stdout=log,
                stderr=subprocess.STDOUT,
                preexec_fn=_default_sigint,
            )
            running.append((proc, task, seed, run_name, time.time(), log))
            print(f"[experiment] started {task} seed {seed}")
        for item in list(running):
            proc, task, seed, run_name, start, log = item
            if proc.poll() is None and args.max_seconds and time.time() - start > args.max_seconds:
                proc.send_signal(signal.SIGINT)  # train.py saves a checkpoint on Ctrl-C
                proc.wait()
            if proc.poll() is not None:
                log.close()
                running.remove(item)
                done.append((task, seed, run_name, proc.returncode, len(args.tasks) * len(args.seeds)))
                print(f"[experiment] finished {task} seed {seed} (exit {proc.returncode})")
        time.sleep(1.0)
    return done, min(args.parallel, len(args.tasks) * len(args.seeds))


def collect(args, task, seed, run_name):
    """Copy one run's CSV, configs and final checkpoint into <out>/runs/<task>_seed<seed>/.

    Returns (run_dir, out, checkpoint file name)."""
    matches = sorted(glob.glob(os.path.join(log_root(), _experiment_name(task), f"*_{run_name}")))
    if not matches:
        raise FileNotFoundError(f"no run folder for {task} {run_name} under {log_root()}")
    run_dir = matches[-1]
    models = model_iterations(run_dir)
    if not models:
        raise FileNotFoundError(f"{run_dir} has no checkpoint")
    out = os.path.join(args.out, "runs", f"{task}_seed{seed}")
    os.makedirs(out, exist_ok=True)
    import yaml

    with open(os.path.join(run_dir, "env_cfg.yaml")) as f:
        num_envs = yaml.safe_load(f)["env"]["num_envs"]
    with open(os.path.join(run_dir, "train_cfg.yaml")) as f:
        steps_per_env = yaml.safe_load(f)["runner"]["num_steps_per_env"]
    write_csv(scalar_rows(run_dir, num_envs, steps_per_env), os.path.join(out, "scalars.csv"))
    for name in ("env_cfg.yaml", "train_cfg.yaml"):
        shutil.copy(os.path.join(run_dir, name), out)
    last = models[max(models)]  # the highest iteration's file name
    shutil.copy(os.path.join(run_dir, last), os.path.join(out, "model_final.pt"))
    return run_dir, out, last


def evaluate_all(args, collected: dict, concurrent: int) -> dict:
    """play.py's evaluator on every collected run, args.parallel at once, with the runs' --set items that apply to an
    evaluation; eval.json + meta.json beside the copies.

    Returns the run folders whose evaluation succeeded, keyed by (task, seed)."""
    card = card_name()
    pending, evaluated = list(collected.items()), {}
    while pending:
        batch, pending = pending[: args.parallel], pending[args.parallel :]
        procs = []
        for (task, seed), (run_dir, out, checkpoint) in batch:
            play = [
                sys.executable,
                os.path.join(SCRIPTS, "play.py"),
                f"--task={task}",
                f"--load_run={run_dir}",
                f"--episodes={args.eval_episodes}",
                f"--num_envs={min(args.eval_episodes, 1000)}",
                "--headless",
                "--no_progress",
                "--curve",
            ]  # every checkpoint: success vs env steps of the deterministic policy
            for item in evaluation_overrides(args.overrides):  # the task as trained, evaluated as play.py does
                play += ["--set", item]
            procs.append((task, seed, run_dir, out, checkpoint, subprocess.Popen(play)))
        for task, seed, run_dir, out, checkpoint, proc in procs:
            if proc.wait() != 0:
                print(f"[experiment] {task} seed {seed}: evaluation exited {proc.returncode}", file=sys.stderr)
                continue
            stem = f"{os.path.splitext(checkpoint)[0]}_{args.eval_episodes}ep"  # play.py's file names
            for source, name in ((f"eval_{stem}.json", "eval.json"), (f"eval_curve_{stem}.json", "eval_curve.json")):
                shutil.copy(os.path.join(run_dir, source), os.path.join(out, name))
            meta = {
                "task": task,
                "seed": seed,
                "run_dir": os.path.relpath(run_dir, GRASP_GYM_ROOT_DIR),
                "card": card,
                "git_commit": git_commit(),
                "checkpoint": checkpoint,
                "concurrent_runs": concurrent,
                "max_iterations": args.max_iterations,
                "overrides": args.overrides,
            }
            with open(os.path.join(out, "meta.json"), "w") as f:
                json.dump(meta, f, indent=1)
            evaluated[(task, seed)] = run_dir
    return evaluated


def measure_energy(args, run_dirs: dict) -> None:
    """scripts/energy.py on the SNN+CRL and ANN+CRL runs of the lowest seed that has both -> <out>/energy.md|json."""
    seeds = sorted(s for (t, s) in run_dirs if t == "franka_grasp_snn" and ("franka_grasp_ann", s) in run_dirs)
    if not seeds:
        return
    snn, ann = run_dirs[("franka_grasp_snn", seeds[0])], run_dirs[("franka_grasp_ann", seeds[0])]
    cmd = [
        sys.executable,
        os.path.join(SCRIPTS, "energy.py"),
        "--task=franka_grasp_snn",
        f"--load_run={snn}",
        f"--ann_load_run={ann}",
        f"--out={args.out}",
    ] + (["--force"] if args.force else [])
    subprocess.run(cmd, check=True)
