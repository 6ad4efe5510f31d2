"""DomainRandomizer: per-world physical parameters resampled at each world's reset, and an action delay.

The parameters live in MuJoCo Warp's batched Model fields (one row per world, WarpSim's per_world_fields), written
in place with torch ops: no host sync, and the captured physics graphs read the new values. What follows from a
changed parameter is written with it: a box's bounds and its body's inertia follow its size, the inertia and the
solver's inverse weights follow the mass (exact for a free body whose centre of mass is its origin, as the cube).
"""

from __future__ import annotations

import mujoco
import torch

# config entry -> the Model fields it writes (these get one row per world)
FIELDS_OF = {
    "geom_friction": ("geom_friction",),
    "body_mass": ("body_mass", "body_inertia", "body_invweight0", "body_subtreemass"),
    "box_size": ("geom_size", "geom_aabb", "geom_rbound", "body_inertia", "body_invweight0"),
    "actuator_gain": ("actuator_gainprm", "actuator_biasprm"),
    "joint_damping": ("dof_damping",),
}
_OBJ = {
    "geom_friction": mujoco.mjtObj.mjOBJ_GEOM,
    "body_mass": mujoco.mjtObj.mjOBJ_BODY,
    "box_size": mujoco.mjtObj.mjOBJ_GEOM,
    "actuator_gain": mujoco.mjtObj.mjOBJ_ACTUATOR,
    "joint_damping": mujoco.mjtObj.mjOBJ_JOINT,
}
_POSITIVE = ("body_mass", "box_size")  # a zero mass or size is not a body


def per_world_fields(cfg) -> tuple:
    """The Model fields a domain_rand section randomizes (empty when it is off)."""
    if not cfg.enabled:
        return ()
    names = {f for entry, fields in FIELDS_OF.items() if getattr(cfg, entry) for f in fields}
    return tuple(sorted(names))


def _checked_range(path: str, value, positive: bool = False, integer: bool = False) -> tuple:
    """(low, high) of one config range, or a ValueError naming the field."""
    try:
        low, high = value
        low, high = (int(low), int(high)) if integer else (float(low), float(high))
    except (TypeError, ValueError):
        raise ValueError(f"domain_rand.{path} must be a (low, high) pair of numbers, got {value!r}") from None
    if low > high:
        raise ValueError(f"domain_rand.{path}: low {low} > high {high}")
    if low < 0 or (positive and low == 0):
        raise ValueError(f"domain_rand.{path} must be {'positive' if positive else 'non-negative'}, got {low}")
    return low, high


class DomainRandomizer:
    """Samples every world's parameters uniformly in the config's ranges and writes them into the model."""

    def __init__(self, cfg, sim, num_envs: int, num_actions: int, device: torch.device) -> None:
        self.sim, self.n, self.device = sim, num_envs, device
        mjm = sim.mjm
        self.ranges, self.ids = {}, {}
        for entry in FIELDS_OF:
            pairs = {}
            for name, value in dict(getattr(cfg, entry)).items():
                idx = mujoco.mj_name2id(mjm, _OBJ[entry], name)
                if idx < 0:
                    raise ValueError(f"domain_rand.{entry}: the scene has no {_OBJ[entry].name[6:].lower()} '{name}'")
                pairs[idx] = _checked_range(f"{entry}['{name}']", value, positive=entry in _POSITIVE)
            self._check_kind(entry, pairs, mjm)
            self.ids[entry] = list(pairs)
            self.ranges[entry] = torch.tensor(list(pairs.values()), dtype=torch.float, device=device).reshape(-1, 2)
        self.delay_range = _checked_range("action_delay", cfg.action_delay, integer=True)
        self.max_delay = self.delay_range[1]
        self._ramp_settings(cfg, num_envs)
        # the model's own values: factors and ratios apply to these
        self.fields = {f: sim.model_field(f) for f in per_world_fields(cfg)}  # (num_worlds, ...) views
        self.nominal = {f: view[0].clone() for f, view in self.fields.items()}
        self.values = {e: torch.ones(num_envs, len(self.ids[e]), device=device) for e in FIELDS_OF}
        self.base = {e: torch.ones(len(self.ids[e]), device=device) for e in FIELDS_OF}  # where s = 0 draws
        for entry in _POSITIVE:  # absolute values: start at the model's
            self.base[entry] = self._model_value(entry)
            self.values[entry][:] = self.base[entry]
        ids = dict(self.ids, joint_damping=[int(mjm.jnt_dofadr[j]) for j in self.ids["joint_damping"]])  # dofs
        self.index = {e: torch.tensor(i, dtype=torch.long, device=device) for e, i in ids.items()}
        self.push_interval, self.push_velocity, self.push_dof = self._push_settings(cfg, mjm)
        self.delay = torch.zeros(num_envs, dtype=torch.long, device=device)
        self.history = torch.zeros(self.max_delay + 1, num_envs, num_actions, device=device)
        self._ancestors = {b: self._ancestors_of(mjm, b) for b in self.ids["body_mass"]}

    @staticmethod
    def _check_kind(entry: str, pairs: dict, mjm) -> None:
        """Refuse what the written fields cannot express: a non-box, a box that shares its body, a non-PD actuator."""
        for idx in pairs:
            name = mujoco.mj_id2name(mjm, _OBJ[entry], idx)
            if entry == "box_size":
                if mjm.geom_type[idx] != mujoco.mjtGeom.mjGEOM_BOX:
                    raise ValueError(f"domain_rand.box_size: geom '{name}' is not a box")
                if mjm.body_geomnum[mjm.geom_bodyid[idx]] != 1:
                    raise ValueError(f"domain_rand.box_size: geom {name!r} shares its body (its inertia cannot follow)")
            if entry == "actuator_gain" and not (
                mjm.actuator_gaintype[idx] == mujoco.mjtGain.mjGAIN_FIXED
                and mjm.actuator_biastype[idx] == mujoco.mjtBias.mjBIAS_AFFINE
            ):
                raise ValueError(f"domain_rand.actuator_gain: actuator '{name}' is not a position (PD) actuator")

    def _ramp_settings(self, cfg, num_envs: int) -> None:
        """The ramp's checked settings and its device state (the strength and the running success mean)."""
        for name in ("ramp_from", "ramp_success"):
            if not 0.0 <= float(getattr(cfg, name)) <= 1.0:
                raise ValueError(f"domain_rand.{name} must be in [0, 1], got {getattr(cfg, name)!r}")
        steps = cfg.ramp_steps
        if isinstance(steps, bool) or not isinstance(steps, int) or steps < 0:
            raise ValueError(f"domain_rand.ramp_steps must be a non-negative integer, got {steps!r}")
        self.ramping = steps > 0 or float(cfg.ramp_from) < 1.0
        self.ramp_metric, self.ramp_success = cfg.ramp_metric, float(cfg.ramp_success)
        self._ramp_rate = 1.0 / steps if steps else 0.0
        self._ema_keep = 1.0 - 1.0 / num_envs  # per finished episode: the mean spans about one episode per world
        self.strength = torch.full((), float(cfg.ramp_from), device=self.device)
        self.success_mean = torch.zeros((), device=self.device)

    def advance_ramp(self, finished: torch.Tensor, outcome: dict) -> None:
        """Fold the finished episodes' successes (outcome[ramp_metric]) into the running mean; grow s while it
        holds (device ops only)."""
        if self.ramp_metric not in outcome:
            raise ValueError(
                f"domain_rand.ramp_metric: {self.ramp_metric!r} is not an episode outcome of this task "
                f"(outcomes: {', '.join(sorted(outcome))})"
            )
        success = outcome[self.ramp_metric].bool()
        n = finished.sum()
        rate = (success & finished).sum() / n.clamp(min=1)
        keep = torch.pow(self._ema_keep, n.float())
        self.success_mean.mul_(keep).add_((1.0 - keep) * rate)
        grow = (self.success_mean >= self.ramp_success).float() * self._ramp_rate
        self.strength.add_(grow).clamp_(max=1.0)

    def log(self) -> dict:
        """The ramp's scalars for extras['log'] (device tensors; none without a ramp)."""
        if not self.ramping:
            return {}
        return {"DomainRand/strength": self.strength, "DomainRand/success_mean": self.success_mean}

    @staticmethod
    def _push_settings(cfg, mjm) -> tuple:
        """(interval, velocity, first dof of the pushed body's free joint), checked."""
        interval, velocity = cfg.push_interval, float(cfg.push_velocity)
        if isinstance(interval, bool) or not isinstance(interval, int) or interval < 0:
            raise ValueError(f"domain_rand.push_interval must be a non-negative integer, got {interval!r}")
        if velocity < 0:
            raise ValueError(f"domain_rand.push_velocity must be non-negative, got {velocity}")
        if interval == 0:
            return 0, 0.0, 0
        body = mujoco.mj_name2id(mjm, mujoco.mjtObj.mjOBJ_BODY, cfg.push_body)
        if body < 0:
            raise ValueError(f"domain_rand.push_body: the scene has no body {cfg.push_body!r}")
        joint = int(mjm.body_jntadr[body])
        if joint < 0 or mjm.jnt_type[joint] != mujoco.mjtJoint.mjJNT_FREE:
            raise ValueError(f"domain_rand.push_body: body {cfg.push_body!r} is not on a free joint")
        return interval, velocity, int(mjm.jnt_dofadr[joint])

    @staticmethod
    def _ancestors_of(mjm, body: int) -> list:
        out, b = [], int(mjm.body_parentid[body])
        while True:
            out.append(b)
            if b == 0:
                return out
            b = int(mjm.body_parentid[b])

    def _model_value(self, entry: str) -> torch.Tensor:
        """The model's mass (kg) or first box edge (m) of each randomized entry."""
        ids = self.ids[entry]
        if entry == "body_mass":
            return torch.as_tensor(self.sim.mjm.body_mass[ids], dtype=torch.float, device=self.device)
        return 2.0 * torch.as_tensor(self.sim.mjm.geom_size[ids, 0], dtype=torch.float, device=self.device)

    # ------------------------------------------------------------------ sampling
    def resample(self, mask: torch.Tensor) -> None:
        """New parameters and delays for the worlds in mask (the others keep theirs), written into the model."""
        m = mask.unsqueeze(1)
        for entry, rng in self.ranges.items():
            if len(rng):
                u = torch.rand(self.n, len(rng), device=self.device)
                draw = rng[:, 0] + u * (rng[:, 1] - rng[:, 0])
                if self.ramping:
                    draw = self.base[entry] + self.strength * (draw - self.base[entry])
                torch.where(m, draw, self.values[entry], out=self.values[entry])
        if self.max_delay > 0:
            low, high = self.delay_range
            draw = torch.randint(low, high + 1, (self.n,), device=self.device)
            if self.ramping:
                draw = torch.where(torch.rand(self.n, device=self.device) < self.strength, draw, low)
            torch.where(mask, draw, self.delay, out=self.delay)
            self.history.masked_fill_(mask.view(1, -1, 1), 0.0)  # a new episode has no past commands
        self.write()

    def write(self) -> None:
        """Write every world's values into the per-world Model fields."""
        field, nom, v, index = self.fields.__getitem__, self.nominal, self.values, self.index
        mjm = self.sim.mjm
        # the factors: one indexed write per field for all entries (few launches inside the recorded step)
        if len(g := index["geom_friction"]):
            field("geom_friction")[:, g, 0] = nom["geom_friction"][g, 0] * v["geom_friction"]
        if len(a := index["actuator_gain"]):  # kp, and the bias's -kp and -kv
            field("actuator_gainprm")[:, a, 0] = nom["actuator_gainprm"][a, 0] * v["actuator_gain"]
            field("actuator_biasprm")[:, a, 1:3] = nom["actuator_biasprm"][a, 1:3] * v["actuator_gain"].unsqueeze(2)
        if len(dof := index["joint_damping"]):
            field("dof_damping")[:, dof] = nom["dof_damping"][dof] * v["joint_damping"]
        mass_ratio, size_ratio = {}, {}  # per body: the factors its inertia follows
        for k, b in enumerate(self.ids["body_mass"]):
            mass_ratio[b] = v["body_mass"][:, k] / float(mjm.body_mass[b])
            field("body_mass")[:, b] = v["body_mass"][:, k]
            delta = v["body_mass"][:, k] - float(mjm.body_mass[b])
            for a in [b] + self._ancestors[b]:  # the body and every body above it carry the change
                field("body_subtreemass")[:, a] = nom["body_subtreemass"][a] + delta
        for k, g in enumerate(self.ids["box_size"]):
            ratio = v["box_size"][:, k] / (2.0 * float(mjm.geom_size[g, 0]))
            half = nom["geom_size"][g].unsqueeze(0) * ratio.unsqueeze(1)
            field("geom_size")[:, g] = half
            field("geom_aabb")[:, g, 1] = half
            field("geom_rbound")[:, g] = torch.linalg.norm(half, dim=1)
            size_ratio[int(mjm.geom_bodyid[g])] = ratio
        one = torch.ones(self.n, device=self.device)
        for b in set(mass_ratio) | set(size_ratio):
            km, ks = mass_ratio.get(b, one), size_ratio.get(b, one)
            field("body_inertia")[:, b] = nom["body_inertia"][b].unsqueeze(0) * (km * ks * ks).unsqueeze(1)
            iw = nom["body_invweight0"][b]
            field("body_invweight0")[:, b, 0] = iw[0] / km
            field("body_invweight0")[:, b, 1] = iw[1] / (km * ks * ks)

    # ------------------------------------------------------------------ pushes
    def push(self, episode_length: torch.Tensor) -> None:
        """Kick the pushed body's x, y velocity in every world whose episode is at a multiple of push_interval."""
        if self.push_interval == 0:
            return
        due = (episode_length > 0) & (episode_length % self.push_interval == 0)
        kick = (2.0 * torch.rand(self.n, 2, device=self.device) - 1.0) * self.push_velocity
        self.sim.qvel[:, self.push_dof : self.push_dof + 2].add_(kick * due.unsqueeze(1))

    # ------------------------------------------------------------------ action delay
    def delayed(self, actions: torch.Tensor) -> torch.Tensor:
        """The command each world's actuators get now: the one of `delay` decisions ago (in place, graph-safe)."""
        if self.max_delay == 0:
            return actions
        self.history[1:].copy_(self.history[:-1].clone())
        self.history[0].copy_(actions)
        index = self.delay.view(1, -1, 1).expand(1, -1, actions.shape[1])
        return self.history.gather(0, index).squeeze(0)

    # ------------------------------------------------------------------ checkpoints
    def state_dict(self) -> dict:
        """Every world's current parameters and delay (a resume continues with them)."""
        ramp = {"strength": self.strength.cpu(), "success_mean": self.success_mean.cpu()}
        return {"values": {k: v.cpu() for k, v in self.values.items()}, "delay": self.delay.cpu(), "ramp": ramp}

    def load_state_dict(self, state: dict) -> None:
        """Restore state_dict's values where the world count matches; else keep the fresh draws."""
        values = state.get("values", {})
        for k, v in state.get("ramp", {}).items():  # the ramp's progress does not depend on the world count
            if k in ("strength", "success_mean") and v.shape == ():
                getattr(self, k).copy_(v.to(self.device))
        if state.get("delay") is None or state["delay"].shape[0] != self.n:
            return
        for k, v in values.items():
            if k in self.values and v.shape == self.values[k].shape:
                self.values[k].copy_(v.to(self.device))
        self.delay.copy_(state["delay"].to(self.device))
        self.write()
