"""rsl-rl plug-ins: the runner, its checkpoints and logger, multi-GPU setup."""
