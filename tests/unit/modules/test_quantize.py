"""Integer weights: the quantization's error bound, and a NIR graph holding the integers that computes exactly the
quantized network (the scales in the neurons' r)."""

import numpy as np
import pytest
import torch
from helpers import nir_actions
from tensordict import TensorDict

from grasp_gym.modules.quantize import quantize_, quantized_copy, symmetric_quantize
from grasp_gym.modules.spiking import SpikingModel

nir = pytest.importorskip("nir")


def _model():
    torch.manual_seed(0)
    obs = TensorDict({"policy": 2.0 + 3.0 * torch.randn(256, 6)}, batch_size=[256])
    model = SpikingModel(
        obs,
        {"actor": ["policy"]},
        "actor",
        3,
        hidden_dims=[40],
        obs_normalization=True,
        distribution_cfg={"class_name": "GaussianDistribution"},
    )
    with torch.no_grad():
        model.mlp.fc_in.bias.normal_(0.0, 0.5)
    model.update_normalization(obs)
    return model.eval(), obs


def test_symmetric_quantization_by_hand():
    weight, bias = torch.tensor([[0.5, -1.27, 0.004]]), torch.tensor([0.251])
    w_q, b_q, scale = symmetric_quantize(weight, bias, bits=8)
    assert scale == pytest.approx(0.01)  # max |W| / 127
    assert w_q.tolist() == [[50.0, -127.0, 0.0]] and b_q.tolist() == [25.0]
    with pytest.raises(ValueError, match="weight bits must lie in 2..16"):
        symmetric_quantize(weight, bias, bits=1)


def test_quantized_copy_keeps_every_weight_within_half_a_step():
    model, obs = _model()
    quantized, report = quantized_copy(model, bits=8)
    for name in ("fc_in", "fc_out"):
        scale = report[name]["scale"]
        levels = getattr(quantized.mlp, name).weight / scale
        assert torch.allclose(levels, levels.round(), atol=1e-4) and levels.abs().max() <= 127 + 1e-4
        assert report[name]["max_weight_error"] <= scale / 2 + 1e-7
    assert torch.equal(model.mlp.fc_in.weight, _model()[0].mlp.fc_in.weight)  # the float model is untouched


def test_an_ann_is_quantized_layer_by_layer():
    from rsl_rl.models import MLPModel

    torch.manual_seed(0)
    obs = TensorDict({"policy": torch.randn(8, 6)}, batch_size=[8])
    ann = MLPModel(obs, {"actor": ["policy"]}, "actor", 3, hidden_dims=[16, 16])
    report = quantize_(ann, bits=8)
    linears = [m for m in ann.mlp.modules() if isinstance(m, torch.nn.Linear)]
    assert len(linears) == 3 and len(report) == 1 + 3  # "bits" and one entry per Linear
    for layer, entry in zip(linears, [v for k, v in report.items() if k != "bits"]):
        levels = layer.weight.detach() / entry["scale"]
        assert torch.allclose(levels, levels.round(), atol=1e-4) and float(levels.abs().max()) == pytest.approx(127)


def test_the_integer_nir_graph_computes_the_quantized_network(tmp_path):

    from grasp_gym.modules.nir_export import export_nir

    model, obs = _model()
    quantized, report = quantized_copy(model, bits=8)
    export_nir(model, tmp_path / "int8.nir", weight_bits=8, verbose=False)
    graph = nir.read(tmp_path / "int8.nir")
    for name in ("fc_in", "fc_out"):
        w = graph.nodes[name].weight
        assert np.array_equal(w, np.round(w)) and np.abs(w).max() <= 127  # the integers themselves
    assert graph.metadata["weight_bits"] == 8
    assert graph.nodes["lif"].r[0] == pytest.approx(report["fc_in"]["scale"])  # R = 1 times the layer's scale
    actions, _ = nir_actions(graph, obs["policy"])
    with torch.no_grad():
        np.testing.assert_allclose(actions, quantized(obs).numpy(), atol=1e-5, rtol=0)
