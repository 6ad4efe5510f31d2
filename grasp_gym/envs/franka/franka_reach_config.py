"""Configs of the example task franka_reach_snn: the Panda's config with a target point, no cube, and the grasp
task's train config."""

from grasp_gym.config.variants import variant
from grasp_gym.envs.franka.franka_base_config import FrankaBaseCfg
from grasp_gym.envs.franka.franka_grasp_config import FrankaGraspCfgPPO

REACH_POLICY_TERMS = ["grip_pos", "target_delta", "grip_vel"]


class FrankaReachCfg(FrankaBaseCfg):
    """Reach a random point above the table with the grip site."""

    class env(FrankaBaseCfg.env):
        num_observations = 9  # grip_pos (3) + target_delta (3) + grip_vel (3)
        episode_length_s = 4.0  # 200 decisions at 50 Hz: a reach needs no 500

    class init_state(FrankaBaseCfg.init_state):
        # m; x, y in the world frame, z above the table top; sampled uniformly per env at every reset
        target_region = {"x": [0.45, 0.70], "y": [-0.25, 0.25], "z": [0.10, 0.40]}

    class observations(FrankaBaseCfg.observations):
        policy = REACH_POLICY_TERMS
        critic = REACH_POLICY_TERMS + ["arm_qpos"]

    class normalization(FrankaBaseCfg.normalization):
        minmax_bounds = {**FrankaBaseCfg.normalization.minmax_bounds, "target_delta": (-0.9, 0.9)}

    class rewards(FrankaBaseCfg.rewards):
        class reach:  # found by name: FrankaReach._reward_reach(sharpness)
            scale = 1.0
            sharpness = 5.0  # 1/m: 0.90 at 2 cm from the target, still sloped at the start distance (~0.4 m)

    class success(FrankaBaseCfg.success):
        reach_tolerance = 0.02  # m: within this of the target counts as reached


# the grasp task's fully spiking actor-critic and PPO settings, for 300 iterations: a reach needs no 1500
FRANKA_REACH_PPO = variant(FrankaGraspCfgPPO, {"runner.max_iterations": 300})
