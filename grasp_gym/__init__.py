"""grasp_gym: Franka grasping with a fully spiking actor-critic, MuJoCo Warp physics and rsl-rl PPO."""

import os

GRASP_GYM_ROOT_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
GRASP_GYM_RESOURCES_DIR = os.path.join(GRASP_GYM_ROOT_DIR, "resources")
GRASP_GYM_LOG_DIR = os.path.join(GRASP_GYM_ROOT_DIR, "logs")
