"""WarpSim: one MuJoCo Warp Model/Data for all worlds, zero-copy torch views, captured physics, masked reset."""

from __future__ import annotations

import warnings
from contextlib import nullcontext

import mujoco
import mujoco_warp as mjw
import numpy as np
import torch
import warp as wp

from grasp_gym.sim.warp_start import start_warp


class ContactCapacityError(RuntimeError):
    """Raised when MuJoCo Warp had to drop contacts or constraints (nconmax/njmax too small)."""


def overflow_message(nconmax: int, njmax: int, num_worlds: int, nacon: int, max_nefc: int) -> str:
    """One-line explanation of a contact/constraint overflow with the values needed."""
    need_con = -(-nacon // max(num_worlds, 1))  # ceil: contacts per world actually requested
    return (
        f"MuJoCo Warp contact buffer overflow: {nacon} contacts over {num_worlds} worlds exceed "
        f"sim.nconmax={nconmax} per world (need >= {need_con}), or constraints exceed sim.njmax={njmax} "
        f"(largest world asked for {max_nefc}); raise sim.nconmax / sim.njmax "
        f"(e.g. --set sim.nconmax={max(2 * need_con, nconmax + 1)} --set sim.njmax={max(2 * max_nefc, njmax + 1)})"
    )


def set_warp_verbose(verbose: bool) -> None:
    """Show (True) or hide (False, the default) warp's info lines: its banner and one "Module ... load" line per
    compiled or cached kernel module (~40 per run)."""
    wp.config.log_level = wp.LOG_INFO if verbose else wp.LOG_WARNING


set_warp_verbose(False)

_INTEGRATORS = {
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
}
_SOLVERS = {"newton": mujoco.mjtSolver.mjSOL_NEWTON, "cg": mujoco.mjtSolver.mjSOL_CG}
# Overflow bits that mean lost contacts or constraints (solver iteration limits are not errors).
_CAPACITY_BITS = (
    int(
        mjw.OverflowType.NEFC
        | mjw.OverflowType.NJMAX_NNZ
        | mjw.OverflowType.BROADPHASE
        | mjw.OverflowType.NARROWPHASE
        | mjw.OverflowType.CCD
    )
    if hasattr(mjw, "OverflowType")
    else 0
)


def quat_to_matrix(q: torch.Tensor) -> torch.Tensor:
    """Rotation matrices (..., 3, 3) of unit quaternions (..., 4) in MuJoCo's (w, x, y, z) order."""
    w, x, y, z = q.unbind(-1)
    rows = (
        (w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)),
        (2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)),
        (2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z),
    )
    return torch.stack([torch.stack(row, dim=-1) for row in rows], dim=-2)


def load_mj_model(xml_path: str, sim_cfg) -> mujoco.MjModel:
    """Load an MJCF and apply the solver settings of a config's sim section (dt in s)."""
    mjm = mujoco.MjModel.from_xml_path(xml_path)
    mjm.opt.timestep = sim_cfg.dt
    mjm.opt.integrator = _INTEGRATORS[sim_cfg.integrator]
    mjm.opt.solver = _SOLVERS[sim_cfg.solver]
    mjm.opt.iterations = sim_cfg.iterations
    mjm.opt.ls_iterations = sim_cfg.ls_iterations
    mjm.opt.gravity[:] = sim_cfg.gravity
    return mjm


class WarpSim:
    """Batched MuJoCo Warp simulation of num_worlds copies of one scene on a torch device."""

    def __init__(
        self, mjm: mujoco.MjModel, num_worlds: int, device: str, sim_cfg, per_world_fields: tuple = ()
    ) -> None:
        """per_world_fields: Model fields (MuJoCo Warp's "*"-batched ones, e.g. "geom_friction") that get one row
        per world, so each world can carry its own value (domain randomization); the others stay shared."""
        start_warp()  # before anything else touches warp: its no-driver line dropped on a CPU machine
        self.mjm = mjm
        self.num_worlds = num_worlds
        self.decimation = sim_cfg.decimation
        self.nconmax, self.njmax = sim_cfg.nconmax, sim_cfg.njmax
        self.torch_device = torch.device(device)
        cpu = self.torch_device.type == "cpu"
        self.wp_device = wp.get_device("cpu" if cpu else f"cuda:{self.torch_device.index or 0}")
        self.is_cuda = self.wp_device.is_cuda
        with wp.ScopedDevice(self.wp_device):
            self.model = mjw.put_model(mjm, batch_sizes={name: num_worlds for name in per_world_fields})
            # hitting the solver's iteration cap is expected with few iterations: warn only about lost data
            self.model.opt.warn_overflow = _CAPACITY_BITS
            self.data = mjw.make_data(mjm, nworld=num_worlds, nconmax=self.nconmax, njmax=self.njmax)
        if self.is_cuda:
            # torch and warp share warp's stream, so ctrl writes and the captured graph are ordered
            self._stream = wp.get_stream(self.wp_device)
            torch.cuda.set_stream(wp.stream_to_torch(self._stream))
        self._reset_mask = torch.zeros(num_worlds, dtype=torch.bool, device=self.torch_device)
        self._reset_mask_wp = wp.from_torch(self._reset_mask, dtype=wp.bool)
        self._make_views()
        self.physics_graph = None
        self.kinematics_graph = None
        self.reset_graph = None
        self.recorder = None  # a StepGraph while an env step is being recorded: graph launches go to it
        self._compile_kernels()
        if self.is_cuda and sim_cfg.use_cuda_graph:
            self._capture_graphs()

    def _make_views(self) -> None:
        """Zero-copy torch views of the warp arrays that the task reads or writes."""
        d = self.data
        t = wp.to_torch
        self.qpos, self.qvel, self.ctrl = t(d.qpos), t(d.qvel), t(d.ctrl)
        self.qacc_warmstart = t(d.qacc_warmstart)
        self.xpos, self.xquat = t(d.xpos), t(d.xquat)
        self.site_xpos = t(d.site_xpos)
        # mujoco_warp 4.0 stores site orientations as matrices only, 4.1 as quaternions only
        self._site_xmat = t(d.site_xmat) if hasattr(d, "site_xmat") else None
        self._site_xquat = t(d.site_xquat) if self._site_xmat is None else None
        self.xanchor, self.xaxis = t(d.xanchor), t(d.xaxis)
        self.overflow = t(d.overflow)
        self.nacon = t(d.nacon)
        self.contact_geom = t(d.contact.geom)
        self.contact_dist = t(d.contact.dist)
        self.contact_worldid = t(d.contact.worldid)
        self.naconmax = self.contact_dist.shape[0]

    def site_rotation(self, site: int) -> torch.Tensor:
        """Rotation matrix of one site in every world (num_worlds, 3, 3), columns the site's axes in the world."""
        if self._site_xmat is not None:
            return self._site_xmat[:, site].reshape(-1, 3, 3)
        return quat_to_matrix(self._site_xquat[:, site])

    def model_field(self, name: str) -> torch.Tensor:
        """Zero-copy torch view of a Model field: (num_worlds, ...) if made per world, else (1, ...). Writes
        reach the physics, the captured graphs included (they read the same memory)."""
        return wp.to_torch(getattr(self.model, name))

    def _physics(self) -> None:
        for _ in range(self.decimation):
            mjw.step(self.model, self.data)
        # poses after step are pre-integration: recompute them for observations and rewards
        mjw.kinematics(self.model, self.data)

    def _kinematics(self) -> None:
        mjw.kinematics(self.model, self.data)

    def _reset(self) -> None:
        # reads the fixed mask array, so the launch sequence can be captured once
        mjw.reset_data(self.model, self.data, self._reset_mask_wp)

    def _compile_kernels(self) -> None:
        """Run the step and reset launch sequences once, then clear the data as make_data left it: warp compiles
        (or loads from its cache) every kernel here rather than inside the first training iteration, where it
        took minutes on a fresh machine and made rsl-rl's first ETA several times the run. Kernels must also be
        compiled before a CUDA graph capture."""
        with wp.ScopedDevice(self.wp_device), wp.ScopedStream(self._stream) if self.is_cuda else nullcontext():
            self._physics()
            self._reset()  # mask all False: compiles the reset kernels, changes nothing
            mjw.reset_data(self.model, self.data)

    def _capture_graphs(self) -> None:
        """Capture the decimated physics step and the kinematics pass as CUDA graphs (fallback: eager)."""
        if not wp.is_mempool_enabled(self.wp_device):
            warnings.warn("warp memory pool is off on this device: CUDA graphs disabled, running eagerly", stacklevel=2)
            return
        with wp.ScopedDevice(self.wp_device), wp.ScopedStream(self._stream):
            try:  # a capture records the launches without running them: the data stays as it is
                with wp.ScopedCapture() as cap:
                    self._physics()
                self.physics_graph = cap.graph
                with wp.ScopedCapture() as cap:
                    self._kinematics()
                self.kinematics_graph = cap.graph
                with wp.ScopedCapture() as cap:
                    self._reset()
                self.reset_graph = cap.graph
            except Exception as err:  # noqa: BLE001 - any capture failure falls back to eager launches
                warnings.warn(f"CUDA graph capture failed ({err}); running physics eagerly", stacklevel=2)
                self.physics_graph = self.kinematics_graph = self.reset_graph = None

    @property
    def graphs_ready(self) -> bool:
        """Physics, kinematics and reset are all captured (what an env-step recording needs)."""
        return None not in (self.physics_graph, self.kinematics_graph, self.reset_graph)

    @torch.compiler.disable  # a torch.compile'd env step calls warp here as an opaque step
    def _launch(self, graph, eager) -> None:
        """Launch a captured graph (or hand it to the recorder), else run its Python launch sequence."""
        if graph is None:
            with wp.ScopedDevice(self.wp_device):
                eager()
            return
        launch = lambda: wp.capture_launch(graph, stream=self._stream)  # noqa: E731
        if self.recorder is not None:
            self.recorder.record_warp(launch)
        else:
            launch()

    def step(self) -> None:
        """Advance every world by decimation physics steps, then update kinematics."""
        self._launch(self.physics_graph, self._physics)

    def forward_kinematics(self) -> None:
        """Recompute body/site poses from qpos in every world."""
        self._launch(self.kinematics_graph, self._kinematics)

    def reset_worlds(self, mask: torch.Tensor, qpos: torch.Tensor, qvel: torch.Tensor, ctrl: torch.Tensor) -> None:
        """Reset the worlds where mask is True to the given state (full-batch tensors; others untouched)."""
        self._reset_mask.copy_(mask)
        self._launch(self.reset_graph, self._reset)
        m = mask.unsqueeze(-1)
        self.qpos.copy_(torch.where(m, qpos, self.qpos))
        self.qvel.copy_(torch.where(m, qvel, self.qvel))
        self.ctrl.copy_(torch.where(m, ctrl, self.ctrl))
        self.forward_kinematics()

    def set_state(self, qpos: torch.Tensor, qvel: torch.Tensor | None = None) -> None:
        """Overwrite qpos (and qvel) of every world and recompute kinematics (tests, scripted states)."""
        self.qpos.copy_(qpos)
        if qvel is not None:
            self.qvel.copy_(qvel)
        self.forward_kinematics()

    def capacity_overflow(self) -> torch.Tensor:
        """Per-world bool: contacts or constraints were dropped since that world's last reset."""
        return (self.overflow & _CAPACITY_BITS) != 0

    def check_capacity(self, seen: torch.Tensor | None = None) -> None:
        """Raise ContactCapacityError if any world overflowed nconmax/njmax (one host sync)."""
        over = self.capacity_overflow() if seen is None else self.capacity_overflow() | seen
        nacon = int(self.nacon[0].item())
        if bool(over.any().item()) or nacon > self.naconmax:
            nefc = wp.to_torch(self.data.nefc)
            raise ContactCapacityError(
                overflow_message(self.nconmax, self.njmax, self.num_worlds, nacon, int(nefc.max().item()))
            )

    def contacts_with(self, geoms: list, other: int, max_dist: float = 0.0) -> torch.Tensor:
        """(num_worlds, len(geoms)) bool: geoms[k] touches geom `other` (distance <= max_dist, m)."""
        n = self.num_worlds
        valid = (torch.arange(self.naconmax, device=self.torch_device) < self.nacon[0]) & (
            self.contact_dist <= max_dist
        )
        g0, g1 = self.contact_geom[:, 0], self.contact_geom[:, 1]
        world = self.contact_worldid.long().clamp(0, n - 1)
        out = torch.zeros(len(geoms), n + 1, device=self.torch_device)
        for k, geom in enumerate(geoms):
            hit = valid & (((g0 == geom) & (g1 == other)) | ((g0 == other) & (g1 == geom)))
            # plain scatter (no atomics): every non-hit writes 0 into the spare slot n
            out[k].scatter_(0, torch.where(hit, world, n), hit.float())
        return out[:, :n].t() > 0

    def name_to_id(self, obj_type: mujoco.mjtObj, name: str) -> int:
        """MuJoCo id of a named object; a clear error if the scene lacks it."""
        idx = mujoco.mj_name2id(self.mjm, obj_type, name)
        if idx < 0:
            raise KeyError(f"the scene has no {obj_type.name[6:].lower()} named '{name}'")
        return idx

    @staticmethod
    def numpy_keyframe_qpos(mjm: mujoco.MjModel, key: str) -> np.ndarray:
        """qpos of a named keyframe of the MjModel."""
        kid = mujoco.mj_name2id(mjm, mujoco.mjtObj.mjOBJ_KEY, key)
        if kid < 0:
            raise KeyError(f"the scene has no keyframe named '{key}'")
        return mjm.key_qpos[kid].copy()
