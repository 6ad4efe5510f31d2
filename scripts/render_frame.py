"""Render one offscreen frame of the grasp scene (keyframe "home") to a PNG: python scripts/render_frame.py."""

import sys

from grasp_gym import cli
from grasp_gym.eval.scene_frame import complete_flags, run_render

RENDER_FLAGS = [
    {
        "name": "--out",
        "default": None,
        "help": "PNG path (default <log root>/render/grasp_scene.png; the README's "
        "picture is docs/images/grasp_scene.png)",
    },
    {"name": "--force", "action": "store_true", "help": "replace --out if it exists"},
    {"name": "--camera", "default": "overview", "help": "named MJCF camera"},
    {"name": "--width", "type": int, "default": 960},
    {"name": "--height", "type": int, "default": 540},
    {"name": "--distance", "type": float, "default": None, "help": "free camera: m from the table centre"},
    {"name": "--azimuth", "type": float, "default": None, "help": "free camera: deg"},
    {"name": "--elevation", "type": float, "default": None, "help": "free camera: deg (negative = from above)"},
]


def main(argv=None) -> int:
    """Parse the flags and render; returns the exit code (2: bad input, one line on stderr)."""
    return run_render(cli.parse_flags(RENDER_FLAGS, argv, __doc__, check=complete_flags))


if __name__ == "__main__":
    sys.exit(main())
