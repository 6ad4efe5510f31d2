"""Where things are written: the log root, the folder for a checkpoint's outputs, and the no-overwrite rule.

Scripts write under the log root by default and into the repository's tracked folders (results/, benchmarks/,
docs/, pretrained/) only when a path is given explicitly; nothing that exists is replaced without --force.
"""

from __future__ import annotations

import os

from grasp_gym import GRASP_GYM_LOG_DIR, GRASP_GYM_ROOT_DIR


def log_root() -> str:
    """Folder holding logs/<experiment>/<run>: $GRASP_GYM_LOG_DIR if set (tests, clusters), else <repo>/logs."""
    return os.environ.get("GRASP_GYM_LOG_DIR") or GRASP_GYM_LOG_DIR


def _inside(path: str, folder: str) -> bool:
    """True when path is folder or lies below it."""
    path, folder = os.path.abspath(path), os.path.abspath(folder)
    return os.path.commonpath([path, folder]) == folder


def outputs_beside(checkpoint: str, out: str | None = None) -> str:
    """The folder for what is made from a checkpoint (evaluations, videos, exports): out if given, else the
    checkpoint's folder; a folder of the repository outside the log root (a tracked one, such as pretrained/) is
    mirrored under <log root>/play/ instead, so nothing is written into tracked files unasked."""
    if out:
        return os.path.abspath(out)
    folder = os.path.dirname(os.path.abspath(checkpoint))
    if _inside(folder, GRASP_GYM_ROOT_DIR) and not _inside(folder, log_root()):
        return os.path.join(log_root(), "play", os.path.relpath(folder, GRASP_GYM_ROOT_DIR).replace(os.sep, "_"))
    return folder


def refuse_existing(paths, force: bool) -> None:
    """FileExistsError naming the first of paths that exists, unless force."""
    existing = [path for path in paths if os.path.exists(path)]
    if existing and not force:
        raise FileExistsError(f"{existing[0]} exists: pass --force to replace it, or --out to write elsewhere")
