# cpu_training/run.sh on four more seeds (3-6), two runs at a time: the baseline and value normalization of one seed
# side by side, now with critic/reward_horizon_value in the diagnostics (main at 9d19d69).
#   bash results/2026-12-22_cpu_critic_scale/cpu_training_more/run.sh   (about 9 min a pair on 2 shared cores)
here=$(dirname "$0")
export GRASP_GYM_LOG_DIR=${GRASP_GYM_LOG_DIR:-/tmp/cpu_training_logs}
one() {  # one run: variant, seed
  extra=""; [ "$1" = vn ] && extra="--set train.critic.value_normalization=True"
  # shellcheck disable=SC2086
  python scripts/speedrun.py --task=franka_grasp_snn --seed "$2" --max_iterations 100 --chunk 50 --keep_training \
    --max_train_s 3000 --out "$here/$1" --force --num_envs 64 --eval_episodes 64 --sim_device cpu --rl_device cpu \
    --set train.algorithm.diagnostics_interval=5 $extra > "/tmp/cpu_more_$1_$2.log" 2>&1
  echo "$1 seed $2 rc=$? $(date +%T)"
}
for seed in ${SEEDS:-3 4 5 6}; do
  one base "$seed" & one vn "$seed" & wait
done
