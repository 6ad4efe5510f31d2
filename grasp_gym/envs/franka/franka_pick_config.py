"""Config of the pick task: the grasp task's config with a goal in the air for the grasped cube."""

from grasp_gym.envs.franka.franka_grasp_config import FrankaGraspCfg, FrankaGraspDrCfg

# 18 actor inputs, the paper's N0: cube_pos of the grasp task (recoverable as grip_pos + delta) makes room for the
# vector from the cube to the goal
PICK_POLICY_TERMS = ["grip_pos", "delta", "goal_delta", "grip_yaw_rel", "grip_tilt", "finger_pos", "grip_vel"]
PICK_PRIVILEGED_TERMS = ["cube_pos", "goal_pos", "arm_qpos", "pad_contacts", "cube_lin_vel"]


class FrankaPickCfg(FrankaGraspCfg):
    """Grasp the cube and bring it to a goal up to 30 cm above the table (ManiSkill3 PickCube's success rule)."""

    class env(FrankaGraspCfg.env):
        num_observations = 18

    class init_state(FrankaGraspCfg.init_state):
        # m; x, y in the world frame over the cube region, z of the cube centre above the table top; sampled
        # uniformly per env at every reset
        goal_region = {"x": [0.40, 0.65], "y": [-0.20, 0.20], "z": [0.05, 0.30]}

        # two thirds of the pre-grasp starts hold the cube in the air: from there the goal's reward is found, and
        # the lift leads to it (lift 5 -> 100 %, pick 0.5 -> 11-66 % at 300 iterations; docs/decisions.md)
        class pre_grasp(FrankaGraspCfg.init_state.pre_grasp):
            grid_z = [0.0, 0.08, 0.16]

    class observations(FrankaGraspCfg.observations):
        policy = PICK_POLICY_TERMS
        critic = PICK_POLICY_TERMS + PICK_PRIVILEGED_TERMS

    class normalization(FrankaGraspCfg.normalization):
        minmax_bounds = {
            **FrankaGraspCfg.normalization.minmax_bounds,
            "goal_delta": ([-0.5, -0.6, -0.1], [0.5, 0.6, 0.5]),
            "goal_pos": ([0.3, -0.3, 0.0], [0.8, 0.3, 0.4]),
        }

    class noise(FrankaGraspCfg.noise):  # off, as the grasp task's
        class noise_scales(FrankaGraspCfg.noise.noise_scales):
            goal_delta = 0.002  # goal - cube, in place of the cube's position: its noise where noise is on

    class rewards(FrankaGraspCfg.rewards):
        class lift(FrankaGraspCfg.rewards.lift):  # grasped x the cube's rise, saturating at success.lift_height
            scale = 2.0
            # saturate at the goal's height where that is lower: the misses of goals < 6.5 cm above the table hold
            # the cube above them (results/2026-12-25_h100_h200_pick/); untried in training, so off
            stop_at_goal = False

        class goal:  # grasped x (1 - tanh(sharpness x |goal - cube|))
            scale = 4.0
            sharpness = 5.0  # 1/m, ManiSkill3 PickCube's place reward: 0.88 of its maximum at 2.5 cm

        class static:  # placed x (1 - tanh(sharpness x |arm joint speeds|)), ManiSkill3 PickCube's stillness reward
            scale = 0.0  # off: untried in training (placed and static is 16-70 % without it, pick 91-100 %)
            sharpness = 5.0  # s/rad, ManiSkill3's

    class success(FrankaGraspCfg.success):
        goal_tolerance = 0.025  # m: the cube centre within this of the goal counts as placed (ManiSkill3)
        static_joint_speed = 0.2  # rad/s: every arm joint slower than this counts as the arm at rest (ManiSkill3)

    class curriculum(FrankaGraspCfg.curriculum):
        # the grasp task's two stages, with the new terms half-weighted while the grasp is learned
        stages = [
            {**stage, "weights": {**stage["weights"], **added}}
            for stage, added in zip(
                FrankaGraspCfg.curriculum.stages, ({"lift": 0.5, "goal": 0.5}, {"lift": 1.0, "goal": 1.0})
            )
        ]

    class viewer(FrankaGraspCfg.viewer):
        camera = "workspace"  # closer than the grasp tasks' overview: the goal in the air stays legible
        goal_marker_radius = 0.012  # m: the goal drawn as a sphere in play.py --video


class FrankaPickDrCfg(FrankaPickCfg):
    """The pick task on the grasp DR task's cubes, arms, delay and noise, with the same ramp: it widens the ranges
    while 30 % of the finished episodes grasp (the grasp is what a randomized start fails to find; the goal comes
    after it); the critic also sees the cube's edge."""

    domain_rand = FrankaGraspDrCfg.domain_rand

    class noise(FrankaGraspDrCfg.noise):
        class noise_scales(FrankaGraspDrCfg.noise.noise_scales):
            goal_delta = 0.005  # goal - cube, with the cube seen within +-5 mm as in delta

    class observations(FrankaPickCfg.observations):
        critic = PICK_POLICY_TERMS + PICK_PRIVILEGED_TERMS + ["cube_size"]
