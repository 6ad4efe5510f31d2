"""scripts/render_frame.py: the picture goes under the log root unless --out names a path, and is never replaced
without --force (the README's picture in docs/images/ stays as committed)."""

import os
import subprocess
import sys

import imageio.v2 as imageio

from grasp_gym import GRASP_GYM_ROOT_DIR

SCRIPT = os.path.join(GRASP_GYM_ROOT_DIR, "scripts", "render_frame.py")
COMMITTED = os.path.join(GRASP_GYM_ROOT_DIR, "docs", "images", "grasp_scene.png")


def _render(*argv, log_dir):
    return subprocess.run(
        [sys.executable, SCRIPT, "--width", "64", "--height", "48", *argv],
        capture_output=True,
        text=True,
        timeout=300,
        env=dict(os.environ, GRASP_GYM_LOG_DIR=str(log_dir)),
    )


def test_default_output_is_under_the_log_root_and_is_not_replaced(tmp_path):
    committed = os.stat(COMMITTED).st_mtime_ns
    p = _render(log_dir=tmp_path)
    assert p.returncode == 0, p.stderr[-2000:]
    path = tmp_path / "render" / "grasp_scene.png"
    frame = imageio.imread(path)
    assert frame.shape == (48, 64, 3) and frame.std() > 5  # a picture of the scene, not a blank frame
    again = _render(log_dir=tmp_path)
    assert again.returncode == 2 and f"{path} exists: pass --force to replace it" in again.stderr
    assert _render("--force", log_dir=tmp_path).returncode == 0
    assert os.stat(COMMITTED).st_mtime_ns == committed
