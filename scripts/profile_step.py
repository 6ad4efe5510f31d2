"""Where env.step's time goes: torch profiler over recorded steps, kernels per step and the top kernels by GPU time.

python scripts/profile_step.py                                        # franka_grasp_snn, 8192 envs on cuda:0
python scripts/profile_step.py --set sim.compile_env_step=false       # the step without torch.compile
python scripts/profile_step.py --collection                           # a rollout step of PPO's collection
Prints (and with --out writes) one summary line (wall ms per step, summed GPU kernel ms per step, kernels per step,
warp's share), the host's launches per step (kernels, graph replays, copies and fills: what a CUDA graph over the
whole step would turn into one) and the profiler's table. Random actions, as benchmark.py's env section; with
--collection the task's own PPO instead: the actor's act, env.step and the storage write, as rsl-rl's rollout.
"""

import sys

from grasp_gym import cli
from grasp_gym.lab.step_profile import complete_flags, profile_step

PROFILE_FLAGS = [
    {"name": "--task", "default": "franka_grasp_snn"},
    {"name": "--num_envs", "type": int, "default": 8192},
    {"name": "--device", "default": None, "help": "cpu | cuda | cuda:N (default: cuda:0 where CUDA is, else cpu)"},
    {
        "name": "--steps",
        "type": int,
        "default": 50,
        "help": "profiled steps (after 20 warm-up steps and 50 timed ones)",
    },
    {"name": "--set", "dest": "overrides", "action": "append", "default": [], "metavar": "SECTION.FIELD=VALUE"},
    {"name": "--collection", "action": "store_true", "help": "profile rollout steps: act + env.step + storage write"},
    {"name": "--out", "default": None, "help": "also write the report to this file"},
    {"name": "--force", "action": "store_true", "help": "replace --out if it exists"},
]


def main(argv=None) -> int:
    """Warm up, time and profile the step; print (and with --out write) the report."""
    return profile_step(cli.parse_flags(PROFILE_FLAGS, argv, __doc__.splitlines()[0], check=complete_flags))


if __name__ == "__main__":
    sys.exit(main())
