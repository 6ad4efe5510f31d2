"""Task registration: every task name users can pass to --task."""

from grasp_gym.envs.franka.franka_grasp import FrankaGrasp
from grasp_gym.envs.franka.franka_grasp_config import (
    FrankaGraspAnnCfgPPO,
    FrankaGraspAnnVanillaCfgPPO,
    FrankaGraspCfg,
    FrankaGraspCfgPPO,
    FrankaGraspDrCfg,
    FrankaGraspDrCfgPPO,
    FrankaGraspSnnLccCfgPPO,
    FrankaGraspSnnVanillaCfgPPO,
    FrankaGraspVanillaCfg,
    FrankaLiftCfg,
    FrankaLiftCfgPPO,
)
from grasp_gym.envs.franka.franka_pick import FrankaPick
from grasp_gym.envs.franka.franka_pick_config import FrankaPickAnnCfgPPO, FrankaPickCfg, FrankaPickCfgPPO
from grasp_gym.envs.franka.franka_reach import FrankaReach
from grasp_gym.envs.franka.franka_reach_config import FrankaReachCfg, FrankaReachCfgPPO
from grasp_gym.registry import task_registry

task_registry.register("franka_grasp_snn", FrankaGrasp, FrankaGraspCfg(), FrankaGraspCfgPPO())
task_registry.register("franka_grasp_ann", FrankaGrasp, FrankaGraspCfg(), FrankaGraspAnnCfgPPO())
task_registry.register("franka_grasp_snn_dr", FrankaGrasp, FrankaGraspDrCfg(), FrankaGraspDrCfgPPO())
task_registry.register("franka_grasp_snn_lcc", FrankaGrasp, FrankaGraspCfg(), FrankaGraspSnnLccCfgPPO())
task_registry.register("franka_grasp_snn_vanilla", FrankaGrasp, FrankaGraspVanillaCfg(), FrankaGraspSnnVanillaCfgPPO())
task_registry.register("franka_grasp_ann_vanilla", FrankaGrasp, FrankaGraspVanillaCfg(), FrankaGraspAnnVanillaCfgPPO())
task_registry.register("franka_lift_snn", FrankaGrasp, FrankaLiftCfg(), FrankaLiftCfgPPO())
task_registry.register("franka_pick_snn", FrankaPick, FrankaPickCfg(), FrankaPickCfgPPO())
task_registry.register("franka_pick_ann", FrankaPick, FrankaPickCfg(), FrankaPickAnnCfgPPO())
task_registry.register("franka_reach_snn", FrankaReach, FrankaReachCfg(), FrankaReachCfgPPO())
