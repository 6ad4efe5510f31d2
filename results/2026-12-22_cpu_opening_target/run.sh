# franka_grasp_snn with pre-grasp starts (share 0.25, as results/2026-12-22_cpu_pre_grasp/share_0.25) and one change
# on top: g* ramped over 2 cm (rewards.grip_geom.open_ramp=0.02), an approach opening of 7 cm inside the fingers'
# range (rewards.grip_geom.open_width=0.07), or the bound loss on action means past the clip
# (train.algorithm.bounds_loss_coef=1.0). 64 CPU worlds, 150 iterations, two runs at a time (about 5.5 min a pair on
# 2 cores); evaluations (64 fixed episodes) from the task's own start.
#   bash results/2026-12-22_cpu_opening_target/run.sh                      (VARIANTS="ramp open", SEEDS="6 1 2 3 4 5")
#   VARIANTS=bound SEEDS="6 4 1 2 3 5" bash results/2026-12-22_cpu_opening_target/run.sh
here=$(dirname "$0")
export GRASP_GYM_LOG_DIR=${GRASP_GYM_LOG_DIR:-/tmp/cpu_opening_logs}
declare -A SET=([ramp]=rewards.grip_geom.open_ramp=0.02 [open]=rewards.grip_geom.open_width=0.07
                [bound]=train.algorithm.bounds_loss_coef=1.0)
declare -A DIR=([ramp]=ramp_0.02 [open]=open_0.07 [bound]=bound_1.0)
one() {  # one run: variant, seed
  python scripts/speedrun.py --task=franka_grasp_snn --metric grasp --seed "$2" \
    --max_iterations 150 --chunk 50 --keep_training --max_train_s 3000 --out "$here/${DIR[$1]}" --force \
    --num_envs 64 --eval_episodes 64 --sim_device cpu --rl_device cpu --set train.algorithm.diagnostics_interval=5 \
    --set init_state.pre_grasp.share=0.25 --set "${SET[$1]}" > "/tmp/cpu_opening_${DIR[$1]}_$2.log" 2>&1
  echo "${DIR[$1]} seed $2 rc=$? $(date +%T)"
}
runs=(); for seed in ${SEEDS:-6 1 2 3 4 5}; do for v in ${VARIANTS:-ramp open}; do runs+=("$v $seed"); done; done
for ((i = 0; i < ${#runs[@]}; i += 2)); do
  one ${runs[i]} & [ -n "${runs[i+1]:-}" ] && one ${runs[i+1]} & wait
done
