"""The Markdown page of a benchmark results dict (scripts/benchmark.py's JSON)."""

from __future__ import annotations


def markdown_report(results: dict) -> str:
    """Markdown table of a benchmark results dict (scripts/benchmark.py's JSON)."""
    lines = [f"# grasp_gym benchmark — {results['card']} ({results['date']}, task {results['task']})", ""]
    if "argv" in results:
        lines += [f"`python scripts/benchmark.py {' '.join(results['argv'])}`", ""]
    head = [
        "num_envs",
        "physics steps/s",
        "env-steps/s",
        "env/ceiling",
        "SNN fwd ms (eager/compiled)",
        "ANN fwd ms",
        "PPO SNN env-steps/s",
        "PPO ANN env-steps/s",
    ]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    fmt = lambda v, f="{:,.0f}": "–" if v is None else f.format(v)  # noqa: E731
    for r in results["runs"]:
        snn = f"{fmt(r.get('snn_forward_ms_eager'), '{:.3f}')} / {fmt(r.get('snn_forward_ms_compiled'), '{:.3f}')}"
        lines.append(
            "| "
            + " | ".join(
                [
                    str(r["num_envs"]),
                    fmt(r.get("physics_steps_per_s")),
                    fmt(r.get("env_steps_per_s")),
                    fmt(r.get("env_vs_ceiling"), "{:.0%}"),
                    snn,
                    fmt(r.get("ann_forward_ms"), "{:.3f}"),
                    fmt(r.get("train_snn", {}).get("env_steps_per_s")),
                    fmt(r.get("train_ann", {}).get("env_steps_per_s")),
                ]
            )
            + " |"
        )
    lines.append("")
    for r in results["runs"]:
        for kind in ("train_snn", "train_ann"):
            t = r.get(kind)
            if t and "collection_s" in t:
                mem = f", peak torch memory {t['peak_torch_mem_gib']:.2f} GiB" if "peak_torch_mem_gib" in t else ""
                alg = f" ({t['algorithm'].rsplit(':', 1)[-1]})" if "algorithm" in t else ""
                lines.append(
                    f"- {r['num_envs']} envs, {kind[6:].upper()} PPO iteration{alg}: collection "
                    f"{t['collection_s']:.3f} s + update {t['update_s']:.3f} s "
                    f"({t['collection_share']:.0%} collection){mem}"
                )
        if "env_steps_per_s_eager" in r:
            how = " (sim.compile_env_step: compiled)" if r.get("step_compiled") else ""
            lines.append(
                f"- {r['num_envs']} envs, env.step{how} as {r['step_graph_launches']} graph launches "
                f"{r['env_step_ms']:.2f} ms, eagerly {r['env_step_ms_eager']:.2f} ms "
                f"({r['env_steps_per_s_eager']:,.0f} env-steps/s)"
            )
        if "compile_flipped" in r:
            c = r["compile_flipped"]
            ratio = f", {c['env_vs_ceiling']:.0%} of the ceiling" if "env_vs_ceiling" in c else ""
            flag = str(c["compile_env_step"]).lower()
            lines.append(
                f"- {r['num_envs']} envs, env.step with sim.compile_env_step={flag}: {c['env_step_ms']:.2f} "
                f"ms as {c['step_graph_launches']} graph launches ({c['env_steps_per_s']:,.0f} env-steps/s"
                f"{ratio}), eagerly {c['env_step_ms_eager']:.2f} ms; first 3 steps {c['first_steps_s']:.1f} s"
            )
        if "graph_agreement" in r:
            g = r["graph_agreement"]
            lines.append(
                f"- {r['num_envs']} envs, recorded vs eager step over {g['steps']} steps (same seed and "
                f"actions; recorded: {g['recorded']}): max |obs diff| first 10 steps "
                f"{g['eager_vs_graph_obs_max_diff_10']:.2e} "
                f"(eager vs eager {g['eager_vs_eager_obs_max_diff_10']:.2e}), "
                f"all steps {g['eager_vs_graph_obs_max_diff']:.2e} ({g['eager_vs_eager_obs_max_diff']:.2e}), "
                f"done mismatches {g['eager_vs_graph_done_mismatches']} "
                f"({g['eager_vs_eager_done_mismatches']})"
            )
        if "step_parts_ms" in r:
            parts = ", ".join(f"{k} {v:.3f}" for k, v in r["step_parts_ms"].items())
            lines.append(f"- {r['num_envs']} envs, ms of each part of env.step run alone: {parts}")
        if "update" in r:
            u = r["update"]
            gpu = f" ({u['update_gpu_ms']:.1f} ms of it GPU kernels)" if "update_gpu_ms" in u else ""
            lines.append(
                f"- {r['num_envs']} envs, SNN PPO update alone {u['update_ms']:.1f} ms{gpu}; with half as "
                f"many mini-batches {u['update_ms_half_mini_batches']:.1f} ms"
            )
            if "update_ms_graphed" in u:
                g = u["graphed_vs_eager"]
                lines.append(
                    f"- {r['num_envs']} envs, GraphedPPO update {u['update_ms_graphed']:.1f} ms (mini-batch "
                    f"step recorded: {g['recorded']}); recorded vs eager from one state: max |param diff| "
                    f"{g['max_param_diff']:.2e} "
                    f"(the update's own largest change {g['max_param_change']:.2e}), "
                    f"max relative loss diff {g['max_loss_rel_diff']:.2e}"
                )
        if "soak" in r:
            s = r["soak"]
            lines.append(
                f"- soak at {r['num_envs']} envs: {s['env_steps']:,} env steps in {s['seconds']:.1f} s — "
                f"non-finite worlds reset {s['nonfinite_worlds_reset']}, contact-overflow world-steps "
                f"{s['contact_overflow_world_steps']}, NaN observations {s['nan_observations']}"
            )
    return "\n".join(lines) + "\n"
