"""A short table of the speedrun JSONs in the given folders: success at each evaluation and, every fifth record,
a few training diagnostics."""

import glob
import json
import sys

KEYS = [
    "actor/firing_rate",
    "actor/silent",
    "critic/firing_rate",
    "critic/explained_variance",
    "critic/value_mean",
    "critic/return_mean",
    "critic/reward_horizon_value",
    "actor/update_kl",
    "actor/learning_rate",
    "actor/action_std_2",
    "actor/action_std_6",
    "rew_task",
]

for folder in sys.argv[1:]:
    for path in sorted(glob.glob(folder + "/*.json")):
        r = json.load(open(path))
        points = " ".join(f"{100 * q['grasp_rate']:.1f}" for q in r["points"])
        print(
            f"{folder.split('/')[-1]} seed {r['seed']}: it {r['iterations']}, {r['env_steps_per_s'] / 1e6:.2f} M/s, "
            f"startup {r['startup_s']:.0f} s | grasp % {points} | final {100 * r['final']['grasp_rate']:.1f}"
        )
        for d in r.get("diagnostics", [])[::5]:
            print("   ", d["iteration"], " ".join(f"{k.split('/')[-1]}={d.get(k, float('nan')):.3g}" for k in KEYS))
