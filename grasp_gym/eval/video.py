"""Offscreen MP4 of a policy roll-out: warp qpos -> host MjData -> mujoco.Renderer, several worlds tiled."""

from __future__ import annotations

import math
import os
import subprocess
import sys

import numpy as np
import torch
from tqdm import tqdm

# mujoco reads MUJOCO_GL once, when it is first imported: select_gl_backend() must run before that, so this
# module imports mujoco only inside its functions.
GL_BACKENDS = ("egl", "osmesa")  # headless ones: EGL (GPU driver or Mesa), then OSMesa (CPU, libosmesa6)
_PROBE = "import mujoco; c = mujoco.GLContext(16, 16); c.make_current(); c.free()"


def _backend_works(backend: str) -> bool:
    """True if a fresh Python can make a MuJoCo GL context with MUJOCO_GL=backend (crashes stay outside)."""
    env = dict(os.environ, MUJOCO_GL=backend)
    if env.get("PYOPENGL_PLATFORM", backend) != backend:
        env.pop("PYOPENGL_PLATFORM")  # mujoco sets it to match MUJOCO_GL; a stale value would block the import
    try:
        probe = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True, timeout=120)
    except (OSError, subprocess.TimeoutExpired):
        return False
    return probe.returncode == 0


def select_gl_backend() -> str:
    """Set MUJOCO_GL to the first headless backend that works (egl, osmesa) unless the user set it; return it."""
    chosen = os.environ.get("MUJOCO_GL", "").strip().lower()
    if chosen:
        return chosen
    if "mujoco" in sys.modules:
        raise RuntimeError("mujoco was imported before the GL backend was chosen; set MUJOCO_GL=egl (or osmesa)")
    for backend in GL_BACKENDS:
        if _backend_works(backend):
            os.environ["MUJOCO_GL"] = backend
            if os.environ.get("PYOPENGL_PLATFORM", backend) != backend:
                del os.environ["PYOPENGL_PLATFORM"]
            return backend
    raise RuntimeError(
        f"no headless OpenGL backend works (tried MUJOCO_GL={', '.join(GL_BACKENDS)}): install "
        "libegl1 (EGL) or libosmesa6 (OSMesa)"
    )


def tile(frames: list[np.ndarray]) -> np.ndarray:
    """Arrange equally sized HxWx3 frames in a near-square grid (row-major, black where the grid is not full)."""
    cols = math.ceil(math.sqrt(len(frames)))
    rows = math.ceil(len(frames) / cols)
    h, w, c = frames[0].shape
    grid = np.zeros((rows * h, cols * w, c), dtype=frames[0].dtype)
    for k, frame in enumerate(frames):
        r, q = divmod(k, cols)
        grid[r * h : (r + 1) * h, q * w : (q + 1) * w] = frame
    return grid


class WorldRenderer:
    """Renders chosen worlds of a WarpSim-backed env through host MjData copies of env.mj_model."""

    def __init__(self, env, env_ids, camera: str, width: int, height: int) -> None:
        import mujoco

        self.mujoco, self.model = mujoco, env.mj_model
        self.env_ids = [int(i) for i in env_ids]
        bad = [i for i in self.env_ids if not 0 <= i < env.num_envs]
        if not self.env_ids or bad:
            raise ValueError(f"video env ids must lie in [0, {env.num_envs}), got {self.env_ids}")
        if mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_CAMERA, camera) < 0:
            names = [mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_CAMERA, i) for i in range(self.model.ncam)]
            raise ValueError(f"camera '{camera}' not in the model; cameras: {', '.join(names) or 'none'}")
        self.camera = camera
        self.datas = [mujoco.MjData(self.model) for _ in self.env_ids]
        try:
            self.renderer = mujoco.Renderer(self.model, height=height, width=width)
        except Exception as err:  # GL context / framebuffer failures come as several exception types
            backend = os.environ.get("MUJOCO_GL", "")
            why = " ".join(str(err).split())
            raise RuntimeError(
                f"cannot render offscreen with MUJOCO_GL={backend!r} ({why}); try "
                f"MUJOCO_GL=egl or osmesa, or a size within the model's offwidth/offheight"
            ) from None

    def render(self, qpos: torch.Tensor, markers=()) -> np.ndarray:
        """One tiled RGB frame (uint8) of the worlds' joint positions qpos [num_worlds, nq] (warp sim view), with
        markers [(world, position (3,), radius m, rgba)] drawn as spheres (the task's render_markers, e.g. goals)."""
        host = qpos[self.env_ids].detach().cpu().numpy()  # one device->host copy per frame
        frames = []
        for world, data, q in zip(self.env_ids, self.datas, host):
            data.qpos[:] = q
            self.mujoco.mj_forward(self.model, data)
            self.renderer.update_scene(data, camera=self.camera)
            for _, pos, radius, rgba in (m for m in markers if m[0] == world):
                self._add_sphere(pos, radius, rgba)
            frames.append(self.renderer.render())
        return tile(frames)

    def _add_sphere(self, pos, radius: float, rgba) -> None:
        """A sphere in the scene about to be rendered (visual only: the physics never sees it)."""
        # imported here: grasp_gym.sim imports mujoco, which must come after select_gl_backend() (above)
        from grasp_gym.sim.markers import add_sphere

        add_sphere(self.mujoco, self.renderer.scene, pos, radius, rgba)

    def close(self) -> None:
        """Free the GL context."""
        self.renderer.close()


def make_renderer(
    env, env_ids=(0,), camera: str | None = None, width: int | None = None, height: int | None = None
) -> WorldRenderer:
    """A WorldRenderer for env_ids; camera and size default to env.cfg.viewer (build one early to check them)."""
    viewer = getattr(env.cfg, "viewer", None)
    camera = camera or getattr(viewer, "camera", "overview")
    width, height = int(width or getattr(viewer, "width", 640)), int(height or getattr(viewer, "height", 480))
    return WorldRenderer(env, env_ids, camera, width, height)


def record_video(
    env,
    policy,
    path: str,
    env_ids=(0,),
    num_steps: int | None = None,
    camera: str | None = None,
    width: int | None = None,
    height: int | None = None,
    progress: bool = True,
) -> dict:
    """Reset env, run policy for num_steps decisions (default one episode) and write one frame per decision of the
    worlds env_ids (tiled) to the MP4 path at 1/env.dt fps; camera/size default to env.cfg.viewer. The frame of a
    decision that ends a world's episode shows the state it ended in, not the next episode's reset."""
    import imageio.v2 as imageio

    num_steps = int(num_steps or env.max_episode_length)
    if num_steps < 1:
        raise ValueError(f"video steps must be a positive integer, got {num_steps}")
    fps = 1.0 / float(env.dt)
    renderer = make_renderer(env, env_ids, camera, width, height)
    camera = renderer.camera
    stem, ext = os.path.splitext(path)
    partial = f"{stem}.partial{ext}"  # written whole, then moved over path: no half-written video on failure
    writer = imageio.get_writer(
        partial,
        format="FFMPEG",
        mode="I",
        fps=fps,
        codec="libx264",
        quality=7,
        macro_block_size=16,
        ffmpeg_log_level="error",
    )
    recurrent = bool(getattr(policy, "is_recurrent", False))
    ids = renderer.env_ids
    # a world whose episode ends at a decision is reset inside that step: its frame is the state it ended in (the
    # env copies it before the reset, in an eager step, which a recorded CUDA graph would not) and its goal
    kept_capture, env.capture_step_enabled = env.capture_step_enabled, False
    env.final_qpos = torch.zeros_like(env.sim.qpos)
    try:
        with torch.inference_mode():
            obs = env.reset()
            for _ in tqdm(range(num_steps), desc="video", unit="frame", disable=not progress, leave=False):
                markers_before = env.render_markers(ids)
                obs, _, dones, _ = env.step(policy(obs))
                if recurrent:
                    policy.reset(dones)
                ended = dones.bool()
                qpos = torch.where(ended.unsqueeze(1), env.final_qpos, env.sim.qpos)
                ended_ids = {i for i in ids if bool(ended[i])}
                markers = [m for m in env.render_markers(ids) if m[0] not in ended_ids]
                markers += [m for m in markers_before if m[0] in ended_ids]
                writer.append_data(renderer.render(qpos, markers))
        writer.close()
        os.replace(partial, path)
    finally:
        env.final_qpos, env.capture_step_enabled = None, kept_capture
        renderer.close()
        if not writer.closed:
            writer.close()
        if os.path.exists(partial):
            os.remove(partial)
    return {"path": path, "frames": num_steps, "fps": fps, "envs": list(renderer.env_ids), "camera": camera}
