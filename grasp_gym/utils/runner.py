"""GraspGymRunner: rsl-rl-lib 5's OnPolicyRunner that also checkpoints the env's own state (curriculum counters)
and keeps its per-step episode bookkeeping on the device (DeviceEpisodeLogger)."""
from __future__ import annotations

from rsl_rl.runners import OnPolicyRunner

from grasp_gym.utils.device_logger import DeviceEpisodeLogger

# What OnPolicyRunner.load already restores on resume (rsl-rl-lib 5.5): actor and critic state dicts (their
# EmpiricalNormalization obs normalizers and the action std are submodules/parameters, so they come along), the
# optimizer state (and alg.learning_rate from it, so the adaptive schedule continues), and "iter" ->
# current_learning_iteration. Not restored: RNG states, the logger's step/time totals and reward buffers, the env's
# episode_length_buf. The env state added here covers what the env itself decides to checkpoint.


class GraspGymRunner(OnPolicyRunner):
    """OnPolicyRunner whose checkpoints carry env.state_dict() under infos["env_state"]."""

    def __init__(self, env, train_cfg: dict, log_dir: str | None = None, device: str = "cpu") -> None:
        """rsl-rl's runner; its logger swapped for the sync-free DeviceEpisodeLogger (not with RND's buffers)."""
        super().__init__(env, train_cfg, log_dir=log_dir, device=device)
        if not train_cfg["algorithm"].get("rnd_cfg"):
            self.logger = DeviceEpisodeLogger.from_logger(self.logger)

    def learn(self, *args, **kwargs) -> None:
        """rsl-rl's learn(); then the TensorBoard writer is flushed. rsl-rl stops only its LogWriters (W&B,
        Neptune), and a SummaryWriter flushes every 10 s, so a process that exits right after learn() could lose
        the last scalars (scripts/experiment.py reads them from the event files)."""
        try:
            super().learn(*args, **kwargs)
        finally:
            writer = self.logger.writer
            if writer is not None and callable(getattr(writer, "flush", None)):
                writer.flush()

    def save(self, path: str, infos: dict | None = None) -> None:
        """Save models, optimizer, iteration and (if the env has state_dict()) the env state to path."""
        infos = dict(infos) if infos else {}
        state_dict = getattr(self.env, "state_dict", None)
        if callable(state_dict):
            infos["env_state"] = state_dict()
        super().save(path, infos or None)

    def load(
        self, path: str, load_cfg: dict | None = None, strict: bool = True, map_location: str | None = None
    ) -> dict | None:
        """Load a checkpoint; restores the env state too unless load_cfg is given without "env_state": True."""
        infos = super().load(path, load_cfg=load_cfg, strict=strict, map_location=map_location)
        wanted = load_cfg is None or bool(load_cfg.get("env_state"))
        load_state_dict = getattr(self.env, "load_state_dict", None)
        if wanted and infos and "env_state" in infos and callable(load_state_dict):
            load_state_dict(infos["env_state"])
        return infos
