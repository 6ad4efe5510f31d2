"""FrankaBaseCfg: the Panda's sections that every Franka task shares (scene, timing, control, the arm's reset)."""

from grasp_gym.envs.base.base_task_config import BaseTaskCfg


class FrankaBaseCfg(BaseTaskCfg):
    """The Panda over the table at 50 Hz decisions, end-effector control, the arm's observation terms."""

    class env(BaseTaskCfg.env):
        num_actions = 7

    class sim(BaseTaskCfg.sim):
        dt = 0.01  # s: the model is tuned stable at 5-10 ms (resources/robots/franka/README.md)
        decimation = 2  # 50 Hz decisions; half the physics steps of dt 0.005 x 4 for the same control rate

    class init_state(BaseTaskCfg.init_state):
        joint_noise = 0.1  # rad

    class control(BaseTaskCfg.control):
        mode = "ee"  # "ee": dpos(3) + daxis-angle(3) + gripper(1); "joint": 7 joint deltas + 2 fingers
        pos_scale = 0.05  # m of IK target per decision at |a| = 1 (the arm tracks ~1/3 of it per decision)
        rot_scale = 0.10  # rad per decision at |a| = 1
        joint_scale = 0.05  # rad per decision at |a| = 1 (joint mode)
        ik_damping = 0.05  # damped least squares lambda
        clip_actions = 1.0

    class normalization(BaseTaskCfg.normalization):
        class obs_scales:
            grip_vel = 0.5

        minmax_bounds = {
            "grip_pos": ([0.0, -0.6, -0.05], [0.9, 0.6, 0.9]),
            "grip_tilt": (-1.0, 1.0),
            "finger_pos": (0.0, 0.04),
            "grip_vel": (-2.0, 2.0),
            "arm_qpos": (-3.1, 3.8),
        }

    class noise(BaseTaskCfg.noise):
        add_noise = False

        class noise_scales:
            grip_pos = 0.002

    class rewards(BaseTaskCfg.rewards):
        class action_rate:  # FrankaBase._reward_action_rate: -|a|^2
            scale = 0.0

    class success:
        hold_steps = 10  # consecutive decisions that make an episode a success
