#!/usr/bin/env bash
# Install grasp_gym (editable) with the exact versions the tests ran with (constraints.txt).
#   bash scripts/install.sh            # the package
#   bash scripts/install.sh test       # + test extras (pytest, ruff, onnx, onnxruntime, imageio, nir, matplotlib)
#   bash scripts/install.sh test --latest   # the newest versions pyproject.toml's ranges allow (CI's drift check)
# Keeps an existing torch (e.g. your CUDA build); where none is installed it installs torch==2.13.0 first, so pip
# does not pull a multi-GB CUDA build on a CPU-only machine. torch is never upgraded or pinned by this script.
set -euo pipefail
cd "$(dirname "$0")/.."
py=${PYTHON:-python3}
extras="" latest=0
for arg in "$@"; do
  case "$arg" in
    test) extras="[test]" ;;
    --latest) latest=1 ;;
    *) echo "install.sh: unknown argument '$arg' (expected: test, --latest)" >&2; exit 2 ;;
  esac
done
if ! "$py" -c "import torch" >/dev/null 2>&1; then
  "$py" -m pip install -q "torch==2.13.0"
fi
# the torch now installed stays as it is, in both modes
keep_torch=$(mktemp)
trap 'rm -f "$keep_torch"' EXIT
"$py" -c "import importlib.metadata as m; print('torch==' + m.version('torch'))" > "$keep_torch"
if [ "$latest" = 1 ]; then
  "$py" -m pip install -q --upgrade --upgrade-strategy eager -c "$keep_torch" -e ".${extras}"
else
  "$py" -m pip install -q -c constraints.txt -c "$keep_torch" -e ".${extras}"
fi
