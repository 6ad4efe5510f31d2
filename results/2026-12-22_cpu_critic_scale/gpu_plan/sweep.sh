# Calls 3 and 4 of the plan: `bash .../sweep.sh a 1 2 3 4 5`, then `bash .../sweep.sh b 6 7 8 9 10`: plan_a's winner
# on five seeds at once, 300 iterations, with experiment.py's sweep (its JSONs go into $OUT for sweep-report here)
here=$(dirname "$0"); . "$here/env.sh"
[ -f /tmp/gpu-site/.complete ] && [ -f /tmp/winner.txt ] || { echo "a fresh machine: run part1, plan_a first"; exit 3; }
part=$1; shift
# shellcheck disable=SC2046
python3 scripts/experiment.py sweep --task franka_grasp_snn --seeds "$@" --parallel $# --max_iterations 300 \
  --out /tmp/gpujobs/sweep_$part $(cat /tmp/winner.txt)
tar -C /tmp/gpujobs -czf $OUT/sweep_$part.tgz sweep_$part
