# Call 2 of the plan (after `bash .gpu/part1/take`): install, then six runs at once, 150 iterations each (ITS):
# the baseline on seed 6 (never grasps) and 5 (learns), seed 6's env with seed 5's initial weights (which of the two
# carries the failure), value normalization on seeds 4 and 6, and value normalization with the critic's own fixed
# learning rate on seed 6. Writes /tmp/winner.txt, the --set flags the sweeps take.
bash .gpu/part2/take || exit 1
here=$(dirname "$0"); . "$here/env.sh"
ITS=${ITS:-150}  # fewer where little device time is left (ITS=100 bash plan_a.sh)
LEAN=${LEAN:-0}  # LEAN=1: the four runs that answer the question (no seed 5, no vnlr) and no diag_cost
VN="--set train.critic.value_normalization=True"
LR="--set train.algorithm.critic_learning_rate=0.001"
pids=()
run base 6 $ITS & pids+=($!)
[ "$LEAN" = 1 ] || { run base 5 $ITS & pids+=($!); }
run swap 6 $ITS --weights_seed 5 & pids+=($!)
run vn 4 $ITS $VN & pids+=($!); run vn 6 $ITS $VN & pids+=($!)
[ "$LEAN" = 1 ] || { run vnlr 6 $ITS $VN $LR & pids+=($!); }
wait "${pids[@]}"
python3 "$here/summary.py" /tmp/gpujobs/base /tmp/gpujobs/swap /tmp/gpujobs/vn /tmp/gpujobs/vnlr
python3 "$here/pick.py" > /tmp/winner.txt; echo "the sweeps take: $(cat /tmp/winner.txt)"
tar -C /tmp/gpujobs -czf $OUT/plan_a.tgz .
# the diagnostics' cost, the card alone now: the update with the measurement off and on, against an iteration
[ "$LEAN" = 1 ] || timeout 150 python3 "$here/diag_cost.py" > $OUT/diag_cost.log 2>&1; tail -9 $OUT/diag_cost.log
