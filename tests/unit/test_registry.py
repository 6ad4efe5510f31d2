"""The task registry: names, fresh configs per call, the env and the runner built from finished configs."""

import json
import os

import pytest
import yaml
from small_configs import ChildCfg, SmallPPO, small_env

from grasp_gym.config.play_variant import PLAY_NUM_ENVS, evaluation_overrides
from grasp_gym.envs.base.base_task_config import BaseTaskCfg, BaseTaskCfgPPO
from grasp_gym.envs.franka.franka_grasp_config import FrankaGraspDrCfg
from grasp_gym.envs.franka.franka_reach import FrankaReach
from grasp_gym.envs.franka.franka_reach_config import FrankaReachCfg
from grasp_gym.registry import TaskRegistry, task_registry
from grasp_gym.rl.checkpoints import CheckpointError
from grasp_gym.rl.run_folder import new_run_dir
from grasp_gym.rl.runner import GraspGymRunner


def test_register_and_fresh_cfgs():
    reg = TaskRegistry()
    reg.register("child", FrankaReach, ChildCfg, SmallPPO)
    reg.register("inst", FrankaReach, ChildCfg(), SmallPPO())
    assert reg.task_names == ["child", "inst"] and reg.get_task_class("child") is FrankaReach
    for name in reg.task_names:
        env_cfg, train_cfg = reg.get_cfgs(name)
        env_cfg.rewards.task.scale = 99.0
        env_cfg.curriculum.stages.append({"until_step": 1})  # class-level list: must not leak
        env_cfg.sim.gravity[2] = 0.0
        train_cfg.runner.obs_groups["actor"].append("x")
        env2, train2 = reg.get_cfgs(name)
        assert env2.rewards.task.scale == 1.5 and env2.curriculum.stages == []
        assert env2.sim.gravity == [0.0, 0.0, -9.81] and train2.runner.obs_groups["actor"] == ["policy"]
    assert BaseTaskCfg.curriculum.stages == []


def test_unknown_task_lists_names():
    reg = TaskRegistry()
    reg.register("b_task", FrankaReach, ChildCfg, SmallPPO)
    reg.register("a_task", FrankaReach, ChildCfg, SmallPPO)
    with pytest.raises(ValueError, match="unknown task 'nope'; registered tasks: a_task, b_task"):
        reg.get_cfgs("nope")
    with pytest.raises(ValueError, match="registered tasks: a_task, b_task"):
        reg.make_env("nope", ChildCfg())
    with pytest.raises(ValueError, match="already registered"):
        reg.register("a_task", FrankaReach, BaseTaskCfg, SmallPPO)


def test_make_env_and_runner_write_the_run_folder(tmp_path, capsys):
    reg = TaskRegistry()
    reg.register("reach", FrankaReach, FrankaReachCfg, SmallPPO)
    env_cfg, train_cfg = reg.get_cfgs("reach")
    env_cfg.env.num_envs, env_cfg.sim.dt, train_cfg.runner.run_name = 4, 0.002, "try"
    env = reg.make_env("reach", env_cfg, "cpu")
    assert isinstance(env, FrankaReach) and env.num_envs == 4 and env.cfg is env_cfg
    log_dir = new_run_dir(str(tmp_path), "try")
    runner = reg.make_runner(env, train_cfg, log_dir, "cpu")
    assert isinstance(runner, GraspGymRunner) and log_dir.endswith("_try")
    with open(os.path.join(log_dir, "env_cfg.yaml")) as f:
        assert yaml.safe_load(f)["sim"]["dt"] == 0.002
    with open(os.path.join(log_dir, "train_cfg.json")) as f:
        assert json.load(f)["runner"]["run_name"] == "try"
    runner.current_learning_iteration = 3
    runner.save(os.path.join(log_dir, "model_3.pt"))
    # resume: a new folder that records its parent checkpoint
    _, resume_cfg = reg.get_cfgs("reach")
    resume_cfg.runner.resume, resume_cfg.runner.resume_path = True, os.path.join(log_dir, "model_3.pt")
    again = new_run_dir(str(tmp_path), "again")
    runner2 = reg.make_runner(env, resume_cfg, again, "cpu")
    assert runner2.current_learning_iteration == 3
    with open(os.path.join(again, "resumed_from.txt")) as f:
        assert f.read().strip() == os.path.join(log_dir, "model_3.pt")
    assert "Loading model from:" in capsys.readouterr().out
    runner3 = reg.make_runner(env, reg.get_cfgs("reach")[1], None, "cpu")
    assert runner3.logger.log_dir is None and len(os.listdir(tmp_path)) == 2


def test_a_failed_resume_or_an_unwritable_folder_leaves_nothing(tmp_path):
    reg = TaskRegistry()
    env = small_env()
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(OSError, match=f"cannot create log directory {blocker}"):
        reg.make_runner(env, SmallPPO(), str(blocker / "logs" / "run"), "cpu")
    train_cfg = SmallPPO()
    train_cfg.runner.resume, train_cfg.runner.resume_path = True, str(tmp_path / "missing.pt")
    with pytest.raises(CheckpointError, match="no checkpoint file"):
        reg.make_runner(env, train_cfg, str(tmp_path / "run"), "cpu")
    assert os.listdir(tmp_path) == ["file"]
    train_cfg.runner.resume_path = None
    with pytest.raises(ValueError, match="no checkpoint"):
        reg.make_runner(env, train_cfg, None, "cpu")


def test_the_registry_imports_first_in_a_fresh_interpreter():
    import subprocess
    import sys

    code = (
        "from grasp_gym.registry import task_registry\n"
        "import grasp_gym.envs\n"
        "print(task_registry.get_cfgs('franka_grasp_snn')[0].env.num_envs)"
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]
    assert p.stdout.split() == ["8192"]  # FrankaGraspCfg.env.num_envs


def test_experiment_name_is_the_task_name_unless_the_config_sets_one():
    reg = TaskRegistry()
    reg.register("unnamed", FrankaReach, ChildCfg, BaseTaskCfgPPO)
    reg.register("named", FrankaReach, ChildCfg, SmallPPO)  # SmallPPO sets experiment_name = "unit"
    assert BaseTaskCfgPPO().runner.experiment_name is None
    assert reg.get_cfgs("unnamed")[1].runner.experiment_name == "unnamed"
    assert reg.get_cfgs("named")[1].runner.experiment_name == "unit"


def test_the_built_in_tasks_log_under_the_names_they_always_had():
    # the run folders logs/<experiment_name>/ of every documented command and of the pretrained runs
    names = {name: task_registry.get_cfgs(name)[1].runner.experiment_name for name in task_registry.task_names}
    assert names == {
        "franka_grasp_snn": "franka_grasp_snn",
        "franka_grasp_ann": "franka_grasp_ann",
        "franka_grasp_snn_dr": "franka_grasp_snn_dr",
        "franka_grasp_snn_lcc": "franka_grasp_snn_lcc",
        "franka_grasp_snn_vanilla": "franka_grasp_snn_vanilla",
        "franka_grasp_ann_vanilla": "franka_grasp_ann_vanilla",
        "franka_lift_snn": "franka_lift_snn",
        "franka_pick_snn": "franka_pick_snn",
        "franka_pick_ann": "franka_pick_ann",
        "franka_pick_snn_dr": "franka_pick_snn_dr",
        "franka_reach_snn": "franka_reach_snn",
    }
    assert task_registry.get_cfgs("franka_reach_snn")[1].runner.max_iterations == 300
    assert task_registry.get_cfgs("franka_grasp_snn")[1].runner.max_iterations == 1500
    lcc = task_registry.get_cfgs("franka_grasp_snn_lcc")[1]
    assert (lcc.actor.snn.encoder, lcc.critic.snn.encoder) == ("lcc", "lcc")
    bounds = [(net.snn.encoder_low, net.snn.encoder_high) for net in (lcc.actor, lcc.critic)]
    assert bounds == [(-1.5, 1.5), (-1.5, 1.5)]  # SnnCfg's, which the LCC task keeps
    assert task_registry.get_cfgs("franka_grasp_snn")[1].actor.snn.encoder == "direct"  # the variant left it alone


def test_only_the_pick_tasks_start_with_the_cube_in_the_air():
    starts = {name: task_registry.get_cfgs(name)[0].init_state for name in task_registry.task_names}
    heights = {name: start.pre_grasp.grid_z for name, start in starts.items() if hasattr(start, "pre_grasp")}
    assert set(heights) == set(task_registry.task_names) - {"franka_reach_snn"}  # reaching has no cube to start on
    held = {name for name, grid_z in heights.items() if grid_z != [0.0]}
    assert held == {"franka_pick_snn", "franka_pick_ann", "franka_pick_snn_dr"}
    assert heights["franka_pick_snn"] == [0.0, 0.08, 0.16]


def test_an_evaluation_takes_the_trainings_set_items_but_those_the_play_variant_fixes():
    items = ["env.episode_length_s=3.0", "train.algorithm.gamma=0.9", "domain_rand.ramp_from=0.5"]
    items += ["init_state.pre_grasp.share=0.5", "rewards.static.scale=4.0", "init_state.goal_region.z=[0.1, 0.2]"]
    assert evaluation_overrides(items) == [items[0], items[4], items[5]]


def test_play_gets_the_play_variant_of_the_env_config():
    reg = TaskRegistry()
    reg.register("dr", FrankaReach, FrankaGraspDrCfg, SmallPPO)
    own = FrankaReachCfg()
    own.env.num_envs = 5
    reg.register("own", FrankaReach, FrankaReachCfg, SmallPPO, play_env_cfg=own)
    train, play = reg.get_cfgs("dr")[0], reg.get_cfgs("dr", play=True)[0]
    assert (train.env.num_envs, train.sim.compile_env_step) == (8192, "auto")
    assert (train.domain_rand.ramp_from, train.domain_rand.ramp_steps) == (0.0, 2400)
    assert (play.env.num_envs, play.sim.compile_env_step) == (PLAY_NUM_ENVS, False)
    assert (play.domain_rand.ramp_from, play.domain_rand.ramp_steps) == (1.0, 0)  # the full ranges
    assert play.domain_rand.body_mass == train.domain_rand.body_mass  # the rest as trained
    play.env.num_envs = 3
    assert reg.get_cfgs("dr", play=True)[0].env.num_envs == PLAY_NUM_ENVS  # a fresh copy per call
    assert reg.get_cfgs("own", play=True)[0].env.num_envs == 5 and own.env.num_envs == 5
