"""Evaluate a trained policy: success table with Wilson 95 % intervals, a JSON per evaluation, optional MP4 and exports.

    python scripts/play.py --task=franka_grasp_snn [--load_run RUN] [--checkpoint IT] [--episodes N]
    python scripts/play.py --task=franka_grasp_snn --checkpoint_path pretrained/franka_grasp_snn/model.pt
        [--num_envs N] [--video [--video_envs 1] [--video_steps N]] [--export [jit,onnx,nir]] [--geometry]
        [--no_eval] [--out DIR] [--force] [--set env.x=...]
    python scripts/play.py --task=franka_grasp_snn --load_run RUN --curve   # every checkpoint of the run

Runs are looked up in $GRASP_GYM_LOG_DIR/<experiment_name>/ (default: the repo's logs/): the run whose last
checkpoint is newest and its highest checkpoint, unless named. The env is the task's play variant
(grasp_gym/config/play_variant.py: 1000 worlds on a GPU, the step not compiled, domain randomization from its full
ranges), the command line on top. The policy acts deterministically (the actor's mean action). Without --headless
a window shows env 0 (--viewer_env N) at real time: Space pauses, Right steps, F runs fast. Outputs go beside the
checkpoint (a checkpoint in a tracked folder of the repo, such as pretrained/: under logs/play/ instead), or into
--out; a file that exists is replaced only with --force.
"""

import sys

from grasp_gym import cli
from grasp_gym.cli.play import PLAY_EPISODES, run_play
from grasp_gym.eval.export import DEFAULT_FORMATS

PLAY_PARAMETERS = [
    {
        "name": "--episodes",
        "type": cli.positive_int,
        "default": None,
        "help": f"episodes to evaluate (default {PLAY_EPISODES} on a GPU, one per env on the CPU)",
    },
    {
        "name": "--no_eval",
        "action": "store_true",
        "default": False,
        "help": "skip the evaluation (e.g. only --export or --video)",
    },
    {"name": "--video", "action": "store_true", "default": False, "help": "write an MP4 of the policy"},
    {"name": "--video_envs", "type": cli.positive_int, "default": 1, "help": "worlds shown in the video, tiled"},
    {
        "name": "--video_steps",
        "type": cli.positive_int,
        "default": None,
        "help": "decisions filmed (default 1 episode)",
    },
    {
        "name": "--export",
        "nargs": "?",
        "const": DEFAULT_FORMATS,
        "default": None,
        "metavar": "FORMATS",
        "help": f"export the actor into exported/<checkpoint>/ (comma list, default {DEFAULT_FORMATS})",
    },
    {
        "name": "--nir_readout",
        "choices": ["li", "lif"],
        "default": "li",
        "help": "--export nir: the readout as NIR's LI, or as a LIF that never spikes (targets without LI)",
    },
    {
        "name": "--quantize",
        "choices": ["int8"],
        "default": None,
        "help": "play and export the actor with per-layer symmetric int8 weights (outputs named <checkpoint>_int8)",
    },
    {"name": "--no_progress", "action": "store_true", "default": False, "help": "no progress bars"},
    {
        "name": "--curve",
        "action": "store_true",
        "default": False,
        "help": "evaluate every checkpoint of the run up to the chosen one (oldest first) too",
    },
    {
        "name": "--geometry",
        "action": "store_true",
        "default": False,
        "help": "trace one episode's grasp geometry (mean over envs per decision)",
    },
    {
        "name": "--out",
        "type": str,
        "default": None,
        "metavar": "DIR",
        "help": "folder for every output (default: beside the checkpoint, or logs/play/ for a tracked one)",
    },
    {"name": "--force", "action": "store_true", "default": False, "help": "replace outputs that exist"},
]


def main(argv=None) -> int:
    """Evaluate / export / film as the flags ask; returns the exit code (2: bad input, one line on stderr)."""
    return run_play(cli.parse_args(PLAY_PARAMETERS, argv))


if __name__ == "__main__":
    sys.exit(main())
