#!/usr/bin/env bash
# Install grasp_gym (editable). Keeps an existing torch (e.g. your CUDA build); where none is installed it
# installs torch==2.13.0 first, so pip does not pull a multi-GB CUDA build on a CPU-only machine.
#   bash scripts/install.sh         # the package
#   bash scripts/install.sh test    # + test extras (pytest, onnx, onnxruntime, imageio, nir, matplotlib)
set -euo pipefail
cd "$(dirname "$0")/.."
py=${PYTHON:-python3}
if ! "$py" -c "import torch" >/dev/null 2>&1; then
  "$py" -m pip install -q "torch==2.13.0"
fi
extras=""
[ "${1:-}" = "test" ] && extras="[test]"
"$py" -m pip install -q -e ".${extras}"
