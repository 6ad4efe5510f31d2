"""BaseTaskCfg and BaseTaskCfgPPO: the sections every task config has, with legged_gym's nesting idiom."""

from grasp_gym.config.base_config import BaseConfig


class BaseTaskCfg(BaseConfig):
    """Environment config: subclass it and override nested sections (class env(BaseTaskCfg.env): ...)."""

    class env:
        num_envs = 8192
        num_observations = None  # size of the "policy" group; where set, checked against the built observation
        num_actions = None  # the task sets it (the Franka tasks: 7 end-effector or 9 joint actions)
        episode_length_s = 10.0  # s; max_episode_length = ceil(episode_length_s / (sim.dt * sim.decimation))
        cpu_num_envs = 64  # num_envs used when no CUDA device is present and --num_envs is not given
        log_interval = 24  # env steps between episode-statistics entries in extras["episode"]
        # True: a task termination (_termination) still ends the episode, but reaches PPO as a time-out
        # (extras["time_outs"]), so PPO bootstraps the value there instead of counting the rest as zero reward
        bootstrap_terminations = False

    class sim:
        dt = 0.005  # s, physics timestep
        decimation = 4  # physics steps per policy decision
        integrator = "implicitfast"
        solver = "newton"
        iterations = 4  # Newton iterations; replaces the MJCF's option (speed: grasps hold at 4, see tests)
        ls_iterations = 8
        nconmax = 24  # contacts per world on average (mujoco_warp pools nconmax * nworld for all worlds)
        njmax = 192  # constraint rows per world, a hard per-world cap: an H100 run overflowed 96; a CPU soak
        # of random extreme actions peaked at 69
        use_cuda_graph = True  # capture the decimated physics step as one CUDA graph
        capture_env_step = True  # record the whole env.step as CUDA graphs (needs use_cuda_graph; CUDA only)
        # torch.compile the step's torch ops into fused kernels (the first step compiles); "auto": on CUDA only, where
        # it took the recorded step from 3.11 to 2.60 ms at 8192 envs on an H100 (docs/performance.md)
        compile_env_step = "auto"
        gravity = [0.0, 0.0, -9.81]  # m/s^2
        overflow_check_interval = 100  # env steps between contact-capacity checks (one host sync each)

    class asset:
        file = "{GRASP_GYM_ROOT_DIR}/resources/robots/franka/grasp_scene.xml"

    class init_state:
        default_joint_angles = {}  # joint name -> rad (or m for slide joints)
        joint_noise = 0.0  # rad, uniform noise added to the default joint angles at reset

    class control:
        clip_actions = 1.0

    class rewards:
        # each reward term is a section named after it, found by name as in legged_gym: its `scale` (0 = not
        # computed) and its parameters, the keyword arguments of the task's _reward_<name> (envs/base/reward_terms.py)
        only_positive_rewards = False

    class curriculum:
        # reward-term weights over training (curriculum.py); a task may add a dead_zone section (the grasp task's)
        enabled = False
        stages = []  # [{"until_step": int | None, "weights": {term: weight}}], in order
        blend_steps = 0  # env steps of linear blending across each stage switch (0 = jump)

    class domain_rand:
        # per world, resampled at each world's reset (docs/domain_randomization.md); off: the model's values
        enabled = False
        geom_friction = {}  # geom name -> (low, high) factor on the model's sliding friction
        body_mass = {}  # body name -> (low, high) kg; its inertia scales with it
        box_size = {}  # box geom name -> (low, high) m of its first edge (the others keep their ratio to it)
        actuator_gain = {}  # position actuator name -> (low, high) factor on its kp and kv
        joint_damping = {}  # joint name -> (low, high) factor on its damping
        action_delay = (0, 0)  # decisions (integers): a world acts on the command of that many decisions ago
        push_body = ""  # a body on a free joint (the cube) whose x, y velocity gets a kick every push_interval
        push_interval = 0  # decisions between two kicks of one world (0 = never)
        push_velocity = 0.0  # m/s: each kick is uniform in +-this, in x and in y
        # the ramp (training only; evaluations use the full ranges): a strength s in [0, 1] draws every value as
        # model value + s x (draw - model value), a world's delay with probability s, the noise times s
        ramp_from = 1.0  # s at the first step (1 = the full ranges from the start)
        ramp_steps = 0  # env steps from s = 0 to 1 while the success below holds (0 = s stays at ramp_from)
        ramp_success = 0.5  # s grows only while this share of the finished episodes succeeds (a running mean)
        ramp_metric = "grasp_success"  # the task's episode outcome that counts as a success

    class observations:
        policy = []  # term names, concatenated in this order into the "policy" group
        critic = []  # the "critic" group (privileged terms allowed); empty = the policy terms

    class normalization:
        class obs_scales:
            pass

        clip_observations = 100.0
        minmax = False  # map every observation to [0, 1] with the bounds below (the paper's min-max scaling)
        minmax_bounds = {}  # term -> (low, high), per entry or broadcast

    class noise:
        add_noise = False
        noise_level = 1.0

        class noise_scales:
            pass

    class viewer:
        camera = "overview"
        width = 640
        height = 480
        env_id = 0  # the env the window shows when a script runs without --headless (--viewer_env)
        real_time = True  # the window paces the run to the env's time (train.py: as fast as it runs; F toggles)


class BaseTaskCfgPPO(BaseConfig):
    """Train config: the fields that become rsl-rl-lib 5's OnPolicyRunner dict (see to_rsl_rl_dict)."""

    seed = 1
    runner_class_name = "grasp_gym.rl.runner:GraspGymRunner"

    class actor:
        class_name = "MLPModel"
        hidden_dims = [256]
        activation = "relu"
        obs_normalization = True

        class distribution_cfg:
            class_name = "GaussianDistribution"
            # tuned: 1.0 (rsl-rl's default) with actions clipped at +-1 is mostly noise for a 5 cm cube; on the H200
            # SNN+CRL grasped 0.1 % with 1.0 and 81.3 % with 0.5 at ~21 M env steps (before the grip_vel fix;
            # results/2026-12-13_h200_gripvel_bug/)
            init_std = 0.5
            std_type = "scalar"
            # [low, high] the learnt std is clamped to (rsl-rl's default); entropy can grow a std far past the +-1
            # action clip, where sampled actions are bang-bang noise (results/2026-12-25_cpu_pick_static/). A clamp
            # passes no gradient: a cap at init_std freezes every dim that once grew
            # (results/2026-12-25_h200_pick_std_cap/)
            std_range = [1e-6, 1e6]

    class critic:
        class_name = "MLPModel"
        hidden_dims = [256]
        activation = "relu"
        obs_normalization = True

    class algorithm:
        # rsl-rl's PPO update without host reads; on CUDA each mini-batch step is a replayed CUDA graph (235 -> 64 ms
        # per update at 8192 envs on an H100, docs/performance.md). "PPO" selects rsl-rl's own class.
        class_name = "grasp_gym.algorithms.graphed_ppo:GraphedPPO"
        cuda_graph = True  # GraphedPPO only: False launches the same step eagerly
        cuda_graph_act = False  # GraphedPPO only: the rollout's act replayed as one CUDA graph (act_graph.py)
        # GraphedPPO only: None = the critic steps at the actor's KL-adapted rate (rsl-rl); a number = its own fixed one
        critic_learning_rate = None
        diagnostics_interval = 5  # GraphedPPO only: updates between training diagnostics (docs/diagnostics.md); 0 = off
        # GraphedPPO only: a loss on action means beyond +-bounds_soft_bound (the env clips at control.clip_actions = 1)
        bounds_loss_coef = 0.0
        bounds_soft_bound = 1.0
        value_loss_coef = 1.0
        # tuned: rsl-rl's default True clips each value update to +-clip_param (0.2) in absolute units, against
        # values of order 300 here; with it off 9 of 10 seeds over the four configs grasp in >= 90 % of episodes,
        # against 2 of 12 with it on (H100; results/2026-12-14_h100_2x2/, and the clipped runs in
        # results/2026-12-13_h100_value_clip_on/)
        use_clipped_value_loss = False
        clip_param = 0.2
        entropy_coef = 0.005
        num_learning_epochs = 5
        num_mini_batches = 4
        learning_rate = 1.0e-3
        schedule = "adaptive"
        gamma = 0.99
        lam = 0.95
        desired_kl = 0.01
        max_grad_norm = 1.0

    class runner:
        num_steps_per_env = 24
        max_iterations = 1500
        cpu_max_iterations = 30  # used on the CPU when --max_iterations is not given (a short, visible run)
        save_interval = 50
        obs_groups = {"actor": ["policy"], "critic": ["critic"]}
        logger = "tensorboard"
        # rsl-rl's per-step NaN check is a host sync; the env resets non-finite worlds before it builds the
        # observations (tested; 0 NaN observations in benchmark.py's soak), so it is off by default
        check_for_nan = False
        torch_compile_mode = None
        experiment_name = None  # runs go to logs/<experiment_name>/; None: the registered task's name
        run_name = ""
        resume = False
        load_run = -1  # -1 = last run
        checkpoint = -1  # -1 = last saved model
        resume_path = None  # filled by the registry
