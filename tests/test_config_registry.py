"""Tests of configs, command-line overrides, checkpoint lookup, the task registry and the rsl-rl runner dict (CPU)."""
import inspect
import json
import os

import pytest
import torch
import yaml
from rsl_rl.algorithms import PPO
from rsl_rl.env import VecEnv
from rsl_rl.models import MLPModel
from rsl_rl.modules.distribution import GaussianDistribution
from rsl_rl.utils import resolve_callable
from tensordict import TensorDict

from grasp_gym.algorithms.graphed_ppo import GraphedPPO
from grasp_gym.envs.base.base_task_config import BaseTaskCfg, BaseTaskCfgPPO
from grasp_gym.utils.helpers import (
    RUNNER_KEYS,
    apply_overrides,
    class_to_dict,
    get_args,
    parse_device,
    set_seed,
    train_cfg_to_runner_dict,
    update_cfg_from_args,
    update_class_from_dict,
)
from grasp_gym.rl.checkpoints import find_checkpoint, latest_run
from grasp_gym.utils.runner import GraspGymRunner
from grasp_gym.utils.task_registry import TaskRegistry


class ChildCfg(BaseTaskCfg):
    """Overrides one field of one nested section."""

    class rewards(BaseTaskCfg.rewards):
        class scales(BaseTaskCfg.rewards.scales):
            task = 1.5


class SmallPPO(BaseTaskCfgPPO):
    """Tiny networks and rollouts for fast runner tests."""

    class actor(BaseTaskCfgPPO.actor):
        hidden_dims = [8]

    class critic(BaseTaskCfgPPO.critic):
        hidden_dims = [8]

    class runner(BaseTaskCfgPPO.runner):
        num_steps_per_env = 4
        experiment_name = "unit"


class FakeEnv(VecEnv):
    """Minimal VecEnv with a step counter checkpointed through state_dict()."""

    def __init__(self, cfg=None, sim_device="cpu", headless=True):
        self.cfg = cfg if cfg is not None else ChildCfg()
        self.num_envs = self.cfg.env.num_envs
        self.num_actions = self.cfg.env.num_actions
        self.device = sim_device
        self.headless = headless
        self.max_episode_length = 10
        self.episode_length_buf = torch.zeros(self.num_envs, dtype=torch.long)
        self.counter = 0

    def get_observations(self):
        n = self.num_envs
        return TensorDict({"policy": torch.randn(n, 18), "critic": torch.randn(n, 18)}, batch_size=[n])

    def step(self, actions):
        self.counter += 1
        zeros = torch.zeros(self.num_envs)
        return self.get_observations(), torch.randn(self.num_envs), zeros.bool(), {"time_outs": zeros}

    def state_dict(self):
        return {"counter": torch.tensor(self.counter)}

    def load_state_dict(self, state):
        self.counter = int(state["counter"])


def small_env():
    """FakeEnv with 4 worlds."""
    cfg = ChildCfg()
    cfg.env.num_envs = 4
    return FakeEnv(cfg)


def cpu_args(*argv):
    """Parsed command line on the CPU device."""
    return get_args(argv=["--sim_device", "cpu", *argv])


# ----------------------------------------------------------------------------------------------- BaseConfig
def test_nested_instantiation_and_inheritance():
    cfg = ChildCfg()
    assert not inspect.isclass(cfg.rewards) and not inspect.isclass(cfg.rewards.scales)
    assert not inspect.isclass(cfg.curriculum.dead_zone)
    assert cfg.rewards.scales.task == 1.5
    assert cfg.rewards.only_positive_rewards is False  # inherited sibling field kept
    assert cfg.sim.dt == 0.005 and cfg.env.num_envs == 8192
    assert not hasattr(BaseTaskCfg().rewards.scales, "task")


def test_class_to_dict_round_trip():
    data = class_to_dict(ChildCfg())
    assert data["rewards"]["scales"] == {"task": 1.5}
    assert data["curriculum"]["dead_zone"]["near"] == 0.05
    assert "init_member_classes" not in data and not any(k.startswith("_") for k in data)
    assert class_to_dict(ChildCfg) == data  # a class gives the same dict as an instance
    data["sim"]["dt"] = 0.01
    data["rewards"]["scales"]["task"] = 3.0
    data["env"]["num_envs"] = 16
    cfg = ChildCfg()
    update_class_from_dict(cfg, data)
    assert class_to_dict(cfg) == data
    assert cfg.sim.dt == 0.01 and cfg.env.num_envs == 16


def test_update_class_from_dict_errors():
    cfg = ChildCfg()
    with pytest.raises(ValueError, match=r"unknown config field 'sim\.dtt'.*dt"):
        update_class_from_dict(cfg, {"sim": {"dtt": 0.01}})
    assert not hasattr(cfg.sim, "dtt")
    with pytest.raises(ValueError, match=r"'env\.num_envs': expected int, got str"):
        update_class_from_dict(cfg, {"env": {"num_envs": "many"}})
    with pytest.raises(ValueError, match="config section"):
        update_class_from_dict(cfg, {"sim": 3})


# ----------------------------------------------------------------------------------------------- overrides
def test_set_overrides_env_and_train():
    env_cfg, train_cfg = ChildCfg(), BaseTaskCfgPPO()
    apply_overrides(env_cfg, train_cfg, [
        "rewards.scales.task=2", "sim.decimation=8", "sim.integrator=euler", "sim.use_cuda_graph=false",
        "curriculum.stages=[{'until_step': 10, 'weights': {'task': 1.0}}]", "sim.gravity=(0, 0, -1)",
        "train.algorithm.learning_rate=3e-4", "train.runner.torch_compile_mode='default'",
        "train.runner.run_name=2024", "train.seed=7", "train.runner.obs_groups.critic=['policy']",
        "sim.compile_env_step=true",  # a tri-state field ("auto" / True / False) takes true and false as bools
    ])
    assert env_cfg.sim.compile_env_step is True
    assert env_cfg.rewards.scales.task == 2.0 and isinstance(env_cfg.rewards.scales.task, float)
    assert env_cfg.sim.decimation == 8 and env_cfg.sim.integrator == "euler"
    assert env_cfg.sim.use_cuda_graph is False
    assert env_cfg.curriculum.stages == [{"until_step": 10, "weights": {"task": 1.0}}]
    assert env_cfg.sim.gravity == [0, 0, -1] and isinstance(env_cfg.sim.gravity, list)
    assert train_cfg.algorithm.learning_rate == 3e-4
    assert train_cfg.runner.torch_compile_mode == "default"
    assert train_cfg.runner.run_name == "2024" and train_cfg.seed == 7
    assert train_cfg.runner.obs_groups["critic"] == ["policy"]
    assert not hasattr(env_cfg, "train")


@pytest.mark.parametrize("item, pattern", [
    ("rewards.scales.tsak=1.0", r"'rewards\.scales' has no field 'tsak'; valid fields: task"),
    ("simm.dt=0.01", r"unknown config path 'simm\.dt'.*valid fields: .*sim"),
    ("train.algorithm.lr=1e-3", r"'train\.algorithm' has no field 'lr'.*learning_rate"),
    ("sim.decimation=4.5", r"'sim\.decimation': expected int, got float"),
    ("sim.decimation=True", r"expected int, got bool"),
    ("sim.use_cuda_graph=1", r"expected bool, got int"),
    ("sim.dt=fast", r"cannot parse value 'fast' for 'sim\.dt'"),
    ("sim.gravity=3", r"expected list or tuple, got int"),
    ("train.runner.obs_groups=[1]", r"expected dict, got list"),
    ("sim=1", r"'sim' is a config section"),
    ("sim.dt.x=1", r"'sim\.dt' is a float field, not a section"),
    ("sim.compile_env_step=sometimes", r"compile_env_step': expected 'auto', true or false, got str \('sometimes'\)"),
    ("sim.dt", r"--set expects section\.field=value"),
])
def test_set_override_errors(item, pattern):
    with pytest.raises(ValueError, match=pattern):
        apply_overrides(ChildCfg(), BaseTaskCfgPPO(), [item])


def test_get_args_flags_and_custom_parameters(capsys):
    args = get_args([{"name": "--video", "action": "store_true", "help": "record"}],
                    argv=["--sim_device", "cpu", "--num_envs", "32", "--set", "sim.dt=0.01", "--set", "train.seed=3",
                          "--video", "--resume", "--load_run", "-1", "--checkpoint", "50"])
    assert args.task == "franka_grasp_snn" and args.num_envs == 32 and args.video and args.resume
    assert args.overrides == ["sim.dt=0.01", "train.seed=3"] and args.rl_device == "cpu"
    for bad in (["--num_envs", "0"], ["--sim_device", "tpu"], ["--set", "nonsense"]):
        with pytest.raises(SystemExit) as exc:
            get_args(argv=bad)
        assert exc.value.code == 2
    assert "--sim_device" in capsys.readouterr().err  # argparse-style one-line error names the flag


def test_update_cfg_from_args():
    env_cfg, train_cfg = ChildCfg(), BaseTaskCfgPPO()
    args = cpu_args("--num_envs", "5", "--seed", "11", "--max_iterations", "3", "--experiment_name", "x",
                    "--run_name", "r", "--resume", "--load_run", "run_a", "--checkpoint", "20",
                    "--set", "rewards.scales.task=4.0")
    update_cfg_from_args(env_cfg, train_cfg, args)
    assert env_cfg.env.num_envs == 5 and env_cfg.rewards.scales.task == 4.0
    r = train_cfg.runner
    assert (train_cfg.seed, r.max_iterations, r.experiment_name, r.run_name) == (11, 3, "x", "r")
    assert (r.resume, r.load_run, r.checkpoint) == (True, "run_a", 20)
    update_cfg_from_args(None, train_cfg, cpu_args("--load_run", "-1"))
    assert train_cfg.runner.load_run == -1 and train_cfg.runner.resume is True  # no --resume keeps the cfg's


@pytest.mark.parametrize("bad", [0, -3])
def test_update_cfg_from_args_bad_num_envs(bad):
    args = cpu_args()
    args.num_envs = bad
    with pytest.raises(ValueError, match=f"--num_envs must be a positive integer, got {bad}"):
        update_cfg_from_args(ChildCfg(), BaseTaskCfgPPO(), args)


def test_cpu_default_num_envs(capsys):
    env_cfg, _ = update_cfg_from_args(ChildCfg(), None, cpu_args())
    assert env_cfg.env.num_envs == ChildCfg().env.cpu_num_envs == 64
    assert "64 envs (use --num_envs to change)" in capsys.readouterr().out
    env_cfg, _ = update_cfg_from_args(ChildCfg(), None, cpu_args("--num_envs", "100"))
    assert env_cfg.env.num_envs == 100


def test_set_seed_and_parse_device():
    assert set_seed(5) == 5
    a = torch.rand(3)
    set_seed(5)
    assert torch.equal(a, torch.rand(3))
    assert set_seed(-1) >= 0
    assert parse_device("cpu") == "cpu" and parse_device(" CPU ") == "cpu"
    for bad in ("gpu", "cuda:x", "cuda:-1", ""):
        with pytest.raises(ValueError, match="invalid device"):
            parse_device(bad)
    if not torch.cuda.is_available():
        with pytest.raises(ValueError, match="CUDA is not available"):
            parse_device("cuda:0")


# ----------------------------------------------------------------------------------------------- checkpoints
def _touch(path):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    open(path, "w").close()


def test_find_checkpoint(tmp_path):
    root = tmp_path / "franka_grasp_snn"
    with pytest.raises(FileNotFoundError, match=f"no runs in {root}"):
        find_checkpoint(str(root))
    for f in ("2024-01-01_00-00-00_a/model_50.pt", "2024-01-02_00-00-00_b/model_2.pt",
              "2024-01-02_00-00-00_b/model_10.pt", "2024-01-02_00-00-00_b/model_9.pt.tmp",
              "2024-01-03_00-00-00_crashed/train_cfg.yaml"):
        _touch(str(root / f))
    latest = root / "2024-01-02_00-00-00_b"
    assert find_checkpoint(str(root)) == str(latest / "model_10.pt")
    assert find_checkpoint(str(root), "2024-01-02_00-00-00_b", 2) == str(latest / "model_2.pt")
    assert find_checkpoint(str(root), str(root / "2024-01-01_00-00-00_a")).endswith("a/model_50.pt")
    with pytest.raises(FileNotFoundError, match=r"no model_7\.pt in .*saved iterations: 2, 10"):
        find_checkpoint(str(root), -1, 7)
    with pytest.raises(FileNotFoundError, match="run 'nope' not found"):
        find_checkpoint(str(root), "nope")
    with pytest.raises(FileNotFoundError, match="no model_\\*\\.pt in .*crashed.*--checkpoint_path FILE"):
        find_checkpoint(str(root), "2024-01-03_00-00-00_crashed")


def test_the_latest_run_is_the_one_saved_last_not_the_last_name(tmp_path):
    # a hand-named folder sorts after every dated one; it holds an older checkpoint, so it is not the latest run
    for name, mtime in (("my_good_run", 1_000), ("2024-01-01_00-00-00", 2_000), ("2024-01-02_00-00-00", 3_000)):
        _touch(str(tmp_path / name / "model_5.pt"))
        os.utime(tmp_path / name / "model_5.pt", (mtime, mtime))
    assert latest_run(str(tmp_path)) == str(tmp_path / "2024-01-02_00-00-00")
    os.utime(tmp_path / "my_good_run" / "model_5.pt", (4_000, 4_000))  # trained on: now it is the latest
    assert latest_run(str(tmp_path)) == str(tmp_path / "my_good_run")


# ----------------------------------------------------------------------------------------------- registry
def test_register_and_fresh_cfgs():
    reg = TaskRegistry()
    reg.register("child", FakeEnv, ChildCfg, SmallPPO)
    reg.register("inst", FakeEnv, ChildCfg(), SmallPPO())
    assert reg.task_names == ["child", "inst"] and reg.get_task_class("child") is FakeEnv
    for name in reg.task_names:
        env_cfg, train_cfg = reg.get_cfgs(name)
        env_cfg.rewards.scales.task = 99.0
        env_cfg.curriculum.stages.append({"until_step": 1})  # class-level list: must not leak
        env_cfg.sim.gravity[2] = 0.0
        train_cfg.runner.obs_groups["actor"].append("x")
        env2, train2 = reg.get_cfgs(name)
        assert env2.rewards.scales.task == 1.5 and env2.curriculum.stages == []
        assert env2.sim.gravity == [0.0, 0.0, -9.81] and train2.runner.obs_groups["actor"] == ["policy"]
    assert BaseTaskCfg.curriculum.stages == []


def test_unknown_task_lists_names():
    reg = TaskRegistry()
    reg.register("b_task", FakeEnv, ChildCfg, SmallPPO)
    reg.register("a_task", FakeEnv, ChildCfg, SmallPPO)
    with pytest.raises(ValueError, match="unknown task 'nope'; registered tasks: a_task, b_task"):
        reg.get_cfgs("nope")
    with pytest.raises(ValueError, match="registered tasks: a_task, b_task"):
        reg.make_env("nope", args=cpu_args())
    with pytest.raises(ValueError, match="already registered"):
        reg.register("a_task", FakeEnv, BaseTaskCfg, SmallPPO)


# ----------------------------------------------------------------------------------------------- rsl-rl dict
def test_runner_dict_matches_rsl_rl():
    d = train_cfg_to_runner_dict(BaseTaskCfgPPO())
    assert set(RUNNER_KEYS) | {"seed", "actor", "critic", "algorithm"} <= set(d)
    # keys OnPolicyRunner / Logger / construct_algorithm read
    for key in ("num_steps_per_env", "save_interval", "obs_groups", "logger", "check_for_nan", "torch_compile_mode"):
        assert key in d
    ppo_params = set(inspect.signature(PPO.__init__).parameters)
    ppo_params |= set(inspect.signature(GraphedPPO.__init__).parameters)
    ppo_params -= {"self", "actor", "critic", "storage", "device", "kwargs"}
    alg = dict(d["algorithm"])
    assert resolve_callable(alg.pop("class_name")) is GraphedPPO and set(alg) <= ppo_params
    assert alg["cuda_graph"] is True
    plain = BaseTaskCfgPPO()
    plain.algorithm.class_name = "PPO"  # rsl-rl's own class does not take GraphedPPO's cuda_graph
    assert "cuda_graph" not in train_cfg_to_runner_dict(plain)["algorithm"]
    mlp_params = set(inspect.signature(MLPModel.__init__).parameters)
    for model in ("actor", "critic"):
        assert d[model]["class_name"] == "MLPModel"
        assert set(d[model]) - {"class_name"} <= mlp_params
    dist = dict(d["actor"]["distribution_cfg"])
    assert dist.pop("class_name") == "GaussianDistribution"
    assert set(dist) <= set(inspect.signature(GaussianDistribution.__init__).parameters)
    assert "runner_class_name" not in d and d["seed"] == 1


def test_runner_dict_builds_ppo():
    d = train_cfg_to_runner_dict(SmallPPO())
    d["multi_gpu"] = None  # set by OnPolicyRunner._configure_multi_gpu
    env = small_env()
    alg = PPO.construct_algorithm(env.get_observations(), env, d, "cpu")
    assert alg.learning_rate == 1e-3 and alg.num_mini_batches == 4


def test_runner_checkpoints_env_state(tmp_path):
    env = small_env()
    runner = GraspGymRunner(env, train_cfg_to_runner_dict(SmallPPO()), None, device="cpu")
    runner.learn(2)
    env.counter = 123
    runner.save(str(tmp_path / "model_1.pt"), infos={"note": 1})
    saved = torch.load(tmp_path / "model_1.pt", weights_only=True)
    assert saved["infos"]["env_state"]["counter"] == 123 and saved["infos"]["note"] == 1
    env2 = small_env()
    runner2 = GraspGymRunner(env2, train_cfg_to_runner_dict(SmallPPO()), None, device="cpu")
    runner2.load(str(tmp_path / "model_1.pt"))
    assert env2.counter == 123 and runner2.current_learning_iteration == 1
    env3 = small_env()
    GraspGymRunner(env3, train_cfg_to_runner_dict(SmallPPO()), None).load(str(tmp_path / "model_1.pt"),
                                                                           load_cfg={"actor": True})
    assert env3.counter == 0  # a partial load_cfg without env_state leaves the env alone


def test_learning_after_a_load_continues_after_the_loaded_iteration(tmp_path):
    runner = GraspGymRunner(small_env(), train_cfg_to_runner_dict(SmallPPO()), None, device="cpu")
    runner.learn(2)  # iterations 0 and 1
    assert runner.current_learning_iteration == 1
    runner.save(str(tmp_path / "model_1.pt"))
    resumed = GraspGymRunner(small_env(), train_cfg_to_runner_dict(SmallPPO()), None, device="cpu")
    resumed.load(str(tmp_path / "model_1.pt"))
    resumed.learn(1)  # iteration 2, not iteration 1 a second time
    assert resumed.current_learning_iteration == 2
    runner.learn(1)  # learning again in the same process also goes on from the last iteration
    assert runner.current_learning_iteration == 2


def test_make_env_and_alg_runner(tmp_path, capsys):
    reg = TaskRegistry()
    reg.register("fake", FakeEnv, ChildCfg, SmallPPO)
    args = cpu_args("--num_envs", "4", "--seed", "9", "--run_name", "try", "--set", "sim.dt=0.002")
    env, env_cfg = reg.make_env("fake", args=args)
    assert env.num_envs == 4 and env.cfg is env_cfg and env_cfg.sim.dt == 0.002 and reg.last_seed == 9
    runner, train_cfg = reg.make_alg_runner(env, "fake", args=args, log_root=str(tmp_path))
    assert isinstance(runner, GraspGymRunner) and train_cfg.seed == 9
    (run_dir,) = os.listdir(tmp_path)
    assert run_dir.endswith("_try")
    with open(tmp_path / run_dir / "env_cfg.yaml") as f:
        assert yaml.safe_load(f)["sim"]["dt"] == 0.002
    with open(tmp_path / run_dir / "train_cfg.json") as f:
        assert json.load(f)["runner"]["run_name"] == "try"
    runner.current_learning_iteration = 3
    runner.save(str(tmp_path / run_dir / "model_3.pt"))
    # resume: a new folder that records its parent checkpoint
    resume_args = cpu_args("--num_envs", "4", "--resume", "--run_name", "again")
    runner2, _ = reg.make_alg_runner(env, "fake", args=resume_args, log_root=str(tmp_path))
    assert runner2.current_learning_iteration == 3
    new_dir = [d for d in os.listdir(tmp_path) if d.endswith("_again")][0]
    with open(tmp_path / new_dir / "resumed_from.txt") as f:
        assert f.read().strip() == str(tmp_path / run_dir / "model_3.pt")
    assert "Loading model from:" in capsys.readouterr().out
    runner3, _ = reg.make_alg_runner(env, "fake", args=args, log_root=None)
    assert runner3.logger.log_dir is None and len(os.listdir(tmp_path)) == 2


def test_make_alg_runner_unwritable_log_root(tmp_path):
    reg = TaskRegistry()
    reg.register("fake", FakeEnv, ChildCfg, SmallPPO)
    env = FakeEnv(ChildCfg())
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(OSError, match=f"cannot create log directory {blocker}"):
        reg.make_alg_runner(env, "fake", args=cpu_args(), log_root=str(blocker / "logs"))
    assert os.listdir(tmp_path) == ["file"]
    with pytest.raises(FileNotFoundError, match="no runs in"):
        reg.make_alg_runner(env, "fake", args=cpu_args("--resume"), log_root=str(tmp_path / "empty"))
    assert not os.path.exists(tmp_path / "empty")


def test_task_registry_imports_first_in_a_fresh_interpreter():
    import subprocess
    import sys

    code = ("from grasp_gym.utils.task_registry import task_registry\n"
            "import grasp_gym.envs\n"
            "print(task_registry.get_cfgs('franka_grasp_snn')[0].env.num_envs)")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]
    assert p.stdout.split() == ["8192"]  # FrankaGraspCfg.env.num_envs


# ----------------------------------------------------------------------------------------------- number checks
def test_every_task_default_passes_the_number_checks():
    import grasp_gym.envs  # noqa: F401  (registers the tasks)
    from grasp_gym.config.checks import check_numbers
    from grasp_gym.utils.task_registry import task_registry

    for name in task_registry.task_names:
        check_numbers(*task_registry.get_cfgs(name))


def test_number_checks_name_the_field():
    from grasp_gym.config.checks import check_numbers

    env_cfg, train_cfg = ChildCfg(), SmallPPO()
    env_cfg.curriculum.stages = [{"until_step": None, "weights": {"task": float("nan")}}]
    with pytest.raises(ValueError, match=r"^curriculum\.stages\[0\]\.weights\.task = nan: config numbers must be"):
        check_numbers(env_cfg, None)
    env_cfg = ChildCfg()
    env_cfg.sim.decimation = 0
    with pytest.raises(ValueError, match=r"^sim\.decimation = 0: must be >= 1$"):
        check_numbers(env_cfg, train_cfg)
    train_cfg.algorithm.learning_rate = 0.0
    with pytest.raises(ValueError, match=r"^train\.algorithm\.learning_rate = 0\.0: must be > 0 and <= 1$"):
        check_numbers(None, train_cfg)
