"""LiveViewer: MuJoCo's passive viewer window on one world of the batch, fed that world's state after each env step.

Keys, besides MuJoCo's own (drag to orbit, scroll to zoom, Esc for the free camera, Tab / Shift+Tab for its panels):
    Space   pause / resume the run (the window stays live while paused)
    Right   one env step while paused
    F       real time <-> as fast as the run goes
"""

from __future__ import annotations

import atexit
import os
import sys
import threading
import time
import warnings

import numpy as np

from grasp_gym.sim.markers import add_sphere

KEY_SPACE, KEY_RIGHT, KEY_F = 32, 262, 70  # GLFW key codes, as mujoco.viewer hands them to key_callback
KEYS_HELP = "Space pause/resume, Right one step while paused, F real time/fast"


def display_problem() -> str | None:
    """Why no window can open here (one phrase), or None when GLFW can open the display."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return "no display (DISPLAY is not set)"
    try:
        import glfw
    except ImportError as err:  # the glfw package (a mujoco dependency) found no GLFW library
        return f"GLFW is not available ({err})"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # glfw turns its error callback into a warning: our line says it
        # mujoco's viewer initializes GLFW again in its own thread (a no-op then) and terminates it at exit
        if not glfw.init():
            return f"GLFW cannot open the display {os.environ.get('DISPLAY', '')!r}"
    return None


class LiveViewer:
    """A passive mujoco.viewer window showing one world's state, with pause / step keys and real-time pacing.

    show() is called once per env step with that world's qpos and qvel (host arrays): it copies them into the
    window's MjData, draws the markers, then waits while paused and, in real time, until the step's time is due."""

    def __init__(self, model, step_dt: float, real_time: bool = True, camera: str | None = None) -> None:
        import mujoco
        import mujoco.viewer

        self.mujoco, self.model, self.step_dt = mujoco, model, float(step_dt)
        self.data = mujoco.MjData(model)
        self.real_time, self.paused = bool(real_time), False
        self._steps_granted = 0
        self._keys = threading.Lock()  # key_callback runs on the viewer's render thread
        running = set(threading.enumerate())
        self.handle = mujoco.viewer.launch_passive(
            model, self.data, key_callback=self._on_key, show_left_ui=False, show_right_ui=False
        )
        # the window's render thread: joined on close, since exiting while it draws crashes in GLX
        self._threads = [t for t in threading.enumerate() if t not in running]
        atexit.register(self.close)
        if camera is not None:  # start on the task's camera (the video's view); Esc frees it
            cam_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
            if cam_id >= 0:
                with self.handle.lock():
                    self.handle.cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
                    self.handle.cam.fixedcamid = cam_id
        self._due = time.perf_counter()

    def _on_key(self, keycode: int) -> None:
        with self._keys:
            if keycode == KEY_SPACE:
                self.paused = not self.paused
            elif keycode == KEY_RIGHT and self.paused:
                self._steps_granted += 1
            elif keycode == KEY_F:
                self.real_time = not self.real_time

    def is_open(self) -> bool:
        """False once the window was closed (by the user or close())."""
        return self.handle.is_running()

    def show(self, qpos: np.ndarray, qvel: np.ndarray | None = None, markers=()) -> bool:
        """Show a state (markers: [(position (3,), radius m, rgba)] spheres), wait while paused and, in real time,
        until the step is due; False once the window is closed."""
        if not self.is_open():
            return False
        with self.handle.lock():
            self.data.qpos[:] = qpos
            if qvel is not None:
                self.data.qvel[:] = qvel
            self.mujoco.mj_forward(self.model, self.data)
            scene = self.handle.user_scn
            scene.ngeom = 0
            for pos, radius, rgba in markers:
                add_sphere(self.mujoco, scene, pos, radius, rgba)
        self.handle.sync()
        self._wait()
        return self.is_open()

    def _wait(self) -> None:
        """Hold the run while paused (until Right grants a step), then pace it to real time where asked."""
        while self.is_open():
            with self._keys:
                if not self.paused:
                    break
                if self._steps_granted:
                    self._steps_granted -= 1
                    break
            time.sleep(0.02)
            self._due = time.perf_counter()  # after a pause, real time restarts from now
        now, target = time.perf_counter(), self._due + self.step_dt
        if not self.real_time or now >= target:  # fast, or behind: never race to catch up
            self._due = now
            return
        self._due = target
        time.sleep(target - now)

    def close(self) -> None:
        """Close the window (if still open) and wait for its render thread to end."""
        self.handle.close()
        for thread in self._threads:
            thread.join(timeout=10.0)
        self._threads = []
