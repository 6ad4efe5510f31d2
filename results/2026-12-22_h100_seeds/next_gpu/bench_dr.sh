# Issue 27's throughput cost of domain randomization: benchmark.py's env section for franka_grasp_snn, then for
# franka_grasp_snn_dr, one after the other on the same card (each alone), and the cost of DR on env.step last.
#   bash results/2026-12-22_h100_seeds/next_gpu/bench_dr.sh                        # on the warm GPU machine
#   bash results/2026-12-22_h100_seeds/next_gpu/bench_dr.sh --device cpu --num_envs 8 --repeats 1 --steps 2  # a check
# Writes $OUT/bench_<task>/ (benchmark.py's JSON and Markdown) and $OUT/bench_dr.json.
[ -f /tmp/gpu-site/.complete ] && . results/2026-12-22_cpu_critic_scale/gpu_plan/env.sh
out=${OUT:-/tmp/bench_dr}
mkdir -p "$out"
flags=("$@")
[ ${#flags[@]} -gt 0 ] || flags=(--num_envs 8192 --repeats 5)
for task in franka_grasp_snn franka_grasp_snn_dr; do
  python3 scripts/benchmark.py --task "$task" --sections env "${flags[@]}" --out "$out/bench_$task" --force \
    > "$out/bench_$task.log" 2>&1 || { echo "benchmark of $task failed: $(tail -1 "$out/bench_$task.log")"; exit 1; }
done
python3 - "$out" <<'EOF'
import glob, json, os, sys

out = sys.argv[1]
rates = {}
for task in ("franka_grasp_snn", "franka_grasp_snn_dr"):
    (path,) = glob.glob(os.path.join(out, f"bench_{task}", "*.json"))
    (row,) = json.load(open(path))["runs"]
    card = json.load(open(path))["card"]
    rates[task] = {"card": card, "num_envs": row["num_envs"], "env_steps_per_s": row["env_steps_per_s"]}
cost = 1 - rates["franka_grasp_snn_dr"]["env_steps_per_s"] / rates["franka_grasp_snn"]["env_steps_per_s"]
json.dump({"rates": rates, "dr_cost_of_env_step": cost}, open(os.path.join(out, "bench_dr.json"), "w"), indent=1)
for task, r in rates.items():
    print(f"| {task} | {r['card']} | {r['num_envs']} | {r['env_steps_per_s']:,.0f} |")
print(f"DR costs {100 * cost:.1f} % of env.step's throughput (issue 27: <= 10 %)")
EOF
