"""Export the actor of a trained rsl-rl runner to deployable files (TorchScript, ONNX; more formats plug in here)."""

from __future__ import annotations

import contextlib
import logging
import os
import warnings
from collections.abc import Callable

DEFAULT_FORMATS = "jit,onnx"


def _export_jit(runner, out_dir: str) -> str:
    """TorchScript of the deterministic actor (input: concatenated actor observations [B, N0])."""
    runner.export_policy_to_jit(out_dir, filename="policy.pt")
    return os.path.join(out_dir, "policy.pt")


@contextlib.contextmanager
def _quiet_onnx_exporter():
    """torch's ONNX exporter without the lines that look like failure and are not: one "torchvision is not
    installed. Skipping torchvision::nms" warning per torchvision op (our actor has none) and pytree's LeafSpec
    deprecation; its errors and other warnings still show."""
    registration = logging.getLogger("torch.onnx._internal.exporter._registration")
    level = registration.level
    registration.setLevel(logging.ERROR)
    try:
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message=r".*isinstance\(treespec, LeafSpec\)", category=FutureWarning)
            yield
    finally:
        registration.setLevel(level)


def _export_onnx(runner, out_dir: str) -> str:
    """ONNX (opset 18) of the deterministic actor, input "obs" [1, N0], output "actions", in one file."""
    import onnx

    path = os.path.join(out_dir, "policy.onnx")
    with _quiet_onnx_exporter():
        runner.export_policy_to_onnx(out_dir, filename="policy.onnx")
    # torch's exporter may put the weights beside the graph (policy.onnx.data); the actor is small, so embed
    # them: a copied policy.onnx then works on its own
    model = onnx.load(path, load_external_data=False)
    locations = {e.value for t in model.graph.initializer for e in t.external_data if e.key == "location"}
    if locations:
        onnx.load_external_data_for_model(model, out_dir)
        onnx.save_model(model, path)
        for location in locations:
            os.remove(os.path.join(out_dir, location))
    return path


def _export_nir(runner, out_dir: str, readout_node: str = "li", weight_bits: int | None = None) -> str:
    """NIR graph of the spiking actor (policy.nir; policy_lif.nir with readout_node="lif", for targets without LI
    nodes; integer weights with weight_bits), for neuromorphic toolchains; needs the 'nir' extra."""
    from grasp_gym.modules.nir_export import export_runner_nir

    return export_runner_nir(runner, out_dir, readout_node=readout_node, weight_bits=weight_bits)


# Extension point: format name -> fn(runner, out_dir, **options) -> written path. A new format is one entry here
# (or register_exporter at import time); --export then accepts it and the error message lists it.
EXPORTERS: dict[str, Callable] = {"jit": _export_jit, "onnx": _export_onnx, "nir": _export_nir}


def register_exporter(name: str, fn: Callable) -> None:
    """Add an export format: fn(runner, out_dir) writes the file(s) and returns the main path."""
    if not name or "," in name:
        raise ValueError(f"export format names are non-empty and have no comma, got {name!r}")
    EXPORTERS[name.lower()] = fn


def parse_formats(text: str | None) -> list[str]:
    """'jit,onnx' -> ['jit', 'onnx'] (None/'' = default formats); ValueError naming an unknown format."""
    names = [t.strip().lower() for t in (text or DEFAULT_FORMATS).split(",") if t.strip()]
    unknown = [t for t in names if t not in EXPORTERS]
    if unknown:
        raise ValueError(f"unknown export format '{unknown[0]}'; available: {', '.join(EXPORTERS)}")
    return list(dict.fromkeys(names))  # keep order, drop repeats


def export_policy(runner, out_dir: str, formats: list[str], options: dict | None = None) -> dict[str, str]:
    """Write the runner's actor in each format into out_dir (options: format -> keyword arguments of its exporter,
    e.g. {"nir": {"readout_node": "lif"}}); returns format -> path."""
    os.makedirs(out_dir, exist_ok=True)
    options = options or {}
    return {
        name: EXPORTERS[name](runner, out_dir, **options.get(name, {})) for name in parse_formats(",".join(formats))
    }
