"""EpisodeStats: per-env episode sums and flags, averaged over the episodes that end in a log window."""

from __future__ import annotations

import torch


class EpisodeStats:
    """Device-side episode bookkeeping with no host sync; emits window means every log_interval steps."""

    def __init__(
        self,
        names: list,
        num_envs: int,
        device: torch.device,
        log_interval: int,
        metric_names: list = (),
        logs_assisted: bool = False,
    ) -> None:
        self.names = list(names)
        self.log_interval = max(int(log_interval), 1)
        # one row per name: the end-of-episode bookkeeping is a few whole-matrix ops, not a few per name
        self._running = torch.zeros(len(self.names), num_envs, device=device)
        self.running = {k: self._running[i] for i, k in enumerate(self.names)}  # row views
        # the sums of the episode each env finished last, kept past the reset that clears _running (evaluation
        # reads them where dones): a buffer written in place, like everything a recorded step touches
        self.finished = torch.zeros_like(self._running)
        self._window = torch.zeros(len(self.names), device=device)
        self._last = torch.zeros(len(self.names), device=device)
        self.window_episodes = torch.zeros((), device=device)
        self.window_nonfinite = torch.zeros((), device=device)
        # episodes begun in a training aid's start (envs/franka/pre_grasp.py), set by the task's reset: the metrics
        # (success flags) count the other episodes alone, so they stay the rate of the task's own start
        self.assisted = torch.zeros(num_envs, dtype=torch.bool, device=device)
        self._is_metric = torch.tensor([name in metric_names for name in self.names], device=device)
        self.window_assisted = torch.zeros((), device=device)
        self.logs_assisted = logs_assisted  # a task with such starts: the log gives their share

    def add(self, name: str, value: torch.Tensor) -> None:
        """Add a per-env value (a reward term) to its running episode sum."""
        self.running[name] += value

    def accumulate_metrics(self, metrics: dict) -> None:
        """Keep the per-env episode maximum of each metric (flags: reached at least once)."""
        own = (~self.assisted).float()
        for name, value in metrics.items():
            torch.maximum(self.running[name], value.float() * own, out=self.running[name])

    def finish(self, done: torch.Tensor, nonfinite: torch.Tensor) -> None:
        """Move the episodes ending now (done mask) into the window and `finished`, and clear their running values."""
        torch.where(done, self._running, self.finished, out=self.finished)
        d = done.float()
        self._window += self._running @ d
        self._running.mul_(1.0 - d)
        self.window_episodes += d.sum()
        self.window_assisted += (d * self.assisted.float()).sum()
        self.window_nonfinite += nonfinite.float().sum()

    def discard(self, mask: torch.Tensor) -> None:
        """Drop the running values of the envs in mask (episodes restarted outside a step: reset(), reset_idx())."""
        self._running.masked_fill_(mask, 0.0)

    def log_dict(self, step: int, step_log) -> dict:
        """Every log_interval steps: window means (last value where no episode ended) plus step_log()."""
        if step % self.log_interval != 0:
            return {}
        # a metric's episodes are those of the task's own start; a reward term's are all
        own = self.window_episodes - self.window_assisted
        episodes = torch.where(self._is_metric, own, self.window_episodes)
        means = torch.where(episodes > 0, self._window / episodes.clamp(min=1.0), self._last)
        self._last.copy_(means)  # in place: a recorded step graph holds these buffers
        self._window.zero_()
        out = {}
        for i, name in enumerate(self.names):
            out[name if name.startswith(("rew_", "Success/", "Episode/")) else f"rew_{name}"] = means[i]
        out["Sim/nonfinite_resets"] = self.window_nonfinite.clone()
        out["Episode/finished"] = self.window_episodes.clone()
        if self.logs_assisted:
            out["Episode/assisted_share"] = self.window_assisted / self.window_episodes.clamp(min=1.0)
        self.window_episodes.zero_()
        self.window_assisted.zero_()
        self.window_nonfinite.zero_()
        out.update(step_log())
        return out
