"""snnTorch, an outside SNN library, runs our exported NIR policy: the same actions as our policy on observations
recorded in the env, and the files it cannot run as they are are refused with the reason."""

import os

import pytest
import torch
from helpers import make_cpu_env

from grasp_gym import GRASP_GYM_ROOT_DIR

pytest.importorskip("snntorch")

CHECKPOINT = os.path.join(GRASP_GYM_ROOT_DIR, "pretrained", "franka_grasp_snn_seed1", "model_299.pt")


@pytest.fixture(scope="module")
def trained():
    """(env, runner, actor) of a committed SNN + CRL policy on 4 CPU worlds."""
    from grasp_gym.registry import task_registry

    env = make_cpu_env(4)
    runner = task_registry.make_runner(env, task_registry.get_cfgs("franka_grasp_snn")[1], None, "cpu")
    runner.load(CHECKPOINT, load_cfg={"actor": True})
    return env, runner, runner.alg.get_policy()


def test_snntorch_gives_our_actions_on_recorded_observations(trained, tmp_path):
    from grasp_gym.eval.snntorch_policy import SnnTorchPolicy
    from grasp_gym.lab.nir_check import action_difference, export_for_snntorch, record_observations

    env, runner, actor = trained
    torch.manual_seed(0)
    recorded = record_observations(env, runner.get_inference_policy(), 200)  # 50 decisions of 4 worlds
    assert recorded.shape == (200, 18) and recorded.std(0).min() > 0  # the observations vary
    outside = SnnTorchPolicy(export_for_snntorch(actor, str(tmp_path)))
    diff = action_difference(actor, outside, recorded)
    # the same arithmetic in float32: the hidden spikes agree, so only rounding separates the actions
    assert diff["observations"] == 200 and diff["max_abs_action_diff"] < 1e-5


def test_files_snntorch_cannot_run_as_they_are_are_refused(trained, tmp_path):
    from grasp_gym.eval.snntorch_policy import SnnTorchPolicy
    from grasp_gym.lab.nir_check import export_for_snntorch
    from grasp_gym.modules.nir_export import export_nir

    _, _, actor = trained
    export_nir(actor, tmp_path / "li.nir", dt=1e-4, verbose=False)
    with pytest.raises(ValueError, match="snnTorch's NIR import has no LI node"):
        SnnTorchPolicy(str(tmp_path / "li.nir"))
    export_nir(actor, tmp_path / "dt.nir", dt=1e-3, readout_node="lif", verbose=False)
    with pytest.raises(ValueError, match=r"exported with dt = 0\.001 s; snnTorch steps its LIF at 0\.0001 s"):
        SnnTorchPolicy(str(tmp_path / "dt.nir"))
    with pytest.raises(ValueError, match="takes the observation itself"):  # input_frames is for LCC files
        SnnTorchPolicy(export_for_snntorch(actor, str(tmp_path)), input_frames=lambda x: x[None])


def test_snntorch_runs_an_lcc_policy_on_the_hosts_spike_frames(tmp_path):
    """encoder='lcc': the file takes spike frames; snnTorch, fed lcc_input_frames one per step, gives our actions."""
    from functools import partial

    from tensordict import TensorDict

    from grasp_gym.eval.snntorch_policy import SnnTorchPolicy
    from grasp_gym.lab.nir_check import action_difference, export_for_snntorch
    from grasp_gym.modules.nir_export import lcc_input_frames
    from grasp_gym.modules.spiking import SpikingModel

    torch.manual_seed(0)
    obs = TensorDict({"policy": 1.0 + 2.0 * torch.randn(200, 18)}, batch_size=[200])
    model = SpikingModel(
        obs,
        {"actor": ["policy"]},
        "actor",
        7,
        hidden_dims=[64],
        obs_normalization=True,
        distribution_cfg={"class_name": "GaussianDistribution"},
        snn={"encoder": "lcc"},
    )
    model.update_normalization(obs)
    model.eval()
    path = export_for_snntorch(model, str(tmp_path))
    with pytest.raises(ValueError, match="takes LCC spike frames: pass input_frames"):
        SnnTorchPolicy(path)
    outside = SnnTorchPolicy(path, input_frames=partial(lcc_input_frames, model))
    with torch.no_grad():
        assert model.mlp.hidden_spikes(model.obs_normalizer(obs["policy"])).mean() > 0.02  # the network is active
    diff = action_difference(model, outside, obs["policy"])
    assert diff["observations"] == 200 and diff["max_abs_action_diff"] < 1e-5
