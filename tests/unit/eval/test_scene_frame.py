"""render_frame.py's output path: under the log root unless --out names one, and an existing picture kept."""

import argparse
import os

import pytest

from grasp_gym.eval.scene_frame import complete_flags


def test_the_picture_goes_under_the_log_root_and_is_not_replaced_unasked(tmp_path, monkeypatch):
    monkeypatch.setenv("GRASP_GYM_LOG_DIR", str(tmp_path))
    args = argparse.Namespace(out=None, force=False)
    complete_flags(args)
    assert args.out == os.path.join(str(tmp_path), "render", "grasp_scene.png")
    picture = tmp_path / "scene.png"
    picture.write_bytes(b"png")
    with pytest.raises(ValueError, match=f"{picture} exists: pass --force to replace it"):
        complete_flags(argparse.Namespace(out=str(picture), force=False))
    forced = argparse.Namespace(out=str(picture), force=True)
    complete_flags(forced)
    assert forced.out == str(picture) and picture.read_bytes() == b"png"  # the check writes nothing
