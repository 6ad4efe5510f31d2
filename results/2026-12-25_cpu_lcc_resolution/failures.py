"""Classify the failing episodes of a grasp policy (one episode per env, real simulator, env/policy as
grasp_gym/cli/play.py builds them): where the gripper is, how open, contacts, grasp streaks, cube motion.
play.py's flags; pass --set init_state.pre_grasp.share=0.0 for the task's own starts. Writes OUT/failures.json.
(A probe kept with its page, not a tool: the 2026-12-24 ANN seed-6 numbers came from the same code.)"""
import json, os, sys
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))  # play.py
import torch
from grasp_gym import cli
from play import PLAY_PARAMETERS
from grasp_gym.cli import checkpoint_to_load, configs_for
from grasp_gym.registry import task_registry
from grasp_gym.seeding import set_seed

args = cli.parse_args(PLAY_PARAMETERS, sys.argv[1:])
env_cfg, train_cfg = configs_for(args, play=True)
path = checkpoint_to_load(args, train_cfg)
set_seed(train_cfg.seed)
env = task_registry.make_env(args.task, env_cfg, args.sim_device, True)
train_cfg.runner.resume = False
runner = task_registry.make_runner(env, train_cfg, None, args.rl_device, task=args.task)
runner.load(path, map_location=str(args.rl_device))
policy = runner.get_inference_policy(device=env.device)
n, T = env.num_envs, int(env.max_episode_length) - 1
F = ["d_mid", "d_align", "height", "opening", "left", "right", "grasped", "closed", "cube_moved", "streak", "eps_xy", "nu_z", "agrip", "rise", "grip_to_start"]
rec = {k: torch.full((T, n), float("nan")) for k in F}
with torch.inference_mode():
    obs = env.reset()
    cube0 = env.geo.cube_pos.clone()
    alive = torch.ones(n, dtype=torch.bool)
    ended_at = torch.full((n,), T)
    success = torch.zeros(n, dtype=torch.bool)
    for t in range(T):
        a = policy(obs)
        obs, _, dones, extras = env.step(a)
        d = dones.bool().cpu()
        newly = alive & d
        ended_at[newly] = t
        alive &= ~d
        success |= env.grasp_success.cpu() & alive
        g = env.geo
        vals = {"d_mid": g.d_mid, "d_align": g.d_align, "height": g.z_mid - g.z_cube, "opening": g.opening,
                "left": g.left_contact.float(), "right": g.right_contact.float(), "grasped": g.grasped.float(),
                "closed": g.closed.float(), "cube_moved": torch.linalg.norm(g.cube_pos - cube0, dim=-1),
                "streak": env.grasp_streak.float(), "eps_xy": g.eps_xy, "nu_z": g.nu_z, "agrip": a[:, 6].clamp(-1, 1),
                "rise": g.cube_pos[:, 2] - env.world_cube_rest_z(), "grip_to_start": torch.linalg.norm(g.grip_pos[:, :2] - cube0[:, :2], dim=-1)}
        for k, v in vals.items():
            v = v.float().cpu().clone(); v[~alive] = float("nan"); rec[k][t] = v
# success flag of finished episodes: time_to_grasp >= 0 while alive is what grasp_success records; recompute from streaks
max_streak = torch.nan_to_num(rec["streak"], nan=0).max(0).values
succ = max_streak >= env.cfg.success.hold_steps
width = float(2 * env.cube_half)
fail = ~succ
def last(k, w=100):
    x = rec[k][-w:]
    return torch.nanmean(x, 0)
rows = []
classes = {}
for i in torch.nonzero(fail).flatten().tolist():
    ever_both = bool((torch.nan_to_num(rec["left"][:, i]) * torch.nan_to_num(rec["right"][:, i])).max() > 0)
    ever_any = bool(torch.nan_to_num(torch.maximum(rec["left"][:, i], rec["right"][:, i])).max() > 0)
    ever_grasped = bool(torch.nan_to_num(rec["grasped"][:, i]).max() > 0)
    s = {k: float(last(k)[i]) for k in ["d_mid", "d_align", "height", "opening", "cube_moved", "eps_xy", "nu_z", "agrip", "grip_to_start"]}
    s.update(env=i, terminated=bool(ended_at[i] < T), ended_at=int(ended_at[i]), max_streak=int(max_streak[i]),
             ever_any_contact=ever_any, ever_both_contact=ever_both, ever_grasped=ever_grasped,
             min_d_mid=float(torch.nan_to_num(rec["d_mid"][:, i], nan=9).min()),
             last_contact=float(torch.nanmean(torch.maximum(rec["left"][-100:, i], rec["right"][-100:, i]))))
    if s["terminated"]:
        c = "cube knocked off the table (episode terminated)"
    elif ever_grasped:
        c = "grasped briefly, streak < hold_steps"
    elif s["d_align"] > 0.02:
        c = "beside the cube (d_align > 2 cm)" + (", fingers closed" if s["opening"] < width - 0.008 else ", fingers open")
    elif s["height"] > 0.015:
        c = "hovering above (pads > 1.5 cm over cube centre)" + (", closed" if s["opening"] < width - 0.008 else ", open")
    elif s["opening"] < width - 0.008:
        c = "closed early / without the cube between pads"
    else:
        c = "at the cube, open, no grasp"
    s["class"] = c
    classes[c] = classes.get(c, 0) + 1
    rows.append(s)
print(f"episodes {n}, grasp successes {int(succ.sum())} ({100*float(succ.float().mean()):.1f} %), failures {int(fail.sum())}")
print("failure classes:", json.dumps(classes, indent=1))
print("| env | class | d_align | height | opening | d_mid | min d_mid | cube moved | last contact | eps_xy | a_grip | max streak | grip-to-cube-start xy |")
for s in rows:
    print(f"| {s['env']} | {s['class']} | {s['d_align']:.3f} | {s['height']:+.3f} | {s['opening']:.3f} | {s['d_mid']:.3f} | {s['min_d_mid']:.3f} | {s['cube_moved']:.3f} | {s['last_contact']:.2f} | {s['eps_xy']:.2f} | {s['agrip']:+.2f} | {s['max_streak']} | {s['grip_to_start']:.3f} |")
ok = succ & (ended_at == T)
print("successful episodes, last 100 decisions: d_align %.3f height %+.3f opening %.3f rise %.3f" % tuple(float(torch.nanmean(last(k)[ok])) for k in ["d_align", "height", "opening", "rise"]))
import statistics
bes=[s for s in rows if s["class"].startswith("beside")]
if bes: print("beside: median d_align %.3f, cube moved %.3f, grip to cube start %.3f, min d_mid %.3f, height %+.3f, opening %.3f" % tuple(statistics.median(s[k] for s in bes) for k in ["d_align","cube_moved","grip_to_start","min_d_mid","height","opening"]))
json.dump({"episodes": n, "successes": int(succ.sum()), "classes": classes, "failures": rows}, open(os.path.join(args.out, "failures.json"), "w"), indent=1)
