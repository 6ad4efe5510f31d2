"""docs/new_task.md shows the example task's code: every block is in its file, every class and method is shown."""

import ast
import os
import re

from helpers import DOC, SOURCES, blocks_by_file, read
from helpers import WALKTHROUGH_TASK as TASK

from grasp_gym import GRASP_GYM_ROOT_DIR


def test_the_walkthrough_shows_the_code_of_the_repo():
    doc = read(DOC)
    by_file = blocks_by_file(doc)
    assert sorted(by_file) == sorted(os.path.relpath(p, GRASP_GYM_ROOT_DIR) for p in SOURCES)
    for path, blocks in by_file.items():
        source = read(os.path.join(GRASP_GYM_ROOT_DIR, path))
        for block in blocks:
            assert block in source, f"docs/new_task.md block not in {path}:\n{block}"
    shown = "".join(b for blocks in by_file.values() for b in blocks)
    # every method of the task and every section of its config is shown somewhere in the walk-through
    for path in SOURCES[:2]:
        for node in ast.walk(ast.parse(read(path))):
            if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
                assert re.search(rf"(def|class) {node.name}\b", shown), f"{node.name} of {path} is not shown"
    assert 'task_registry.register("franka_reach_snn"' in shown
    assert f"python scripts/train.py --task={TASK}" in doc and f"python scripts/play.py --task={TASK}" in doc
