"""The top-level setup.py defers to pyproject.toml: tools that run it see the project's own name and version."""

import ast
import os
import re
import subprocess
import sys

from grasp_gym import GRASP_GYM_ROOT_DIR

SETUP_PY = os.path.join(GRASP_GYM_ROOT_DIR, "setup.py")


def test_setup_py_reads_its_metadata_from_pyproject():
    with open(os.path.join(GRASP_GYM_ROOT_DIR, "pyproject.toml")) as f:  # tomllib is 3.11+, we support 3.10
        table = f.read().split("[project]", 1)[1].split("\n[", 1)[0]
    project = dict(re.findall(r'^(name|version) = "([^"]+)"$', table, re.M))
    done = subprocess.run(
        [sys.executable, SETUP_PY, "--name", "--version"],
        cwd=GRASP_GYM_ROOT_DIR,
        capture_output=True,
        text=True,
        check=True,
    )
    assert done.stdout.split() == [project["name"], project["version"]]


def test_setup_py_declares_nothing_of_its_own():
    calls = [n for n in ast.walk(ast.parse(open(SETUP_PY).read())) if isinstance(n, ast.Call)]
    assert [(c.func.id, c.args, c.keywords) for c in calls] == [("setup", [], [])]
