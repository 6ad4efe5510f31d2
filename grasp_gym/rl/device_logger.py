"""DeviceEpisodeLogger: rsl-rl's Logger with its per-step episode bookkeeping kept on the device.

rsl-rl-lib 5's Logger.process_env_step runs `(dones > 0).nonzero()` and `.cpu()` on every env step to append the
returns of finished episodes to a 100-long deque: two host-device syncs per step that stop the host from queueing
the next step while the GPU works. Here the last 100 finished returns and lengths live in a device ring buffer
written with a scatter (no sync); the deques rsl-rl's log() averages are filled from it once per iteration.
"""

from __future__ import annotations

import os

import git
import torch
from rsl_rl.utils.logger import Logger

from grasp_gym.rl.dead_start import dead_start_verdict
from grasp_gym.rl.diagnostics_log import console_block, read_record, write_scalars


class DeviceEpisodeLogger(Logger):
    """Same logs as Logger; the rewbuffer/lenbuffer deques are refreshed from device rings at log time."""

    @classmethod
    def from_logger(cls, logger: Logger) -> DeviceEpisodeLogger:
        """Take over a constructed Logger (its config, writer state and buffers) and add the device rings."""
        new = cls.__new__(cls)
        new.__dict__.update(logger.__dict__)
        new.rnd = bool(logger.cfg["algorithm"].get("rnd_cfg"))  # RND's extra buffers: rsl-rl's own bookkeeping
        new.last_iteration = None  # the last iteration log() was called for (the runner's completed iteration)
        # rsl-rl stores the git state of its own install: keep it only where a checkout tracks it (a clone of
        # rsl-rl installed with -e), not a pip install, even one in a venv inside our checkout (.venv/)
        new.git_status_repos = [p for p in logger.git_status_repos if _tracked_by_a_checkout(p)]
        new._init_rings()
        new.diagnostics_source = None  # the algorithm whose take_diagnostics() is read at log time (the runner's)
        new.diagnostics_history = []  # every measured record, also without a writer (speedrun.py keeps them)
        new.last_episode_log = None  # the env's last non-empty extras["episode"], device tensors
        new.early_warning = None  # the dead-start verdict, once the history reaches its check iteration
        return new

    def add_git_repo(self, path: str) -> None:
        """Also store the git state of the checkout holding path (skipped where no checkout tracks it)."""
        if _tracked_by_a_checkout(path) and path not in self.git_status_repos:
            self.git_status_repos.append(path)

    def _init_rings(self) -> None:
        self.ring_size = self.rewbuffer.maxlen
        dev = self.cur_reward_sum.device
        # one spare slot at the end takes the writes of envs whose episode did not end
        self._ring_return = torch.zeros(self.ring_size + 1, device=dev)
        self._ring_length = torch.zeros(self.ring_size + 1, device=dev)
        self._ring_next = torch.zeros((), dtype=torch.long, device=dev)
        self._ring_filled = torch.zeros((), dtype=torch.long, device=dev)

    def process_env_step(self, rewards, dones, extras, intrinsic_rewards=None) -> None:
        """Like Logger.process_env_step, without a host sync (with RND: rsl-rl's own)."""
        if extras.get("episode"):
            self.last_episode_log = extras["episode"]
        if self.rnd:
            super().process_env_step(rewards, dones, extras, intrinsic_rewards)
            return
        if self.writer is None:
            return
        if "episode" in extras:
            self.ep_extras.append(extras["episode"])
        elif "log" in extras:
            self.ep_extras.append(extras["log"])
        self.cur_reward_sum += rewards
        self.cur_episode_length += 1
        done = dones.reshape(-1) > 0
        rank = torch.cumsum(done.long(), dim=0) - 1  # order of the finished episodes, in env order like the deque
        finished = rank[-1] + 1
        # of more than ring_size finishing at once, the deque keeps the last ring_size: so do we (distinct slots)
        keep = done & (rank >= finished - self.ring_size)
        slot = torch.where(keep, (self._ring_next + rank) % self.ring_size, self.ring_size)
        self._ring_return.scatter_(0, slot, self.cur_reward_sum)
        self._ring_length.scatter_(0, slot, self.cur_episode_length)
        self._ring_next = (self._ring_next + finished) % self.ring_size
        self._ring_filled = torch.clamp(self._ring_filled + finished, max=self.ring_size)
        self.cur_reward_sum.masked_fill_(done, 0.0)
        self.cur_episode_length.masked_fill_(done, 0.0)

    def sync_buffers(self) -> None:
        """Fill rewbuffer/lenbuffer from the rings (one host copy)."""
        filled = int(self._ring_filled.item())
        # until the ring wraps the valid slots are 0..filled-1; once full, all of them
        self.rewbuffer.clear()
        self.rewbuffer.extend(self._ring_return[:filled].tolist())
        self.lenbuffer.clear()
        self.lenbuffer.extend(self._ring_length[:filled].tolist())

    def log(self, it: int, *args, **kwargs) -> None:
        """rsl-rl's log() of iteration it (called once it completed), after the deques are brought up to date."""
        self.last_iteration = it
        if self.writer is not None and not self.rnd:
            self.sync_buffers()
        super().log(it, *args, **kwargs)
        self._log_diagnostics(it)

    def _log_diagnostics(self, it: int) -> None:
        """Read the algorithm's diagnostics of this iteration, if it measured any: history, scalars, console."""
        take = getattr(self.diagnostics_source, "take_diagnostics", None)
        diagnostics = take() if take is not None else None
        if not diagnostics:
            return
        record = read_record(it, diagnostics, self.last_episode_log)
        self.diagnostics_history.append(record)
        if self.writer is not None:
            write_scalars(self.writer, record)
            print(console_block(record))
        if self.early_warning is None:
            self.early_warning = dead_start_verdict(self.diagnostics_history)
            if self.early_warning is not None and self.early_warning["dead_start"]:
                print(f"[train] warning: {self.early_warning['message']}", flush=True)


def _tracked_by_a_checkout(path: str) -> bool:
    """True when a git working tree tracks path (a file) or files under it (a folder): lying inside one is not
    enough, since a venv made in the checkout holds installed packages the checkout does not track."""
    try:
        repo = git.Repo(path, search_parent_directories=True)
        return bool(repo.git.ls_files("--", os.path.abspath(path)))
    except (git.InvalidGitRepositoryError, git.NoSuchPathError, git.GitCommandError):
        return False
