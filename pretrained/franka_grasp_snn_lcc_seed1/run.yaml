# franka_grasp_snn_lcc_seed1: where model_260.pt came from (provenance), its evaluation over 1000 episodes on the
# card that trained it, and the run's full env and train configs (pretrained/README.md)
provenance:
  task: franka_grasp_snn_lcc
  seed: 1
  card: NVIDIA H200
  git_commit: 5126fa43c492e32d5a4a307cf3e25a75c0a5a09a
  checkpoint: model_260.pt
  concurrent_runs: 2
  iterations: 261
  train_s: 240.3
  command: python scripts/speedrun.py --task franka_grasp_snn_lcc --seed 1 --headless
    --max_train_s 240 --chunk 50 --keep_training --max_iterations 3000 --save_best
    --set train.actor.encoder_low=-1.5 --set train.actor.encoder_high=1.5 --set train.critic.encoder_low=-1.5
    --set train.critic.encoder_high=1.5 --set train.runner.experiment_name=franka_grasp_snn_lcc_narrow
  overrides:
  - train.actor.encoder_low=-1.5
  - train.actor.encoder_high=1.5
  - train.critic.encoder_low=-1.5
  - train.critic.encoder_high=1.5
  - train.runner.experiment_name=franka_grasp_snn_lcc_narrow
evaluation:
  episodes: 1000
  num_envs: 1000
  episode_length_s: 10.0
  mean_return: 2898.605
  std_return: 977.2209238319648
  terminated: 98
  mean_return_grip_geom: 260.82215625
  mean_return_pose: 95.4336484375
  mean_return_pose_penalty: -15.149291015625
  mean_return_prox_align: 1329.9635
  mean_return_task: 1227.535
  grasp_successes: 910
  grasp_rate: 0.91
  grasp_ci:
  - 0.8906582073569279
  - 0.926203850684917
  lift_successes: 9
  lift_rate: 0.009
  lift_ci:
  - 0.0047420606674770625
  - 0.01701581616533807
  mean_time_to_grasp_s: 1.6849890109890109
  steps: 500
  wall_s: 3.53881993899995
  episodes_per_s: 282.5800739335142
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
  control:
    clip_actions: 1.0
    mode: ee
    pos_scale: 0.05
    rot_scale: 0.1
    joint_scale: 0.05
    ik_damping: 0.05
  rewards:
    scales:
      prox_align: 1.0
      grip_geom: 1.0
      task: 1.0
      pose: 1.0
      pose_penalty: 1.0
      lift: 0.0
      action_rate: 0.0
    only_positive_rewards: false
    alpha:
    - 1.0
    - 1.0
    - 2.0
    - 1.0
    kappa:
    - 3.0
    - 5.0
    - 10.0
    - 5.0
    beta:
    - 0.1
    - 0.3
    - 0.5
    xi:
    - 50.0
    - 10.0
    - 50.0
    gamma: 1.0
    varsigma: 5.0
    delta:
    - 0.25
    - 0.25
    vartheta:
    - 3.0
    - 1.0
    - 1.0
    penalty_lambda: 0.1
    g_open: 0.08
    close_radius: 0.02
    squeeze_margin: 0.002
    width_tolerance: 0.008
    lift_height: 0.04
  curriculum:
    enabled: true
    stages:
    - until_step: 2000
      weights:
        prox_align: 1.0
        grip_geom: 0.3
        task: 0.5
        pose: 1.0
    - until_step: null
      weights:
        prox_align: 0.7
        grip_geom: 1.0
        task: 1.0
        pose: 0.5
    blend_steps: 0
    dead_zone:
      enabled: true
      hold_steps: 50
      align_gain: 1.5
      grasp_gain: 0.5
      align_terms:
      - prox_align
      - grip_geom
      grasp_terms:
      - task
      - pose
      near: 0.05
      rise: 0.03
      margin: 0.01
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
  observations:
    policy:
    - grip_pos
    - cube_pos
    - delta
    - grip_yaw_rel
    - grip_tilt
    - finger_pos
    - grip_vel
    critic:
    - grip_pos
    - cube_pos
    - delta
    - grip_yaw_rel
    - grip_tilt
    - finger_pos
    - grip_vel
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
      pad_contacts:
      - 0.0
      - 1.0
      cube_lin_vel:
      - -2.0
      - 2.0
      cube_size:
      - 0.03
      - 0.07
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
  success:
    hold_steps: 10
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
    snn_timesteps: 8
    encoder: lcc
    encoder_low: -1.5
    encoder_high: 1.5
  critic:
    class_name: grasp_gym.modules.spiking:SpikingModel
    hidden_dims:
    - 256
    activation: relu
    obs_normalization: true
    snn_timesteps: 8
    encoder: lcc
    encoder_low: -1.5
    encoder_high: 1.5
  algorithm:
    class_name: grasp_gym.algorithms.graphed_ppo:GraphedPPO
    cuda_graph: true
    cuda_graph_act: false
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
    experiment_name: franka_grasp_snn_lcc_narrow
    run_name: ''
    resume: false
    load_run: -1
    checkpoint: -1
    resume_path: null
