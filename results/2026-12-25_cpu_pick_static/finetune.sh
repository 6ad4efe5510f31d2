#!/usr/bin/env bash
# Fine-tune a committed franka_pick_snn policy on the CPU with extra --set flags, then evaluate it on the CPU's fixed
# episodes (play.py: the same episodes at every call) and probe the arm at the goal.
#   bash results/2026-12-25_cpu_pick_static/finetune.sh NAME CHECKPOINT ITERATIONS [--set ...]
# Writes logs/franka_pick_snn/<date>_<NAME>/ (training) and OUT/NAME/ (eval + arm probe), OUT=${OUT:-/tmp/pick_static}.
set -euo pipefail
name=$1 ckpt=$2 iters=$3
shift 3
out=${OUT:-/tmp/pick_static}/$name
envs=${NUM_ENVS:-128}
episodes=${EPISODES:-256}
here=$(dirname "$0")
mkdir -p "$out"
if [ "$iters" -gt 0 ]; then
  python scripts/train.py --task=franka_pick_snn --headless --sim_device cpu --num_envs "$envs" \
    --checkpoint_path "$ckpt" --max_iterations "$iters" --run_name "$name" "$@" > "$out/train.log" 2>&1
  ckpt=$(sed -n 's/^\[train\] done: the policy is //p' "$out/train.log")
fi
python scripts/play.py --task=franka_pick_snn --headless --sim_device cpu --num_envs 128 --episodes "$episodes" \
  --checkpoint_path "$ckpt" --no_progress --out "$out" > "$out/play.log" 2>&1
python "$here/../2026-12-25_h100_h200_pick/arm_at_goal.py" --task=franka_pick_snn --headless --num_envs 32 \
  --checkpoint_path "$ckpt" --out "$out" > "$out/arm.log" 2>&1
echo "$name: $(grep -E 'pick|placed' "$out/play.log" | tr -s ' ' | tr '\n' ';')"
