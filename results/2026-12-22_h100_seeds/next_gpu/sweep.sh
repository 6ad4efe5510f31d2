# The GPU session's calls, each started the moment the last returns (the machine stays warm 30 s), after
# `../shared/gpu/prepare` has packed .gpu/part1..N and `bash .gpu/partK/take` (carry .gpu/partK) ran for every part
# but the last; the call with INSTALL=1 carries the last part and installs. It also pays the cold compile (115-229 s at
# start-up on the H100, against 21-33 s warm), so it runs at most three runs of 300 iterations (two took 330 s).
# Warm: one run alone ~145 s (63 s of training), five at once ~485 s, six 521 s (LIMIT_S=585), three ~220 s.
# Run on 2026-12-22 (fifth session): novn, seeds_a, seeds_b (results/2026-12-22_h100_sweep10/).
# Run on 2026-12-22 (sixth session): pg6, pg_a, pg_b, pg6_300, r150pg + r150 (results/2026-12-22_h100_pre_grasp/).
# Run on 2026-12-22 (seventh session): b64, ramp6 + rb6 + half6, ramp_a, ramp_b (results/2026-12-22_h100_open_ramp/).
# Run on 2026-12-24 (eighth session): ann_a, ann_b, ann_c + snnv + annv, dr + pick (results/2026-12-24_h100_recipe/);
# the recipe is the default since, so no --set is needed for it.
# Run on 2026-12-25 (ninth session): lcc_a (killed: start-up 229 s, not the 120 s then guessed), dr + lcc_b, lcc_c
# (results/2026-12-25_h100_dr_lcc/); the runs have written their results by a deadline since (--deadline_s).
# Run on 2026-12-25 (tenth session): held (pick, install call), lcc15_a, lcc15_b (results/2026-12-25_h100_pick_held/,
# results/2026-12-25_h100_lcc15/); both settings are defaults since, so no --set is needed for them.
# Run on 2026-12-25 (eleventh session): pick1 (H100, alone, install call), then the H100 was taken back; pick23 (H200,
# seeds 2 + 3 at once, install call, LIMIT_S=515) (results/2026-12-25_h100_h200_pick/).
# Run on 2026-12-25 (thirteenth session, H200 after four failed starts): pcap1 (install call, 543 s), pcap2
# (LIMIT_S=370), pcap3 (LIMIT_S=380): the std cap, no fix (results/2026-12-25_h200_pick_std_cap/).
# Before the next session's calls, after prepare (which empties .gpu/), on the CPU machine (~4 min, 2.3 MiB):
#   python results/2026-12-22_h100_seeds/next_gpu/cuda_kernel_cache.py --out /tmp/wcc franka_pick_snn \
#     franka_grasp_snn franka_grasp_snn_dr franka_pick_snn_dr franka_lift_snn && tar -C /tmp/wcc -cJf .gpu/warp_cuda_cache.txz 1.20.1
# and the install call carries it beside the last part (carry [".gpu/partN", ".gpu/warp_cuda_cache.txz"]; if the
# call is refused for size, PART_MIB=50 for prepare). env.sh unpacks it: Warp's CUDA kernels compiled on the CPU
# machine. They were found on 2026-12-25: the cold env build took 11 s (128-144 s without), start-up 149 s (216-250 s).
# Run on 2026-12-25 (fourteenth session, H100): pick2 (install call, 416 s), pick3 (340 s), pann1 (297 s), bench_dr.sh +
# pann2 (394 s), lift1 (LIMIT_S=205) (results/2026-12-25_h100_pick_alone/, benchmarks/2026-12-25_h100-80gb-hbm3_domain_rand.md).
# From the next session on env.sh compiles the packages' bytecode once per machine, as a user's pip install has it
# (issue 29: the warm imports took 14.1-15.8 s of a 27-40 s start-up); compare import_* against 2026-12-25's runs.
# Next (~1500 s of the session's 1800): issue 28's last runs alone on an H100, then issue 27's pick DR task:
#   INSTALL=1 bash results/2026-12-22_h100_seeds/next_gpu/sweep.sh pann3 franka_pick_ann 1000 3 -- --metric pick   (~420 s)
#   for s in 2 3; do LIMIT_S=120 bash .../sweep.sh lift$s franka_lift_snn 200 $s -- --metric lift; done  (one call, ~240 s;
#     lift1: 100 % from it. 99)
#   LIMIT_S=560 bash .../sweep.sh pdr franka_pick_snn_dr 1000 1 2 3 -- --metric pick      (three at once: issue 27 asks no
#     card of its own per run; the deadline stops them near 0.28 M env-steps/s each, ~120 M env steps, past the nominal
#     task's 95 % at 69-88 M)
# Then, with what is left, issue 29's first goal at today's defaults (the README's grasp speedrun is of 2026-12-15,
# before the pre-grasp starts; lift1 grasped and lifted 93.2 % at it. 49, 10 s): franka_grasp_snn seeds 1-3 alone,
# 200 iterations, evaluated every 10, two calls (~120 s a run warm):
#   for s in 1 2; do LIMIT_S=130 bash .../sweep.sh grasp$s franka_grasp_snn 200 $s -- --metric grasp --chunk 10; done
#   LIMIT_S=130 bash .../sweep.sh grasp3 franka_grasp_snn 200 3 -- --metric grasp --chunk 10
# Issue 27: then on the CPU the pick DR seeds' held-out rows beside the nominal ones (seed 1 in
# results/2026-12-25_cpu_pick_robustness/, seeds 2 and 3 trained to 1000 iterations in results/2026-12-25_h100_pick_alone/;
# the command there, with --task franka_pick_snn_dr).
# Levers, each a flag away: the low goals that seeds 2 and 3 miss, -- --set rewards.lift.stop_at_goal=True; placed and
# static (24.6 / 3.1 / 7.7 % alone on the H100), whose cause is the hand's rotation at the goal, which no reward term shapes
# (results/2026-12-25_cpu_pick_static/; the std cap did not fix it: results/2026-12-25_h200_pick_std_cap/): ManiSkill's
# stillness reward, against seed 1's 100.0 / 24.6 % at 1000 iterations (~310 s warm):
#   LIMIT_S=360 bash .../sweep.sh pstatic1 franka_pick_snn 1000 1 -- --metric pick --set rewards.static.scale=4.0
# Issue 27's <= 10 % was measured on 2026-12-25 (3.6 %); bash results/2026-12-22_h100_seeds/next_gpu/bench_dr.sh repeats it.
# Then on the CPU: sweep-report per task.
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
# each run writes its JSON by the deadline, whatever its start-up took (cold 144-229 s, warm 21-56 s), training less
# where it took long: a run cut short says so in its iterations, a killed one writes nothing. 25 s stay for the
# seeds JSON and the tar
timeout "$limit" python3 scripts/experiment.py sweep --task "$task" --seeds "${seeds[@]}" --parallel ${#seeds[@]} \
  --max_iterations "$its" --deadline_s $((limit - 25)) --out /tmp/gpujobs/$name "$@"
# the runs' policies too (a few hundred kB each), so a failing one can be played on the CPU
for j in /tmp/gpujobs/$name/speedrun/*.json; do
  cp "$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["checkpoint"])' "$j")" /tmp/gpujobs/$name/speedrun/ 2>/dev/null
done
tar -C /tmp/gpujobs -czf $OUT/$name.tgz $name
