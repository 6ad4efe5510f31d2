"""Checks of our Panda + Franka Hand MJCF against published facts and physics (CPU MuJoCo, MuJoCo Warp on CPU)."""

import itertools
import os

import mujoco
import numpy as np
import pytest

from grasp_gym import GRASP_GYM_ROOT_DIR as ROOT

SCENE = os.path.join(ROOT, "resources", "robots", "franka", "grasp_scene.xml")

# Franka's modified (Craig) DH table: (a_{i-1} m, d_i m, alpha_{i-1} rad) for joint1..joint7, then the flange.
DH = [
    (0.0, 0.333, 0.0),
    (0.0, 0.0, -np.pi / 2),
    (0.0, 0.316, np.pi / 2),
    (0.0825, 0.0, np.pi / 2),
    (-0.0825, 0.384, -np.pi / 2),
    (0.0, 0.0, np.pi / 2),
    (0.088, 0.0, np.pi / 2),
]
D_FLANGE = 0.107
# Franka datasheet limits.
Q_LIMITS = np.array(
    [
        [-2.8973, 2.8973],
        [-1.7628, 1.7628],
        [-2.8973, 2.8973],
        [-3.0718, -0.0698],
        [-2.8973, 2.8973],
        [-0.0175, 3.7525],
        [-2.8973, 2.8973],
    ]
)
TAU_LIMITS = np.array([87, 87, 87, 87, 12, 12, 12], dtype=float)
DQ_LIMITS = np.array([2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61])
Q_HOME = np.array([0, -0.785, 0, -2.356, 0, 1.571, 0.785])
ARM_JOINTS = [f"joint{i}" for i in range(1, 8)]
GRIPPER_GEOMS = {"hand_geom", "left_finger_geom", "right_finger_geom", "left_pad", "right_pad"}


@pytest.fixture(scope="module")
def model():
    """The compiled grasp scene."""
    return mujoco.MjModel.from_xml_path(SCENE)


def _rot_x(a):
    """4x4 homogeneous rotation about x by a (rad)."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _rot_z(a):
    """4x4 homogeneous rotation about z by a (rad)."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _trans(x, y, z):
    """4x4 homogeneous translation (m)."""
    t = np.eye(4)
    t[:3, 3] = (x, y, z)
    return t


def dh_flange(q):
    """Flange pose (4x4, m) from the DH product T_i = RotX(alpha) TransX(a) RotZ(q_i) TransZ(d)."""
    t = np.eye(4)
    for (a, d, alpha), qi in zip(DH, q):
        t = t @ _rot_x(alpha) @ _trans(a, 0, 0) @ _rot_z(qi) @ _trans(0, 0, d)
    return t @ _trans(0, 0, D_FLANGE)


def _arm_qadr(m):
    """qpos addresses of joint1..joint7."""
    return np.array([m.jnt_qposadr[m.joint(n).id] for n in ARM_JOINTS])


def _rot_err(r_a, r_b):
    """Angle (rad) of the rotation between two 3x3 rotation matrices."""
    c = (np.trace(r_a.T @ r_b) - 1.0) / 2.0
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


def test_fk_matches_dh(model):
    """(a) flange_site pose equals the DH chain at 20 random configurations."""
    d = mujoco.MjData(model)
    rng = np.random.default_rng(0)
    adr = _arm_qadr(model)
    site = model.site("flange_site").id
    for _ in range(20):
        q = rng.uniform(Q_LIMITS[:, 0], Q_LIMITS[:, 1])
        d.qpos[adr] = q
        mujoco.mj_kinematics(model, d)
        t = dh_flange(q)
        assert np.linalg.norm(d.site_xpos[site] - t[:3, 3]) < 1e-3
        assert _rot_err(d.site_xmat[site].reshape(3, 3), t[:3, :3]) < 1e-3


def test_limits_match_datasheet(model):
    """(b) joint ranges, actuator ctrl/force ranges and velocity limits equal Franka's datasheet."""
    for i, name in enumerate(ARM_JOINTS):
        j = model.joint(name)
        assert j.limited[0] == 1
        np.testing.assert_allclose(j.range, Q_LIMITS[i], atol=1e-9)
        a = model.actuator(f"actuator{i + 1}")
        assert a.trnid[0] == j.id
        np.testing.assert_allclose(a.ctrlrange, Q_LIMITS[i], atol=1e-9)
        np.testing.assert_allclose(a.forcerange, [-TAU_LIMITS[i], TAU_LIMITS[i]], atol=1e-9)
        assert a.ctrllimited[0] == 1 and a.forcelimited[0] == 1
    for i in (1, 2):
        np.testing.assert_allclose(model.joint(f"finger_joint{i}").range, [0.0, 0.04], atol=1e-9)
        a = model.actuator(f"finger_actuator{i}")
        np.testing.assert_allclose(a.ctrlrange, [0.0, 0.04], atol=1e-9)
        np.testing.assert_allclose(a.forcerange, [-70.0, 70.0], atol=1e-9)
    np.testing.assert_allclose(model.numeric("joint_velocity_limits").data, DQ_LIMITS)


def test_home_holds_and_points_down(model):
    """(c) at home with ctrl = home, the arm stays within 0.01 rad for 2 s and grip_site's z points down."""
    d = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, d, model.key("home").id)
    adr = _arm_qadr(model)
    np.testing.assert_allclose(d.qpos[adr], Q_HOME)
    np.testing.assert_allclose(d.ctrl[:7], Q_HOME)
    worst = 0.0
    for _ in range(int(round(2.0 / model.opt.timestep))):
        mujoco.mj_step(model, d)
        worst = max(worst, np.abs(d.qpos[adr] - Q_HOME).max())
    assert worst < 0.01
    mujoco.mj_forward(model, d)
    z = d.site("grip_site").xmat.reshape(3, 3)[:, 2]
    assert z @ np.array([0, 0, -1.0]) > np.cos(1e-2)
    # TCP is 0.1034 m beyond the flange along the approach axis
    np.testing.assert_allclose(d.site("grip_site").xpos - d.site("flange_site").xpos, 0.1034 * z, atol=1e-6)


def _geom_name(m, g):
    """Geom name, or its body's name with the index when unnamed."""
    return m.geom(g).name or f"{m.body(m.geom_bodyid[g]).name}#{g}"


def _allowed_pair(a, b):
    """Whether a geom-name pair is one of the grasping pairs of the README."""
    pair = {a, b}
    if pair == {"cube_geom", "table"}:
        return True
    return len(pair & GRIPPER_GEOMS) == 1 and len(pair & {"cube_geom", "table"}) == 1


def test_only_grasp_contact_pairs(model):
    """(d) contype/conaffinity admit exactly gripper-{cube, table} and cube-table."""
    possible = set()
    for g1, g2 in itertools.combinations(range(model.ngeom), 2):
        if model.geom_bodyid[g1] == model.geom_bodyid[g2]:
            continue
        contype, affinity = model.geom_contype, model.geom_conaffinity
        if (contype[g1] & affinity[g2]) or (contype[g2] & affinity[g1]):
            possible.add(frozenset((_geom_name(model, g1), _geom_name(model, g2))))
    expected = {frozenset((g, o)) for g in GRIPPER_GEOMS for o in ("cube_geom", "table")}
    expected.add(frozenset(("cube_geom", "table")))
    assert possible == expected
    # every arm link is visual only
    for g in range(model.ngeom):
        body = model.body(model.geom_bodyid[g]).name
        if body.startswith("link") or model.geom(g).name in ("floor", "pedestal"):
            assert model.geom_contype[g] == 0 and model.geom_conaffinity[g] == 0, _geom_name(model, g)


def test_contacts_in_random_configs_are_grasp_pairs(model):
    """(d) contacts MuJoCo finds in random arm poses (many through the table) are only allowed pairs."""
    d = mujoco.MjData(model)
    rng = np.random.default_rng(1)
    adr = _arm_qadr(model)
    seen = set()
    for _ in range(300):
        mujoco.mj_resetDataKeyframe(model, d, model.key("home").id)
        d.qpos[adr] = rng.uniform(Q_LIMITS[:, 0], Q_LIMITS[:, 1])
        d.qpos[_cube_qadr(model) : _cube_qadr(model) + 3] = rng.uniform([0.3, -0.3, 0.0], [0.8, 0.3, 0.4])
        mujoco.mj_forward(model, d)
        for c in d.contact[: d.ncon]:
            names = (_geom_name(model, c.geom1), _geom_name(model, c.geom2))
            assert _allowed_pair(*names), names
            seen.add(frozenset(names))
    assert frozenset(("cube_geom", "table")) in seen
    assert any(p & GRIPPER_GEOMS and "table" in p for p in seen)


def _cube_qadr(m):
    """qpos address of the cube's free joint."""
    return m.jnt_qposadr[m.joint("cube_joint").id]


def test_mujoco_warp_matches_cpu(model):
    """(e) MuJoCo Warp (CPU device) loads the scene and its steps equal CPU MuJoCo's."""
    wp = pytest.importorskip("warp")
    mjw = pytest.importorskip("mujoco_warp")
    nstep, nworld = 10, 2
    ctrl = np.tile(model.key("home").ctrl, (nworld, 1))
    ctrl[1, :7] += [0.2, -0.1, 0.1, 0.1, -0.2, 0.1, 0.3]  # world 1 moves; world 0 holds
    ctrl[1, 7:] = 0.0
    with wp.ScopedDevice("cpu"):
        m = mjw.put_model(model)
        d = mjw.make_data(model, nworld=nworld)
        mjw.reset_data_keyframe(m, d, model.key("home").id)
        d.ctrl.assign(ctrl.astype(np.float32))
        for _ in range(nstep):
            mjw.step(m, d)
        qpos = d.qpos.numpy()
    assert np.isfinite(qpos).all()
    ref = mujoco.MjData(model)
    for w in range(nworld):
        mujoco.mj_resetDataKeyframe(model, ref, model.key("home").id)
        ref.ctrl[:] = ctrl[w]
        for _ in range(nstep):
            mujoco.mj_step(model, ref)
        np.testing.assert_allclose(qpos[w], ref.qpos, atol=1e-4)
    assert np.abs(qpos[1] - qpos[0]).max() > 1e-3  # the two worlds really differ


def _ik(m, d, pos, rot, q0, iters=200):
    """Damped least-squares IK of grip_site to (pos m, rot 3x3) over the arm joints; returns q (rad)."""
    adr = _arm_qadr(m)
    dof = np.array([m.jnt_dofadr[m.joint(n).id] for n in ARM_JOINTS])
    site = m.site("grip_site").id
    d.qpos[adr] = q0
    jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    for _ in range(iters):
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        r = d.site_xmat[site].reshape(3, 3)
        e_pos = pos - d.site_xpos[site]
        e_rot = 0.5 * (np.cross(r[:, 0], rot[:, 0]) + np.cross(r[:, 1], rot[:, 1]) + np.cross(r[:, 2], rot[:, 2]))
        err = np.concatenate([e_pos, e_rot])
        if np.linalg.norm(err) < 1e-6:
            break
        mujoco.mj_jacSite(m, d, jp, jr, site)
        j = np.vstack([jp[:, dof], jr[:, dof]])
        dq = j.T @ np.linalg.solve(j @ j.T + 1e-4 * np.eye(6), err)
        d.qpos[adr] = np.clip(d.qpos[adr] + dq, Q_LIMITS[:, 0], Q_LIMITS[:, 1])
    return d.qpos[adr].copy()


def test_scripted_pinch_lifts_cube(model):
    """(f) pads around the cube, fingers closed, arm raised 10 cm: the 0.1 kg cube rises with the hand."""
    d = mujoco.MjData(model)
    home = model.key("home").id
    mujoco.mj_resetDataKeyframe(model, d, home)
    mujoco.mj_forward(model, d)
    rot_down = d.site("grip_site").xmat.reshape(3, 3).copy()  # approach -z, fingers along world y
    cube = _cube_qadr(model)
    cube_c = d.qpos[cube : cube + 3].copy()
    q_grasp = _ik(model, mujoco.MjData(model), cube_c, rot_down, Q_HOME)
    q_lift = _ik(model, mujoco.MjData(model), cube_c + [0, 0, 0.10], rot_down, q_grasp)

    adr = _arm_qadr(model)
    d.qpos[adr] = q_grasp
    d.ctrl[:7] = q_grasp
    mujoco.mj_forward(model, d)
    assert np.linalg.norm(d.site("grip_site").xpos - cube_c) < 1e-3

    def run(seconds):
        for _ in range(int(round(seconds / model.opt.timestep))):
            mujoco.mj_step(model, d)

    run(0.2)
    d.ctrl[7:] = 0.0  # close both fingers
    run(0.5)
    pads = {model.geom("left_pad").id, model.geom("right_pad").id}
    cube_g = model.geom("cube_geom").id
    touching = {c.geom1 if c.geom2 == cube_g else c.geom2 for c in d.contact[: d.ncon] if cube_g in (c.geom1, c.geom2)}
    assert pads <= touching  # both pads press on the cube
    # ramp the arm targets over 1 s (a step target whips the hand about the pinch axis)
    for k in range(int(round(1.5 / model.opt.timestep))):
        d.ctrl[:7] = q_grasp + (q_lift - q_grasp) * min(k * model.opt.timestep / 1.0, 1.0)
        mujoco.mj_step(model, d)
    z_rise = d.qpos[cube + 2] - cube_c[2]
    assert z_rise > 0.09
    # still pinched at the TCP and not spun about the pinch axis
    assert np.linalg.norm(d.qpos[cube : cube + 3] - d.site("grip_site").xpos) < 0.01
    assert abs(d.qpos[cube + 3]) > np.cos(0.1 / 2)


def test_mujoco_warp_pinch_lifts_cube(model):
    """(f) the same pinch-and-lift on MuJoCo Warp (CPU device, 2 worlds): condim-4 pads hold the cube there too."""
    wp = pytest.importorskip("warp")
    mjw = pytest.importorskip("mujoco_warp")
    mjd = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, mjd, model.key("home").id)
    mujoco.mj_forward(model, mjd)
    rot_down = mjd.site("grip_site").xmat.reshape(3, 3).copy()
    cube = _cube_qadr(model)
    cube_c = mjd.qpos[cube : cube + 3].copy()
    q_grasp = _ik(model, mujoco.MjData(model), cube_c, rot_down, Q_HOME)
    q_lift = _ik(model, mujoco.MjData(model), cube_c + [0, 0, 0.10], rot_down, q_grasp)
    mjd.qpos[_arm_qadr(model)] = q_grasp
    mjd.ctrl[:7] = q_grasp
    dt = model.opt.timestep
    ctrl = np.tile(mjd.ctrl, (2, 1))
    with wp.ScopedDevice("cpu"):
        m = mjw.put_model(model)
        d = mjw.put_data(model, mjd, nworld=2)

        def run(seconds, arm_ramp=False):
            for k in range(int(round(seconds / dt))):
                if arm_ramp:
                    ctrl[:, :7] = q_grasp + (q_lift - q_grasp) * min(k * dt / 1.0, 1.0)
                d.ctrl.assign(ctrl.astype(np.float32))
                mjw.step(m, d)

        run(0.2)
        ctrl[:, 7:] = 0.0
        run(0.5)
        run(1.5, arm_ramp=True)
        qpos = d.qpos.numpy()
    assert np.isfinite(qpos).all()
    assert (qpos[:, cube + 2] - cube_c[2] > 0.09).all()
    assert (np.abs(qpos[:, cube + 3]) > np.cos(0.1 / 2)).all()
