"""Render one offscreen frame of the grasp scene (keyframe "home") to a PNG: python scripts/render_frame.py."""

import argparse
import os
import sys

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.eval.video import select_gl_backend
from grasp_gym.paths import log_root, refuse_existing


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


def main(argv=None) -> int:
    """Parse the arguments, choose a headless GL backend (EGL, else OSMesa) and render."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument(
        "--out",
        default=None,
        help="PNG path (default <log root>/render/grasp_scene.png; the README's "
        "picture is docs/images/grasp_scene.png)",
    )
    parser.add_argument("--force", action="store_true", help="replace --out if it exists")
    parser.add_argument("--camera", default="overview", help="named MJCF camera")
    parser.add_argument("--width", type=int, default=960)
    parser.add_argument("--height", type=int, default=540)
    parser.add_argument("--distance", type=float, default=None, help="free camera: m from the table centre")
    parser.add_argument("--azimuth", type=float, default=None, help="free camera: deg")
    parser.add_argument("--elevation", type=float, default=None, help="free camera: deg (negative = from above)")
    args = parser.parse_args(argv)
    args.out = args.out or os.path.join(log_root(), "render", "grasp_scene.png")
    try:
        refuse_existing([args.out], args.force)
    except FileExistsError as err:
        parser.error(str(err))
    backend = select_gl_backend()  # before mujoco is imported
    path = render(args.out, args.camera, args.width, args.height, args.distance, args.azimuth, args.elevation)
    print(f"[render_frame] MUJOCO_GL={backend}: wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
