"""Recording an env's device step as a StepGraph, with the check that makes replaying it safe.

A replayed graph reads and writes the buffers it was recorded with. State carried from one step to the next must
therefore be updated in place; only attributes that the step recomputes before anything reads them (the task's
step_outputs) may be rebound, and after the recording they keep pointing at the graph's static outputs.
"""

from __future__ import annotations

import warnings

# helper objects of an env whose tensors a step touches (their attributes are checked like the env's own)
PARTS = ("curriculum", "episode_stats", "obs_builder", "sim")


def snapshot(env) -> dict:
    """Attribute bindings of the env and its parts: {owner: dict(owner.__dict__)} ("" is the env)."""
    snap = {"": dict(env.__dict__)}
    for name in PARTS:
        part = getattr(env, name, None)
        if part is not None:
            snap[name] = dict(part.__dict__)
    return snap


def _owner(env, name: str):
    return env if name == "" else getattr(env, name)


def rebound_since(env, snap: dict) -> dict:
    """{"attr" or "part.attr": new value} for every binding that changed (or appeared) since snap."""
    out = {}
    for owner, before in snap.items():
        for key, value in _owner(env, owner).__dict__.items():
            if before.get(key) is not value:
                out[f"{owner}.{key}" if owner else key] = value
    return out


def restore(env, snap: dict) -> None:
    """Put every binding back as it was at snap (drops bindings to never-written capture outputs)."""
    for owner in reversed(list(snap)):  # parts first: the env's own dict holds the part objects
        obj = _owner(env, owner)
        obj.__dict__.clear()
        obj.__dict__.update(snap[owner])


def rebind(env, outputs: dict) -> None:
    """Point the outputs' attributes back at the graph's static tensors (after eager calls rebound them)."""
    for name, value in outputs.items():
        owner, _, attr = name.rpartition(".")
        setattr(_owner(env, owner), attr, value)


def unexpected_rebinds(env, rebound: dict) -> list:
    """Names among rebound that are not the env's declared step_outputs."""
    return sorted(set(rebound) - set(env.step_outputs))


def record_step(env, step_fn):
    """StepGraph of step_fn and the env's static outputs, or None (after a warning) where it cannot be replayed."""
    from grasp_gym.sim.step_graph import StepGraph

    snap = snapshot(env)
    graph = StepGraph()
    try:
        graph.record(env.sim, step_fn)
    except Exception as err:  # noqa: BLE001 - any capture failure (e.g. a sync in a task hook) falls back
        restore(env, snap)
        warnings.warn(
            f"recording env.step as CUDA graphs failed ({type(err).__name__}: {err}); stepping eagerly "
            "(sim.capture_env_step=False skips the attempt)",
            stacklevel=2,
        )
        return None
    rebound = rebound_since(env, snap)
    unexpected = unexpected_rebinds(env, rebound)
    if unexpected:
        restore(env, snap)
        warnings.warn(
            f"{type(env).__name__}'s step rebinds {unexpected}: state carried between steps must be updated "
            "in place (or listed in step_outputs if recomputed before every read); stepping eagerly",
            stacklevel=2,
        )
        return None
    return graph, rebound
