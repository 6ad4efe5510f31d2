"""Seconds to a grasping policy: train one task alone, evaluate it every few seconds of training on 1000 fixed
deterministic episodes (untimed), and report the time to 50 / 90 / 95 % success.

    python scripts/speedrun.py --task=franka_grasp_snn --seed 1 [--max_train_s 120] [--chunk 5] [--keep_training]
                               [--deadline_s 540]   # the result written 540 s after the start at the latest
                               [--save_best]   # also keep the best evaluated policy, not only the final one
    python scripts/speedrun.py --summarize RESULT.json [...]      # the Markdown table of several runs

Writes <date>_<card>_<task>_seed<seed>.json under $GRASP_GYM_LOG_DIR/speedrun/ (or --out; an existing one is replaced
only with --force): the start-up phases (imports of torch, then of warp / mujoco_warp / rsl-rl and the tasks, CUDA
context, configs, env build = warp compile or cache load and physics graph capture, runner build = models, env warm-up
= the step's torch.compile and CUDA-graph recording, policy warm-up = the actor's compile, update warm-up = the
update's compile and CUDA-graph recording, which the first training iteration paid before), every evaluation point,
the time to each threshold in seconds of training and from process start (start-up + training, evaluations excluded),
and the final policy's success.
"""

import time

START = time.perf_counter()  # the clock starts before the heavy imports

import sys  # noqa: E402

SPEEDRUN_FLAGS = [
    {
        "name": "--max_train_s",
        "type": float,
        "default": 120.0,
        "help": "stop after this much training (s): the last chunk is cut to end within an iteration of it",
    },
    {
        "name": "--deadline_s",
        "type": float,
        "default": None,
        "help": "write the result within this many seconds of the start: training ends where the evaluations "
        "and the save still fit (for a job with a wall-clock limit, whatever the start-up takes)",
    },
    {"name": "--chunk", "type": int, "default": 5, "help": "training iterations between evaluations"},
    {"name": "--eval_episodes", "type": int, "default": 1000, "help": "episodes of every evaluation"},
    {"name": "--eval_seed", "type": int, "default": 12345, "help": "seed of the fixed evaluation episodes"},
    {"name": "--metric", "default": "grasp", "help": "the success flag to time (grasp, lift, reach, ...)"},
    {
        "name": "--keep_training",
        "action": "store_true",
        "help": "train on after 95 %% up to --max_train_s / max_iterations (a policy for robustness, not a time)",
    },
    {
        "name": "--save_best",
        "action": "store_true",
        "help": "also keep the policy of the best evaluation (<result name>_best.pt beside the final one)",
    },
    {
        "name": "--weights_seed",
        "type": int,
        "default": None,
        "help": "CUDA only: draw the networks' initial weights (the CPU generator) from this seed, while env resets, "
        "action noise and mini-batch order (the CUDA generator) keep --seed's: which of the two carries an outcome",
    },
    {"name": "--out", "default": None, "help": "folder of the result JSON (default <log root>/speedrun)"},
    {"name": "--force", "action": "store_true", "help": "replace a result of the same day, card, task and seed"},
    {"name": "--summarize", "nargs": "+", "default": None, "metavar": "JSON", "help": "print the table of results"},
]


def main(argv=None) -> int:
    """Speedrun (or summarize) as the flags ask; returns the exit code (2: bad input, one line on stderr)."""
    from grasp_gym import cli
    from grasp_gym.cli.speedrun import run_speedrun

    return run_speedrun(cli.parse_args(SPEEDRUN_FLAGS, argv), START)


if __name__ == "__main__":
    sys.exit(main())
