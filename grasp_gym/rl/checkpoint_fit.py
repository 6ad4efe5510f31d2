"""Why a checkpoint does not fit a task's models, in one line: the task it was trained on and what differs.

torch's load_state_dict error starts "Error(s) in loading state_dict for MLPModel:" and lists the keys on lines of
their own, which a one-line error cuts off. Here the saved state dicts are compared with the models' own, and the
task is read from the checkpoint (infos["task"], written since issue 51) or, for older ones, from the files beside
it (a pretrained folder's run.yaml, a run folder's train_cfg.json).
"""

from __future__ import annotations

import json
import os

import yaml

MODELS = (("actor", "actor_state_dict"), ("critic", "critic_state_dict"))
SHOWN = 3  # names listed per kind of difference; the count says how many in all


def trained_on(path: str, loaded: dict) -> str | None:
    """'<task> (<where that was read>)' for a checkpoint, or None where nothing says."""
    infos = loaded.get("infos") or {}
    if isinstance(infos, dict) and infos.get("task"):
        return f"{infos['task']} (saved in the checkpoint)"
    folder = os.path.dirname(os.path.abspath(path))
    try:
        with open(os.path.join(folder, "run.yaml")) as f:
            task = (yaml.safe_load(f) or {}).get("provenance", {}).get("task")
        if task:
            return f"{task} (its run.yaml)"
    except (OSError, yaml.YAMLError, AttributeError):
        pass
    try:
        with open(os.path.join(folder, "train_cfg.json")) as f:
            experiment = json.load(f).get("runner", {}).get("experiment_name")
        if experiment:
            return f"experiment {experiment} (its run folder's train_cfg.json)"
    except (OSError, ValueError, AttributeError):
        pass
    return None


def _names(keys) -> str:
    keys = sorted(keys)
    shown = ", ".join(keys[:SHOWN])
    return shown + (f" and {len(keys) - SHOWN} more" if len(keys) > SHOWN else "")


def state_dict_differences(expected: dict, saved: dict) -> list[str]:
    """Phrases for the keys the model has and the file lacks, the other way round, and the shapes that differ."""
    if not isinstance(saved, dict):
        return ["no state dict in the file"]
    missing, extra = set(expected) - set(saved), set(saved) - set(expected)
    shapes = [
        f"{key} {list(saved[key].shape)} in the file, {list(expected[key].shape)} here"
        for key in sorted(set(expected) & set(saved))
        if hasattr(saved[key], "shape") and tuple(saved[key].shape) != tuple(expected[key].shape)
    ]
    out = []
    if missing:
        out.append(f"{len(missing)} keys missing from the file ({_names(missing)})")
    if extra:
        out.append(f"{len(extra)} keys not in this model ({_names(extra)})")
    if shapes:
        out.append(
            f"shapes differ: {'; '.join(shapes[:SHOWN])}"
            + (f" and {len(shapes) - SHOWN} more" if len(shapes) > SHOWN else "")
        )
    return out


def misfit_message(path: str, task: str | None, loaded: dict, models: dict, fallback: str) -> str:
    """One line: path does not fit the models of this task (task), the task it was trained on, and per model
    (actor, critic) what differs; fallback (torch's first line) where the state dicts agree on keys and shapes."""
    where = f" ({task})" if task else ""
    parts = []
    origin = trained_on(path, loaded)
    if origin:
        parts.append(f"trained on {origin}")
    for name, key in MODELS:
        if name in models:
            differences = state_dict_differences(models[name].state_dict(), loaded.get(key))
            if differences:
                parts.append(f"{name}: {', '.join(differences)}")
    if not any(part.startswith(("actor:", "critic:")) for part in parts):
        parts.append(fallback)
    return f"{path} does not fit the models of this task{where}: {'; '.join(parts)}"
