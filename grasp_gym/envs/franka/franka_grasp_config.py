"""Configs of the Franka grasp tasks: the paper's task, its vanilla baseline, a randomized and a lift variant, the
spiking actor-critic and its spike-input variant (envs/franka/__init__.py registers them)."""

import math

from grasp_gym.config.variants import variant
from grasp_gym.envs.base.base_task_config import BaseTaskCfgPPO
from grasp_gym.envs.franka.franka_base_config import FrankaBaseCfg
from grasp_gym.modules.snn_config import SnnCfg

# The paper's default actor observation (N0 = 18); "delta" is its delta observation vector.
POLICY_TERMS = ["grip_pos", "cube_pos", "delta", "grip_yaw_rel", "grip_tilt", "finger_pos", "grip_vel"]
VANILLA_POLICY_TERMS = [t for t in POLICY_TERMS if t != "delta"]
PRIVILEGED_TERMS = ["arm_qpos", "pad_contacts", "cube_lin_vel"]


class FrankaGraspCfg(FrankaBaseCfg):
    """SNN + curriculum task of the paper: end-effector control, 18 observations, 500 decisions."""

    class env(FrankaBaseCfg.env):
        num_envs = 8192
        num_observations = 18
        episode_length_s = 10.0  # 500 decisions at 50 Hz: the paper's T = 500
        fall_margin = 0.05  # m below the table top: the cube left the table

    class init_state(FrankaBaseCfg.init_state):
        cube_region = {"x": [0.40, 0.65], "y": [-0.20, 0.20], "yaw": [-math.pi / 4, math.pi / 4]}

        # a training aid: this share of training episodes starts with the open fingers around the cube at one of
        # the grid's points (envs/franka/pre_grasp.py); evaluations never do (config/play_variant.py). With it (and
        # open_ramp) 10 of 10 seeds grasp, without it seed 6 never does (docs/decisions.md)
        class pre_grasp:
            share = 0.25
            grid_x = [0.45, 0.525, 0.60]  # m: the grip site's positions, inside cube_region
            grid_y = [-0.15, 0.0, 0.15]
            grid_z = [0.0]  # m above the resting cube's centre; a start above the table holds it in closed fingers
            offset = 0.005  # m: the cube's uniform offset from the grip site in x and in y
            yaw_noise = 0.1  # rad: the cube's uniform yaw about square to the closing axis

    class observations(FrankaBaseCfg.observations):
        policy = POLICY_TERMS
        critic = POLICY_TERMS + PRIVILEGED_TERMS

    class normalization(FrankaBaseCfg.normalization):
        minmax_bounds = {
            **FrankaBaseCfg.normalization.minmax_bounds,
            "cube_pos": ([0.2, -0.45, -0.05], [0.9, 0.45, 0.5]),
            "delta": ([-0.8, -0.8, -0.9], [0.8, 0.8, 0.9]),
            "grip_yaw_rel": (-1.0, 1.0),
            "pad_contacts": (0.0, 1.0),
            "cube_lin_vel": (-2.0, 2.0),
            "cube_size": (0.03, 0.07),  # m (the *_dr tasks' critic)
        }

    class noise(FrankaBaseCfg.noise):
        class noise_scales(FrankaBaseCfg.noise.noise_scales):
            cube_pos = 0.002
            delta = 0.002

    # the paper's five terms (docs/rewards.md maps each parameter to its symbol). Tuned: the distance kernels wide
    # enough that the start (d ~ 0.5 m) still has a gradient; the grip-geometry terms, which can be satisfied far
    # from the cube, kept small against proximity and the task reward
    class rewards(FrankaBaseCfg.rewards):
        class prox_align:  # r_prox-align: four 1 - tanh(sharpness x distance) kernels
            scale = 1.0
            distance_weight = 1.0  # alpha1, on (d + d_lf + d_rf) / 3: grip site and both pads to the cube
            distance_sharpness = 3.0  # kappa1, 1/m
            xy_alignment_weight = 1.0  # alpha2, on d_align: grip site to the cube in the xy plane
            xy_alignment_sharpness = 5.0  # kappa2, 1/m
            pad_midpoint_weight = 2.0  # alpha3, on d_mid: the pads' midpoint to the cube, 3-D
            pad_midpoint_sharpness = 10.0  # kappa3, 1/m
            axis_offset_weight = 1.0  # alpha4, on dx + dy
            axis_offset_sharpness = 5.0  # kappa4, 1/m

        class grip_geom:  # r_grip-geom
            scale = 1.0
            level_pads_weight = 0.1  # beta1, on |z_lf - z_rf|
            level_pads_sharpness = 50.0  # xi1, 1/m
            pad_height_weight = 0.3  # beta2, on |z_mid - z_cube|
            pad_height_sharpness = 10.0  # xi2, 1/m
            opening_weight = 0.5  # beta3, exp(-xi3 |g - g*|)
            opening_sharpness = 50.0  # xi3, 1/m
            open_width = 0.08  # m, the target opening g* while approaching (fully open)
            close_radius = 0.02  # m: with the pads' midpoint this close to the cube (xy and height), g* = cube width
            open_ramp = 0.02  # m beyond close_radius over which g* opens linearly to open_width (0: a step)

        class task:  # r_task = gamma x 1_grasped x varsigma
            scale = 1.0
            grasp_weight = 1.0  # gamma (the curriculum's weight gamma(t) comes on top)
            grasp_bonus = 5.0  # varsigma, the reward of one grasped decision

        class pose:  # r_pose
            scale = 1.0
            verticality_weight = 0.25  # delta1, on nu_z = |(R z)_z|
            yaw_alignment_weight = 0.25  # delta2, on 1 - tanh(vartheta1 eps_xy)
            yaw_alignment_sharpness = 3.0  # vartheta1

        class pose_penalty:  # p_pose = -(vartheta2 eps_xy + vartheta3 (1 - nu_z)) lambda
            scale = 1.0
            yaw_misalignment_weight = 1.0  # vartheta2
            tilt_weight = 1.0  # vartheta3
            penalty_factor = 0.1  # lambda

        class lift:  # beyond the paper: the cube's rise while grasped, saturating at success.lift_height
            scale = 0.0

    class success(FrankaBaseCfg.success):
        # grasped: both pads touch the cube, the fingers squeeze and the opening is near the cube's width
        squeeze_margin = 0.002  # m, finger target this much narrower than the opening = squeezing
        width_tolerance = 0.008  # m, opening within cube width +- this counts as closed on the cube
        lift_height = 0.04  # m above rest for "lifted" (a lift success; the lift term saturates there)

    class curriculum(FrankaBaseCfg.curriculum):
        enabled = True
        stages = [
            {"until_step": 2000, "weights": {"prox_align": 1.0, "grip_geom": 0.3, "task": 0.5, "pose": 1.0}},
            {"until_step": None, "weights": {"prox_align": 0.7, "grip_geom": 1.0, "task": 1.0, "pose": 0.5}},
        ]
        blend_steps = 0

        # the paper's dead zone: while d_mid drifts away from its episode minimum, the alignment terms weigh more
        # and the grasp terms less (docs/curriculum.md)
        class dead_zone:
            enabled = True
            hold_steps = 50  # env steps the dead zone lasts at most
            near = 0.05  # m: the episode's minimum d_mid must go below this first
            rise = 0.03  # m: d_mid rising more than this above the minimum enters the dead zone
            margin = 0.01  # m: leaving early once d_mid < minimum + margin
            term_gains = {"prox_align": 1.5, "grip_geom": 1.5, "task": 0.5, "pose": 0.5}  # weight x gain inside


SPIKING_MODEL = "grasp_gym.modules.spiking:SpikingModel"


class FrankaGraspCfgPPO(BaseTaskCfgPPO):
    """PPO with the fully spiking actor and critic (one LIF layer of N1 = 256, N-LIF readout): each model's `snn`
    section is the network's settings (SnnCfg), given to it whole. The ANN baseline of the same depth (one hidden
    ReLU layer of 256) is BaseTaskCfgPPO itself."""

    class actor(BaseTaskCfgPPO.actor):
        class_name = SPIKING_MODEL
        snn = SnnCfg

    class critic(BaseTaskCfgPPO.critic):
        class_name = SPIKING_MODEL
        snn = SnnCfg
        # the readout in units of the returns' running mean and std: a spiking readout reaches returns of hundreds
        # from the first updates, and seeds 4 and 6 learn (docs/decisions.md, docs/spiking.md)
        value_normalization = True


class FrankaGraspVanillaCfg(FrankaGraspCfg):
    """The paper's baseline: no curriculum, no dead zone, no delta observation."""

    class env(FrankaGraspCfg.env):
        num_observations = 15

    class observations(FrankaGraspCfg.observations):
        policy = VANILLA_POLICY_TERMS
        critic = VANILLA_POLICY_TERMS + PRIVILEGED_TERMS

    class curriculum(FrankaGraspCfg.curriculum):
        enabled = False

        class dead_zone(FrankaGraspCfg.curriculum.dead_zone):
            enabled = False


class FrankaGraspDrCfg(FrankaGraspCfg):
    """The grasp task on cubes of 3.5-6.5 cm, 0.03-0.6 kg, other frictions, arm gains and damping, a delay of up
    to one decision and noisy positions; the critic also sees the cube's edge."""

    class domain_rand(FrankaGraspCfg.domain_rand):
        # the held-out settings of docs/domain_randomization.md lie inside these ranges
        enabled = True
        geom_friction = {"left_pad": (0.4, 1.2), "right_pad": (0.4, 1.2), "cube_geom": (0.4, 1.2)}
        body_mass = {"cube": (0.03, 0.6)}  # kg; the scene's cube: 0.1
        box_size = {"cube_geom": (0.035, 0.065)}  # m of edge; the scene's: 0.05
        actuator_gain = {f"actuator{i}": (0.8, 1.2) for i in range(1, 8)}
        joint_damping = {f"joint{i}": (0.8, 1.2) for i in range(1, 8)}
        action_delay = (0, 1)
        # the grasp is found on the scene's cube first: the ranges widen over 100 iterations (24 steps each) while
        # 30 % of the finished episodes grasp (with the full ranges from the start 1 seed of 3 learned)
        ramp_from = 0.0
        ramp_steps = 2400
        ramp_success = 0.3

    class noise(FrankaGraspCfg.noise):
        add_noise = True  # uniform noise on the actor's positions (m): a cube seen by a camera within +-5 mm

        class noise_scales(FrankaGraspCfg.noise.noise_scales):
            cube_pos = 0.005
            delta = 0.005

    class observations(FrankaGraspCfg.observations):
        critic = POLICY_TERMS + PRIVILEGED_TERMS + ["cube_size"]


# variants that differ from a config above in a field or two
FRANKA_LIFT_CFG = variant(FrankaGraspCfg, {"rewards.lift.scale": 2.0})  # beyond the paper: success = lifted
# spikes in, as a chip takes them: both networks read the observation through the paper's LCC latency code
FRANKA_GRASP_LCC_PPO = variant(FrankaGraspCfgPPO, {"actor.snn.encoder": "lcc", "critic.snn.encoder": "lcc"})
