"""The tasks users can pass to --task: importing this package registers them, each robot's folder its own."""

import grasp_gym.envs.franka  # noqa: F401  (registers the Franka tasks)
