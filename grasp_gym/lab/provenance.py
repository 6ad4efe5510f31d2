"""Where a result came from: the commit of the checkout that made it."""

from __future__ import annotations

import subprocess

from grasp_gym import GRASP_GYM_ROOT_DIR


def git_commit() -> str | None:
    """HEAD of the checkout that ran the experiment (None outside a git checkout)."""
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], cwd=GRASP_GYM_ROOT_DIR, capture_output=True, text=True)
    except OSError:
        return None
    if out.returncode != 0:
        return None
    return out.stdout.strip() or None
