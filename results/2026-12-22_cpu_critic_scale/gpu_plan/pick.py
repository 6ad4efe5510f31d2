"""The --set flags of plan_a's better candidate on the seeds the baseline loses (final grasp on seed 6, then the
mean over its seeds): value normalization alone, or with the critic's own learning rate."""

import glob
import json

FLAGS = {
    "vn": "--set train.critic.value_normalization=True",
    "vnlr": "--set train.critic.value_normalization=True --set train.algorithm.critic_learning_rate=0.001",
}


def score(name: str) -> tuple:
    """(final grasp on seed 6, mean final grasp over the candidate's seeds)."""
    runs = {
        r["seed"]: r["final"]["grasp_rate"]
        for r in map(lambda p: json.load(open(p)), glob.glob(f"/tmp/gpujobs/{name}/*.json"))
    }
    return runs.get(6, 0.0), sum(runs.values()) / max(len(runs), 1)


print(FLAGS[max(FLAGS, key=score)])
