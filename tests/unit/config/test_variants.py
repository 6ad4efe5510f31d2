"""Config variants: a fresh copy with a few fields set, checked as --set checks them, the source left alone."""

import pytest

from grasp_gym.config.variants import variant
from grasp_gym.envs.franka.franka_grasp_config import FrankaGraspCfg, FrankaGraspCfgPPO


def test_a_variant_sets_its_fields_and_leaves_the_source_alone():
    source = FrankaGraspCfg()
    lifted = variant(source, {"rewards.lift.scale": 2, "observations.policy": ["grip_pos"]})
    assert lifted.rewards.lift.scale == 2.0 and isinstance(lifted.rewards.lift.scale, float)  # int promoted
    assert lifted.observations.policy == ["grip_pos"]
    assert source.rewards.lift.scale == 0.0 and source.observations.policy[0] == "grip_pos"
    assert len(source.observations.policy) == 7 and FrankaGraspCfg.rewards.lift.scale == 0.0
    of_class = variant(FrankaGraspCfgPPO, {"critic.snn.encoder": "lcc"})
    assert (of_class.critic.snn.encoder, of_class.actor.snn.encoder) == ("lcc", "direct")
    assert FrankaGraspCfgPPO().critic.snn.encoder == "direct"


@pytest.mark.parametrize(
    "changes, message",
    [
        ({"rewards.lift.scael": 2.0}, "'rewards.lift' has no field 'scael'"),
        ({"rewards.lift": 2.0}, "'rewards.lift' is a config section"),
        ({"rewards.lift.scale": "2"}, "wrong type for 'rewards.lift.scale'"),
        ({"curriculum.enabled": 1}, "wrong type for 'curriculum.enabled'"),
    ],
)
def test_a_variant_of_a_field_that_does_not_exist_or_fit_fails(changes, message):
    with pytest.raises(ValueError, match=message):
        variant(FrankaGraspCfg, changes)
