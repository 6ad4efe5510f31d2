"""The page's figure: pick success of the three franka_pick_snn runs against env steps and against seconds of
training, with ManiSkill3's PickCube speedrun figure marked beside them (>= 95 % after ~80 s on one RTX 4090, 4 M
env steps in all: StoneT2000/rl-robotics-speedrun, README and records/10312024_cudagraphs/script.sh).
A plot kept with its page, not a tool: python results/2026-12-25_h100_h200_pick/pick_curves.py
"""

import glob
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
MANISKILL = {"train_s": 80.0, "env_steps": 4.0e6, "success": 0.95}


def runs() -> list:
    """(label, points) per speedrun JSON of the page, seed order."""
    found = []
    for path in sorted(glob.glob(os.path.join(HERE, "*", "2026-*_franka_pick_snn_seed*.json"))):
        run = json.load(open(path))
        sharing = "alone" if os.path.basename(os.path.dirname(path)).startswith("alone") else "two at once"
        card = run["card"].replace("NVIDIA ", "").replace(" 80GB HBM3", "")
        found.append((run["seed"], f"seed {run['seed']} ({card}, {sharing})", run["points"]))
    return [(label, points) for _, label, points in sorted(found)]


def main() -> None:
    """Write pick_curves.png beside this script."""
    fig, (by_steps, by_time) = plt.subplots(1, 2, figsize=(12, 5.2))
    for label, points in runs():
        steps = [p["env_steps"] / 1e6 for p in points]
        seconds = [p["train_s"] for p in points]
        pick = [100 * p["pick_rate"] for p in points]
        static = [100 * p["placed_static_rate"] for p in points]
        line = by_steps.plot(steps, pick, marker="o", ms=3, label=label)[0]
        by_steps.plot(steps, static, ls=":", color=line.get_color())
        by_time.plot(seconds, pick, marker="o", ms=3, color=line.get_color(), label=label)
    by_steps.plot([], [], ls=":", color="grey", label="placed and static (ManiSkill's success rule)")
    star = {"marker": "*", "s": 160, "color": "k", "zorder": 5}
    steps_label = "ManiSkill3 PickCube speedrun: all of its 4 M env steps"
    by_steps.scatter([MANISKILL["env_steps"] / 1e6], [100 * MANISKILL["success"]], label=steps_label, **star)
    time_label = "ManiSkill3 PickCube speedrun: >= 95 % after ~80 s (RTX 4090)"
    by_time.scatter([MANISKILL["train_s"]], [100 * MANISKILL["success"]], label=time_label, **star)
    by_steps.set_xlabel("env steps (M)")
    by_time.set_xlabel("seconds of training (evaluations and start-up excluded)")
    for ax in (by_steps, by_time):
        ax.axhline(95, color="grey", lw=0.6)
        ax.set_ylabel("success over 1000 episodes (%)")
        ax.set_ylim(-2, 102)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)
    fig.suptitle("franka_pick_snn (SNN + CRL, 8192 worlds): pick success (solid) per evaluation", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(HERE, "pick_curves.png"), dpi=110)


if __name__ == "__main__":
    main()
