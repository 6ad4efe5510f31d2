"""Checkpoint files: find them in run folders, and read them safely (torch.load with weights_only=True).

A checkpoint ``model_<N>.pt`` holds the state after PPO iteration N (iterations count from 0, so N + 1 updates);
its "iter" entry is N. A run resumed from it continues at iteration N + 1 (GraspGymRunner.load).
"""

from __future__ import annotations

import os
import pickle
import re
import zipfile

import torch

# what rsl-rl's OnPolicyRunner.save writes; a file without these is not a policy checkpoint
CHECKPOINT_KEYS = ("actor_state_dict", "critic_state_dict", "optimizer_state_dict", "iter")


class CheckpointError(ValueError):
    """A checkpoint that cannot be used; the message is one line saying which file and why."""


def _first_line(err: BaseException) -> str:
    """The first non-empty line of an exception's message."""
    lines = [line.strip() for line in str(err).splitlines() if line.strip()]
    return lines[0] if lines else type(err).__name__


def load_checkpoint(path: str, map_location: str | torch.device | None = "cpu") -> dict:
    """Read a checkpoint with torch.load(weights_only=True): tensors and plain containers only, never code.

    A file that needs more (a pickled object, e.g. one whose unpickling calls os.system) is refused, as are
    corrupt files and files that are not rsl-rl checkpoints: CheckpointError with a one-line reason."""
    if not os.path.isfile(path):
        raise CheckpointError(f"no checkpoint file {path}")
    try:
        data = torch.load(path, weights_only=True, map_location=map_location)
    except pickle.UnpicklingError as err:
        unsafe = re.search(r"unsupported GLOBAL (\S+)", str(err))
        if unsafe:
            raise CheckpointError(
                f"refused {path}: it holds a pickled object ({unsafe.group(1)}), not only tensors and plain "
                "containers; grasp_gym loads checkpoints with weights_only=True and never runs code from a file"
            ) from None
        raise CheckpointError(f"cannot read {path}: not a torch checkpoint or corrupt ({_first_line(err)})") from None
    except (RuntimeError, EOFError, OSError, ValueError, zipfile.BadZipFile) as err:
        raise CheckpointError(f"cannot read {path}: not a torch checkpoint or corrupt ({_first_line(err)})") from None
    missing = [k for k in CHECKPOINT_KEYS if not isinstance(data, dict) or k not in data]
    if missing:
        raise CheckpointError(f"{path} is not an rsl-rl policy checkpoint: it has no {', '.join(missing)}")
    return data


def model_iterations(run_dir: str) -> dict[int, str]:
    """Map iteration -> file name of the model_<it>.pt files in run_dir."""
    found = {}
    for name in os.listdir(run_dir):
        match = re.fullmatch(r"model_(\d+)\.pt", name)
        if match and os.path.isfile(os.path.join(run_dir, name)):
            found[int(match.group(1))] = name
    return found


def _last_saved(run_dir: str) -> float:
    """Modification time of the newest model_<it>.pt in run_dir (0 when it has none)."""
    models = model_iterations(run_dir)
    return max((os.path.getmtime(os.path.join(run_dir, name)) for name in models.values()), default=0.0)


def latest_run(root: str) -> str:
    """The run folder of root whose last checkpoint was written most recently (not the last name in sort order:
    a hand-named folder must not beat newer dated runs)."""
    runs = (
        [os.path.join(root, d) for d in os.listdir(root) if os.path.isdir(os.path.join(root, d))]
        if os.path.isdir(root)
        else []
    )
    if not runs:
        raise FileNotFoundError(f"no runs in {root}")
    with_models = [d for d in runs if model_iterations(d)]  # a run that crashed before its first save has none
    if not with_models:
        raise FileNotFoundError(f"no model_*.pt in any of the {len(runs)} runs in {root}")
    return max(with_models, key=lambda d: (_last_saved(d), d))


def find_checkpoint(root: str, load_run: int | str = -1, checkpoint: int = -1) -> str:
    """Path of model_<checkpoint>.pt in run load_run of root (-1 = the latest run / the highest iteration).

    load_run is a folder name under root, or a path to a run folder (absolute, or relative to the working
    directory)."""
    if str(load_run) == "-1":
        run_dir = latest_run(root)
    else:
        name = str(load_run)
        under_root = os.path.join(root, name)
        run_dir = name if os.path.isabs(name) or (not os.path.isdir(under_root) and os.path.isdir(name)) else under_root
        if not os.path.isdir(run_dir):
            available = sorted(os.listdir(root)) if os.path.isdir(root) else []
            raise FileNotFoundError(
                f"run {load_run!r} not found: no folder {run_dir} (runs in {root}: {', '.join(available) or 'none'})"
            )
    models = model_iterations(run_dir)
    if not models:
        raise FileNotFoundError(f"no model_*.pt in {run_dir} (--checkpoint_path FILE loads a file of any name)")
    it = max(models) if int(checkpoint) == -1 else int(checkpoint)
    if it not in models:
        raise FileNotFoundError(
            f"no model_{it}.pt in {run_dir} (saved iterations: {', '.join(map(str, sorted(models)))})"
        )
    return os.path.join(run_dir, models[it])
