"""scripts/install.sh's torch: an installed one is kept; with none, the CPU-only build where no NVIDIA driver is, and
PyPI's (CUDA) build where one is (--dry_run: pip resolves and installs nothing)."""

import os
import shutil
import subprocess
import sys

import pytest
import torch

from grasp_gym import GRASP_GYM_ROOT_DIR

INSTALL = os.path.join(GRASP_GYM_ROOT_DIR, "scripts", "install.sh")


def _dry_run(python, path=None):
    env = dict(os.environ, PYTHON=str(python))
    if path is not None:
        env["PATH"] = path
    done = subprocess.run(["bash", INSTALL, "--dry_run"], env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    return done.stdout


@pytest.fixture(scope="module")
def bare_python(tmp_path_factory):
    """The python of a new venv: no torch in it."""
    venv = tmp_path_factory.mktemp("bare") / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    return venv / "bin" / "python"


def _has_nvidia_driver():
    if os.path.exists("/proc/driver/nvidia/version"):
        return True
    return shutil.which("nvidia-smi") is not None and subprocess.run(["nvidia-smi", "-L"]).returncode == 0


def test_an_installed_torch_is_kept():
    assert _dry_run(sys.executable).splitlines() == [f"install.sh: keeps the installed torch {torch.__version__}"]


@pytest.mark.skipif(_has_nvidia_driver(), reason="this machine has an NVIDIA driver")
def test_without_torch_or_a_driver_it_takes_the_cpu_only_build(bare_python):
    out = _dry_run(bare_python)
    assert "install.sh: would run" in out and "--extra-index-url https://download.pytorch.org/whl/cpu" in out
    assert "Would install torch-2.13.0+cpu" in out  # pip's own verdict: the CPU build, not PyPI's CUDA one


def test_with_a_driver_it_takes_pypis_build(bare_python, tmp_path):
    fake_bin = tmp_path / "bin"
    fake_bin.mkdir()
    (fake_bin / "nvidia-smi").write_text("#!/bin/sh\necho 'GPU 0: a stand-in for the driver probe'\n")
    (fake_bin / "nvidia-smi").chmod(0o755)
    out = _dry_run(bare_python, path=f"{fake_bin}:{os.environ['PATH']}")
    (line,) = [line for line in out.splitlines() if line.startswith("install.sh: would run")]
    assert line.endswith("-m pip install torch==2.13.0")
