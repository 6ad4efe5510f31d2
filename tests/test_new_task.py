"""The example task franka_reach_snn (docs/new_task.md): build, observation, reward by hand, success, training."""
import ast
import os
import re
import shutil
import subprocess
import sys

import pytest
import torch

from conftest import make_cpu_env
from grasp_gym import GRASP_GYM_ROOT_DIR

TASK = "franka_reach_snn"
NUM_ENVS = 4
DOC = os.path.join(GRASP_GYM_ROOT_DIR, "docs", "new_task.md")
SOURCES = [os.path.join(GRASP_GYM_ROOT_DIR, "grasp_gym", "envs", *p) for p in
           [("franka", "franka_reach.py"), ("franka", "franka_reach_config.py"), ("__init__.py",)]]


@pytest.fixture(scope="module")
def reach_env():
    return make_cpu_env(NUM_ENVS, task=TASK)


def _read(path):
    with open(path) as f:
        return f.read()


def test_builds_with_the_listed_observations_and_only_the_reach_reward(reach_env):
    env = reach_env
    assert env.obs_buf["policy"].shape == (NUM_ENVS, 9)  # grip_pos 3 + target_delta 3 + grip_vel 3
    assert env.obs_buf["critic"].shape == (NUM_ENVS, 16)  # + arm_qpos 7
    # the grasp terms have scale 0: not discovered, not computed, not logged; no curriculum without them
    assert env.reward_scales == {"reach": 1.0}
    assert env.curriculum is None
    assert env.max_episode_length == 200


def test_targets_lie_in_the_region_and_only_reset_envs_get_new_ones(reach_env):
    env = reach_env
    env.reset()
    region = env.cfg.init_state.target_region
    low = torch.tensor([region["x"][0], region["y"][0], env.table_top + region["z"][0]])
    high = torch.tensor([region["x"][1], region["y"][1], env.table_top + region["z"][1]])
    assert torch.all((env.target_pos >= low) & (env.target_pos <= high))
    assert torch.unique(env.target_pos[:, 0]).numel() == NUM_ENVS  # sampled per env
    before = env.target_pos.clone()
    env.reset_idx(torch.tensor([1]))
    changed = torch.any(env.target_pos != before, dim=1)
    assert changed.tolist() == [False, True, False, False]


def test_target_delta_and_reach_reward_by_hand(reach_env):
    env = reach_env
    env.reset()
    grip = env.geo.grip_pos.clone()
    offset = torch.tensor([0.03, 0.04, 0.12])  # |offset| = 0.13 m (3-4-12-13)
    env.target_pos = grip + offset
    layout = {name: (a, b) for name, a, b in env.obs_builder.layout(env._observation_terms())}
    a, b = layout["target_delta"]
    assert torch.allclose(env.compute_observations()["policy"][:, a:b], offset.expand(NUM_ENVS, 3), atol=1e-6)
    # 1 - tanh(reach_kappa * d) = 1 - tanh(5 * 0.13) = 1 - 0.5716700
    expected = torch.full((NUM_ENVS,), 0.4283300)
    assert torch.allclose(env._reward_reach(), expected, atol=1e-6)
    with torch.inference_mode():
        env.compute_reward()  # the total: the only non-zero term, scale 1, no curriculum weight
    assert torch.allclose(env.rew_buf, expected, atol=1e-6)
    env.target_pos = grip.clone()
    assert torch.allclose(env._reward_reach(), torch.ones(NUM_ENVS))
    env.reset()


def test_scripted_reach_gets_there_and_counts_as_success(reach_env):
    env = reach_env
    torch.manual_seed(0)
    env.reset()
    target = env.target_pos.clone()  # random points of the region: they must be reachable
    for _ in range(80):
        a = torch.zeros(NUM_ENVS, 7)
        a[:, 0:3] = torch.clamp((target - env.geo.grip_pos) / env.cfg.control.pos_scale, -1.0, 1.0)
        _, rew, dones, _ = env.step(a)
        assert not dones.any()
    assert torch.all(env.target_distance() < env.cfg.rewards.reach_tolerance)
    assert torch.all(rew > 0.9)
    assert env.reach_success.all()
    assert torch.all((env.time_to_reach >= env.cfg.success.hold_steps) & (env.time_to_reach < 80))
    env.reset()  # the outcome is handed to evaluation (extras["final"]) before it is cleared
    final = env.extras["final"]
    # the task's outcome, and the reward term's episode sum that the base class adds for every term
    assert sorted(final) == ["reach_success", "return_reach", "time_to_reach"] and final["reach_success"].all()
    assert not env.reach_success.any() and torch.all(env.time_to_reach == -1)


def test_one_training_iteration_through_the_registry(tmp_path):
    import grasp_gym.envs  # noqa: F401  (registers the tasks)
    from grasp_gym.utils.helpers import get_args
    from grasp_gym.utils.task_registry import task_registry

    args = get_args(argv=[f"--task={TASK}", "--sim_device=cpu", "--num_envs=8", "--max_iterations=1",
                          "--set", "env.episode_length_s=0.3"])
    env, env_cfg = task_registry.make_env(name=TASK, args=args)
    runner, train_cfg = task_registry.make_alg_runner(env=env, name=TASK, args=args, log_root=tmp_path)
    assert train_cfg.runner.experiment_name == TASK and env_cfg.env.num_envs == 8
    runner.learn(num_learning_iterations=train_cfg.runner.max_iterations)
    (run,) = os.listdir(tmp_path)
    models = [f for f in os.listdir(tmp_path / run) if re.fullmatch(r"model_\d+\.pt", f)]
    assert models, os.listdir(tmp_path / run)
    ckpt = torch.load(tmp_path / run / models[0], weights_only=True, map_location="cpu")
    weights = [v for k, v in ckpt["actor_state_dict"].items() if k.endswith("weight") and v.dim() == 2]
    assert weights[0].shape[1] == 9  # the SNN's input layer sees the 9 policy observations
    assert "reach" in _read(tmp_path / run / "env_cfg.yaml")


def _blocks_by_file(text):
    """The fenced ```python blocks of the walk-through grouped by the `File: <path>` line before them, in order."""
    out, current = {}, None
    for marker, block in re.findall(r"^File: `([^`]+)`$|^```python\n(.*?)^```", text, flags=re.S | re.M):
        if marker:
            current = marker
        else:
            assert current is not None, f"a python block before any File: line:\n{block}"
            out.setdefault(current, []).append(block)
    return out


def test_the_walkthrough_shows_the_code_of_the_repo():
    doc = _read(DOC)
    by_file = _blocks_by_file(doc)
    assert sorted(by_file) == sorted(os.path.relpath(p, GRASP_GYM_ROOT_DIR) for p in SOURCES)
    for path, blocks in by_file.items():
        source = _read(os.path.join(GRASP_GYM_ROOT_DIR, path))
        for block in blocks:
            assert block in source, f"docs/new_task.md block not in {path}:\n{block}"
    shown = "".join(b for blocks in by_file.values() for b in blocks)
    # every method of the task and every section of its config is shown somewhere in the walk-through
    for path in SOURCES[:2]:
        for node in ast.walk(ast.parse(_read(path))):
            if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
                assert re.search(rf"(def|class) {node.name}\b", shown), f"{node.name} of {path} is not shown"
    assert 'task_registry.register("franka_reach_snn"' in shown
    assert f"python scripts/train.py --task={TASK}" in doc and f"python scripts/play.py --task={TASK}" in doc


def test_the_walkthrough_pasted_into_fresh_files_builds_and_trains(tmp_path):
    """A copy of the package without the example task; the doc's blocks, pasted in order into its files, make a task
    that scripts/train.py trains for one iteration (the copy, not the installed package, is imported)."""
    copy = tmp_path / "src"
    shutil.copytree(os.path.join(GRASP_GYM_ROOT_DIR, "grasp_gym"), copy / "grasp_gym",
                    ignore=shutil.ignore_patterns("__pycache__"))
    os.symlink(os.path.join(GRASP_GYM_ROOT_DIR, "resources"), copy / "resources")  # the scene files
    for path in SOURCES[:2]:
        os.remove(copy / os.path.relpath(path, GRASP_GYM_ROOT_DIR))
    registry = copy / "grasp_gym" / "envs" / "__init__.py"
    kept = [line for line in _read(registry).splitlines() if "reach" not in line.lower()]
    registry.write_text("\n".join(kept) + "\n")
    for path, blocks in _blocks_by_file(_read(DOC)).items():
        with open(copy / path, "a") as f:
            f.write("\n\n".join(blocks))
    env = dict(os.environ, PYTHONPATH=str(copy), GRASP_GYM_LOG_DIR=str(tmp_path / "logs"))
    p = subprocess.run([sys.executable, os.path.join(GRASP_GYM_ROOT_DIR, "scripts", "train.py"), f"--task={TASK}",
                        "--sim_device=cpu", "--num_envs=4", "--max_iterations=1", "--set", "env.episode_length_s=0.3"],
                       env=env, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-3000:]
    (run,) = os.listdir(tmp_path / "logs" / TASK)
    assert os.path.isfile(tmp_path / "logs" / TASK / run / "model_0.pt")
    where = subprocess.run([sys.executable, "-c", "import grasp_gym.envs.franka.franka_reach as m; print(m.__file__)"],
                           env=env, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert where.stdout.strip() == str(copy / "grasp_gym" / "envs" / "franka" / "franka_reach.py")


def test_the_example_task_can_be_recorded_as_a_graph(reach_env):
    reach_env.reset()
    assert reach_env.rebound_by_step() == []  # docs/new_task.md says so
    reach_env.reset()
