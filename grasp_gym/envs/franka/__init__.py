"""The Franka Panda's tasks, registered under the names --task takes (mjlab's per-robot registration). No train
config sets runner.experiment_name: each task logs under logs/<task name>/."""

from grasp_gym.envs.base.base_task_config import BaseTaskCfgPPO
from grasp_gym.envs.franka.franka_grasp import FrankaGrasp
from grasp_gym.envs.franka.franka_grasp_config import (
    FRANKA_GRASP_LCC_PPO,
    FRANKA_LIFT_CFG,
    FrankaGraspCfg,
    FrankaGraspCfgPPO,
    FrankaGraspDrCfg,
    FrankaGraspVanillaCfg,
)
from grasp_gym.envs.franka.franka_pick import FrankaPick
from grasp_gym.envs.franka.franka_pick_config import FrankaPickCfg, FrankaPickDrCfg
from grasp_gym.envs.franka.franka_reach import FrankaReach
from grasp_gym.envs.franka.franka_reach_config import FRANKA_REACH_PPO, FrankaReachCfg
from grasp_gym.registry import task_registry

# the ANN baseline's train config is the base one: one hidden ReLU layer of 256, the SNN's depth
task_registry.register("franka_grasp_snn", FrankaGrasp, FrankaGraspCfg, FrankaGraspCfgPPO)
task_registry.register("franka_grasp_ann", FrankaGrasp, FrankaGraspCfg, BaseTaskCfgPPO)
task_registry.register("franka_grasp_snn_dr", FrankaGrasp, FrankaGraspDrCfg, FrankaGraspCfgPPO)
task_registry.register("franka_grasp_snn_lcc", FrankaGrasp, FrankaGraspCfg, FRANKA_GRASP_LCC_PPO)
task_registry.register("franka_grasp_snn_vanilla", FrankaGrasp, FrankaGraspVanillaCfg, FrankaGraspCfgPPO)
task_registry.register("franka_grasp_ann_vanilla", FrankaGrasp, FrankaGraspVanillaCfg, BaseTaskCfgPPO)
task_registry.register("franka_lift_snn", FrankaGrasp, FRANKA_LIFT_CFG, FrankaGraspCfgPPO)
task_registry.register("franka_pick_snn", FrankaPick, FrankaPickCfg, FrankaGraspCfgPPO)
task_registry.register("franka_pick_ann", FrankaPick, FrankaPickCfg, BaseTaskCfgPPO)
task_registry.register("franka_pick_snn_dr", FrankaPick, FrankaPickDrCfg, FrankaGraspCfgPPO)
task_registry.register("franka_reach_snn", FrankaReach, FrankaReachCfg, FRANKA_REACH_PPO)
