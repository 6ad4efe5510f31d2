# franka_grasp_snn (or TASK) at today's defaults with pre-grasp starts off and at a share of 0.25, 64 CPU worlds, 150
# iterations, the pair of one seed side by side (about 7 min a pair on 2 shared cores). The evaluations (64 fixed
# episodes) start from the task's own start in both: speedrun applies the evaluation settings after --set.
#   bash results/2026-12-22_cpu_pre_grasp/run.sh        (SEEDS="6 4" by default; then SEEDS="1 2")
#   TASK=franka_pick_snn METRIC=pick SEEDS=1 bash results/2026-12-22_cpu_pre_grasp/run.sh   (the pick task's pair)
here=$(dirname "$0")
export GRASP_GYM_LOG_DIR=${GRASP_GYM_LOG_DIR:-/tmp/cpu_pre_grasp_logs}
one() {  # one run: share, seed
  python scripts/speedrun.py --task="${TASK:-franka_grasp_snn}" --metric "${METRIC:-grasp}" --seed "$2" \
    --max_iterations 150 --chunk 50 --keep_training --max_train_s 3000 --out "$here/share_$1" --force \
    --num_envs 64 --eval_episodes 64 --sim_device cpu --rl_device cpu --set train.algorithm.diagnostics_interval=5 \
    --set init_state.pre_grasp.share="$1" > "/tmp/cpu_pre_grasp_${TASK:-grasp}_$1_$2.log" 2>&1
  echo "share $1 seed $2 rc=$? $(date +%T)"
}
for seed in ${SEEDS:-6 4}; do
  one 0.0 "$seed" & one 0.25 "$seed" & wait
done
