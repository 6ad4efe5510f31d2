"""Domain randomization on the CPU: per-world values that reach the physics, only resetting worlds resampled, the
cube's size followed by the task, the action delay, the state in a checkpoint, and bad ranges refused."""

import copy
import io

import mujoco
import mujoco_warp as mjw
import pytest
import torch
import warp as wp
from helpers import make_cpu_env

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.envs.base.domain_rand import DomainRandomizer

TASK = "franka_grasp_snn_dr"
NUM_ENVS = 4
G = 9.81
FULL_RANGES = {"domain_rand.ramp_from": 1.0, "domain_rand.ramp_steps": 0}  # the task's ramp off: every draw in full


@pytest.fixture(scope="module")
def dr_env():
    return make_cpu_env(NUM_ENVS, task=TASK, **FULL_RANGES)


def set_cube(env, edges, masses):
    """Give the worlds these cube edges (m) and masses (kg), written into the model."""
    dr = env.domain_rand
    dr.values["box_size"][:, 0] = torch.tensor(edges)
    dr.values["body_mass"][:, 0] = torch.tensor(masses)
    dr.write()


def settle_cube(env, steps=100):
    """Drop every world's cube from 5 mm above its rest height at (0.5, 0), away from the arm, and let it settle."""
    q = env.sim.qpos.clone()
    c = env.cube_qadr
    q[:, c : c + 3] = torch.stack([torch.full((NUM_ENVS,), 0.5), torch.zeros(NUM_ENVS), env.world_cube_rest_z()], 1)
    q[:, c + 2] += 0.005
    q[:, c + 3 : c + 7] = torch.tensor([1.0, 0.0, 0.0, 0.0])
    env.sim.set_state(q, torch.zeros_like(env.sim.qvel))
    for _ in range(steps):
        env.sim.step()


def cube_normal_force(env) -> torch.Tensor:
    """(n,) sum of the normal forces on each world's cube, N (MuJoCo Warp's contact_force)."""
    n = int(env.sim.nacon[0])
    force = wp.zeros(n, dtype=wp.spatial_vector)
    mjw.contact_force(env.sim.model, env.sim.data, wp.array(list(range(n)), dtype=wp.int32), False, force)
    normal = wp.to_torch(force)[:, 0]
    on_cube = (env.sim.contact_geom[:n] == env.cube_geom).any(dim=1)
    world = env.sim.contact_worldid[:n].long()
    return torch.zeros(NUM_ENVS).index_add_(0, world[on_cube], normal[on_cube])


def test_a_smaller_cube_rests_lower_and_a_heavier_one_presses_harder(dr_env):
    env = dr_env
    env.reset()
    set_cube(env, [0.05, 0.04, 0.05, 0.06], [0.1, 0.1, 0.5, 0.1])
    settle_cube(env)
    rest = env.sim.qpos[:, env.cube_qadr + 2] - env.table_top
    # a box rests on its half-edge: the 4 cm cube 5 mm below the 5 cm one, the 6 cm one 5 mm above
    assert rest.tolist() == pytest.approx([0.025, 0.020, 0.025, 0.030], abs=3e-4)
    force = cube_normal_force(env)
    assert force[0].item() == pytest.approx(0.1 * G, rel=0.01)
    assert (force[2] - force[0]).item() == pytest.approx(0.4 * G, rel=0.01)  # 0.4 kg more weighs 3.92 N more


def test_inertia_and_solver_weights_follow_mass_and_size_as_mujoco_computes_them(dr_env):
    env = dr_env
    set_cube(env, [0.05, 0.04, 0.05, 0.06], [0.1, 0.3, 0.5, 0.05])
    body = mujoco.mj_name2id(env.mj_model, mujoco.mjtObj.mjOBJ_BODY, "cube")
    for w, (edge, mass) in enumerate([(0.05, 0.1), (0.04, 0.3), (0.05, 0.5), (0.06, 0.05)]):
        host = mujoco.MjModel.from_xml_path(env.cfg.asset.file.format(GRASP_GYM_ROOT_DIR=GRASP_GYM_ROOT_DIR))
        host.body_mass[body] = mass
        host.body_inertia[body] = mass * edge**2 / 6.0  # solid cube
        host.geom_size[env.cube_geom] = edge / 2.0
        mujoco.mj_setConst(host, mujoco.MjData(host))
        model = env.sim.model_field
        assert model("body_inertia")[w, body].tolist() == pytest.approx([mass * edge**2 / 6.0] * 3, rel=1e-5)
        assert model("body_invweight0")[w, body].tolist() == pytest.approx(host.body_invweight0[body], rel=1e-4)
        assert model("geom_rbound")[w, env.cube_geom].item() == pytest.approx(3**0.5 * edge / 2.0, rel=1e-6)
        assert model("body_subtreemass")[w, 0].item() == pytest.approx(host.body_subtreemass[0], rel=1e-5)


def test_the_grasp_definition_and_observation_use_each_worlds_cube(dr_env):
    env = dr_env
    set_cube(env, [0.04, 0.06, 0.04, 0.06], [0.1] * 4)
    env._compute_derived()
    assert env._observation_terms()["cube_size"][:, 0].tolist() == pytest.approx([0.04, 0.06, 0.04, 0.06])
    # fingers open to 4 cm and squeezing: closed on a 4 cm cube, not around a 6 cm one
    q = env.sim.qpos.clone()
    q[:, env.finger_qadr] = 0.02
    env.sim.set_state(q)
    env.sim.ctrl[:, env.finger_act] = 0.0
    env._compute_derived()
    assert env.geo.closed.tolist() == [True, False, True, False]
    assert env.target_opening(0.08, 0.02).max() <= 0.08  # open_width or the world's width, never another world's


def test_only_resetting_worlds_get_new_values_and_rest_heights(dr_env):
    env = dr_env
    env.reset()
    dr = env.domain_rand
    before = {k: v.clone() for k, v in dr.values.items()}
    mask = torch.tensor([True, False, True, False])
    env.reset_envs(mask)
    for entry in ("geom_friction", "body_mass", "box_size", "actuator_gain", "joint_damping"):
        changed = (dr.values[entry] != before[entry]).any(dim=1)
        assert changed.tolist() == mask.tolist(), entry
    low, high = env.cfg.domain_rand.box_size["cube_geom"]
    assert bool(((dr.values["box_size"] >= low) & (dr.values["box_size"] <= high)).all())
    # the reset cube stands on the table at its own half-edge
    z = env.sim.qpos[mask, env.cube_qadr + 2]
    assert z.tolist() == pytest.approx((env.table_top + dr.values["box_size"][mask, 0] / 2).tolist(), abs=1e-6)
    pad = env.left_pad
    friction = env.sim.model_field("geom_friction")[:, pad, 0]
    k = dr.ids["geom_friction"].index(pad)
    expected = env.mj_model.geom_friction[pad, 0] * dr.values["geom_friction"][:, k]
    assert friction.tolist() == pytest.approx(expected.tolist())


def test_the_action_delay_replays_commands_of_that_many_decisions_ago(dr_env):
    dr = dr_env.domain_rand
    dr.delay.copy_(torch.tensor([0, 1, 1, 0]))
    dr.history.zero_()
    a = [torch.full((NUM_ENVS, 7), float(i + 1)) for i in range(3)]
    out = [dr.delayed(x)[:, 0].tolist() for x in a]
    assert out == [[1, 0, 0, 1], [2, 1, 1, 2], [3, 2, 2, 3]]
    dr.resample(torch.tensor([False, True, False, False]))  # a new episode forgets the old commands
    assert dr.history[:, 1].abs().sum() == 0 and dr.history[:, 2].abs().sum() > 0


def test_the_randomized_state_survives_a_checkpoint(dr_env):
    env = dr_env
    env.reset()
    buffer = io.BytesIO()
    torch.save({"env_state": env.state_dict()}, buffer)
    saved = {k: v.clone() for k, v in env.domain_rand.values.items()}
    env.reset()  # new draws everywhere
    assert not torch.equal(env.domain_rand.values["body_mass"], saved["body_mass"])
    buffer.seek(0)
    env.load_state_dict(torch.load(buffer, weights_only=True)["env_state"])
    for k, v in saved.items():
        assert torch.equal(env.domain_rand.values[k], v), k
    assert env.sim.model_field("body_mass")[:, env.domain_rand.ids["body_mass"][0]].tolist() == pytest.approx(
        saved["body_mass"][:, 0].tolist()
    )


def test_the_paper_tasks_keep_one_shared_model():
    import grasp_gym.envs  # noqa: F401
    from grasp_gym.registry import task_registry

    for task in ("franka_grasp_snn", "franka_grasp_ann", "franka_grasp_snn_vanilla", "franka_grasp_ann_vanilla"):
        assert not task_registry.get_cfgs(task)[0].domain_rand.enabled, task


@pytest.mark.parametrize(
    "entry, value, message",
    [
        ("body_mass", {"cube": (0.5, 0.1)}, r"domain_rand\.body_mass\['cube'\]: low 0\.5 > high 0\.1"),
        ("body_mass", {"cube": (-0.1, 0.1)}, r"domain_rand\.body_mass\['cube'\] must be positive, got -0\.1"),
        ("geom_friction", {"no_such_geom": (0.5, 1.0)}, r"domain_rand\.geom_friction: the scene has no geom"),
        ("box_size", {"left_pad": (0.01, 0.02)}, r"domain_rand\.box_size: geom 'left_pad' shares its body"),
        ("action_delay", (2, 1), r"domain_rand\.action_delay: low 2 > high 1"),
    ],
)
def test_bad_ranges_are_one_line_errors_naming_the_field(dr_env, entry, value, message):
    cfg = copy.deepcopy(dr_env.cfg.domain_rand)
    setattr(cfg, entry, value)
    with pytest.raises(ValueError, match=message):
        DomainRandomizer(cfg, dr_env.sim, NUM_ENVS, 7, torch.device("cpu"))


def test_arm_gains_and_damping_scale_the_mjcf_values(dr_env):
    env = dr_env
    dr = env.domain_rand
    dr.values["actuator_gain"][:] = torch.tensor([0.8, 1.0, 1.2, 1.1]).unsqueeze(1)
    dr.values["joint_damping"][:] = torch.tensor([1.2, 0.8, 1.0, 0.9]).unsqueeze(1)
    dr.write()
    a1 = mujoco.mj_name2id(env.mj_model, mujoco.mjtObj.mjOBJ_ACTUATOR, "actuator1")
    j1 = mujoco.mj_name2id(env.mj_model, mujoco.mjtObj.mjOBJ_JOINT, "joint1")
    gain, bias = env.sim.model_field("actuator_gainprm"), env.sim.model_field("actuator_biasprm")
    # panda.xml: actuator1 kp = 2000, kv = 120 (a position actuator: gain kp, bias -kp q - kv qdot); joint1 damping 0.7
    assert gain[:, a1, 0].tolist() == pytest.approx([1600.0, 2000.0, 2400.0, 2200.0])
    assert bias[:, a1, 1].tolist() == pytest.approx([-1600.0, -2000.0, -2400.0, -2200.0])
    assert bias[:, a1, 2].tolist() == pytest.approx([-96.0, -120.0, -144.0, -132.0])
    damping = env.sim.model_field("dof_damping")[:, int(env.mj_model.jnt_dofadr[j1])]
    assert damping.tolist() == pytest.approx([0.84, 0.56, 0.7, 0.63])


def test_pushes_kick_the_cube_only_at_their_interval(dr_env):
    env = dr_env
    cfg = copy.deepcopy(env.cfg.domain_rand)
    cfg.push_body, cfg.push_interval, cfg.push_velocity = "cube", 5, 1.0
    dr = DomainRandomizer(cfg, env.sim, NUM_ENVS, 7, torch.device("cpu"))
    set_cube(env, [0.05] * 4, [0.1] * 4)
    settle_cube(env)
    v = env.sim.qvel[:, env.cube_vadr : env.cube_vadr + 6].clone()
    torch.manual_seed(0)
    dr.push(torch.tensor([5, 4, 10, 0]))  # decisions into the episode: worlds 0 and 2 are due, 3 just started
    kicked = env.sim.qvel[:, env.cube_vadr : env.cube_vadr + 6] - v
    assert kicked[[1, 3]].abs().max() == 0 and kicked[:, 2:].abs().max() == 0  # x, y only
    speed = torch.linalg.norm(kicked[:, :2], dim=1)
    assert bool((kicked[[0, 2], :2].abs() <= 1.0).all()) and speed[[0, 2]].min() > 0.3  # seed 0's kicks
    x0 = env.sim.qpos[:, env.cube_qadr : env.cube_qadr + 2].clone()
    env.sim.step()  # one decision (2 x 10 ms): the kicked cubes slide (friction takes < 0.25 m/s), the others stay
    moved = torch.linalg.norm(env.sim.qpos[:, env.cube_qadr : env.cube_qadr + 2] - x0, dim=1)
    assert moved[1].item() < 1e-5 and moved[3].item() < 1e-5 and moved[[0, 2]].min().item() > 1e-3


@pytest.mark.parametrize(
    "changes, message",
    [
        ({"push_interval": 5, "push_body": "hand"}, r"domain_rand\.push_body: body 'hand' is not on a free joint"),
        ({"push_interval": 5, "push_body": "moon"}, r"domain_rand\.push_body: the scene has no body 'moon'"),
        ({"push_interval": -1}, r"domain_rand\.push_interval must be a non-negative integer, got -1"),
    ],
)
def test_bad_push_settings_are_one_line_errors(dr_env, changes, message):
    cfg = copy.deepcopy(dr_env.cfg.domain_rand)
    for key, value in changes.items():
        setattr(cfg, key, value)
    with pytest.raises(ValueError, match=message):
        DomainRandomizer(cfg, dr_env.sim, NUM_ENVS, 7, torch.device("cpu"))


def test_a_delayed_world_drives_its_gripper_with_the_previous_command(dr_env):
    env = dr_env
    env.reset()
    dr = env.domain_rand
    dr.delay.copy_(torch.tensor([0, 1, 0, 1]))
    dr.history.zero_()
    close = torch.zeros(NUM_ENVS, 7)
    close[:, 6] = -1.0  # gripper command -1: finger target 0
    env.step(close)
    fingers = env.sim.ctrl[:, env.finger_act[0]]
    # ee control maps the gripper command g to 0.5 (g + 1) finger_max: now -1 -> 0; one decision late: 0 -> half
    assert fingers.tolist() == pytest.approx([0.0, 0.5 * env.finger_max, 0.0, 0.5 * env.finger_max])
    env.step(close)
    assert env.sim.ctrl[:, env.finger_act[0]].tolist() == pytest.approx([0.0] * 4)
