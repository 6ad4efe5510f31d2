"""docs/new_task.md: its python blocks grouped by the `File: <path>` line before them (for the doc tests)."""

import os
import re

from grasp_gym import GRASP_GYM_ROOT_DIR

DOC = os.path.join(GRASP_GYM_ROOT_DIR, "docs", "new_task.md")
TASK = "franka_reach_snn"
SOURCES = [
    os.path.join(GRASP_GYM_ROOT_DIR, "grasp_gym", "envs", *p)
    for p in [("franka", "franka_reach.py"), ("franka", "franka_reach_config.py"), ("__init__.py",)]
]


def read(path):
    """The text of a file."""
    with open(path) as f:
        return f.read()


def blocks_by_file(text):
    """The fenced ```python blocks of the walk-through grouped by the `File: <path>` line before them, in order."""
    out, current = {}, None
    for marker, block in re.findall(r"^File: `([^`]+)`$|^```python\n(.*?)^```", text, flags=re.S | re.M):
        if marker:
            current = marker
        else:
            assert current is not None, f"a python block before any File: line:\n{block}"
            out.setdefault(current, []).append(block)
    return out
