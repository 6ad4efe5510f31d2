"""Tests of grasp_gym.curriculum: stage schedule, blend, dead-zone rule, reset, resuming (CPU, hand values)."""

import pytest
import torch

from grasp_gym.curriculum import Curriculum
from grasp_gym.envs.franka.franka_grasp_config import FrankaGraspCfg

TERMS = ["prox_align", "grip_geom", "task", "pose", "pose_penalty"]
STAGE_I = {"prox_align": 1.0, "grip_geom": 0.2, "task": 0.1, "pose": 0.8}  # pose_penalty omitted -> 1.0
STAGE_II = {"prox_align": 0.5, "grip_geom": 1.0, "task": 1.0, "pose": 0.4, "pose_penalty": 2.0}


def make_cfg(enabled=True, blend=0, dz=False, hold=50, t1=2000):
    """A curriculum config section with hand-picked values (the grasp task's, which has a dead zone)."""
    cfg = FrankaGraspCfg().curriculum
    cfg.enabled = enabled
    cfg.stages = [{"until_step": t1, "weights": dict(STAGE_I)}, {"until_step": None, "weights": dict(STAGE_II)}]
    cfg.blend_steps = blend
    cfg.dead_zone.enabled = dz
    cfg.dead_zone.near, cfg.dead_zone.rise, cfg.dead_zone.margin = 0.05, 0.03, 0.01
    cfg.dead_zone.hold_steps = hold
    cfg.dead_zone.term_gains = {"prox_align": 1.5, "grip_geom": 1.5, "task": 0.5, "pose": 0.5}
    return cfg


def at_step(cur, t):
    """Take one step at env step t (no dead zone movement: d_mid far, not grasped)."""
    cur.step(torch.full((cur.num_envs,), 1.0), torch.zeros(cur.num_envs, dtype=torch.bool), t)
    return {k: v.tolist() for k, v in cur.weights.items()}


def run(cur, d_traj, grasp_traj=None, t0=0):
    """Feed a d_mid trajectory (list of per-step lists, one value per env) from env step t0 on; return in_dead_zone
    per step."""
    out = []
    for i, d in enumerate(d_traj):
        g = grasp_traj[i] if grasp_traj is not None else [False] * len(d)
        cur.step(torch.tensor(d), torch.tensor(g), t0 + i)
        out.append(cur.in_dead_zone.tolist())
    return out


def test_stage_switch_exactly_at_t1():
    cur = Curriculum(make_cfg(), TERMS, 2, "cpu")
    assert cur.stage == 0
    w = at_step(cur, 0)
    assert w["prox_align"] == [1.0, 1.0] and w["grip_geom"] == pytest.approx([0.2, 0.2])
    assert w["pose_penalty"] == [1.0, 1.0]  # missing from stage I -> 1.0
    w = at_step(cur, 1999)
    assert cur.stage == 0
    assert w["task"] == pytest.approx([0.1, 0.1]) and w["pose"] == pytest.approx([0.8, 0.8])
    w = at_step(cur, 2000)
    assert cur.stage == 1
    assert w == {k: pytest.approx([v, v]) for k, v in STAGE_II.items()}
    w = at_step(cur, 10**7)  # the last stage lasts forever
    assert cur.stage == 1 and w["pose_penalty"] == [2.0, 2.0]


def test_blend_starts_at_switch():
    cur = Curriculum(make_cfg(blend=4), TERMS, 1, "cpu")
    w = at_step(cur, 1999)
    assert w["prox_align"] == [1.0] and w["grip_geom"] == pytest.approx([0.2])
    w = at_step(cur, 2000)  # 1/4 of the way: 1.0 + 0.25 * (0.5 - 1.0), 0.2 + 0.25 * 0.8
    assert w["prox_align"] == pytest.approx([0.875]) and w["grip_geom"] == pytest.approx([0.4])
    assert w["pose_penalty"] == pytest.approx([1.25])
    w = at_step(cur, 2001)
    assert w["prox_align"] == pytest.approx([0.75]) and w["grip_geom"] == pytest.approx([0.6])
    w = at_step(cur, 2003)  # blend done at T1 + B - 1
    assert w["prox_align"] == pytest.approx([0.5]) and w["grip_geom"] == pytest.approx([1.0])
    w = at_step(cur, 2004)
    assert w["task"] == pytest.approx([1.0]) and w["pose"] == pytest.approx([0.4])


def test_overlapping_blends_stay_continuous():
    cfg = make_cfg(blend=4)
    cfg.stages = [
        {"until_step": 10, "weights": {"task": 0.0}},
        {"until_step": 12, "weights": {"task": 10.0}},
        {"until_step": None, "weights": {"task": 20.0}},
    ]
    cur = Curriculum(cfg, TERMS, 1, "cpu")
    expected = {9: 0.0, 10: 2.5, 11: 5.0, 12: 10.0, 13: 15.0, 14: 17.5, 15: 20.0, 16: 20.0}
    for t, value in expected.items():
        assert at_step(cur, t)["task"] == pytest.approx([value]), t


# approach 0.20 -> 0.02, hover, drift away without a grasp; the rise above min=0.02 first exceeds 0.03 at 0.052
APPROACH = [0.20, 0.15, 0.10, 0.05, 0.03, 0.02, 0.02, 0.021, 0.025, 0.03, 0.045, 0.049]
DRIFT = [0.052, 0.06, 0.07]
ENTER = len(APPROACH)


def test_dead_zone_enters_on_rise_and_leaves_under_min_plus_margin():
    cur = Curriculum(make_cfg(dz=True), TERMS, 1, "cpu")
    traj = APPROACH + DRIFT + [0.035, 0.029, 0.06]  # 0.035 > 0.02+0.01 stays; 0.029 < 0.03 leaves
    flags = [f[0] for f in run(cur, [[d] for d in traj])]
    # in at 0.052, stays through 0.035, out at 0.029; recovery re-arms, so 0.06 (rise 0.04) is a second entry
    assert flags == [False] * ENTER + [True, True, True, True, False, True]
    assert cur.entries.tolist() == [2]


def test_dead_zone_released_after_hold_steps_and_rearms_on_recovery():
    cur = Curriculum(make_cfg(dz=True, hold=3), TERMS, 1, "cpu")
    traj = APPROACH + [0.06, 0.07, 0.08, 0.09, 0.10, 0.025, 0.06]
    flags = [f[0] for f in run(cur, [[d] for d in traj])]
    # active exactly 3 steps; no restart while still drifting; recovery (0.025 < 0.03) re-arms; 0.06 enters again
    assert flags == [False] * ENTER + [True, True, True, False, False, False, True]
    assert cur.entries.tolist() == [2]


def test_weights_inside_dead_zone_are_stage_weight_times_gain():
    cur = Curriculum(make_cfg(dz=True), TERMS, 2, "cpu")
    run(cur, [[d, d] for d in APPROACH] + [[0.052, 0.02]])
    assert cur.in_dead_zone.tolist() == [True, False]
    w = {k: v.tolist() for k, v in cur.weights.items()}
    assert w["prox_align"] == pytest.approx([1.5, 1.0])
    assert w["grip_geom"] == pytest.approx([0.3, 0.2])
    assert w["task"] == pytest.approx([0.05, 0.1])
    assert w["pose"] == pytest.approx([0.4, 0.8])
    assert w["pose_penalty"] == pytest.approx([1.0, 1.0])  # in neither group


def test_successful_grasp_never_triggers_and_ends_dead_zone():
    cur = Curriculum(make_cfg(dz=True), TERMS, 2, "cpu")
    traj = APPROACH + DRIFT + [0.08]
    grasp = [[i == 6, False] for i in range(len(traj))]  # env 0 grasps once while hovering
    grasp[ENTER + 1][1] = True  # env 1 grasps inside its dead zone
    flags = run(cur, [[d, d] for d in traj], grasp)
    assert [f[0] for f in flags] == [False] * len(traj)
    assert [f[1] for f in flags] == [False] * ENTER + [True, False, False, False]


def test_not_near_enough_never_triggers():
    cur = Curriculum(make_cfg(dz=True), TERMS, 1, "cpu")
    flags = run(cur, [[d] for d in [0.20, 0.10, 0.06, 0.051, 0.10, 0.20]])  # min 0.051 never < near 0.05
    assert [f[0] for f in flags] == [False] * 6


def test_per_env_independence():
    cur = Curriculum(make_cfg(dz=True), TERMS, 2, "cpu")
    hover = [0.02] * len(DRIFT)
    flags = run(cur, [[d, d] for d in APPROACH] + [[a, b] for a, b in zip(DRIFT, hover)])
    assert [f for f in flags[ENTER:]] == [[True, False]] * len(DRIFT)
    assert cur.entries.tolist() == [1, 0]


def test_reset_clears_state_and_records_entries():
    cur = Curriculum(make_cfg(dz=True), TERMS, 2, "cpu")
    run(cur, [[d, d] for d in APPROACH + DRIFT[:1]])
    assert cur.in_dead_zone.tolist() == [True, True]
    cur.reset(torch.tensor([0]))
    assert cur.in_dead_zone.tolist() == [False, True]
    assert cur.entries.tolist() == [0, 1] and cur.d_min[0].item() == float("inf")
    assert cur.weights["prox_align"].tolist() == pytest.approx([1.0, 1.5])
    run(cur, [[0.06, 0.06]], t0=len(APPROACH) + 1)  # env 0: new episode, min 0.06 is not near -> no dead zone
    assert cur.in_dead_zone.tolist() == [False, True]
    log = cur.log()
    assert log["Curriculum/dead_zone_entries"].item() == pytest.approx(1.0)
    assert log["Curriculum/dead_zone_fraction"].item() == pytest.approx(0.5)
    assert log["Curriculum/weight_prox_align"].item() == pytest.approx(1.25)
    assert log["Curriculum/stage"] == 0.0 and log["Curriculum/t"] == float(ENTER + 1)
    assert cur.log()["Curriculum/dead_zone_entries"].item() == pytest.approx(1.0)  # none finished: last value
    cur.reset(torch.tensor([0, 1]))  # entries 0 (new episode) and 1
    assert cur.log()["Curriculum/dead_zone_entries"].item() == pytest.approx(0.5)


def test_reset_with_bool_mask_matches_indices():
    cur = Curriculum(make_cfg(dz=True), TERMS, 3, "cpu")
    run(cur, [[d, d, d] for d in APPROACH + DRIFT[:1]])
    cur.reset(torch.tensor([True, False, True]))
    assert cur.in_dead_zone.tolist() == [False, True, False] and cur.entries.tolist() == [0, 1, 0]
    run(cur, [[0.2, 0.2, 0.2]])
    cur.reset(torch.tensor([False, True, True]))  # adds entries 1 (env 1) and 0 (env 2, new episode)
    assert cur.log()["Curriculum/dead_zone_entries"].item() == pytest.approx(3.0 / 4.0)  # (1 + 1 + 1 + 0) / 4


def test_start_at_continues_in_the_stage_of_that_step():
    cur = Curriculum(make_cfg(t1=3, dz=True), TERMS, 2, "cpu")
    run(cur, [[0.04, 0.04], [0.1, 0.1]])  # both envs enter the dead zone
    assert cur.in_dead_zone.all() and cur.stage == 0
    cur.start_at(5)  # a resumed run at env step 5: stage II, the dead-zone state fresh
    assert cur.stage == 1 and not cur.in_dead_zone.any()
    assert cur.weights["task"].tolist() == [1.0, 1.0] and cur.log()["Curriculum/t"] == 5.0
    cur.step(torch.ones(2), torch.zeros(2, dtype=torch.bool), 5)
    assert cur.stage == 1


@pytest.mark.parametrize("cfg", [None, "disabled"])
def test_disabled_gives_constant_ones(cfg):
    cfg = make_cfg(enabled=False, dz=True) if cfg == "disabled" else None
    cur = Curriculum(cfg, TERMS, 2, "cpu")
    for t in [0, 1999, 2000, 5000]:
        w = at_step(cur, t)
        assert w == {k: [1.0, 1.0] for k in TERMS}
    run(cur, [[d, d] for d in APPROACH + DRIFT])
    assert cur.in_dead_zone.tolist() == [False, False]
    assert all(torch.equal(v, torch.ones(2)) for v in cur.weights.values())
    assert "Curriculum/dead_zone_fraction" not in cur.log()


def test_unknown_term_and_bad_stage_order_raise():
    cfg = make_cfg()
    cfg.stages = [{"until_step": None, "weights": {"typo": 2.0}}]
    with pytest.raises(ValueError, match="unknown reward term 'typo'"):
        Curriculum(cfg, TERMS, 1, "cpu")
    with pytest.raises(ValueError, match="unknown reward term 'typo'"):
        Curriculum(cfg, TERMS, 1, "cpu", switched_off=["goal"])
    cfg.stages = [{"until_step": 10, "weights": {}}, {"until_step": 5, "weights": {}}, {"until_step": None}]
    with pytest.raises(ValueError):
        Curriculum(cfg, TERMS, 1, "cpu")


def test_a_switched_off_term_may_be_named_and_is_skipped():
    """A term scaled to 0 (dropped from the reward) may stay in the stages and the dead zone; the others keep
    their weights."""
    cfg = make_cfg()
    cfg.stages = [
        {"until_step": 10, "weights": {TERMS[0]: 0.5, "goal": 0.3}},
        {"until_step": None, "weights": {TERMS[0]: 2.0, "goal": 1.0}},
    ]
    cfg.dead_zone.enabled = True
    cfg.dead_zone.term_gains = {"prox_align": 1.5, "grip_geom": 1.5, "task": 0.5, "goal": 0.5}
    cur = Curriculum(cfg, TERMS, 1, "cpu", switched_off=["goal"])
    assert at_step(cur, 0)[TERMS[0]] == [0.5] and at_step(cur, 20)[TERMS[0]] == [2.0]
    assert set(at_step(cur, 20)) == set(TERMS)
    gains = dict(zip(TERMS, cur.dz_gains.flatten().tolist()))
    assert gains == {"prox_align": 1.5, "grip_geom": 1.5, "task": 0.5, "pose": 1.0, "pose_penalty": 1.0}
