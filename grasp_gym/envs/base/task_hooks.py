"""TaskHooks: what a task implements on top of BaseTask, each hook with its default (or the error that names it)."""

from __future__ import annotations

import torch


class TaskHooks:
    """The hooks BaseTask calls in its step skeleton (docs/architecture.md, One env step); a task overrides those
    it needs: _pre_physics_step, _sample_reset_state and _observation_terms always, _reward_<name>(**params) for
    every term of cfg.rewards with a non-zero scale."""

    def _init_buffers(self) -> None:
        """Task buffers (ids, defaults); called before the first reset."""

    def _curriculum_signals(self) -> tuple:
        """(distance, success) per env, the dead zone's signals: a distance in m whose rise away from its episode
        minimum enters the dead zone, and a bool that ends it (the grasp task: d_mid and grasped)."""
        raise NotImplementedError(f"{type(self).__name__} enables curriculum.dead_zone but gives no signals")

    def _pre_physics_step(self, actions: torch.Tensor) -> None:
        raise NotImplementedError(f"{type(self).__name__} must write actions into self.sim.ctrl")

    def _compute_derived(self, after_reset: bool = False) -> None:
        """Derived quantities (poses, distances, contacts) shared by rewards and observations."""

    def _termination(self) -> torch.Tensor:
        """Task terminations besides time-out (per-env bool)."""
        return torch.zeros(self.num_envs, dtype=torch.bool, device=self.device)

    def _sample_reset_state(self, mask: torch.Tensor):
        raise NotImplementedError(f"{type(self).__name__} must sample (qpos, qvel, ctrl) for resets")

    def _on_reset(self, mask: torch.Tensor) -> None:
        """Clear task buffers of the envs in mask."""

    def _episode_outcome(self) -> dict:
        """Per-env results of an episode (success flags, times) handed to evaluation in extras["final"]."""
        return {}

    def _observation_terms(self) -> dict:
        raise NotImplementedError(f"{type(self).__name__} must return its observation terms")

    def _has_assisted_starts(self) -> bool:
        """Whether some training episodes start in a training aid's state (the grasp task's pre-grasp starts): the
        task then marks them in episode_stats.assisted at reset, and the log gives their share."""
        return False

    def _episode_metric_names(self) -> list:
        """Names of per-episode metrics besides reward terms (e.g. success flags)."""
        return []

    def _episode_metrics(self) -> dict:
        """Per-env values this step for the metrics in _episode_metric_names (max over the episode)."""
        return {}

    def _step_log(self) -> dict:
        """Per-step scalars for extras['log'] (curriculum weights, rates)."""
        return {}

    def render_markers(self, env_ids) -> list:
        """Spheres drawn into play.py's video for the worlds env_ids (e.g. goals): [(world, position, radius, rgba)]."""
        return []
