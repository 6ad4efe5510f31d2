"""The paper's four tasks (and pick, lift, reach) train bit-identically to the digests in tests/data/: 3 PPO
iterations on the CPU from a fixed seed, each checkpoint tensor and the last observations and rewards compared by
sha256. A refactor of the envs, the configs or the models must leave them equal; a change that means to alter what
a task computes rewrites them on purpose: python tests/unit/rl/test_tasks_compute_unchanged.py --write.

The digests hold for the numeric stack they were recorded with (NUMERIC_PACKAGES at the versions stored beside them,
constraints.txt's): another physics or torch release computes other bits, so there the test is skipped, naming
the versions (CI's run with the newest releases; other tests check behaviour there)."""

from __future__ import annotations

import hashlib
import importlib.metadata
import json
import os
import sys

import pytest
import torch

DIGESTS = os.path.join(os.path.dirname(__file__), "..", "..", "data", "task_digests.json")
PAPER_TASKS = ["franka_grasp_snn", "franka_grasp_ann", "franka_grasp_snn_vanilla", "franka_grasp_ann_vanilla"]
OTHER_TASKS = [
    "franka_grasp_snn_lcc",
    "franka_grasp_snn_dr",
    "franka_pick_snn",
    "franka_pick_snn_dr",
    "franka_lift_snn",
    "franka_reach_snn",
]
NUM_ENVS, ITERATIONS, SEED = 6, 3, 7
STAGE_SWITCH = 40  # env step of the curriculum's second stage: 3 x 24 steps cover both stages
NUMERIC_PACKAGES = ["torch", "numpy", "warp-lang", "mujoco", "mujoco-warp", "rsl-rl-lib"]
VERSIONS = "_versions"


def installed_versions() -> dict:
    """The installed version of each package whose arithmetic the digests depend on (public part: torch's CPU and
    PyPI wheels of one release, 2.13.0+cpu and 2.13.0, compute the same on the CPU)."""
    return {name: importlib.metadata.version(name).split("+")[0] for name in NUMERIC_PACKAGES}


def _digest(tensor: torch.Tensor) -> str:
    return hashlib.sha256(tensor.detach().cpu().contiguous().numpy().tobytes()).hexdigest()[:16]


def _flatten(prefix: str, value, out: dict) -> None:
    """name -> digest of every tensor (and repr of every number) inside nested dicts and lists."""
    if isinstance(value, torch.Tensor):
        out[prefix] = _digest(value)
    elif isinstance(value, dict):
        for key in sorted(value, key=str):
            _flatten(f"{prefix}.{key}", value[key], out)
    elif isinstance(value, (list, tuple)):
        for i, item in enumerate(value):
            _flatten(f"{prefix}[{i}]", item, out)
    elif isinstance(value, (int, float, bool)):
        out[prefix] = repr(value)


def train_digests(task: str) -> dict:
    """Digests of the checkpoint tensors, observations and rewards after ITERATIONS iterations of task."""
    import grasp_gym.envs  # noqa: F401  (registers the tasks)
    from grasp_gym.registry import task_registry
    from grasp_gym.seeding import set_seed

    env_cfg, train_cfg = task_registry.get_cfgs(task)
    env_cfg.env.num_envs = NUM_ENVS
    if env_cfg.curriculum.enabled:
        env_cfg.curriculum.stages[0]["until_step"] = STAGE_SWITCH
    train_cfg.seed = set_seed(SEED)
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # one thread: the CPU's matmuls sum in one order, whatever the machine's cores
    try:
        env = task_registry.make_env(task, env_cfg, "cpu")
        runner = task_registry.make_runner(env, train_cfg, None, "cpu")
        runner.learn(ITERATIONS, init_at_random_ep_len=True)
    finally:
        torch.set_num_threads(threads)
    out: dict = {}
    saved = runner.alg.save()
    for key in ("actor_state_dict", "critic_state_dict", "optimizer_state_dict"):
        _flatten(key, saved[key], out)
    for group in ("policy", "critic"):
        out[f"obs.{group}"] = _digest(env.obs_buf[group])
    out["rew_buf"] = _digest(env.rew_buf)
    out["common_step_counter"] = repr(env.common_step_counter)
    return out


def _stored() -> dict:
    with open(DIGESTS) as f:
        return json.load(f)


@pytest.mark.parametrize("task", PAPER_TASKS + OTHER_TASKS)
def test_training_is_bit_identical_to_the_recorded_digests(task):
    stored = _stored()
    other = {
        k: f"{v} (digests: {stored[VERSIONS].get(k)})"
        for k, v in installed_versions().items()
        if stored[VERSIONS].get(k) != v
    }
    if other:
        pytest.skip(f"digests recorded with another numeric stack: {other}")
    expected = stored[task]
    got = train_digests(task)
    differ = sorted(k for k in set(expected) | set(got) if expected.get(k) != got.get(k))
    assert not differ, f"{task}: {len(differ)} of {len(expected)} entries differ, e.g. {differ[:6]}"


if __name__ == "__main__" and "--write" in sys.argv:
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", ".."))
    tasks = [a for a in sys.argv[1:] if not a.startswith("--")] or PAPER_TASKS + OTHER_TASKS
    stored = _stored() if os.path.exists(DIGESTS) else {}
    if stored.get(VERSIONS, installed_versions()) != installed_versions():
        sys.exit(
            f"the stored digests are of {stored[VERSIONS]}: write all of them anew (remove {DIGESTS}) or install those"
        )
    stored[VERSIONS] = installed_versions()
    for name in tasks:
        stored[name] = train_digests(name)
        print(f"{name}: {len(stored[name])} digests")
    with open(DIGESTS, "w") as f:
        json.dump(stored, f, indent=1, sort_keys=True)
        f.write("\n")
