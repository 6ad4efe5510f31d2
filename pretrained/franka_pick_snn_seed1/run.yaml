# franka_pick_snn_seed1: where model_999.pt came from (provenance), its evaluation over 1000 episodes on the card that
# trained it, and the run's full env and train configs at that commit (pretrained/README.md)
provenance:
  task: franka_pick_snn
  seed: 1
  card: NVIDIA H100 80GB HBM3
  git_commit: d0dd19f3ff79f5bb3136dad96f0d2d43570a44f5
  checkpoint: model_999.pt
  concurrent_runs: 1
  iterations: 1000
  train_s: 243.8
  command: python scripts/speedrun.py --task franka_pick_snn --seed 1 --max_iterations 1000 --metric pick (through results/2026-12-22_h100_seeds/next_gpu/sweep.sh)
  overrides: []
  results: results/2026-12-25_h100_h200_pick/
evaluation:
  episodes: 1000
  num_envs: 1000
  episode_length_s: 10.0
  mean_return: 7025.3245
  std_return: 70.2383776844878
  terminated: 0
  mean_return_goal: 1757.5265
  mean_return_grip_geom: 352.013125
  mean_return_lift: 923.0093125
  mean_return_pose: 88.98259375
  mean_return_pose_penalty: -22.7698671875
  mean_return_prox_align: 1606.507875
  mean_return_task: 2320.055
  grasp_successes: 1000
  grasp_rate: 1.0
  grasp_ci:
  - 0.996173241514445
  - 1.0
  lift_successes: 1000
  lift_rate: 1.0
  lift_ci:
  - 0.996173241514445
  - 1.0
  pick_successes: 1000
  pick_rate: 1.0
  pick_ci:
  - 0.996173241514445
  - 1.0
  placed_static_successes: 246
  placed_static_rate: 0.246
  placed_static_ci:
  - 0.22031215328683612
  - 0.2736318400238259
  mean_time_to_grasp_s: 0.92188
  mean_time_to_pick_s: 1.03402
  steps: 500
  wall_s: 2.1595204160000776
  episodes_per_s: 463.0657772859713
env_cfg:
  env:
    num_envs: 8192
    num_observations: 18
    num_actions: 7
    episode_length_s: 10.0
    cpu_num_envs: 64
    log_interval: 24
    bootstrap_terminations: false
    fall_margin: 0.05
  sim:
    dt: 0.01
    decimation: 2
    integrator: implicitfast
    solver: newton
    iterations: 4
    ls_iterations: 8
    nconmax: 24
    njmax: 192
    use_cuda_graph: true
    capture_env_step: true
    compile_env_step: auto
    gravity:
    - 0.0
    - 0.0
    - -9.81
    overflow_check_interval: 100
  asset:
    file: '{GRASP_GYM_ROOT_DIR}/resources/robots/franka/grasp_scene.xml'
  init_state:
    default_joint_angles: {}
    joint_noise: 0.1
    cube_region:
      x:
      - 0.4
      - 0.65
      y:
      - -0.2
      - 0.2
      yaw:
      - -0.7853981633974483
      - 0.7853981633974483
    pre_grasp:
      share: 0.25
      grid_x:
      - 0.45
      - 0.525
      - 0.6
      grid_y:
      - -0.15
      - 0.0
      - 0.15
      grid_z:
      - 0.0
      - 0.08
      - 0.16
      offset: 0.005
      yaw_noise: 0.1
    goal_region:
      x:
      - 0.4
      - 0.65
      y:
      - -0.2
      - 0.2
      z:
      - 0.05
      - 0.3
  control:
    clip_actions: 1.0
    mode: ee
    pos_scale: 0.05
    rot_scale: 0.1
    joint_scale: 0.05
    ik_damping: 0.05
  rewards:
    only_positive_rewards: false
    action_rate:
      scale: 0.0
    prox_align:
      scale: 1.0
      distance_weight: 1.0
      distance_sharpness: 3.0
      xy_alignment_weight: 1.0
      xy_alignment_sharpness: 5.0
      pad_midpoint_weight: 2.0
      pad_midpoint_sharpness: 10.0
      axis_offset_weight: 1.0
      axis_offset_sharpness: 5.0
    grip_geom:
      scale: 1.0
      level_pads_weight: 0.1
      level_pads_sharpness: 50.0
      pad_height_weight: 0.3
      pad_height_sharpness: 10.0
      opening_weight: 0.5
      opening_sharpness: 50.0
      open_width: 0.08
      close_radius: 0.02
      open_ramp: 0.02
    task:
      scale: 1.0
      grasp_weight: 1.0
      grasp_bonus: 5.0
    pose:
      scale: 1.0
      verticality_weight: 0.25
      yaw_alignment_weight: 0.25
      yaw_alignment_sharpness: 3.0
    pose_penalty:
      scale: 1.0
      yaw_misalignment_weight: 1.0
      tilt_weight: 1.0
      penalty_factor: 0.1
    lift:
      scale: 2.0
    goal:
      scale: 4.0
      sharpness: 5.0
  curriculum:
    enabled: true
    stages:
    - until_step: 2000
      weights:
        prox_align: 1.0
        grip_geom: 0.3
        task: 0.5
        pose: 1.0
        lift: 0.5
        goal: 0.5
    - until_step: null
      weights:
        prox_align: 0.7
        grip_geom: 1.0
        task: 1.0
        pose: 0.5
        lift: 1.0
        goal: 1.0
    blend_steps: 0
    dead_zone:
      enabled: true
      hold_steps: 50
      near: 0.05
      rise: 0.03
      margin: 0.01
      term_gains:
        prox_align: 1.5
        grip_geom: 1.5
        task: 0.5
        pose: 0.5
  domain_rand:
    enabled: false
    geom_friction: {}
    body_mass: {}
    box_size: {}
    actuator_gain: {}
    joint_damping: {}
    action_delay:
    - 0
    - 0
    push_body: ''
    push_interval: 0
    push_velocity: 0.0
    ramp_from: 1.0
    ramp_steps: 0
    ramp_success: 0.5
    ramp_metric: grasp_success
  observations:
    policy:
    - grip_pos
    - delta
    - goal_delta
    - grip_yaw_rel
    - grip_tilt
    - finger_pos
    - grip_vel
    critic:
    - grip_pos
    - delta
    - goal_delta
    - grip_yaw_rel
    - grip_tilt
    - finger_pos
    - grip_vel
    - cube_pos
    - goal_pos
    - arm_qpos
    - pad_contacts
    - cube_lin_vel
  normalization:
    obs_scales:
      grip_vel: 0.5
    clip_observations: 100.0
    minmax: false
    minmax_bounds:
      grip_pos:
      - - 0.0
        - -0.6
        - -0.05
      - - 0.9
        - 0.6
        - 0.9
      grip_tilt:
      - -1.0
      - 1.0
      finger_pos:
      - 0.0
      - 0.04
      grip_vel:
      - -2.0
      - 2.0
      arm_qpos:
      - -3.1
      - 3.8
      cube_pos:
      - - 0.2
        - -0.45
        - -0.05
      - - 0.9
        - 0.45
        - 0.5
      delta:
      - - -0.8
        - -0.8
        - -0.9
      - - 0.8
        - 0.8
        - 0.9
      grip_yaw_rel:
      - -1.0
      - 1.0
      pad_contacts:
      - 0.0
      - 1.0
      cube_lin_vel:
      - -2.0
      - 2.0
      cube_size:
      - 0.03
      - 0.07
      goal_delta:
      - - -0.5
        - -0.6
        - -0.1
      - - 0.5
        - 0.6
        - 0.5
      goal_pos:
      - - 0.3
        - -0.3
        - 0.0
      - - 0.8
        - 0.3
        - 0.4
  noise:
    add_noise: false
    noise_level: 1.0
    noise_scales:
      grip_pos: 0.002
      cube_pos: 0.002
      delta: 0.002
  viewer:
    camera: overview
    width: 640
    height: 480
    env_id: 0
    real_time: true
    goal_marker_radius: 0.012
  success:
    hold_steps: 10
    squeeze_margin: 0.002
    width_tolerance: 0.008
    lift_height: 0.04
    goal_tolerance: 0.025
    static_joint_speed: 0.2
train_cfg:
  seed: 1
  runner_class_name: grasp_gym.rl.runner:GraspGymRunner
  actor:
    class_name: grasp_gym.modules.spiking:SpikingModel
    hidden_dims:
    - 256
    activation: relu
    obs_normalization: true
    distribution_cfg:
      class_name: GaussianDistribution
      init_std: 0.5
      std_type: scalar
    snn:
      timesteps: 8
      lam: 0.5
      resistance: 1.0
      v_threshold: 1.0
      reset: hard
      readout: mean
      surrogate: atan
      surrogate_slope: 2.0
      encoder: direct
      encoder_low: -1.5
      encoder_high: 1.5
      input_gain: 2.0
      compile: auto
  critic:
    class_name: grasp_gym.modules.spiking:SpikingModel
    hidden_dims:
    - 256
    activation: relu
    obs_normalization: true
    snn:
      timesteps: 8
      lam: 0.5
      resistance: 1.0
      v_threshold: 1.0
      reset: hard
      readout: mean
      surrogate: atan
      surrogate_slope: 2.0
      encoder: direct
      encoder_low: -1.5
      encoder_high: 1.5
      input_gain: 2.0
      compile: auto
    value_normalization: true
  algorithm:
    class_name: grasp_gym.algorithms.graphed_ppo:GraphedPPO
    cuda_graph: true
    cuda_graph_act: false
    critic_learning_rate: null
    diagnostics_interval: 5
    bounds_loss_coef: 0.0
    bounds_soft_bound: 1.0
    value_loss_coef: 1.0
    use_clipped_value_loss: false
    clip_param: 0.2
    entropy_coef: 0.005
    num_learning_epochs: 5
    num_mini_batches: 4
    learning_rate: 0.001
    schedule: adaptive
    gamma: 0.99
    lam: 0.95
    desired_kl: 0.01
    max_grad_norm: 1.0
  runner:
    num_steps_per_env: 24
    max_iterations: 1500
    cpu_max_iterations: 30
    save_interval: 50
    obs_groups:
      actor:
      - policy
      critic:
      - critic
    logger: tensorboard
    check_for_nan: false
    torch_compile_mode: null
    experiment_name: franka_pick_snn
    run_name: ''
    resume: false
    load_run: -1
    checkpoint: -1
    resume_path: null
