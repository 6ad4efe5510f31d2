seed: 1
runner_class_name: grasp_gym.utils.runner:GraspGymRunner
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
critic:
  class_name: grasp_gym.modules.spiking:SpikingModel
  hidden_dims:
  - 256
  activation: relu
  obs_normalization: true
  snn_timesteps: 8
algorithm:
  class_name: grasp_gym.algorithms.graphed_ppo:GraphedPPO
  cuda_graph: true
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
  max_iterations: 300
  cpu_max_iterations: 30
  save_interval: 25
  obs_groups:
    actor:
    - policy
    critic:
    - critic
  logger: tensorboard
  check_for_nan: false
  torch_compile_mode: null
  experiment_name: franka_grasp_snn
  run_name: exp12140427_seed1
  resume: false
  load_run: -1
  checkpoint: -1
  resume_path: null
