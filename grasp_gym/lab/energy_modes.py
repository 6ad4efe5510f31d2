"""The body of scripts/energy.py: its modes, each a function run_<mode>(args) -> dict registered in MODES (paper:
the paper's table from its own inputs and the SOP convention; task: the rates measured on trained SNN and ANN
policies), and the checks of its flags."""

from __future__ import annotations

import json
import os

from grasp_gym import energy as E
from grasp_gym.energy_table import energy_table_dict, energy_table_markdown


def run_paper(args) -> dict:
    """Print the paper's table (its convention) and the same inputs under the SOP convention."""
    snn_in, ann_in = E.paper_inputs(args.alpha_m, args.alpha_a)
    paper_rows = [E.snn_energy(snn_in), E.ann_energy(ann_in)]
    print("## Paper convention (Eq. snn_energy / ann_energy), paper's inputs\n")
    print(energy_table_markdown(paper_rows))
    s, a = paper_rows
    print(
        f"\nE_SNN = {s.total_mj:.2f} mJ, E_ANN = {a.total_mj:.2f} mJ, "
        f"saving = {100 * E.energy_saving(s.total_mj, a.total_mj):.2f} %"
    )

    # SOP: the paper's r is "fired at least once in the sample"; the SOP needs a per-step rate, which lies
    # between r / T_snn (every firing neuron fires exactly once) and r (it fires at every step)
    t, sizes = args.t_snn, (snn_in.N0, snn_in.N1, snn_in.N2)
    dims = dict(B=snn_in.B, T=snn_in.T, alpha_m=args.alpha_m, alpha_a=args.alpha_a)
    r = snn_in.r1
    sop_rows = [
        E.sop_snn_energy(t, sizes, (r,), encoding="direct", label=f"direct, rate/step={r:g}", **dims),
        E.sop_ann_energy(sizes, label="dense", **dims),
        E.sop_ann_energy(
            sizes,
            (ann_in.r1, ann_in.r2),
            sparsity_aware=True,
            label=f"sparsity-aware r_in={ann_in.r1:g}, r_out={ann_in.r2:g}",
            **dims,
        ),
        E.sop_snn_energy(t, sizes, (r / t,), encoding="direct", label=f"direct, rate/step={r:g}/T_snn", **dims),
        E.sop_snn_energy(t, sizes, (r,), encoding="direct", leak=True, label=f"direct, rate/step={r:g}, leak", **dims),
        E.sop_snn_energy(t, sizes, (r,), encoding="lcc", label=f"LCC as real input, rate/step={r:g}", **dims),
        E.sop_snn_energy(
            t,
            sizes,
            (r,),
            encoding="lcc",
            lcc_binary_input=True,
            label=f"LCC as binary spikes, rate/step={r:g}",
            **dims,
        ),
    ]
    print(f"\n## SOP convention, same inputs, T_snn = {t} (ASSUMED: the paper does not state T_snn)\n")
    print(energy_table_markdown(sop_rows))
    print("\nSaving of each SNN row (SOP) vs the dense / sparsity-aware ANN:")
    for row in sop_rows:
        if row.model == "SNN":
            dense, sparse = (100 * E.energy_saving(row.total_mj, ann.total_mj) for ann in sop_rows[1:3])
            print(f"  {row.label}: {dense:.1f} % / {sparse:.1f} %")
    return {"paper": energy_table_dict(paper_rows), "sop": {"T_snn_assumed": t, **energy_table_dict(sop_rows)}}


def run_task(args) -> dict:
    """Measure r, r_mem (SNN) and r_in, r_out (ANN) on rollouts of trained policies; print both tables and write
    them as energy.md and energy.json (energy_int8.* with --quantize int8) beside the SNN checkpoint (or into
    --out)."""
    from grasp_gym.lab.energy_measure import checkpoint_of, measure_trained_pair
    from grasp_gym.paths import outputs_beside, refuse_existing

    folder = outputs_beside(checkpoint_of(args.task, args.load_run, args.checkpoint), args.out)
    stem = "energy_int8" if args.quantize else "energy"
    paths = [os.path.join(folder, stem + ext) for ext in (".md", ".json")]
    refuse_existing(paths, args.force)  # before the roll-outs
    out, md = measure_trained_pair(args)
    print(md)
    os.makedirs(folder, exist_ok=True)
    with open(paths[0], "w") as f:
        f.write(md)
    with open(paths[1], "w") as f:
        json.dump(out, f, indent=2)
    print(f"wrote {paths[0]} and {paths[1]}")
    return out


MODES = {"paper": run_paper, "task": run_task}


def run_energy(parser, args) -> int:
    """Complete and check args (parser.error: one line, exit 2), run the selected mode, optionally dump its tables
    as JSON; returns the exit code."""
    mode = next((m for m in MODES if getattr(args, m, None)), None)
    if mode is None:
        parser.error("give a mode: --paper, or --task NAME to measure a trained policy")
    if args.quantize and not args.task:
        parser.error("--quantize needs --task: the paper's inputs have no weights to quantize")
    int8 = args.quantize == "int8"
    if args.alpha_m is None:
        args.alpha_m = E.ALPHA_M_INT8_PJ if int8 else E.ALPHA_M_PJ
    if args.alpha_a is None:
        args.alpha_a = E.ALPHA_A_INT8_PJ if int8 else E.ALPHA_A_PJ
    if args.t_snn < 1:
        parser.error(f"--t_snn must be >= 1, got {args.t_snn}")
    for name in ("num_envs", "steps", "batch"):
        if getattr(args, name) is not None and getattr(args, name) < 1:
            parser.error(f"--{name} must be >= 1, got {getattr(args, name)}")
    try:
        if args.json:
            from grasp_gym.paths import refuse_existing

            refuse_existing([args.json], args.force)
        out = MODES[mode](args)
    except (ValueError, FileNotFoundError, FileExistsError) as exc:  # bad options, missing or wrong checkpoints
        parser.error(str(exc))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=2)
    return 0
