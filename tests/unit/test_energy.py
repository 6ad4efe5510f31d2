"""Energy model: the paper's table, rate probes against hand counts, the SOP convention."""

import json

import pytest
import torch

from grasp_gym import energy as E
from grasp_gym.energy_table import energy_table_dict, energy_table_markdown


def test_paper_table():
    snn_in, ann_in = E.paper_inputs()
    snn, ann = E.snn_energy(snn_in), E.ann_energy(ann_in)
    # hand check: N0 a_m + (N0-1) a_a = 18*4.6 + 17*0.9 = 98.1 pJ
    # SNN per decision: 256*0.31*98.1 + 7*1*256*0.9 = 7785.216 + 1612.8 = 9398.016 pJ
    # ANN per decision: 256*1*98.1 + 7*0.48*(256*4.6 + 255*0.9) = 25113.6 + 4727.856 = 29841.456 pJ
    # x B T = 4.096e6 decisions, 1 mJ = 1e9 pJ -> 38.494 mJ and 122.231 mJ
    assert snn.per_decision_pj == pytest.approx(9398.016)
    assert ann.per_decision_pj == pytest.approx(29841.456)
    assert abs(snn.total_mj - 38.49) < 0.01 and round(snn.total_mj, 2) == 38.49
    assert abs(ann.total_mj - 122.23) < 0.01 and round(ann.total_mj, 2) == 122.23
    saving = 100 * E.energy_saving(snn.total_mj, ann.total_mj)
    assert abs(saving - 68.51) < 0.01 and round(saving, 2) == 68.51
    assert E.paper_energy(snn_in) == snn and E.paper_energy(ann_in) == ann


def test_alphas_configurable():
    snn_in, _ = E.paper_inputs(alpha_m=1.0, alpha_a=1.0)
    r = E.snn_energy(snn_in)
    assert r.per_decision_pj == pytest.approx(256 * 0.31 * 35 + 7 * 256)


def test_spike_rate_hand_count():
    s = torch.zeros(3, 2, 4)  # (T, B, N1)
    s[0, 0, 0] = s[1, 0, 0] = 1  # sample 0: neuron 0 fires twice
    s[2, 0, 1] = 1  # sample 0: neuron 1 fires once
    s[:, 1, 1] = 1  # sample 1: neuron 1 fires at all three steps
    s[0, 1, 2] = 1  # sample 1: neuron 2 fires once
    # fired at least once: sample 0 {0, 1}, sample 1 {1, 2} -> 4 of B*N1 = 8
    assert E.spike_rate(s) == pytest.approx(4 / 8)
    assert E.spike_rate(s, mode="any") == pytest.approx(0.5)
    # per step: 2 + 1 + 3 + 1 = 7 spikes of T*B*N1 = 24
    assert E.spike_rate(s, mode="per_step") == pytest.approx(7 / 24)
    assert E.spike_rate(s.permute(1, 0, 2), mode="any", time_dim=1) == pytest.approx(0.5)
    assert E.spike_rate(s.any(0).float()) == pytest.approx(0.5)  # (B, N1) input
    with pytest.raises(ValueError):
        E.spike_rate(s * 0.5 + 0.25)
    with pytest.raises(ValueError):
        E.spike_rate(s, mode="bogus")


def test_membrane_rate_hand_count():
    v = torch.zeros(2, 3, 2)  # (T, B, N2)
    v[0, 0, 0], v[1, 0, 0] = 1.0, -1.0  # sums to 0 but sum |V| = 2 > 0: active
    v[1, 1, 0] = -0.5  # sample 1, neuron 0 active
    # sample 2 all zero; neuron 1 never active
    # per sample: 1/2, 1/2, 0 -> mean 1/3; any sample: neuron 0 only -> 1/2
    assert E.membrane_activation_rate(v) == pytest.approx(1 / 3)
    assert E.membrane_activation_rate(v, batch="any") == pytest.approx(0.5)
    assert E.membrane_activation_rate(v[:, 0]) == pytest.approx(0.5)  # (T, N2) input


def test_ann_rates_hand_count():
    x = torch.tensor([[1.0, -1.0, 0.0, 2.0], [0.0, 0.0, 3.0, -2.0]])
    assert E.ann_input_rate(x) == pytest.approx(3 / 8)  # 1, 2, 3 are > 0
    assert E.ann_input_rate(x, criterion="nonzero") == pytest.approx(5 / 8)
    h = torch.relu(x)
    assert E.ann_hidden_rate(h) == pytest.approx(3 / 8)


def test_sop_hand_count():
    T_snn, sizes = 5, (4, 10, 3)
    spikes = torch.zeros(T_snn, 1, 10)
    spikes[torch.arange(10) % 5, 0, torch.arange(10)] = 1  # 10 spikes over T_snn * N1 = 50 slots
    rate = E.spike_rate(spikes, mode="per_step")
    assert rate == pytest.approx(0.2)
    r = E.sop_snn_energy(T_snn, sizes, (rate,), leak=True, B=2, T=3)
    # direct: MACs = N0*N1 = 40 (once); ACs = T_snn*rate*N1*N2 = 5*0.2*10*3 = 30; leak = 5*(10+3) = 65
    # pJ = 40*(4.6+0.9) + 30*0.9 + 65*(4.6+0.9) = 220 + 27 + 357.5 = 604.5; total = 2*3*604.5 pJ = 3.627e-6 mJ
    assert (r.macs, r.acs, r.leak_updates) == (pytest.approx(40), pytest.approx(30), pytest.approx(65))
    assert r.per_decision_pj == pytest.approx(604.5)
    assert r.total_mj == pytest.approx(3627e-9)
    # LCC as real input: 5*40 = 200 MACs; as binary spikes: 40 + 30 = 70 ACs and no MACs
    lcc = E.sop_snn_energy(T_snn, sizes, (rate,), encoding="lcc")
    assert lcc.macs == pytest.approx(200) and lcc.per_decision_pj == pytest.approx(200 * 5.5 + 27)
    lccb = E.sop_snn_energy(T_snn, sizes, (rate,), encoding="lcc", lcc_binary_input=True)
    assert (lccb.macs, lccb.acs) == (0.0, pytest.approx(70))
    # ANN dense: 40 + 30 = 70 MACs = 385 pJ; sparsity-aware r_in=0.5, r_out=0.4: 20 + 12 = 32 MACs = 176 pJ
    assert E.sop_ann_energy(sizes).per_decision_pj == pytest.approx(385)
    sparse = E.sop_ann_energy(sizes, (0.5, 0.4), sparsity_aware=True)
    assert sparse.macs == pytest.approx(32) and sparse.per_decision_pj == pytest.approx(176)
    assert E.sop_ann_energy(sizes, (0.5, 0.4)).macs == pytest.approx(70)  # rates ignored when dense
    with pytest.raises(ValueError):
        E.sop_snn_energy(0, sizes, (rate,))
    with pytest.raises(ValueError):
        E.sop_snn_energy(T_snn, sizes, (rate, rate))


def test_tables():
    rows = [E.snn_energy(i) for i in E.paper_inputs()[:1]] + [E.ann_energy(E.paper_inputs()[1])]
    md = energy_table_markdown(rows)
    assert "38.49" in md and "122.23" in md and "68.51%" in md
    d = energy_table_dict(rows)
    json.dumps(d)
    assert d["saving"] == pytest.approx(0.68507, abs=1e-5)
    sop = [E.sop_snn_energy(8, (18, 256, 7), (0.31,)), E.sop_ann_energy((18, 256, 7))]
    assert "| SNN |" in energy_table_markdown(sop)
    json.dumps(energy_table_dict(sop))


def test_measured_rows_count_lcc_input_spikes_as_accumulates():
    """energy_rows of an LCC policy: layer 1 is N0 input spikes x N1 accumulates (no MACs), layer 2 T_snn r N1 N2."""
    from grasp_gym.lab.energy_measure import energy_rows

    snn, ann = {"r": 0.4, "r_mem": 1.0, "r_step": 0.25}, {"r_in": 0.5, "r_out": 0.3}
    sizes, t_snn = (4, 10, 3), 8
    direct = energy_rows(snn, ann, sizes, t_snn, 1, 1, 4.6, 0.9)[1][0]
    lcc = energy_rows(snn, ann, sizes, t_snn, 1, 1, 4.6, 0.9, lcc_input=True)[1][0]
    assert (direct.macs, direct.acs) == (40.0, pytest.approx(8 * 0.25 * 10 * 3))
    assert (lcc.macs, lcc.acs) == (0.0, pytest.approx(4 * 10 + 8 * 0.25 * 10 * 3))
    assert lcc.per_decision_pj == pytest.approx(100 * 0.9) and lcc.label.startswith("LCC spikes in")
