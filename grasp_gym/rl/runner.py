"""GraspGymRunner: rsl-rl-lib 5's OnPolicyRunner that loads checkpoints safely, checkpoints the env's own state
(curriculum counters), keeps its per-step episode bookkeeping on the device and saves on Ctrl-C."""

from __future__ import annotations

import os

from rsl_rl.runners import OnPolicyRunner

from grasp_gym.rl.checkpoint_fit import misfit_message
from grasp_gym.rl.checkpoints import CheckpointError, load_checkpoint
from grasp_gym.rl.device_logger import DeviceEpisodeLogger

# What load restores (as rsl-rl-lib 5.5's OnPolicyRunner.load does): actor and critic state dicts (their
# EmpiricalNormalization obs normalizers and the action std are submodules/parameters, so they come along), the
# optimizer state (and alg.learning_rate from it, so the adaptive schedule continues) and the iteration. Not
# restored: RNG states, the logger's step/time totals and reward buffers, the env's episode_length_buf. The env
# state added here covers what the env itself decides to checkpoint.

# optimizer flags that depend on the device the optimizer was built for, not on the training state
_DEVICE_FLAGS = ("capturable", "foreach", "fused")


class GraspGymRunner(OnPolicyRunner):
    """OnPolicyRunner whose checkpoints carry env.state_dict() under infos["env_state"].

    Iteration numbers: model_<N>.pt holds the state after iteration N; a run resumed from it runs iteration N + 1
    next, so no checkpoint name is written twice with different contents (grasp_gym/rl/checkpoints.py)."""

    def __init__(self, env, train_cfg: dict, log_dir: str | None = None, device: str = "cpu") -> None:
        """rsl-rl's runner; its logger swapped for the sync-free DeviceEpisodeLogger."""
        super().__init__(env, train_cfg, log_dir=log_dir, device=device)
        self.logger = DeviceEpisodeLogger.from_logger(self.logger)
        self.logger.diagnostics_source = self.alg  # GraphedPPO's take_diagnostics(); other algorithms have none
        self.saved_on_interrupt: str | None = None  # the checkpoint a Ctrl-C left (save_last_completed)
        self.task_name: str | None = None  # the registered task (registry.make_runner): saved in checkpoints

    def add_git_repo_to_log(self, path: str) -> None:
        """Store the git state of the checkout holding path in the run folder (rsl-rl keeps a list of them)."""
        self.logger.add_git_repo(path)

    def learn(self, num_learning_iterations: int, init_at_random_ep_len: bool = False) -> None:
        """rsl-rl's learn(); Ctrl-C saves the last completed iteration, and the TensorBoard writer is flushed at
        the end (a SummaryWriter flushes every 10 s; experiment.py reads the scalars right after the process)."""
        if self.logger.last_iteration is not None:  # resumed (or learning again): continue after the last one
            self.current_learning_iteration = self.logger.last_iteration + 1
        try:
            super().learn(num_learning_iterations, init_at_random_ep_len=init_at_random_ep_len)
        except KeyboardInterrupt:
            self.saved_on_interrupt = self.save_last_completed()
            raise
        finally:
            writer = self.logger.writer
            if writer is not None and callable(getattr(writer, "flush", None)):
                writer.flush()

    def save_last_completed(self) -> str | None:
        """Checkpoint of the last completed iteration N as model_<N>.pt in the run folder; returns its path.

        Nothing is written when no iteration has completed, or when model_<N>.pt exists already (saved at its
        save_interval: it holds exactly that state, while the one in memory may hold part of iteration N + 1)."""
        it = self.logger.last_iteration
        if it is None or self.logger.log_dir is None:
            return None
        path = os.path.join(self.logger.log_dir, f"model_{it}.pt")
        if not os.path.exists(path):
            self.current_learning_iteration = it
            self.save(path)
        return path

    def save(self, path: str, infos: dict | None = None) -> None:
        """Save models, optimizer, iteration and (if the env has state_dict()) the env state to path."""
        infos = dict(infos) if infos else {}
        if self.task_name:
            infos["task"] = self.task_name  # a checkpoint that does not fit another task says which one it is
        state_dict = getattr(self.env, "state_dict", None)
        if callable(state_dict):
            infos["env_state"] = state_dict()
        super().save(path, infos or None)

    def load(
        self, path: str, load_cfg: dict | None = None, strict: bool = True, map_location: str | None = None
    ) -> dict | None:
        """Load a checkpoint (weights_only, onto this runner's device unless map_location says otherwise); restores
        the env state too unless load_cfg is given without "env_state": True. CheckpointError (one line) when the
        file is unsafe, corrupt, or does not fit this task's models."""
        loaded = load_checkpoint(path, map_location or self.device)
        self._fit_optimizer_flags(loaded)
        try:
            load_iteration = self.alg.load(loaded, load_cfg, strict)
        except (RuntimeError, KeyError, ValueError, IndexError) as err:
            reason = next((line.strip() for line in str(err).splitlines() if line.strip()), type(err).__name__)
            models = {name: getattr(self.alg, name) for name in ("actor", "critic") if hasattr(self.alg, name)}
            raise CheckpointError(misfit_message(path, self.task_name, loaded, models, reason)) from None
        if load_iteration:
            self.current_learning_iteration = self.logger.last_iteration = int(loaded["iter"])
        infos = loaded["infos"]
        wanted = load_cfg is None or bool(load_cfg.get("env_state"))
        load_state_dict = getattr(self.env, "load_state_dict", None)
        if wanted and infos and "env_state" in infos and callable(load_state_dict):
            load_state_dict(infos["env_state"])
        return infos

    def _fit_optimizer_flags(self, loaded: dict) -> None:
        """Give the saved optimizer param groups this optimizer's device flags: a checkpoint of a capturable CUDA
        Adam (foreach, capturable) must load into a CPU one, and the other way round."""
        optimizer = getattr(self.alg, "optimizer", None)
        saved = loaded.get("optimizer_state_dict", {}).get("param_groups")
        if optimizer is None or not isinstance(saved, list):
            return
        for saved_group, group in zip(saved, optimizer.param_groups):
            for key in _DEVICE_FLAGS:
                if key in group:
                    saved_group[key] = group[key]
