"""Activity rates of trained SNN and ANN policies on rollouts, turned into the energy tables of grasp_gym.energy."""

from __future__ import annotations

import os

import torch

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym import energy as E
from grasp_gym.energy_table import energy_table_dict, energy_table_markdown


def checkpoint_of(task: str, load_run, checkpoint: int) -> str:
    """Path of a task's trained checkpoint in the log root (load_run None = the latest run)."""
    import grasp_gym.envs  # noqa: F401  (registers the tasks)
    from grasp_gym.paths import log_root
    from grasp_gym.registry import task_registry
    from grasp_gym.rl.checkpoints import find_checkpoint

    root = os.path.join(log_root(), task_registry.get_cfgs(task)[1].runner.experiment_name)
    return find_checkpoint(root, -1 if load_run is None else load_run, checkpoint)


def _load_policy(
    task: str, load_run, checkpoint: int, num_envs: int | None, device: str, want_snn: bool, quantize: str | None = None
):
    """(env, actor, checkpoint path) of a task's trained run; clear errors for a missing or wrong checkpoint.

    num_envs None: the task's own (on the CPU its cpu_num_envs)."""
    from grasp_gym.config.device_defaults import fit_to_device
    from grasp_gym.config.play_variant import evaluation_settings
    from grasp_gym.modules.spiking import SpikingModel
    from grasp_gym.registry import task_registry

    path = checkpoint_of(task, load_run, checkpoint)
    env_cfg, train_cfg = task_registry.get_cfgs(task)
    fit_to_device(env_cfg, None, device)
    if num_envs is not None:
        env_cfg.env.num_envs = num_envs
    evaluation_settings(env_cfg)  # the step not compiled, a randomized task measured on its full ranges
    env = task_registry.make_env(task, env_cfg, device)
    runner = task_registry.make_runner(env, train_cfg, None, device)
    runner.load(path, map_location=device)  # a checkpoint trained on a GPU, measured on the CPU
    actor = runner.alg.get_policy()
    if quantize == "int8":
        from grasp_gym.modules.quantize import quantize_

        quantize_(actor, bits=8)
    if isinstance(actor, SpikingModel) != want_snn:
        kind = "a spiking (SNN)" if want_snn else "an ANN (MLPModel)"
        raise ValueError(f"{path} is not {kind} policy: its actor is {type(actor).__name__}")
    runner.alg.eval_mode()
    return env, actor, path


def rollout_rates(env, actor, steps: int) -> dict:
    """Rates of the actor's forward passes over `steps` deterministic decisions (paper's definitions)."""
    from grasp_gym.modules.activity import ActivityProbe

    with torch.inference_mode(), ActivityProbe(actor) as probe:
        obs = env.reset()
        for _ in range(steps):
            obs, _, _, _ = env.step(actor(obs))
    return probe.rates()


def energy_rows(
    snn_rates: dict,
    ann_rates: dict,
    sizes: tuple,
    t_snn: int,
    batch: int,
    decisions: int,
    alpha_m: float,
    alpha_a: float,
    lcc_input: bool = False,
):
    """Paper-convention rows and SOP-convention rows for measured rates. lcc_input: the SNN takes the LCC spike
    code (one input spike per decision drives N1 accumulates) instead of a current that W_in x computes once."""
    n0, n1, n2 = sizes
    common = dict(B=batch, T=decisions, N0=n0, N1=n1, N2=n2, alpha_m=alpha_m, alpha_a=alpha_a)
    paper = [
        E.snn_energy(E.EnergyInputs("SNN", snn_rates["r"], snn_rates["r_mem"], label="ours", **common)),
        E.ann_energy(E.EnergyInputs("ANN", ann_rates["r_in"], ann_rates["r_out"], label="ours", **common)),
    ]
    dims = dict(B=batch, T=decisions, alpha_m=alpha_m, alpha_a=alpha_a)
    sop = [
        E.sop_snn_energy(
            t_snn,
            sizes,
            (snn_rates["r_step"],),
            encoding="lcc" if lcc_input else "direct",
            lcc_binary_input=lcc_input,
            label=f"{'LCC spikes in' if lcc_input else 'direct'}, measured rate/step={snn_rates['r_step']:.3f}",
            **dims,
        ),
        E.sop_ann_energy(sizes, label="dense", **dims),
        E.sop_ann_energy(
            sizes,
            (ann_rates["r_in"], ann_rates["r_out"]),
            sparsity_aware=True,
            label="sparsity-aware, measured rates",
            **dims,
        ),
    ]
    return paper, sop


def _shown(path: str) -> str:
    """A checkpoint path as written in reports: relative to the repository when inside it, else
    <experiment>/<run>/<file> (a log root like /tmp/logs means nothing to a reader of the committed report)."""
    rel = os.path.relpath(path, GRASP_GYM_ROOT_DIR)
    if not rel.startswith(".."):
        return rel
    return "/".join(os.path.normpath(path).split(os.sep)[-3:])


def measure_trained_pair(args) -> tuple[dict, str]:
    """Roll out the SNN and ANN runs named by args; returns the tables as (dict, markdown)."""
    device = args.device or ("cuda:0" if torch.cuda.is_available() else "cpu")
    ann_task = args.ann_task or args.task.replace("_snn", "_ann")
    if ann_task == args.task:
        raise ValueError(f"cannot derive the ANN task from '{args.task}': pass --ann_task")
    quantize = getattr(args, "quantize", None)
    snn_env, snn, snn_path = _load_policy(
        args.task, args.load_run, args.checkpoint, args.num_envs, device, True, quantize
    )
    num_envs = snn_env.num_envs
    snn_rates = rollout_rates(snn_env, snn, args.steps)
    decisions = snn_env.max_episode_length
    sizes = (snn.obs_dim, snn.mlp.hidden_dim, snn_env.num_actions)
    del snn_env
    ann_env, ann, ann_path = _load_policy(ann_task, args.ann_load_run, -1, num_envs, device, False, quantize)
    ann_rates = rollout_rates(ann_env, ann, args.steps)
    paper, sop = energy_rows(
        snn_rates,
        ann_rates,
        sizes,
        snn.mlp.timesteps,
        args.batch,
        decisions,
        args.alpha_m,
        args.alpha_a,
        snn.mlp.use_lcc,
    )
    md = "\n".join(
        [
            f"Measured on {args.steps} decisions x {num_envs} envs ({device}); SNN `{_shown(snn_path)}`, "
            f"ANN `{_shown(ann_path)}`.",
            f"Rates: SNN r = {snn_rates['r']:.3f} (fired at least once per decision), r per SNN step = "
            f"{snn_rates['r_step']:.3f}, r_mem = {snn_rates['r_mem']:.3f}; ANN r_in = {ann_rates['r_in']:.3f}, "
            f"r_out = {ann_rates['r_out']:.3f}. B = {args.batch}, T = {decisions} decisions, "
            f"T_snn = {snn.mlp.timesteps}. Weights: {'int8 (both policies)' if quantize else 'float32'}; "
            f"alpha_m = {args.alpha_m:g} pJ, alpha_a = {args.alpha_a:g} pJ.",
            "",
            "### Paper convention",
            "",
            energy_table_markdown(paper),
            "",
            "### Synaptic-operation (SOP) convention",
            "",
            energy_table_markdown(sop),
            "",
        ]
    )
    out = {
        "snn_checkpoint": _shown(snn_path),
        "ann_checkpoint": _shown(ann_path),
        "device": device,
        "num_envs": num_envs,
        "steps": args.steps,
        "weights": quantize or "float32",
        "alpha_m_pj": args.alpha_m,
        "alpha_a_pj": args.alpha_a,
        "snn_rates": snn_rates,
        "ann_rates": ann_rates,
        "paper": energy_table_dict(paper),
        "sop": energy_table_dict(sop),
    }
    return out, md
