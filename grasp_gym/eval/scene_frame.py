"""The body of scripts/render_frame.py: one offscreen frame of the grasp scene (keyframe "home") as a PNG, from a
named MJCF camera or a free one, with a headless GL backend (EGL, else OSMesa)."""

from __future__ import annotations

import os

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.eval.video import select_gl_backend
from grasp_gym.paths import log_root, refuse_existing


def complete_flags(args) -> None:
    """Fill in --out (<log root>/render/grasp_scene.png); ValueError where it exists (without --force)."""
    args.out = args.out or os.path.join(log_root(), "render", "grasp_scene.png")
    try:
        refuse_existing([args.out], args.force)
    except FileExistsError as err:
        raise ValueError(str(err)) from None


def render(
    out: str,
    camera: str,
    width: int,
    height: int,
    distance: float | None,
    azimuth: float | None,
    elevation: float | None,
) -> str:
    """Write the PNG of the scene seen from the MJCF camera, or from a free camera when any angle is given."""
    import imageio.v2 as imageio
    import mujoco

    from grasp_gym.envs.franka.franka_grasp_config import FrankaGraspCfg

    xml = FrankaGraspCfg.asset.file.format(GRASP_GYM_ROOT_DIR=GRASP_GYM_ROOT_DIR)
    model = mujoco.MjModel.from_xml_path(xml)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, "home"))
    mujoco.mj_forward(model, data)
    view = camera
    if any(v is not None for v in (distance, azimuth, elevation)):
        # a free camera looking at the table centre; the MJCF camera stays as it is
        view = mujoco.MjvCamera()
        view.type = mujoco.mjtCamera.mjCAMERA_FREE
        view.lookat[:] = [0.35, 0.0, 0.3]
        view.distance = 1.8 if distance is None else distance
        view.azimuth = 145.0 if azimuth is None else azimuth
        view.elevation = -25.0 if elevation is None else elevation
    with mujoco.Renderer(model, height=height, width=width) as renderer:
        renderer.update_scene(data, camera=view)
        frame = renderer.render()
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    imageio.imwrite(out, frame)
    return out


def run_render(args) -> int:
    """Choose a headless GL backend before mujoco is imported, render args (complete_flags'd); returns 0."""
    backend = select_gl_backend()  # before mujoco is imported
    path = render(args.out, args.camera, args.width, args.height, args.distance, args.azimuth, args.elevation)
    print(f"[render_frame] MUJOCO_GL={backend}: wrote {path}")
    return 0
