"""The page's figure: the std of the hand's rotation action (dim 5) and the placed-and-static rate per evaluation,
for the three runs with the std capped at 0.5 (this page) beside the three default runs of
../2026-12-25_h100_h200_pick/. A plot kept with its page, not a tool:
python results/2026-12-25_h200_pick_std_cap/cap_curves.py
"""

import glob
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT = os.path.join(HERE, "..", "2026-12-25_h100_h200_pick")


def runs(folder: str) -> list:
    """The speedrun JSONs one folder below `folder`, in seed order."""
    paths = glob.glob(os.path.join(folder, "*", "2026-*_franka_pick_snn_seed*.json"))
    return sorted((json.load(open(p)) for p in paths), key=lambda run: run["seed"])


def main() -> None:
    """Write cap_curves.png beside this script."""
    fig, (std_ax, static_ax) = plt.subplots(1, 2, figsize=(12, 4.8))
    for folder, style, name in ((DEFAULT, "--", "default"), (HERE, "-", "std capped at 0.5")):
        for run, color in zip(runs(folder), ("C0", "C1", "C2")):
            label = f"seed {run['seed']}, {name} ({run['iterations']} it.)"
            diag = run["diagnostics"]
            std_ax.plot([d["iteration"] for d in diag], [d["actor/action_std_5"] for d in diag], style, color=color)
            points = run["points"]
            static = [100 * p["placed_static_rate"] for p in points]
            static_ax.plot([p["iteration"] for p in points], static, style, color=color, marker="o", ms=3, label=label)
    std_ax.set_ylabel("actor std of action dim 5 (hand rotation)")
    static_ax.set_ylabel("placed and static over 1000 episodes (%)")
    static_ax.set_ylim(-2, 102)
    for ax in (std_ax, static_ax):
        ax.set_xlabel("iteration")
        ax.grid(alpha=0.3)
    static_ax.legend(fontsize=7, loc="upper right")
    fig.suptitle("franka_pick_snn: the cap holds the std at 0.5, and placed and static still falls", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(HERE, "cap_curves.png"), dpi=110)


if __name__ == "__main__":
    main()
