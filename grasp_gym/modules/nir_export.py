"""Export a SpikingModel actor (or critic) to the Neuromorphic Intermediate Representation (NIR, nir >= 1.0).

Graph: Input → obs_norm (Affine) → fc_in (Affine) → lif (LIF) → fc_out (Affine) → li (LI) [→ mean (I)] → Output.
Our per-step update v ← v + λ(−v + R·I) is the forward-Euler step (dt) of NIR's τ dv/dt = (v_leak − v) + R·I with
τ = dt/λ, v_leak = 0. How to run the graph (T_snn steps per decision, the input per step, states reset to 0 per
decision, which step/average to read) is stored in the graph metadata. Derivation and caveats: docs/nir.md.

encoder="lcc": the graph starts at the spikes, Input → fc_in → ..., as a chip receives them. Normalizing and latency
coding the observation is the host's sensor stage (lcc_input_frames); no NIR node computes an input-dependent spike
time, and at this boundary nothing has to: the metadata carries its numbers (normalizer, bounds, rule) instead.
"""

from __future__ import annotations

import os

import numpy as np
import torch
import torch.nn as nn

DEFAULT_DT = 1e-3  # 1 ms per SNN timestep: a nominal choice, only τ = dt/λ depends on it
INSTALL_HINT = "NIR export needs the optional 'nir' package: pip install -e .[nir]"


class NIRExportError(ValueError):
    """The model uses a feature the NIR graph cannot express exactly; nothing was written."""


def _require_nir():
    """Import nir or raise an ImportError that says how to install it."""
    try:
        import nir
    except ImportError as err:
        raise ImportError(INSTALL_HINT) from err
    return nir


def _np(t: torch.Tensor) -> np.ndarray:
    """Detached float32 numpy copy on the CPU."""
    return t.detach().to("cpu", torch.float32).numpy().copy()


def _normalizer_stats(normalizer: nn.Module, obs_dim: int, dtype: torch.dtype) -> tuple[torch.Tensor, torch.Tensor]:
    """mean and std + eps of rsl-rl's EmpiricalNormalization (x − mean)/(std + eps), in dtype on the CPU; 0 and 1
    without normalization."""
    if isinstance(normalizer, nn.Identity):
        return torch.zeros(obs_dim, dtype=dtype), torch.ones(obs_dim, dtype=dtype)
    mean = normalizer._mean.detach().cpu().to(dtype).flatten()
    return mean, normalizer._std.detach().cpu().to(dtype).flatten() + normalizer.eps


def _normalizer_affine(normalizer: nn.Module, obs_dim: int) -> tuple[np.ndarray, np.ndarray]:
    """The normalizer as W = diag(1/(std+eps)), b = −mean/(std+eps), computed in float64."""
    mean, std_eps = _normalizer_stats(normalizer, obs_dim, torch.float64)
    scale = 1.0 / std_eps
    return np.diag(scale.numpy()).astype(np.float32), (-mean * scale).numpy().astype(np.float32)


LCC_RULE = (
    "x_norm = (x - obs_norm_mean) / obs_norm_std_eps for the raw observation x; "
    "t_i = floor((1 - clip((x_norm - encoder_low) / (encoder_high - encoder_low), 0, 1)) * (T_snn - 1)); "
    "the Input's frame at step t (t = 0 ... T_snn - 1) is 1 at input i where t == t_i, else 0: one spike per input "
    "per decision. Computed in float32 this gives the trained model's frames bit for bit"
)


def _lcc_input_metadata(model: nn.Module, obs_dim: int) -> dict:
    """The numbers a host needs to make an LCC graph's input frames from the raw observation (LCC_RULE). The
    normalizer's mean and std + eps are float32 as its forward computes them, so the rule in float32 is exact."""
    encoder = model.mlp.encoder
    mean, std_eps = _normalizer_stats(model.obs_normalizer, obs_dim, torch.float32)
    return {
        "obs_norm_mean": _np(mean),
        "obs_norm_std_eps": _np(std_eps),
        "encoder_low": _np(encoder.low),
        "encoder_high": _np(encoder.high),
        "encoder_rule": LCC_RULE,
    }


def lcc_input_frames(model: nn.Module, obs: torch.Tensor) -> torch.Tensor:
    """The input of an encoder="lcc" model's NIR graph, made on the host: spike frames [T_snn, B, N0] in {0, 1} (frame
    t feeds SNN step t) of the raw concatenated observations obs [B, N0], by the model's own normalizer and encoder."""
    encoder = getattr(getattr(model, "mlp", None), "encoder", None)
    if encoder is None:
        raise ValueError("lcc_input_frames needs an encoder='lcc' model; a direct graph takes the observation itself.")
    with torch.no_grad():
        return encoder(model.obs_normalizer(obs))


def _output_rows(model: nn.Module) -> tuple[slice, str]:
    """Rows of fc_out that form the deterministic output, and a one-word description of it."""
    from rsl_rl.modules.distribution import GaussianDistribution, HeteroscedasticGaussianDistribution

    dist = model.distribution
    n_flat = model.mlp.fc_out.out_features
    if dist is None:
        if not isinstance(model.mlp.output_reshape, nn.Identity):
            raise NIRExportError("a model without distribution and a multi-dimensional output is not supported.")
        return slice(0, n_flat), "value"
    if isinstance(dist, HeteroscedasticGaussianDistribution):
        # Output is Unflatten(-1, (2, A)) and the mean is [..., 0, :] = the first A flat rows; the readout is
        # per neuron, so dropping the std rows changes nothing for the mean
        return slice(0, dist.output_dim), "gaussian_mean"
    if type(dist) is GaussianDistribution:
        return slice(0, n_flat), "gaussian_mean"  # deterministic_output is the identity
    raise NIRExportError(
        f"the deterministic output of {type(dist).__name__} is not an affine function of the readout "
        "(e.g. Beta: softplus ratio); NIR has no node for it. Use GaussianDistribution."
    )


def _layer(layer: nn.Linear, resistance: float, weight_bits: int | None) -> tuple:
    """(weight, bias, r of the neurons it drives) of a Linear layer: float, or integers with the scale in r."""
    if weight_bits is None:
        return _np(layer.weight), _np(layer.bias), float(resistance)
    from grasp_gym.modules.quantize import symmetric_quantize

    w_q, b_q, scale = symmetric_quantize(layer.weight, layer.bias, weight_bits)
    return _np(w_q), _np(b_q), float(resistance) * scale


def check_nir_exportable(model: nn.Module) -> None:
    """Raise NIRExportError (or TypeError) with the reason if export_nir cannot represent `model` exactly."""
    from grasp_gym.modules.network import SpikingNetwork

    net = getattr(model, "mlp", None)
    if not isinstance(net, SpikingNetwork) or not hasattr(model, "obs_normalizer"):
        raise TypeError(f"export_nir needs a grasp_gym SpikingModel, got {type(model).__name__}.")
    if net.lif.subtract_reset:
        raise NIRExportError(
            "reset='subtract' is not expressible: NIR's LIF always resets to the constant v_reset "
            "(v ← v − v_th is not a NIR reset). Train with reset='hard'."
        )
    _output_rows(model)


READOUT_NODES = ("li", "lif")


def unreachable_threshold(w_out: np.ndarray, b_out: np.ndarray, resistance: float) -> float:
    """A LIF threshold the readout's membrane can never reach: its input I = W s + b with spikes s in {0, 1} is at
    most max_j (sum_k |W_jk| + |b_j|) in size, and v <- v + lam (r I - v) with 0 < lam <= 1 keeps |v| <= r max|I|
    from v = 0; ten times that bound, plus one."""
    bound = float(resistance) * float((np.abs(w_out).sum(axis=1) + np.abs(b_out)).max())
    return 10.0 * bound + 1.0


def export_nir(
    model: nn.Module,
    path: str | os.PathLike,
    dt: float = DEFAULT_DT,
    mean_as_integrator: bool = False,
    readout_node: str = "li",
    weight_bits: int | None = None,
    verbose: bool = True,
):
    """Write `model` (grasp_gym SpikingModel) as a NIR graph to `path` and return the nir.NIRGraph.

    dt: SNN timestep in seconds (τ = dt/λ). mean_as_integrator: for readout='mean', append a NIR integrator
    I(r = 1/(T_snn·dt)) after the LI layer, so the Output at step T_snn *is* the mean (exact under forward
    Euler); otherwise the Output is the LI state and the metadata says to average it over the T_snn steps.
    readout_node: "li" (NIR's leaky integrator), or "lif" for targets without LI (Loihi, SpiNNaker2): the same
    neuron as a LIF whose threshold it can never reach (unreachable_threshold), so it never spikes or resets and
    its membrane is exactly the LI state; the action is then read from that membrane (the metadata says how).
    weight_bits: store fc_in and fc_out as integers of that many bits (modules/quantize.py) with each layer's scale
    moved into the next neurons' r, so the graph computes the quantized network exactly (None: float weights).
    An encoder="lcc" model's graph has no obs_norm: its Input takes at step t the spike frame t of lcc_input_frames,
    and the metadata holds what makes those frames from the raw observation (obs_norm_*, encoder_*, encoder_rule).
    """
    nir = _require_nir()
    check_nir_exportable(model)
    if not dt > 0:
        raise ValueError(f"dt must be > 0, got {dt}.")
    if readout_node not in READOUT_NODES:
        raise ValueError(f"readout_node must be one of {', '.join(READOUT_NODES)}, got {readout_node!r}")
    if readout_node == "lif" and mean_as_integrator:
        raise NIRExportError(
            "mean_as_integrator integrates the readout's output, which a LIF readout keeps at 0 "
            "spikes: read its membrane instead (readout_node='lif' without mean_as_integrator)."
        )
    net = model.mlp
    lif = net.lif
    rows, output_kind = _output_rows(model)
    T, lam, R, v_th = net.timesteps, lif.lam, lif.resistance, lif.v_threshold
    n_in, n_hidden = net.input_dim, net.hidden_dim
    w_in, b_in, r_in = _layer(net.fc_in, R, weight_bits)
    w_out, b_out, r_out = _layer(net.fc_out, R, weight_bits)
    w_out, b_out = w_out[rows], b_out[rows]
    n_out = w_out.shape[0]

    def full(n: int, value: float) -> np.ndarray:
        return np.full(n, value, dtype=np.float32)

    # Order matters only for readability: nir.read returns nodes sorted by name, follow the edges instead
    nodes = {"input": nir.Input(input_type=np.array([n_in]))}
    if not net.use_lcc:  # an LCC graph's input is already spikes of the normalized observation (host side)
        norm_w, norm_b = _normalizer_affine(model.obs_normalizer, n_in)
        nodes["obs_norm"] = nir.Affine(weight=norm_w, bias=norm_b)
    nodes |= {
        "fc_in": nir.Affine(weight=w_in, bias=b_in),
        # λ = dt/τ; hard reset v ← 0; v_leak = 0 (our leak pulls towards 0)
        "lif": nir.LIF(
            tau=full(n_hidden, dt / lam),
            r=full(n_hidden, r_in),
            v_leak=full(n_hidden, 0.0),
            v_threshold=full(n_hidden, v_th),
            v_reset=full(n_hidden, 0.0),
        ),
        "fc_out": nir.Affine(weight=w_out, bias=b_out),
        "li": nir.LI(tau=full(n_out, dt / lam), r=full(n_out, r_out), v_leak=full(n_out, 0.0)),
    }
    if readout_node == "lif":
        threshold = unreachable_threshold(w_out, b_out, r_out)
        nodes["li"] = nir.LIF(
            tau=full(n_out, dt / lam),
            r=full(n_out, r_out),
            v_leak=full(n_out, 0.0),
            v_threshold=full(n_out, threshold),
            v_reset=full(n_out, 0.0),
        )
    chain = list(nodes)
    use_integrator = net.mean_readout and mean_as_integrator
    if use_integrator:
        # Euler: m[t] = m[t−1] + dt·r·u[t] = Σ u / T at t = T, i.e. (1/(T dt)) ∫ u dt, the continuous time-mean
        nodes["mean"] = nir.I(r=full(n_out, 1.0 / (T * dt)))
        chain.append("mean")
    nodes["output"] = nir.Output(output_type=np.array([n_out]))
    chain.append("output")
    edges = list(zip(chain[:-1], chain[1:]))

    if readout_node == "lif":
        which = "its mean over the T_snn steps" if net.mean_readout else "its value at step T_snn"
        readout = "mean" if net.mean_readout else "last"
        rule = (
            f"the membrane potential v of node 'li' (a LIF with v_threshold {threshold:.6g}, which v never "
            f"reaches: it never spikes, so v is the LI state), {which}; the Output carries its spikes (none)"
        )
    elif not net.mean_readout:
        readout, rule = "last", "the Output at step T_snn (the LI state u[T_snn])"
    elif use_integrator:
        readout, rule = "mean", "the Output at step T_snn (the integrator, = mean over the T_snn LI states)"
    else:
        readout, rule = "mean", "the mean over the T_snn steps of the Output (the LI state); NIR has no time-mean node"
    groups = f"concatenated raw observation groups {','.join(getattr(model, 'obs_groups', []))} ({n_in} values)"
    if net.use_lcc:
        input_desc = (
            f"spike frames of {n_in} inputs in {{0, 1}}, frame t at SNN step t (not held constant): the latency code "
            f"(encoder_rule) of the {groups}, normalized on the host (obs_norm_mean, obs_norm_std_eps)"
        )
        input_rule = "feed the Input at step t the spike frame t (encoder_rule; not held constant) over T_snn steps"
    else:
        input_desc = f"{groups}, normalized inside the graph (obs_norm)"
        input_rule = "hold the input constant for T_snn steps"
    metadata = {
        "source": "grasp_gym SpikingModel (rsl-rl-lib 5), exported by grasp_gym.modules.nir_export",
        "dt": float(dt),
        "T_snn": int(T),
        "lam": float(lam),
        "readout": readout,
        "readout_rule": f"action = {rule}",
        "readout_in_graph": bool(readout_node == "li" and (use_integrator or not net.mean_readout)),
        "readout_node": readout_node,
        "weights": (
            "float32"
            if weight_bits is None
            else f"fc_in and fc_out hold integers of {weight_bits} bits (symmetric, one scale per layer); each scale "
            "is folded into the r of the neurons they drive"
        ),
        "output": output_kind,
        "simulation": (
            f"per decision: reset every state (LIF v, LI u, integrator) to 0, {input_rule} of forward Euler with "
            "step dt, v += dt/tau*(v_leak - v + r*I); each step evaluates the nodes in edge order with no delay "
            "(spikes of step t drive the LI at step t)"
        ),
        "spike_condition": (
            "trained model spikes at v >= v_threshold, NIR at v > v_threshold: they differ only when v equals "
            "v_threshold exactly"
        ),
        "encoder": "lcc" if net.use_lcc else "direct",
        "input_desc": input_desc,
        "action_clipping": "none in the policy (the environment clips actions, as for the JIT/ONNX exports)",
    }
    if net.use_lcc:
        metadata |= _lcc_input_metadata(model, n_in)
    if weight_bits is not None:
        metadata["weight_bits"] = int(weight_bits)  # HDF5 stores no None: the key is there for integer weights only
    graph = nir.NIRGraph(nodes=nodes, edges=edges, metadata=metadata)
    path = os.fspath(path)
    if os.path.dirname(path):
        os.makedirs(os.path.dirname(path), exist_ok=True)
    nir.write(path, graph)
    if verbose:
        print(f"[export_nir] {path}: {' -> '.join(chain)}, dt={dt:g} s, T_snn={T}, readout: action = {rule}")
    return graph


def export_runner_nir(runner, out_dir: str, readout_node: str = "li", weight_bits: int | None = None) -> str:
    """Exporter for grasp_gym.eval.export (fn(runner, out_dir) -> path): <out_dir>/policy.nir of the actor
    (policy_lif.nir with readout_node='lif'; integer weights with weight_bits)."""
    path = os.path.join(out_dir, "policy.nir" if readout_node == "li" else f"policy_{readout_node}.nir")
    export_nir(runner.alg.get_policy(), path, readout_node=readout_node, weight_bits=weight_bits)
    return path
