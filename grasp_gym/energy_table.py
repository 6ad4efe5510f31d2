"""Tables of energy results (the paper's columns or the synaptic-operation ones), as Markdown and as a JSON dict,
with the saving of the first SNN row against the first ANN row."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict

from grasp_gym.energy import EnergyResult, SopResult, energy_saving


def _saving_of(rows) -> float | None:
    snn = next((r for r in rows if _model(r) == "SNN"), None)
    ann = next((r for r in rows if _model(r) == "ANN"), None)
    return None if snn is None or ann is None else energy_saving(snn.total_mj, ann.total_mj)


def _model(row) -> str:
    return (row.inputs.model if isinstance(row, EnergyResult) else row.model).upper()


def energy_table_markdown(rows: Sequence[EnergyResult | SopResult]) -> str:
    """Markdown table of result rows (paper columns or SOP columns); saving = first SNN vs first ANN row."""
    rows = list(rows)
    if not rows:
        return ""
    if all(isinstance(r, EnergyResult) for r in rows):
        lines = [
            "| Model | r (r_in) | r_mem (r_out) | B | T | N0 | N1 | N2 | E_final (mJ) |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
        for r in rows:
            i = r.inputs
            name = f"{i.model} ({i.label})" if i.label else i.model
            lines.append(
                f"| {name} | {i.r1:g} | {i.r2:g} | {i.B} | {i.T} | {i.N0} | {i.N1} | {i.N2} | {r.total_mj:.2f} |"
            )
    elif all(isinstance(r, SopResult) for r in rows):
        lines = [
            "| Model | T_snn | MACs/decision | ACs/decision | leak updates | pJ/decision | E_total (mJ) |",
            "|---|---|---|---|---|---|---|",
        ]
        for r in rows:
            name = f"{r.model} ({r.label})" if r.label else r.model
            lines.append(
                f"| {name} | {r.T_snn} | {r.macs:.1f} | {r.acs:.1f} | {r.leak_updates:.0f} "
                f"| {r.per_decision_pj:.1f} | {r.total_mj:.2f} |"
            )
    else:
        raise ValueError("rows must be all EnergyResult or all SopResult")
    saving = _saving_of(rows)
    if saving is not None:
        lines.append(
            f"| **Energy saving** (first SNN vs first ANN row) | | | | | | | | **{100 * saving:.2f}%** |"
            if isinstance(rows[0], EnergyResult)
            else f"| **Energy saving** (first SNN vs first ANN row) | | | | | | **{100 * saving:.2f}%** |"
        )
    return "\n".join(lines)


def energy_table_dict(rows: Sequence[EnergyResult | SopResult]) -> dict:
    """JSON-serializable dict {"rows": [...], "saving": fraction or None} of the same rows."""
    rows = list(rows)
    return {"rows": [asdict(r) for r in rows], "saving": _saving_of(rows)}
