# The vanilla SNN configuration (no curriculum, no delta observation) with value normalization off and on (the
# default since d420fbd), seeds 1 and 2, 64 CPU worlds, 100 iterations, the pair of one seed side by side.
#   bash results/2026-12-22_cpu_critic_scale/cpu_training_vanilla/run.sh   (about 9 min a pair on 2 shared cores)
here=$(dirname "$0")
export GRASP_GYM_LOG_DIR=${GRASP_GYM_LOG_DIR:-/tmp/cpu_training_logs}
one() {  # one run: variant (novn or vn), seed
  python scripts/speedrun.py --task=franka_grasp_snn_vanilla --seed "$2" --max_iterations 100 --chunk 50 \
    --keep_training --max_train_s 3000 --out "$here/$1" --force --num_envs 64 --eval_episodes 64 --sim_device cpu \
    --rl_device cpu --set train.algorithm.diagnostics_interval=5 \
    --set train.critic.value_normalization="$([ "$1" = vn ] && echo True || echo False)" > "/tmp/cpu_vanilla_$1_$2.log" 2>&1
  echo "$1 seed $2 rc=$? $(date +%T)"
}
for seed in ${SEEDS:-1 2}; do
  one novn "$seed" & one vn "$seed" & wait
done
