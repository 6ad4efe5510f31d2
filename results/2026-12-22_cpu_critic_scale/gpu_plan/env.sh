# sourced by the plan's calls: the GPU machine's packages (../shared/gpu/prepare), logs, one speedrun per call of run
export PYTHONPATH=/tmp/gpu-site:$PWD PYTHONUNBUFFERED=1 GRASP_GYM_LOG_DIR=/tmp/gglogs TORCHINDUCTOR_COMPILE_THREADS=1
mkdir -p /tmp/gpujobs/logs
# Warp's CUDA kernels built on the CPU machine (results/2026-12-22_h100_seeds/next_gpu/cuda_kernel_cache.py), carried
# once as .gpu/warp_cuda_cache.txz: unpacked on the first call, then every call's cache (new kernels land there too)
if [ -f .gpu/warp_cuda_cache.txz ] && [ ! -d /tmp/warp-cache ]; then
  mkdir -p /tmp/warp-cache && tar -C /tmp/warp-cache -xJf .gpu/warp_cuda_cache.txz
fi
[ -d /tmp/warp-cache ] && export WARP_CACHE_PATH=/tmp/warp-cache
# bytecode, as a user's pip install has it: prepare's take installs with --no-compile, and where PYTHONDONTWRITEBYTECODE
# is set (it is on the CPU machine) no import writes any, so each process compiles warp, mujoco_warp, rsl-rl and
# tensordict from source (2-core CPU: 7.4-9.2 s against 6.1-6.3 s for their imports with torch). Once per machine; the
# line it prints says whether the GPU machine wrote any
# (torch's own folder too, where the machine's install left it without)
if [ -f /tmp/gpu-site/.complete ] && [ ! -f /tmp/gpu-site/.compiled ]; then
  torch_dir=$(python3 -c 'import os, torch; print(os.path.dirname(torch.__file__))')
  echo "[env] dont_write_bytecode=$(python3 -c 'import sys; print(sys.flags.dont_write_bytecode)')," \
    ".pyc before: gpu-site $(find /tmp/gpu-site -name '*.pyc' | wc -l), torch $(find "$torch_dir" -name '*.pyc' | wc -l)"
  start=$(date +%s)
  python3 -m compileall -q -j 0 /tmp/gpu-site > /dev/null 2>&1
  [ -w "$torch_dir" ] && python3 -m compileall -q -j 0 "$torch_dir" > /dev/null 2>&1
  echo "[env] compiled in $(( $(date +%s) - start )) s"; touch /tmp/gpu-site/.compiled
fi
# run NAME SEED ITERATIONS [speedrun flags...]: one speedrun, its JSON under /tmp/gpujobs/NAME/, its log in logs/
run() {
  local name=$1 seed=$2 its=$3; shift 3
  python3 scripts/speedrun.py --task=franka_grasp_snn --seed "$seed" --max_iterations "$its" --chunk 25 \
    --keep_training --max_train_s 200 --out /tmp/gpujobs/$name --force "$@" > /tmp/gpujobs/logs/${name}_seed${seed}.log 2>&1
  echo "[plan] $name seed $seed rc=$? $(date +%T)"
}
