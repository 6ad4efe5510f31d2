"""update_buffers: the warm-up before a recording leaves parameters, Adam state and extra tensors as they were."""

import torch

from grasp_gym.algorithms.update_buffers import run_undone, zeroed_buffers


def test_run_undone_restores_parameters_adam_state_and_extras():
    torch.manual_seed(0)
    layer = torch.nn.Linear(2, 1)
    opt = torch.optim.Adam(layer.parameters(), lr=0.1)
    layer(torch.ones(1, 2)).sum().backward()
    opt.step()  # both have Adam state now; dropping the bias's leaves one parameter without any
    del opt.state[layer.bias]
    weight, bias = layer.weight.detach().clone(), layer.bias.detach().clone()
    exp_avg = opt.state[layer.weight]["exp_avg"].clone()
    counter = torch.zeros(())

    def step():
        layer(torch.ones(1, 2)).sum().backward()
        opt.step()
        counter.add_(1.0)

    run_undone(opt, step, [counter], times=3)
    assert torch.equal(layer.weight, weight) and torch.equal(layer.bias, bias)
    assert torch.equal(opt.state[layer.weight]["exp_avg"], exp_avg)
    # the bias had no state before: Adam made it during the warm-up, and it is left as fresh state (zeros)
    assert all(torch.count_nonzero(v) == 0 for v in opt.state[layer.bias].values())
    assert counter.item() == 0.0  # three steps counted 3, undone
    assert all(p.grad is None for p in layer.parameters())


def test_zeroed_buffers_take_each_sources_trailing_shape_and_dtype():
    sources = {"a": torch.ones(10, 3), "b": torch.ones(10, dtype=torch.long)}
    buffers = zeroed_buffers(sources, 4, "cpu")
    assert buffers["a"].shape == (4, 3) and buffers["b"].shape == (4,)
    assert buffers["b"].dtype == torch.long and int(buffers["a"].abs().sum()) == 0
