"""A training run's folder: a new timestamped name, and the configs written into it before training starts."""

from __future__ import annotations

import json
import os
from datetime import datetime

import yaml

from grasp_gym.config.fields import class_to_dict, to_plain


def new_run_dir(experiment_root: str, run_name: str = "") -> str:
    """<experiment_root>/<YYYY-mm-dd_HH-MM-SS>[_<run_name>], with -1, -2, ... when two runs start in one second;
    not created yet."""
    stamp = datetime.now().strftime("%Y-%m-%d_%H-%M-%S")
    base = os.path.join(experiment_root, f"{stamp}_{run_name}" if run_name else stamp)
    path, suffix = base, 1
    while os.path.exists(path):
        path, suffix = f"{base}-{suffix}", suffix + 1
    return path


def write_run_folder(log_dir: str, env_cfg, train_cfg, resume_path: str | None) -> None:
    """Create log_dir and write env/train configs (yaml + json) and resumed_from.txt; one-line OSError if not."""
    try:
        os.makedirs(log_dir, exist_ok=False)
    except OSError as err:
        raise type(err)(f"cannot create log directory {log_dir}: {err.strerror or err}") from None
    files = {"train_cfg": to_plain(class_to_dict(train_cfg))}
    if env_cfg is not None:
        files["env_cfg"] = to_plain(env_cfg if isinstance(env_cfg, dict) else class_to_dict(env_cfg))
    try:
        for stem, data in files.items():
            with open(os.path.join(log_dir, f"{stem}.yaml"), "w") as f:
                yaml.safe_dump(data, f, sort_keys=False)
            with open(os.path.join(log_dir, f"{stem}.json"), "w") as f:
                json.dump(data, f, indent=2)
        if resume_path is not None:
            with open(os.path.join(log_dir, "resumed_from.txt"), "w") as f:
                f.write(resume_path + "\n")
    except OSError as err:
        raise type(err)(f"cannot write the run config to {log_dir}: {err.strerror or err}") from None
