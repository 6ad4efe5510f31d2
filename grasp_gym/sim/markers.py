"""Visual-only marker spheres (the pick task's goal) added to a MuJoCo scene about to be drawn."""

import numpy as np


def add_sphere(mujoco, scene, pos, radius: float, rgba) -> None:
    """Append a sphere to scene (an MjvScene: a renderer's scene or a viewer's user_scn), if it has room; the physics
    never sees it."""
    if scene.ngeom >= scene.maxgeom:
        return
    mujoco.mjv_initGeom(
        scene.geoms[scene.ngeom],
        mujoco.mjtGeom.mjGEOM_SPHERE,
        np.array([radius, 0.0, 0.0]),
        np.asarray(pos, dtype=np.float64),
        np.eye(3).flatten(),
        np.asarray(rgba, dtype=np.float32),
    )
    scene.ngeom += 1
