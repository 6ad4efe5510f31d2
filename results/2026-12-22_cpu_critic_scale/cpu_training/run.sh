# The baseline and value normalization in real PPO training on the CPU: franka_grasp_snn, seeds 1 and 2, 64 worlds,
# 100 iterations each, one run at a time, diagnostics every 5 iterations, evaluated on 64 fixed episodes.
#   bash results/2026-12-22_cpu_critic_scale/cpu_training/run.sh   (about 4.5 min a run on 2 cores)
here=$(dirname "$0")
export GRASP_GYM_LOG_DIR=${GRASP_GYM_LOG_DIR:-/tmp/cpu_training_logs}
for seed in 1 2; do
  for v in base vn; do
    extra=""; [ $v = vn ] && extra="--set train.critic.value_normalization=True"
    # shellcheck disable=SC2086
    python scripts/speedrun.py --task=franka_grasp_snn --seed $seed --max_iterations 100 --chunk 50 --keep_training \
      --max_train_s 3000 --out "$here/$v" --force --num_envs 64 --eval_episodes 64 --sim_device cpu --rl_device cpu \
      --set train.algorithm.diagnostics_interval=5 $extra
  done
done
