#!/usr/bin/env bash
# Install grasp_gym (editable) with the exact versions the tests ran with (constraints.txt).
#   bash scripts/install.sh            # the package
#   bash scripts/install.sh test       # + test extras (pytest, ruff, onnx, onnxruntime, imageio, nir, matplotlib)
#   bash scripts/install.sh test --latest   # the newest versions pyproject.toml's ranges allow (CI's drift check)
#   bash scripts/install.sh --dry_run  # only say which torch it would install (pip --dry-run), install nothing
# Keeps an existing torch (e.g. your CUDA build): it is never upgraded or replaced. Where none is installed it
# installs torch==2.13.0 first: on a machine without an NVIDIA driver the CPU-only build from PyTorch's CPU index
# (on Linux PyPI's torch is the multi-GB CUDA build; "2.13.0+cpu" sorts above it, so pip takes the CPU one), and
# PyPI's default build where a driver is found.
set -euo pipefail
cd "$(dirname "$0")/.."
py=${PYTHON:-python3}
cpu_index=https://download.pytorch.org/whl/cpu
extras="" latest=0 dry=0
for arg in "$@"; do
  case "$arg" in
    test) extras="[test]" ;;
    --latest) latest=1 ;;
    --dry_run) dry=1 ;;
    *) echo "install.sh: unknown argument '$arg' (expected: test, --latest, --dry_run)" >&2; exit 2 ;;
  esac
done
torch_install=()
if ! "$py" -c "import torch" >/dev/null 2>&1; then
  if [ -e /proc/driver/nvidia/version ] || nvidia-smi -L >/dev/null 2>&1; then
    torch_install=("$py" -m pip install "torch==2.13.0")  # a GPU: PyPI's build, with CUDA
  else  # torch's own wheel alone from the CPU index; its dependencies come from the usual one, below
    torch_install=("$py" -m pip install "torch==2.13.0" --no-deps --extra-index-url "$cpu_index")
  fi
fi
if [ "$dry" = 1 ]; then
  if [ "${#torch_install[@]}" = 0 ]; then
    echo "install.sh: keeps the installed torch $("$py" -c "import torch; print(torch.__version__)")"
  else
    echo "install.sh: would run ${torch_install[*]}"
    "${torch_install[@]}" --dry-run --no-deps --ignore-installed
  fi
  exit 0
fi
if [ "${#torch_install[@]}" != 0 ]; then
  "${torch_install[@]}" -q
  "$py" -m pip install -q "torch==$("$py" -c "import importlib.metadata as m; print(m.version('torch'))")"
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
