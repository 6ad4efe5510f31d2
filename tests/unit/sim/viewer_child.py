"""Run by test_viewer.py under Xvfb: a task built without headless (the window of play.py and train.py), stepped
with the viewer's keys pressed through its key callback, then left open for the test's screenshot.

    python tests/unit/sim/viewer_child.py TASK ENV_ID    # prints one JSON line, waits for a line on stdin
"""

import json
import sys
import threading
import time

import torch

import grasp_gym.envs  # noqa: F401  (registers the tasks)
from grasp_gym.registry import task_registry
from grasp_gym.sim.viewer import KEY_F, KEY_RIGHT, KEY_SPACE

task, env_id = sys.argv[1], int(sys.argv[2])
env_cfg, _ = task_registry.get_cfgs(task)
env_cfg.env.num_envs = 2
env_cfg.viewer.env_id = env_id
env = task_registry.make_env(task, env_cfg, "cpu", headless=False)
viewer = env.viewer
report = {"opened": viewer is not None, "dt": env.dt}
if viewer is not None:
    push = torch.full((env.num_envs, env.num_actions), 0.8)  # moves the arm away from its reset pose
    for _ in range(10):
        env.step(push)
    # real time: showing a state 10 times takes 10 env steps of time (a CPU step alone is slower than that)
    qpos, qvel = env.sim.qpos[env_id].numpy(), env.sim.qvel[env_id].numpy()
    start = time.perf_counter()
    for _ in range(10):
        viewer.show(qpos, qvel)
    report["real_time_s"] = time.perf_counter() - start
    viewer._on_key(KEY_F)
    report["real_time_after_f"] = viewer.real_time
    viewer._on_key(KEY_F)

    viewer._on_key(KEY_SPACE)  # what GLFW calls on Space: pause
    before = env.common_step_counter
    stepper = threading.Thread(target=env.step, args=(push,))
    stepper.start()
    stepper.join(2.0)
    report["held_while_paused"] = stepper.is_alive()
    viewer._on_key(KEY_RIGHT)  # one step
    stepper.join(60.0)
    report["one_step_on_right"] = (not stepper.is_alive()) and env.common_step_counter == before + 1

    scene = viewer.handle.user_scn
    report["markers"] = [scene.geoms[i].pos.tolist() for i in range(scene.ngeom)]
    report["goal"] = env.goal_pos[env_id].tolist() if hasattr(env, "goal_pos") else None
    report["qpos"] = env.sim.qpos[env_id].tolist()
print(json.dumps(report), flush=True)
sys.stdin.readline()  # the screenshot is taken now
if viewer is not None:
    viewer.close()
