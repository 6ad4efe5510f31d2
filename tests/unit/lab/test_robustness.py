"""The held-out settings of robustness.py: each is one fixed world in place of the DR task's ranges, the rest of the
scene as it is."""

from grasp_gym.config import apply_overrides
from grasp_gym.envs.franka.franka_grasp_config import FrankaGraspDrCfg
from grasp_gym.envs.franka.franka_pick_config import FrankaPickCfg, FrankaPickDrCfg
from grasp_gym.lab.robustness import SETTINGS, setting_overrides


def _dr_cfg_at(setting, cfg_class=FrankaGraspDrCfg):
    cfg = cfg_class()
    apply_overrides(cfg, None, setting_overrides(setting, cfg))
    return cfg


def test_a_setting_fixes_its_parameter_and_leaves_the_others_the_scenes():
    heavy = _dr_cfg_at("mass_0.5kg").domain_rand
    assert heavy.enabled and heavy.body_mass == {"cube": (0.5, 0.5)}  # the one fixed world: 0.5 kg
    assert heavy.geom_friction == {} and heavy.box_size == {} and heavy.actuator_gain == {}  # the scene's own
    assert heavy.joint_damping == {} and tuple(heavy.action_delay) == (0, 0)
    assert not _dr_cfg_at("mass_0.5kg").noise.add_noise


def test_nominal_is_the_scene_and_all_at_once_combines_the_hardest():
    nominal = _dr_cfg_at("nominal")
    assert nominal.domain_rand.body_mass == {} and nominal.domain_rand.box_size == {} and not nominal.noise.add_noise
    hardest = _dr_cfg_at("all_at_once")
    assert hardest.domain_rand.box_size == {"cube_geom": (0.04, 0.04)}
    assert hardest.domain_rand.body_mass == {"cube": (0.5, 0.5)}
    half = (0.5, 0.5)
    assert hardest.domain_rand.geom_friction == {"left_pad": half, "right_pad": half, "cube_geom": half}
    assert hardest.noise.add_noise and hardest.noise.noise_scales.cube_pos == 0.005
    assert hardest.noise.noise_scales.delta == 0.005
    assert list(SETTINGS)[0] == "nominal" and len(SETTINGS) == 8


def test_the_noise_reaches_every_term_of_the_cubes_position_the_task_observes():
    # the grasp tasks observe no goal: their noise setting names no goal_delta (it would be an unknown field there)
    assert not any("goal_delta" in item for item in setting_overrides("noise_5mm", FrankaGraspDrCfg()))
    for cfg_class in (FrankaPickCfg, FrankaPickDrCfg):  # the pick tasks see the cube through goal - cube too
        scales = _dr_cfg_at("noise_5mm", cfg_class).noise.noise_scales
        assert (scales.cube_pos, scales.delta, scales.goal_delta) == (0.005, 0.005, 0.005)
        assert scales.grip_pos == 0.002  # the grip's own noise stays the task's
    assert not _dr_cfg_at("edge_4cm", FrankaPickCfg).noise.add_noise
