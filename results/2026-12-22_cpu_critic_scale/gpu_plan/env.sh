# sourced by the plan's calls: the GPU machine's packages (../shared/gpu/prepare), logs, one speedrun per call of run
export PYTHONPATH=/tmp/gpu-site:$PWD PYTHONUNBUFFERED=1 GRASP_GYM_LOG_DIR=/tmp/gglogs TORCHINDUCTOR_COMPILE_THREADS=1
mkdir -p /tmp/gpujobs/logs
# Warp's CUDA kernels built on the CPU machine (results/2026-12-22_h100_seeds/next_gpu/cuda_kernel_cache.py), carried
# once as .gpu/warp_cuda_cache.txz: unpacked on the first call, then every call's cache (new kernels land there too)
if [ -f .gpu/warp_cuda_cache.txz ] && [ ! -d /tmp/warp-cache ]; then
  mkdir -p /tmp/warp-cache && tar -C /tmp/warp-cache -xJf .gpu/warp_cuda_cache.txz
fi
[ -d /tmp/warp-cache ] && export WARP_CACHE_PATH=/tmp/warp-cache
# run NAME SEED ITERATIONS [speedrun flags...]: one speedrun, its JSON under /tmp/gpujobs/NAME/, its log in logs/
run() {
  local name=$1 seed=$2 its=$3; shift 3
  python3 scripts/speedrun.py --task=franka_grasp_snn --seed "$seed" --max_iterations "$its" --chunk 25 \
    --keep_training --max_train_s 200 --out /tmp/gpujobs/$name --force "$@" > /tmp/gpujobs/logs/${name}_seed${seed}.log 2>&1
  echo "[plan] $name seed $seed rc=$? $(date +%T)"
}
