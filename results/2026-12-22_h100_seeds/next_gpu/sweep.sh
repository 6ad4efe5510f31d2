# The next GPU session's calls, each started the moment the last returns (the machine stays warm 30 s), after
# `../shared/gpu/prepare` has packed .gpu/part1 and .gpu/part2 and `bash .gpu/part1/take` (carry .gpu/part1) ran:
#   INSTALL=1 bash results/2026-12-22_h100_seeds/next_gpu/sweep.sh seeds6 franka_grasp_snn 300 6 7 8 9 10  (carry .gpu/part2)
#   bash .../sweep.sh novn franka_grasp_snn 150 4 6 -- --set train.critic.value_normalization=False
#   bash .../sweep.sh vanilla franka_grasp_snn_vanilla 300 1 2 3
# NAME TASK ITERATIONS SEEDS... [-- experiment.py flags]: the seeds at once with experiment.py sweep, -> $OUT/NAME.tgz
[ "${INSTALL:-0}" = 1 ] && { bash .gpu/part2/take || exit 1; }
. results/2026-12-22_cpu_critic_scale/gpu_plan/env.sh
[ -f /tmp/gpu-site/.complete ] || { echo "a fresh machine: run part 1, then this with INSTALL=1"; exit 3; }
name=$1 task=$2 its=$3; shift 3
seeds=(); while [ $# -gt 0 ] && [ "$1" != -- ]; do seeds+=("$1"); shift; done; [ "${1:-}" = -- ] && shift
timeout 540 python3 scripts/experiment.py sweep --task "$task" --seeds "${seeds[@]}" --parallel ${#seeds[@]} \
  --max_iterations "$its" --out /tmp/gpujobs/$name "$@"
tar -C /tmp/gpujobs -czf $OUT/$name.tgz $name
