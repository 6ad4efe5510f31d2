"""The pretrained pick policy still picks with today's code: the task, the checkpoint and the evaluation agree."""

import json
import os

from helpers import run_script


def test_the_pretrained_pick_policy_brings_every_cube_to_its_goal_on_the_cpu(tmp_path):
    # 100 % of its 1000 H100 evaluation episodes and of 128 CPU ones (results/2026-12-25_h100_h200_pick/)
    checkpoint = os.path.join("pretrained", "franka_pick_snn_seed1", "model_999.pt")
    flags = f"--task franka_pick_snn --num_envs 4 --episodes 4 --checkpoint_path {checkpoint} --no_progress"
    p = run_script("play.py", *flags.split(), log_dir=tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    with open(tmp_path / "play" / "pretrained_franka_pick_snn_seed1" / "eval_model_999_4ep.json") as f:
        result = json.load(f)
    assert result["iteration"] == 999 and result["episodes"] == 4
    assert result["pick_successes"] == 4 and result["grasp_successes"] == 4
    assert 0.5 < result["mean_time_to_pick_s"] < 3.0  # a pick takes about 1 s of the 10 s episode
