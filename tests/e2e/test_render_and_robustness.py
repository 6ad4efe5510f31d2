"""Two scripts that write beside the runs: render_frame.py (the picture goes under the log root unless --out names a
path, never replaced without --force: the README's picture in docs/images/ stays as committed) and robustness.py
(held-out settings, grasps followed by a scripted lift, or on a pick task the policy's own lift and pick)."""

import json
import os

import imageio.v2 as imageio
from helpers import run_script

from grasp_gym import GRASP_GYM_ROOT_DIR

COMMITTED = os.path.join(GRASP_GYM_ROOT_DIR, "docs", "images", "grasp_scene.png")


def _render(*argv, log_dir):
    return run_script("render_frame.py", "--width", "64", "--height", "48", *argv, log_dir=log_dir)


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


SEED3 = os.path.join(GRASP_GYM_ROOT_DIR, "pretrained", "franka_grasp_snn_seed3", "model_299.pt")


# 3 s episodes, not 10: the grasps come after about 0.9 s, the lifts and picks by about 1.5 s
SHORT_EPISODES = ["--set", "env.episode_length_s=3.0"]


def test_robustness_evaluates_each_setting_and_lifts_after_the_grasp(tmp_path):
    args = ["--task", "franka_grasp_snn", "--sim_device", "cpu", "--num_envs", "4", "--episodes", "4", *SHORT_EPISODES]
    args += ["--checkpoints", SEED3]
    p = run_script("robustness.py", *args, "--settings", "nominal", "edge_4cm", log_dir=tmp_path, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    path = tmp_path / "robustness" / "robustness.json"
    rows = json.loads(path.read_text())["rows"]
    assert [(r["setting"], r["episodes"]) for r in rows] == [("nominal", 4), ("edge_4cm", 4)]
    nominal = rows[0]
    # this policy grasps the scene's cube in 100 % of 64 CPU episodes (of 10 s), and the lift raises every one of them
    assert nominal["grasp_rate"] >= 0.75 and nominal["lift_share"] >= 0.75 and nominal["lift_by"] == "scripted"
    assert "pick_rate" not in nominal
    for r in rows:
        assert r["grasps"] == round(r["grasp_rate"] * 4) and (r["lift_share"] is None or 0 <= r["lift_share"] <= 1)
    again = run_script("robustness.py", *args, "--settings", "nominal", log_dir=tmp_path)
    assert again.returncode == 2 and f"{path} exists: pass --force to replace it" in again.stderr
    bad = run_script("robustness.py", *args, "--settings", "moon_gravity", log_dir=tmp_path)
    errors = [line for line in bad.stderr.splitlines() if "error:" in line]
    assert bad.returncode == 2 and errors == [
        "error: unknown setting 'moon_gravity'; available: "
        + ", ".join(
            [
                "nominal",
                "edge_4cm",
                "edge_6cm",
                "mass_0.05kg",
                "mass_0.5kg",
                "friction_half",
                "noise_5mm",
                "all_at_once",
            ]
        )
    ]


PICK = os.path.join(GRASP_GYM_ROOT_DIR, "pretrained", "franka_pick_snn_seed1", "model_999.pt")


def test_robustness_of_a_pick_policy_lets_it_lift_and_reports_its_picks(tmp_path):
    args = ["--task", "franka_pick_snn", "--sim_device", "cpu", "--num_envs", "4", "--episodes", "4", *SHORT_EPISODES]
    p = run_script("robustness.py", *args, "--checkpoints", PICK, "--settings", "nominal", log_dir=tmp_path)
    assert p.returncode == 0, p.stderr[-2000:]
    (row,) = json.loads((tmp_path / "robustness" / "robustness.json").read_text())["rows"]
    # no scripted lift: the policy's own picks, all 4 as in play.py's evaluation of it (test_pretrained_pick.py)
    assert row["lift_by"] == "policy" and row["grasps"] == 4 and row["lift_share"] == 1.0
    assert row["pick_rate"] == 1.0 and row["pick_ci"][1] == 1.0 and 0 <= row["placed_static_rate"] <= 1
    assert "grasp 100.0 %, lift (policy) 100.0 %, pick 100.0 %" in p.stdout
