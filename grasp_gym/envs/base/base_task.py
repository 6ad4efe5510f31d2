"""BaseTask: an rsl-rl VecEnv over one batched MuJoCo Warp simulation, with legged_gym's step skeleton."""

from __future__ import annotations

import math

import torch
from rsl_rl.env import VecEnv
from tensordict import TensorDict

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.curriculum import Curriculum
from grasp_gym.envs.base import live_view, step_recording
from grasp_gym.envs.base.domain_rand import DomainRandomizer, per_world_fields
from grasp_gym.envs.base.episode_resets import EpisodeResets
from grasp_gym.envs.base.episode_stats import EpisodeStats
from grasp_gym.envs.base.observations import ObservationBuilder
from grasp_gym.envs.base.reward_terms import bind_reward_terms
from grasp_gym.envs.base.task_hooks import TaskHooks
from grasp_gym.sim import WarpSim, load_mj_model


class BaseTask(TaskHooks, EpisodeResets, VecEnv):
    """Buffers, decimated stepping, masked resets (EpisodeResets), reward discovery by name and observation groups.

    step/reset run under torch.inference_mode (as rsl-rl's rollout does), so buffers they create can be
    updated in place by any later call, inside or outside a training loop.

    Subclasses implement the hooks of TaskHooks: _pre_physics_step (actions -> sim.ctrl), _compute_derived
    (geometry shared by rewards and observations), _termination, _sample_reset_state, _observation_terms and
    _reward_<name> methods for every reward term of cfg.rewards with a non-zero scale (reward_terms.py).

    State carried from one step to the next is updated in place (``x.add_()``, ``torch.where(..., out=x)``): on
    CUDA the step is recorded once as CUDA graphs, which keep reading the buffers they were recorded with.
    Attributes recomputed every step before anything reads them may be rebound and are listed in step_outputs;
    a step that rebinds anything else is not recorded (a warning names it) and runs eagerly.
    """

    step_outputs: tuple = ("obs_buf", "reset_buf", "time_out_buf", "nonfinite_buf")

    def __init__(self, cfg, sim_device: str = "cpu", headless: bool = True) -> None:
        if cfg.env.num_envs < 1:
            raise ValueError(f"num_envs must be a positive integer, got {cfg.env.num_envs}")
        if cfg.sim.compile_env_step not in ("auto", True, False):
            raise ValueError(f"sim.compile_env_step must be 'auto', true or false, got {cfg.sim.compile_env_step!r}")
        self.cfg = cfg
        self.headless = headless
        self.device = torch.device(sim_device)
        if cfg.env.num_actions is None:
            raise ValueError(f"{type(self).__name__}'s config sets no env.num_actions")
        self.num_envs = int(cfg.env.num_envs)
        self.num_actions = int(cfg.env.num_actions)
        self.dt = cfg.sim.dt * cfg.sim.decimation  # s per policy decision
        self.max_episode_length_s = cfg.env.episode_length_s
        self.max_episode_length = int(math.ceil(self.max_episode_length_s / self.dt))
        self.common_step_counter = 0

        xml = cfg.asset.file.format(GRASP_GYM_ROOT_DIR=GRASP_GYM_ROOT_DIR)
        self.mj_model = load_mj_model(xml, cfg.sim)
        self.sim = WarpSim(self.mj_model, self.num_envs, sim_device, cfg.sim, per_world_fields(cfg.domain_rand))

        n, dev = self.num_envs, self.device
        dr = cfg.domain_rand
        self.domain_rand = DomainRandomizer(dr, self.sim, n, self.num_actions, dev) if dr.enabled else None
        self.actions = torch.zeros(n, self.num_actions, device=dev)
        self.rew_buf = torch.zeros(n, device=dev)
        self.reset_buf = torch.ones(n, dtype=torch.bool, device=dev)
        self.time_out_buf = torch.zeros(n, dtype=torch.bool, device=dev)
        self._episode_length = torch.zeros(n, dtype=torch.long, device=dev)
        self.nonfinite_buf = torch.zeros(n, dtype=torch.bool, device=dev)
        self._overflow_seen = torch.zeros(n, dtype=torch.bool, device=dev)  # sticky: a reset does not hide it
        self._action_in = torch.zeros(n, self.num_actions, device=dev)  # the graph's fixed input
        self.extras: dict = {}
        self.step_extras: dict = {}  # task entries of extras, device buffers written in place by the step
        self.capture_step_enabled = True  # False: step eagerly even where a recording exists (benchmarks)
        self.final_qpos = None  # a [num_envs, nq] buffer here: each reset first copies the ending episodes' qpos
        self._step_graph = None
        self._step_outputs: dict = {}
        self._eager_steps = 0
        self._record_failed = False

        # inductor fuses the step's ~500 small torch ops; the warp launches stay opaque (WarpSim._launch). "auto"
        # leaves the CPU eager: there compiling takes ~35 s on 2 cores and was not measured to pay off
        self.step_compiled = cfg.sim.compile_env_step is True or (
            cfg.sim.compile_env_step == "auto" and self.device.type == "cuda"
        )
        if self.step_compiled:
            self._device_step = torch.compile(self._device_step, dynamic=False)
        self._init_buffers()
        # what the ending episodes achieved, copied before the reset clears it (valid where dones; evaluation reads
        # it): device buffers written in place, so extras["final"] is the same dict every step
        outcome = self._episode_outcome()
        if outcome:
            self.step_extras["final"] = {k: torch.zeros_like(v) for k, v in outcome.items()}
        self._prepare_reward_function()
        curriculum = cfg.curriculum
        self.curriculum = (
            Curriculum(curriculum, list(self.reward_scales), n, dev, self.switched_off_terms)
            if curriculum.enabled
            else None
        )
        self.obs_builder = ObservationBuilder(cfg, dev)
        if self.domain_rand is not None and self.domain_rand.ramping:
            self.obs_builder.noise_gain = self.domain_rand.strength  # the ramp scales the noise too
        metrics = self._episode_metric_names()
        self.episode_stats = EpisodeStats(
            list(self.reward_scales) + metrics, n, dev, cfg.env.log_interval, metrics, self._has_assisted_starts()
        )
        final = self.step_extras.setdefault("final", {})
        for i, name in enumerate(self.reward_scales):  # each term's sum over the ending episodes (evaluation)
            final[f"return_{name}"] = self.episode_stats.finished[i]
        self.reset()
        self.num_obs = self.obs_buf["policy"].shape[1]
        if cfg.env.num_observations is not None and self.num_obs != cfg.env.num_observations:
            raise ValueError(
                f"env.num_observations={cfg.env.num_observations} but the policy terms "
                f"{cfg.observations.policy} make {self.num_obs} entries"
            )
        self.viewer = None if headless else live_view.open_for(self)  # None: headless, or no display (said why)

    # ------------------------------------------------------------------ rsl-rl VecEnv
    @property
    def episode_length_buf(self) -> torch.Tensor:
        """Decisions since each world's reset [num_envs] (long)."""
        return self._episode_length

    @episode_length_buf.setter
    def episode_length_buf(self, lengths: torch.Tensor) -> None:
        # rsl-rl's learn(init_at_random_ep_len=True) assigns a new tensor, but a recorded step graph reads and
        # writes the one it was recorded with: copy into that one, or the worlds' episodes stay in step
        self._episode_length.copy_(lengths)

    def get_observations(self) -> TensorDict:
        """Current observation groups ("policy", "critic") as a TensorDict (a copy once the step is a graph)."""
        return self._observations_out()

    @torch.inference_mode()
    def step(self, actions: torch.Tensor):
        """Apply actions, advance decimation physics steps and return (obs, rewards, dones, extras).

        On CUDA (sim.capture_env_step) the device part of the step is recorded once, on the third call, and
        replayed from then on as a few graph launches; the host part (counters, logging) runs every call."""
        self._action_in.copy_(actions)
        self._host_pre_step()
        if self._step_graph is None and self._should_record_step():
            self._record_step()
        if self._step_graph is not None and self.capture_step_enabled:
            self._step_graph.replay()
            step_recording.rebind(self, self._step_outputs)  # eager calls (reset, parts) may have rebound them
        else:
            self._device_step()
            self._eager_steps += 1
        self._host_post_step()
        if self.viewer is not None:
            self.viewer = live_view.show(self, self.viewer)
        return self._observations_out(), self.rew_buf, self.reset_buf.long(), self.extras

    def _observations_out(self) -> TensorDict:
        # once the step is a graph, replays overwrite obs_buf in place, while rsl-rl keeps the observations it
        # acted on until process_env_step: hand out a copy
        return self.obs_buf.clone() if self._step_graph is not None else self.obs_buf

    # ------------------------------------------------------------------ step skeleton
    def _host_pre_step(self) -> None:
        """Python-side counters of a step (before the device part, which reads the curriculum's stage row)."""
        self.common_step_counter += 1
        if self.curriculum is not None:
            self.curriculum.advance(self.common_step_counter - 1)  # the index of the step being computed

    def _device_step(self) -> None:
        """Everything on the device: clip, control, physics, post-physics; no host sync, no Python state."""
        clip = self.cfg.control.clip_actions
        torch.clamp(self._action_in, -clip, clip, out=self.actions)
        self._pre_physics_step(self.actions if self.domain_rand is None else self.domain_rand.delayed(self.actions))
        if self.domain_rand is not None:
            self.domain_rand.push(self.episode_length_buf)
        self.sim.step()
        self.post_physics_step()

    def post_physics_step(self) -> None:
        """Counters -> derived quantities -> curriculum -> termination -> reward -> reset -> observations."""
        self._episode_length += 1  # in place (the setter would copy it onto itself)
        self.nonfinite_buf = self._nonfinite_worlds()
        self._overflow_seen |= self.sim.capacity_overflow()
        self._compute_derived()
        self._update_curriculum()
        self.check_termination()
        self.compute_reward()
        self.episode_stats.accumulate_metrics(self._episode_metrics())
        self.episode_stats.finish(self.reset_buf, self.nonfinite_buf)
        self.reset_envs(self.reset_buf)
        self._compute_derived(after_reset=True)
        self.obs_buf = self.compute_observations()

    def _host_post_step(self) -> None:
        """extras (persistent device buffers + the log every log_interval) and the periodic capacity check."""
        self.extras = {"time_outs": self.time_out_buf, **self.step_extras}
        self.extras["episode"] = self.episode_stats.log_dict(self.common_step_counter, self._log_scalars)
        self.extras["log"] = self.extras["episode"]
        if self.common_step_counter % self.cfg.sim.overflow_check_interval == 0:
            self._check_contact_capacity()

    # ------------------------------------------------------------------ step recording (CUDA graphs)
    def _should_record_step(self) -> bool:
        # two eager steps first: they build the lazy caches (observation vectors, cuBLAS handles) outside a capture
        return (
            self.capture_step_enabled
            and self.cfg.sim.capture_env_step
            and self.sim.is_cuda
            and self.sim.graphs_ready
            and not self._record_failed
            and self._eager_steps >= 2
        )

    def _record_step(self) -> None:
        """Record _device_step as a StepGraph; where that fails, warn once and stay eager (state is untouched)."""
        recorded = step_recording.record_step(self, self._device_step)
        if recorded is None:
            self._record_failed = True
            return
        self._step_graph, self._step_outputs = recorded

    def rebound_by_step(self) -> list:
        """Run one step eagerly; name what it rebinds outside step_outputs ([] = safe to record as a graph)."""
        with torch.inference_mode():
            self._host_pre_step()  # host counters are not part of a recording
            snap = step_recording.snapshot(self)
            self._device_step()
        return step_recording.unexpected_rebinds(self, step_recording.rebound_since(self, snap))

    def compute_reward(self) -> None:
        """Sum of _reward_<name>() x scale x curriculum weight; per-term episode sums are kept."""
        self.rew_buf.zero_()
        weights = self.curriculum.weights if self.curriculum is not None else {}
        for name, scale in self.reward_scales.items():
            term = self.reward_functions[name]() * scale
            if name in weights:
                term = term * weights[name]
            term = torch.nan_to_num(term, nan=0.0, posinf=0.0, neginf=0.0)
            self.rew_buf += term
            self.episode_stats.add(name, term)
        if self.cfg.rewards.only_positive_rewards:
            self.rew_buf.clamp_(min=0.0)

    def compute_observations(self) -> TensorDict:
        """Observation groups from the task's named terms (scales, noise, min-max, clipping from the config)."""
        return self.obs_builder.build(self._observation_terms(), self.num_envs)

    def _check_contact_capacity(self) -> None:
        """Raise a clear error if any world has dropped contacts so far (one host sync per interval)."""
        self.sim.check_capacity(self._overflow_seen)

    # ------------------------------------------------------------------ rewards
    def _prepare_reward_function(self) -> None:
        """Bind a _reward_<name> method, with its parameters, to every reward term of non-zero scale."""
        self.reward_scales, self.reward_functions, self.switched_off_terms = bind_reward_terms(self, self.cfg.rewards)

    # ------------------------------------------------------------------ checkpoint state
    def state_dict(self) -> dict:
        """Env state that must survive a resume: the step counter (the curriculum's clock too), and every world's
        randomized parameters."""
        state = {"common_step_counter": self.common_step_counter}
        if self.domain_rand is not None:
            state["domain_rand"] = self.domain_rand.state_dict()
        return state

    def load_state_dict(self, state: dict) -> None:
        """Restore what state_dict saved; the curriculum continues at that step."""
        self.common_step_counter = int(state.get("common_step_counter", 0))
        if self.domain_rand is not None and "domain_rand" in state:
            self.domain_rand.load_state_dict(state["domain_rand"])
        if self.curriculum is not None:
            self.curriculum.start_at(self.common_step_counter)

    # ------------------------------------------------------------------ curriculum
    def _update_curriculum(self) -> None:
        """The curriculum's device half of the step, fed with the task's dead-zone signals."""
        if self.curriculum is not None:
            signals = self._curriculum_signals() if self.curriculum.dz_enabled else (None, None)
            self.curriculum.update(*signals)

    def _log_scalars(self) -> dict:
        """The task's per-step scalars and the curriculum's, for extras['log']."""
        log = self._step_log()
        if self.curriculum is not None:
            log.update(self.curriculum.log())
        if self.domain_rand is not None:
            log.update(self.domain_rand.log())
        return log
