# Call 2 of the plan (after `bash .gpu/part1/take`): install, then five runs at once, 150 iterations each:
# the baseline on seed 6 (never grasps) and 5 (learns), value normalization on seeds 4 and 6, and value normalization
# with the critic's own fixed learning rate on seed 6. Writes /tmp/winner.txt, the --set flags the sweeps take.
bash .gpu/part2/take || exit 1
here=$(dirname "$0"); . "$here/env.sh"
VN="--set train.critic.value_normalization=True"
LR="--set train.algorithm.critic_learning_rate=0.001"
pids=()
run base 6 150 & pids+=($!); run base 5 150 & pids+=($!)
run vn 4 150 $VN & pids+=($!); run vn 6 150 $VN & pids+=($!)
run vnlr 6 150 $VN $LR & pids+=($!)
wait "${pids[@]}"
python3 "$here/summary.py" /tmp/gpujobs/base /tmp/gpujobs/vn /tmp/gpujobs/vnlr
python3 "$here/pick.py" > /tmp/winner.txt; echo "the sweeps take: $(cat /tmp/winner.txt)"
tar -C /tmp/gpujobs -czf $OUT/plan_a.tgz .
