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
    from grasp_gym.modules.nir_export import export_nir

    _, _, actor = trained
    export_nir(actor, tmp_path / "li.nir", dt=1e-4, verbose=False)
    with pytest.raises(ValueError, match="snnTorch's NIR import has no LI node"):
        SnnTorchPolicy(str(tmp_path / "li.nir"))
    export_nir(actor, tmp_path / "dt.nir", dt=1e-3, readout_node="lif", verbose=False)
    with pytest.raises(ValueError, match=r"exported with dt = 0\.001 s; snnTorch steps its LIF at 0\.0001 s"):
        SnnTorchPolicy(str(tmp_path / "dt.nir"))
