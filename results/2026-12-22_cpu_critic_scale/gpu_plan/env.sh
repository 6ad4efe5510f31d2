# sourced by the plan's calls: the GPU machine's packages (../shared/gpu/prepare), logs, one speedrun per call of run
export PYTHONPATH=/tmp/gpu-site:$PWD PYTHONUNBUFFERED=1 GRASP_GYM_LOG_DIR=/tmp/gglogs TORCHINDUCTOR_COMPILE_THREADS=1
mkdir -p /tmp/gpujobs/logs
# run NAME SEED ITERATIONS [speedrun flags...]: one speedrun, its JSON under /tmp/gpujobs/NAME/, its log in logs/
run() {
  local name=$1 seed=$2 its=$3; shift 3
  python3 scripts/speedrun.py --task=franka_grasp_snn --seed "$seed" --max_iterations "$its" --chunk 25 \
    --keep_training --max_train_s 200 --out /tmp/gpujobs/$name --force "$@" > /tmp/gpujobs/logs/${name}_seed${seed}.log 2>&1
  echo "[plan] $name seed $seed rc=$? $(date +%T)"
}
