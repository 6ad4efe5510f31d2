# The GPU session's calls, each started the moment the last returns (the machine stays warm 30 s), after
# `../shared/gpu/prepare` has packed .gpu/part1 and .gpu/part2 and `bash .gpu/part1/take` (carry .gpu/part1) ran.
# The call that installs also pays the cold compile (115 s at start-up on the H100 on 2026-12-22, against 21-33 s
# warm), so it runs the short question; five runs of 300 iterations took 503-517 s warm and would not fit a 600 s
# call cold. Run on 2026-12-22 (fifth session): novn, seeds_a, seeds_b (results/2026-12-22_h100_sweep10/).
# Run on 2026-12-22 (sixth session): pg6, pg_a, pg_b, pg6_300, r150pg + r150 (results/2026-12-22_h100_pre_grasp/).
# Next, pre-grasp starts with the bound loss on action means past the clip (train.algorithm.bounds_loss_coef, first
# run on the GPU: the install call shows whether its graphed step records), then the g* ramp if budget is left
# (results/2026-12-22_cpu_opening_target/). One run alone takes ~145 s warm (63 s of training), five at once ~485 s:
#   INSTALL=1 bash results/2026-12-22_h100_seeds/next_gpu/sweep.sh b6 franka_grasp_snn 300 6 -- --set init_state.pre_grasp.share=0.25 --set train.algorithm.bounds_loss_coef=1.0   (carry .gpu/part2; ~330 s cold)
#   bash .../sweep.sh b_a franka_grasp_snn 300 1 2 3 4 5 -- (the same two --set)   (~485 s)
#   bash .../sweep.sh b_b franka_grasp_snn 300 6 7 8 9 10 -- (the same two --set)  (~485 s; then on the CPU
#     experiment.py sweep-report --speedruns b_a/speedrun/*.json b_b/speedrun/*.json --out results/<date>_<card>_bound_loss)
#   bash .../sweep.sh ramp6 franka_grasp_snn 300 6 -- --set init_state.pre_grasp.share=0.25 --set rewards.grip_geom.open_ramp=0.02   (~145 s)
# and after them, as budget allows: vanilla franka_grasp_snn_vanilla 300 1 2 3 (the 2x2 row the VN default owes),
# ann franka_grasp_ann 300 1..10, the DR and LCC tasks' five, pick franka_pick_snn 300 1 2 3 -- --metric pick.
# Every run's checkpoint comes back in NAME.tgz (speedrun/*.pt), for play.py --geometry on the CPU.
# LIMIT_S (default: what is left of 575 s after the install) bounds the sweep inside the call's 600 s, and each run's
# training ends in time to write its result.
T0=$(date +%s)
# NAME TASK ITERATIONS SEEDS... [-- experiment.py flags]: the seeds at once with experiment.py sweep, -> $OUT/NAME.tgz
# the install call carries the last part that prepare packed (the one that installs); the earlier parts came before
[ "${INSTALL:-0}" = 1 ] && { bash "$(ls -d .gpu/part* | sort -V | tail -1)/take" || exit 1; }
. results/2026-12-22_cpu_critic_scale/gpu_plan/env.sh
[ -f /tmp/gpu-site/.complete ] || { echo "a fresh machine: run part 1, then this with INSTALL=1"; exit 3; }
name=$1 task=$2 its=$3; shift 3
seeds=(); while [ $# -gt 0 ] && [ "$1" != -- ]; do seeds+=("$1"); shift; done; [ "${1:-}" = -- ] && shift
limit=${LIMIT_S:-$((575 - $(date +%s) + T0))}
# the runs also stop training in time to evaluate and write their JSONs (start-up 115 s cold, 21 s warm; the
# evaluations and the final one about 60 s): a run cut short says so in its iterations, a killed one writes nothing
startup=$([ "${INSTALL:-0}" = 1 ] && echo 120 || echo 30)
timeout "$limit" python3 scripts/experiment.py sweep --task "$task" --seeds "${seeds[@]}" --parallel ${#seeds[@]} \
  --max_iterations "$its" --max_train_s $((limit - startup - 90)) --out /tmp/gpujobs/$name "$@"
# the runs' policies too (a few hundred kB each), so a failing one can be played on the CPU
for j in /tmp/gpujobs/$name/speedrun/*.json; do
  cp "$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["checkpoint"])' "$j")" /tmp/gpujobs/$name/speedrun/ 2>/dev/null
done
tar -C /tmp/gpujobs -czf $OUT/$name.tgz $name
