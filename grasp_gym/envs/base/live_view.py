"""The window of a task built without headless: world cfg.viewer.env_id of the batch, live, after every env step.

Where no window can open (no display, no GLFW) the task says so in one line and runs headless; closing the window
lets the run go on headless too.
"""

from __future__ import annotations

from grasp_gym.sim.viewer import KEYS_HELP, LiveViewer, display_problem


def open_for(env):
    """A LiveViewer on env's world cfg.viewer.env_id showing its current state, or None (printed why) where no
    window can open; ValueError for a world the batch does not have."""
    world = int(env.cfg.viewer.env_id)
    if not 0 <= world < env.num_envs:
        raise ValueError(
            f"viewer.env_id = {world}: this run has {env.num_envs} envs (0..{env.num_envs - 1}); --viewer_env picks one"
        )
    problem = display_problem()
    if problem is not None:
        print(f"[viewer] {problem}: running headless (--headless skips the viewer)")
        return None
    viewer = LiveViewer(env.mj_model, env.dt, env.cfg.viewer.real_time, env.cfg.viewer.camera)
    pace = "real time" if viewer.real_time else "as fast as it runs"
    print(f"[viewer] env {world} of {env.num_envs} in a window at {pace} ({KEYS_HELP}); closing it goes on headless")
    show(env, viewer)
    return viewer


def show(env, viewer) -> LiveViewer | None:
    """Show env's viewed world in viewer (its qpos, qvel and the task's markers, e.g. the pick goal); returns the
    viewer, or None once its window was closed."""
    world = int(env.cfg.viewer.env_id)
    qpos, qvel = env.sim.qpos[world].cpu().numpy(), env.sim.qvel[world].cpu().numpy()
    markers = [(pos, radius, rgba) for _, pos, radius, rgba in env.render_markers([world])]
    if viewer.show(qpos, qvel, markers):
        return viewer
    print("[viewer] window closed: going on headless")
    return None
