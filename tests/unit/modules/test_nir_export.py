"""NIR export: round trip through nir.write/nir.read and an independent NIR interpreter (observation or LCC spike
input), refusals, missing nir."""

import sys
import types

import numpy as np
import pytest
import torch
from helpers import nir_actions, nir_chain, simulate_nir
from rsl_rl.models import MLPModel
from tensordict import TensorDict

from grasp_gym.modules.nir_export import NIRExportError, export_nir, export_runner_nir, lcc_input_frames
from grasp_gym.modules.quantize import quantized_copy
from grasp_gym.modules.spiking import SpikingModel

nir = pytest.importorskip("nir")

N0, N1, A, B = 7, 48, 3, 256


def _model(dist: str | None = "GaussianDistribution", **snn) -> tuple[SpikingModel, TensorDict]:
    """A SpikingModel with random weights and a normalizer updated on shifted, scaled data; snn: its network's
    settings (SnnCfg's fields)."""
    torch.manual_seed(0)
    obs = TensorDict({"policy": 3.0 + torch.randn(B, N0) * torch.linspace(0.5, 4.0, N0)}, batch_size=[B])
    dist_cfg = {"class_name": dist} if dist else None
    model = SpikingModel(
        obs,
        {"actor": ["policy"]},
        "actor",
        A,
        hidden_dims=[N1],
        obs_normalization=True,
        distribution_cfg=dist_cfg,
        snn=snn,
    )
    with torch.no_grad():
        model.mlp.fc_in.bias.normal_(0.0, 0.5)  # non-zero b_in, so the bias path is exercised
        model.mlp.fc_out.bias.normal_(0.0, 0.5)
    model.update_normalization(obs)
    assert model.obs_normalizer.count == B  # non-trivial mean/std
    model.eval()
    return model, obs


@pytest.mark.parametrize(
    "readout,integrator,dist",
    [
        ("mean", False, "GaussianDistribution"),
        ("mean", True, "GaussianDistribution"),
        ("last", False, "HeteroscedasticGaussianDistribution"),
        ("mean", False, None),
    ],
)
def test_round_trip_matches_spikes_and_actions(tmp_path, readout, integrator, dist):
    model, obs = _model(dist, readout=readout, lam=0.3, resistance=1.5, v_threshold=0.8, timesteps=6)
    path = tmp_path / "exported" / "policy.nir"
    export_nir(model, path, dt=1e-3, mean_as_integrator=integrator, verbose=False)
    graph = nir.read(path)
    actions, traces = nir_actions(graph, obs["policy"])
    with torch.no_grad():
        spikes = model.mlp.hidden_spikes(model.obs_normalizer(obs["policy"])).numpy()
        expected = model(obs).numpy()
    assert 0.02 < spikes.mean() < 0.9  # the spike match below is not trivial
    assert np.array_equal(traces["lif"], spikes)
    # Spike agreement is robust, not lucky: no membrane lies within float rounding of the threshold
    assert np.abs(traces["lif.v"] - 0.8).min() > 1e-6
    assert actions.shape == expected.shape == (B, A)
    np.testing.assert_allclose(actions, expected, atol=1e-5, rtol=0)


def test_file_node_types_parameters_and_metadata(tmp_path, capsys):
    model, _ = _model(lam=0.25, resistance=2.0, v_threshold=1.5, timesteps=5)
    path = tmp_path / "policy.nir"
    export_nir(model, path, dt=2e-3)
    assert path.exists()
    assert "readout: action = the mean over the T_snn steps" in capsys.readouterr().out  # one-line report
    graph = nir.read(path)
    types_ = [type(graph.nodes[n]).__name__ for n in nir_chain(graph)]
    assert types_ == ["Input", "Affine", "Affine", "LIF", "Affine", "LI", "Output"]
    lif, li, norm = graph.nodes["lif"], graph.nodes["li"], graph.nodes["obs_norm"]
    np.testing.assert_allclose(lif.tau, 2e-3 / 0.25)  # tau = dt/λ
    np.testing.assert_allclose(li.tau, 2e-3 / 0.25)
    assert np.all(lif.r == 2.0) and np.all(li.r == 2.0) and np.all(lif.v_threshold == 1.5)
    assert np.all(lif.v_leak == 0) and np.all(lif.v_reset == 0) and np.all(li.v_leak == 0)
    std, mean, eps = model.obs_normalizer.std.double(), model.obs_normalizer.mean.double(), model.obs_normalizer.eps
    np.testing.assert_allclose(np.diag(norm.weight), (1 / (std + eps)).numpy(), rtol=1e-6)
    np.testing.assert_allclose(norm.bias, (-mean / (std + eps)).numpy(), rtol=1e-6)
    assert np.count_nonzero(norm.weight - np.diag(np.diag(norm.weight))) == 0
    meta = graph.metadata
    assert meta["T_snn"] == 5 and meta["dt"] == 2e-3 and meta["readout"] == "mean" and not meta["readout_in_graph"]
    assert meta["encoder"] == "direct" and "hold the input constant" in meta["simulation"]
    assert "v >= v_threshold" in meta["spike_condition"]


def test_integrator_readout_node(tmp_path):
    model, _ = _model(timesteps=4)
    graph = nir.read(
        export_runner_nir(types.SimpleNamespace(alg=types.SimpleNamespace(get_policy=lambda: model)), str(tmp_path))
    )
    assert nir_chain(graph)[-2:] == ["li", "output"]  # default: no integrator node
    export_nir(model, tmp_path / "m.nir", dt=1e-3, mean_as_integrator=True, verbose=False)
    graph = nir.read(tmp_path / "m.nir")
    assert [type(graph.nodes[n]).__name__ for n in nir_chain(graph)][-3:] == ["LI", "I", "Output"]
    np.testing.assert_allclose(graph.nodes["mean"].r, 1.0 / (4 * 1e-3), rtol=1e-6)
    assert graph.metadata["readout_in_graph"]


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"reset": "subtract"}, "subtract"),
        ({"dist": "BetaDistribution"}, "BetaDistribution"),
    ],
)
def test_refuses_what_nir_cannot_express(tmp_path, kwargs, match):
    dist = kwargs.pop("dist", "GaussianDistribution")
    model, _ = _model(dist, **kwargs)
    path = tmp_path / "policy.nir"
    with pytest.raises(NIRExportError, match=match):
        export_nir(model, path, verbose=False)
    assert not path.exists()


def test_refuses_non_spiking_model(tmp_path):
    obs = TensorDict({"policy": torch.randn(4, N0)}, batch_size=[4])
    mlp = MLPModel(obs, {"actor": ["policy"]}, "actor", A, hidden_dims=[8])
    with pytest.raises(TypeError, match="SpikingModel"):
        export_nir(mlp, tmp_path / "p.nir")


def test_missing_nir_gives_install_hint(tmp_path, monkeypatch):
    model, _ = _model()
    monkeypatch.setitem(sys.modules, "nir", None)  # makes `import nir` raise ImportError
    with pytest.raises(ImportError, match=r"pip install -e \.\[nir\]"):
        export_nir(model, tmp_path / "p.nir")


def test_play_export_formats_include_nir(tmp_path):
    """--export nir goes through the same exporter table as jit/onnx."""
    from grasp_gym.eval.export import EXPORTERS, parse_formats

    assert parse_formats("jit,nir") == ["jit", "nir"]
    assert EXPORTERS["nir"].__name__ == "_export_nir"


@pytest.mark.parametrize("readout", ["mean", "last"])
def test_a_lif_readout_is_the_li_export_for_targets_without_li(tmp_path, readout):
    """readout_node='lif': the readout a LIF that never spikes; its membrane is the LI state step by step, so the
    actions read from it equal the LI export's and the trained model's."""
    model, obs = _model(readout=readout, lam=0.3, resistance=1.5, v_threshold=0.8, timesteps=6)
    export_nir(model, tmp_path / "li.nir", verbose=False)
    export_nir(model, tmp_path / "lif.nir", readout_node="lif", verbose=False)
    li, lif = nir.read(tmp_path / "li.nir"), nir.read(tmp_path / "lif.nir")
    assert isinstance(lif.nodes["li"], nir.LIF) and lif.metadata["readout_node"] == "lif"
    x = obs["policy"].double().numpy()
    li_traces = simulate_nir(li, x, 6, 1e-3)
    lif_traces = simulate_nir(lif, x, 6, 1e-3)
    assert not lif_traces["li"].any()  # no spike ever
    # the threshold is out of reach: ten times the largest membrane the readout can have, which it stays under
    assert np.abs(lif_traces["li.v"]).max() * 10 < lif.nodes["li"].v_threshold[0]
    np.testing.assert_array_equal(lif_traces["li.v"], li_traces["li"])  # the same numbers, not just close
    membrane = lif_traces["li.v"].mean(0) if readout == "mean" else lif_traces["li.v"][-1]
    with torch.no_grad():
        np.testing.assert_allclose(membrane, model(obs).numpy(), atol=1e-5, rtol=0)
    with pytest.raises(NIRExportError, match="mean_as_integrator integrates the readout's output"):
        export_nir(model, tmp_path / "x.nir", readout_node="lif", mean_as_integrator=True, verbose=False)


LCC = {"encoder": "lcc", "lam": 0.3, "resistance": 1.5, "v_threshold": 0.8, "timesteps": 6}


@pytest.mark.parametrize(
    "readout,readout_node,weight_bits",
    [("mean", "li", None), ("last", "li", 8), ("mean", "lif", None), ("mean", "lif", 8)],
)
def test_an_lcc_graph_takes_the_spike_frames_and_computes_the_model(tmp_path, readout, readout_node, weight_bits):
    """encoder='lcc': the graph starts at the spikes (no obs_norm); fed frame t at step t it spikes as the model
    and gives its actions (int8: the quantized model's)."""
    model, obs = _model(readout=readout, **LCC)
    export_nir(model, tmp_path / "lcc.nir", readout_node=readout_node, weight_bits=weight_bits, verbose=False)
    graph = nir.read(tmp_path / "lcc.nir")
    assert [type(graph.nodes[n]).__name__ for n in nir_chain(graph)] == (
        ["Input", "Affine", "LIF", "Affine", "LIF" if readout_node == "lif" else "LI", "Output"]
    )
    assert list(graph.nodes["input"].input_type["input"]) == [N0]
    frames = lcc_input_frames(model, obs["policy"])
    assert frames.shape == (6, B, N0) and torch.equal(frames.sum(0), torch.ones(B, N0))  # one spike per input
    actions, traces = nir_actions(graph, frames)
    if readout_node == "lif":
        assert not traces["li"].any()
        actions = traces["li.v"].mean(0)  # the membrane, as the metadata's readout_rule says
    reference = quantized_copy(model, bits=weight_bits)[0] if weight_bits else model
    with torch.no_grad():
        spikes = reference.mlp.hidden_spikes(reference.obs_normalizer(obs["policy"])).numpy()
        expected = reference(obs).numpy()
    assert 0.02 < spikes.mean() < 0.9  # the spike match below is not trivial
    assert np.array_equal(traces["lif"], spikes)
    assert np.abs(traces["lif.v"] - 0.8).min() > 1e-6  # no membrane within rounding of the threshold
    np.testing.assert_allclose(actions, expected, atol=1e-5, rtol=0)


def test_the_lcc_metadata_makes_the_frames_with_numpy_alone(tmp_path):
    """A foreign host needs only the file: its numbers and rule give lcc_encode's frames bit for bit (float32)."""
    low, high = np.linspace(-3.0, -1.0, N0), np.linspace(1.0, 2.5, N0)  # per-input bounds, some inputs clipped
    model, obs = _model(**{**LCC, "encoder_low": low.tolist(), "encoder_high": high.tolist()})
    export_nir(model, tmp_path / "lcc.nir", verbose=False)
    graph = nir.read(tmp_path / "lcc.nir")
    meta, steps = graph.metadata, int(graph.metadata["T_snn"])
    assert "obs_norm" not in graph.nodes and meta["encoder"] == "lcc"
    assert "not held constant" in meta["input_desc"] and "spike frame t" in meta["simulation"]
    x = obs["policy"].numpy()  # float32, raw
    x_norm = (x - meta["obs_norm_mean"]) / meta["obs_norm_std_eps"]
    x_hat = np.clip((x_norm - meta["encoder_low"]) / (meta["encoder_high"] - meta["encoder_low"]), 0, 1)
    spike_step = np.floor((1 - x_hat) * (steps - 1))
    frames = (np.arange(steps)[:, None, None] == spike_step).astype(np.float32)
    assert x_norm.dtype == np.float32 and len(np.unique(spike_step)) == steps  # float32; spikes at every step
    np.testing.assert_array_equal(frames, lcc_input_frames(model, obs["policy"]).numpy())
    np.testing.assert_allclose(meta["encoder_low"], low, rtol=1e-6)
    with pytest.raises(ValueError, match="encoder='lcc'"):
        lcc_input_frames(_model()[0], obs["policy"])
