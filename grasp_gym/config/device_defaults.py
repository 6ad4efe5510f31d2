"""The sizes a config takes on the CPU: fewer envs and iterations, so a run without a GPU is short and visible."""

from __future__ import annotations


def fit_to_device(env_cfg, train_cfg, device: str) -> list[str]:
    """On the CPU, cap env.num_envs at env.cpu_num_envs and runner.max_iterations at runner.cpu_max_iterations
    (where the configs have them; either may be None); returns what was capped, for the user to read."""
    if not str(device).startswith("cpu"):
        return []
    capped = []
    if env_cfg is not None and getattr(env_cfg.env, "cpu_num_envs", None):
        if env_cfg.env.num_envs > env_cfg.env.cpu_num_envs:
            env_cfg.env.num_envs = env_cfg.env.cpu_num_envs
            capped.append(f"{env_cfg.env.num_envs} envs (--num_envs to change)")
    runner = getattr(train_cfg, "runner", None)
    if runner is not None and getattr(runner, "cpu_max_iterations", None):
        if runner.max_iterations > runner.cpu_max_iterations:
            runner.max_iterations = runner.cpu_max_iterations
            capped.append(f"{runner.max_iterations} iterations (--max_iterations to change)")
    return capped
