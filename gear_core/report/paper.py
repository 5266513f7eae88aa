"""The reference paper's numbers and the side-by-side comparison with ours.

Reference: "Dynamic Modeling, Optimization and Experiment for a High-Speed Spur Gear Set"
(MDPI, 2022, CC BY 4.0), the paper case of ``experiments/paper_2022``. Its numbers are a
reference to compare against, never a target: nothing here feeds back into a computation.

:data:`PAPER` is the ONE table of the paper's numbers, each with its source (table, figure or
section). :func:`paper_comparison` puts our values beside them:

    difference = ours - paper,    difference_percent = 100 (ours - paper) / paper

and improvements are computed from our own numbers the way the paper does,
improvement = 100 (1 - value_optimum / value_original).

Where the paper's "optimum design" is compared, two of our designs stand beside it: our
``paper_optimum`` (the paper's Table 4 design analysed by our models) and ``optimum`` (the
result of our own optimiser), each when present.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

__all__ = ["PAPER", "paper_table", "paper_value", "paper_comparison", "COMPARISON_COLUMNS", "OPTIMUM_DESIGNS",
           "design_table"]

CONDITIONS = ("ideal", "horizontal", "vertical")
#: our designs compared with the paper's "optimum design", in this order
OPTIMUM_DESIGNS = ("paper_optimum", "optimum")

#: the end of the quantity of a PPLTE row read from the elastic part of the LTE (LTE - STE)
ELASTIC_PART = " (elastic part)"

COMPARISON_COLUMNS = ["key", "quantity", "design", "condition", "ours", "paper", "difference",
                      "difference_percent", "unit", "source", "note"]


def _rows():
    rows = []

    def add(key, quantity, design, condition, value, unit, source, note=""):
        rows.append(dict(key=key, quantity=quantity, design=design, condition=condition,
                         paper=float(value), unit=unit, source=source, note=note))

    for c, v in zip(CONDITIONS, (0.721, 0.721, 0.720)):
        add("pplte_original", "PPLTE", "original", c, v, "um", "Table 3")
    for member in ("pinion", "gear"):
        add(f"tip_relief_amount_{member}", f"tip relief amount Ca, {member}", "optimum", "-", 6.0,
            "um", "Table 4")
        add(f"tip_relief_length_{member}", f"tip relief length La, {member}", "optimum", "-", 0.83,
            "mm", "Table 4")
    add("crowning_gear", "longitudinal crowning, gear", "optimum", "-", 6.0, "um", "Table 4")
    for c, v in zip(CONDITIONS, (0.191, 0.197, 0.192)):
        add("pplte_optimum", "PPLTE", "optimum", c, v, "um", "Table 5")
    for c, v in zip(CONDITIONS, (73.5, 72.7, 73.3)):
        add("pplte_improvement", "PPLTE improvement", "optimum", c, v, "%", "Table 5")
    for c, v, src in zip(CONDITIONS, (1029.0, 1076.0, 986.1),
                         ("section 3.3, Figure 7", "section 3.3, Figure 8", "section 3.3, Figure 9")):
        add("max_contact_pressure_optimum", "max contact pressure", "optimum", c, v, "MPa", src)
    for c, v in zip(CONDITIONS, (77.38, 99.54, 96.32)):
        add("peak_rms_original", "peak RMS acceleration (simulation)", "original", c, v, "m/s^2", "Table 6")
    for c, v in zip(CONDITIONS, (36.30, 40.49, 39.63)):
        add("peak_rms_optimum", "peak RMS acceleration (simulation)", "optimum", c, v, "m/s^2", "Table 6")
    for c, v in zip(CONDITIONS, (53.1, 59.3, 58.9)):
        add("peak_rms_improvement", "peak RMS improvement (simulation)", "optimum", c, v, "%", "Table 6")
    for c in CONDITIONS:
        add("natural_frequency_original", "natural frequency", "original", c, 7500.0, "Hz",
            "section 4, Figure 12", "paper: 'approximately', one value for all conditions")
    for c in CONDITIONS:
        add("natural_frequency_optimum", "natural frequency", "optimum", c, 8167.0, "Hz",
            "section 4, Figure 12", "paper: 'approximately', one value for all conditions")
    add("rig_peak_rms_original", "peak RMS acceleration (test)", "original", "rig", 29.35, "m/s^2",
        "section 5.2, Figure 15", "paper gives no unit for the test RMS")
    add("rig_peak_rms_optimum", "peak RMS acceleration (test)", "optimum", "rig", 10.53, "m/s^2",
        "section 5.2, Figure 15", "paper gives no unit for the test RMS")
    add("rig_peak_reduction", "peak RMS reduction (test)", "optimum", "rig", 64.1, "%",
        "section 5.2, Figure 15")
    add("rig_peak_mesh_frequency_original", "mesh frequency at the test peak", "original", "rig",
        9300.0, "Hz", "section 5.2, Figure 15")
    add("rig_peak_mesh_frequency_optimum", "mesh frequency at the test peak", "optimum", "rig",
        9100.0, "Hz", "section 5.2, Figure 15")
    return rows


#: The paper's numbers, one row each: key, quantity, design (the paper's: original / optimum),
#: condition (ideal / horizontal / vertical, '-' for design data, 'rig' for the test), paper
#: value, unit, source (table / figure / section of the paper), note.
PAPER: tuple[dict, ...] = tuple(_rows())


def paper_value(key: str, condition: str) -> float:
    """One number of the paper (:data:`PAPER`) by key and condition ('-' design data, 'rig' the
    test); KeyError when the paper gives none."""
    for row in PAPER:
        if row["key"] == key and row["condition"] == condition:
            return row["paper"]
    raise KeyError(f"the paper gives no {key!r} for condition {condition!r}")


def paper_table() -> pd.DataFrame:
    """:data:`PAPER` as a DataFrame."""
    return pd.DataFrame(list(PAPER))


# --------------------------------------------------------------------------- our values


def _value(df: pd.DataFrame | None, design: str, condition: str | None, column: str) -> float:
    if df is None or len(df) == 0 or column not in df.columns:
        return math.nan
    sel = df["design"] == design
    if condition is not None and "condition" in df.columns:
        sel &= df["condition"] == condition
    vals = df.loc[sel, column]
    return float(vals.iloc[0]) if len(vals) else math.nan


def _improvement(opt: float, orig: float) -> float:
    if not (np.isfinite(opt) and np.isfinite(orig)) or orig == 0:
        return math.nan
    return 100.0 * (1.0 - opt / orig)


def design_table(experiment=None, optimum_design: pd.DataFrame | None = None) -> pd.DataFrame:
    """One row per (design, member) with tip relief kind / amount / length and crowning: the
    experiment's designs, plus the optimiser's ``optimum`` from the ``optimum_design`` table."""
    from gear_core.optimize import optimum_table

    frames = []
    if experiment is not None:
        frames += [optimum_table(d, name) for name, d in experiment.designs.items()]
    if optimum_design is not None and len(optimum_design):
        have = {n for f in frames for n in f["design"]}
        frames.append(optimum_design[~optimum_design["design"].isin(have)])
    if not frames:
        return pd.DataFrame(columns=["design", "member", "tip_relief_kind", "tip_relief_amount_um",
                                     "tip_relief_length_mm", "crowning_um"])
    return pd.concat(frames, ignore_index=True)


def _member_value(designs, design, member, column) -> float:
    if designs is None or len(designs) == 0:
        return math.nan
    sel = designs[(designs["design"] == design) & (designs["member"] == member)]
    return float(sel[column].iloc[0]) if len(sel) else math.nan


def _rig_peaks(rig_rms: pd.DataFrame | None, pinion_teeth: int | None = None,
               base_design: str | None = None) -> pd.DataFrame | None:
    """Peaks of the combined channel per design, with the mesh frequency at the peak (from the
    table's ``mesh_frequency_hz``, else z1 n / 60); reductions against ``base_design``."""
    if rig_rms is None or len(rig_rms) == 0:
        return None
    from gear_core.rig import design_peaks

    pk = design_peaks(rig_rms, base_design)
    pk = pk[pk["channel"] == "combined"].copy()
    if "mesh_frequency_hz" in rig_rms.columns:
        fm = rig_rms.groupby(["design", "speed_rpm"])["mesh_frequency_hz"].first()
        pk["peak_mesh_frequency_hz"] = [float(fm.get((d, s), math.nan))
                                        for d, s in zip(pk["design"], pk["peak_speed_rpm"])]
    elif pinion_teeth:
        pk["peak_mesh_frequency_hz"] = pk["peak_speed_rpm"] * pinion_teeth / 60.0
    return pk


#: the paper's gear set (Table 1): the side-by-side is made for it only
PAPER_PAIR = {"teeth": (20, 58), "module_mm": 1.0, "pressure_angle_deg": 20.0}


def is_paper_pair(exp) -> bool:
    """True when the experiment's gear set is the paper's (teeth, module, pressure angle)."""
    return ((exp.pinion.teeth, exp.gear.teeth) == PAPER_PAIR["teeth"]
            and abs(exp.rack.module_mm - PAPER_PAIR["module_mm"]) < 1e-9
            and abs(exp.rack.pressure_angle_deg - PAPER_PAIR["pressure_angle_deg"]) < 1e-9)


# --------------------------------------------------------------------------- the rules


@dataclass(frozen=True)
class Rule:
    """Where our value of one paper key comes from.

    designs : "original" (our original) or "optimum" (each of :data:`OPTIMUM_DESIGNS`).
    frame : the table: ltca, dynamics, rig, or pinion / gear (the design table, that member).
    column : the column of that table.
    improvement : report 100 (1 - value / value of original) instead of the value.
    elastic : also a row for the elastic part of the LTE (``pplte_elastic_um``).
    note : the note of every row.
    """

    designs: str
    frame: str
    column: str
    improvement: bool = False
    elastic: bool = False
    note: str = ""


_RULES = {
    "pplte_original": Rule("original", "ltca", "pplte_um", elastic=True),
    "tip_relief_amount": Rule("optimum", "member", "tip_relief_amount_um"),
    "tip_relief_length": Rule("optimum", "member", "tip_relief_length_mm"),
    "crowning": Rule("optimum", "member", "crowning_um"),
    "pplte_optimum": Rule("optimum", "ltca", "pplte_um", elastic=True),
    "pplte_improvement": Rule("optimum", "ltca", "pplte_um", improvement=True, elastic=True),
    "max_contact_pressure_optimum": Rule("optimum", "ltca", "max_contact_pressure_mpa",
                                         note="flank contact (corner contact excluded)"),
    "peak_rms_original": Rule("original", "dynamics", "peak_rms_acceleration_mps2"),
    "peak_rms_optimum": Rule("optimum", "dynamics", "peak_rms_acceleration_mps2"),
    "peak_rms_improvement": Rule("optimum", "dynamics", "peak_rms_acceleration_mps2", improvement=True),
    "natural_frequency_original": Rule("original", "dynamics", "natural_frequency_hz"),
    "natural_frequency_optimum": Rule("optimum", "dynamics", "natural_frequency_hz"),
    "rig_peak_rms_original": Rule("original", "rig", "peak_rms_mps2"),
    "rig_peak_rms_optimum": Rule("optimum", "rig", "peak_rms_mps2"),
    "rig_peak_reduction": Rule("optimum", "rig", "peak_rms_mps2", improvement=True),
    "rig_peak_mesh_frequency_original": Rule("original", "rig", "peak_mesh_frequency_hz"),
    "rig_peak_mesh_frequency_optimum": Rule("optimum", "rig", "peak_mesh_frequency_hz"),
}


def _rule(key: str) -> tuple[Rule, str | None]:
    """The rule of a paper key, and the member for the design-table keys (``..._pinion``)."""
    if key in _RULES:
        return _RULES[key], None
    stem, member = key.rsplit("_", 1)
    return _RULES[stem], member


def _notes(rule: Rule, design: str, elastic: bool, synthetic_rig: bool, base_design: str) -> str:
    parts = [rule.note]
    if rule.frame == "member":
        parts.append("the paper's design, taken as input" if design == "paper_optimum" else "our optimiser")
    reading = ("elastic part" if rule.improvement else "elastic part LTE - STE") if elastic else "total LTE"
    if rule.improvement:
        parts.append(f"100 (1 - {design} / {base_design})" + (f", {reading}" if rule.elastic else ""))
    elif rule.elastic:
        parts.append(reading)
    if rule.frame == "rig" and synthetic_rig:
        parts.append("virtual rig (synthetic recordings)")
    return "; ".join(p for p in parts if p)


def paper_comparison(*, ltca: pd.DataFrame | None = None, designs: pd.DataFrame | None = None,
                     dynamic_summary: pd.DataFrame | None = None, rig_rms: pd.DataFrame | None = None,
                     pinion_teeth: int | None = None, base_design: str = "original") -> pd.DataFrame:
    """Our numbers beside the paper's (:data:`PAPER`), one row per (paper number, our design),
    each found by the rule of its key (:data:`_RULES`). ``base_design``: our design that stands
    for the paper's original design (the experiment's base design, ``Experiment.base_design_name``).

    Inputs (each optional; a missing one gives NaN in ``ours`` and the note "not computed"):

    - ``ltca``: the LTCA summary (design, condition, pplte_um, pplte_elastic_um,
      max_contact_pressure_mpa ...). PPLTE rows are given for the total LTE (our default) and,
      as extra rows, for its elastic part LTE - STE (the paper leaves the reading open).
    - ``designs``: :func:`design_table` (Table 4).
    - ``dynamic_summary``: natural_frequency_hz, peak_rms_acceleration_mps2 per design/condition.
    - ``rig_rms``: the test-rig RMS table; peaks by :func:`gear_core.rig.design_peaks`
      (channel 'combined'), mesh frequency at the peak from its ``mesh_frequency_hz`` column or
      z1 n / 60 with ``pinion_teeth``.

    Columns: :data:`COMPARISON_COLUMNS` (``ours`` / ``paper`` in ``unit``; ``difference`` = ours -
    paper; ``difference_percent`` relative to the paper).
    """
    frames = {"ltca": ltca, "dynamics": dynamic_summary, "rig": _rig_peaks(rig_rms, pinion_teeth, base_design)}
    synthetic_rig = bool(rig_rms is not None and "synthetic" in rig_rms.columns and rig_rms["synthetic"].any())

    def ours(rule: Rule, member, design, condition, column) -> float:
        if rule.frame == "member":
            return _member_value(designs, design, member, column)
        cond = None if rule.frame == "rig" else condition
        value = _value(frames[rule.frame], design, cond, column)
        return _improvement(value, _value(frames[rule.frame], base_design, cond, column)) if rule.improvement else value

    out = []
    for p in PAPER:
        rule, member = _rule(p["key"])
        for design in ([base_design] if rule.designs == "original" else list(OPTIMUM_DESIGNS)):
            for elastic in ((False, True) if rule.elastic else (False,)):
                column = "pplte_elastic_um" if elastic else rule.column
                value = ours(rule, member, design, p["condition"], column)
                notes = [n for n in (p["note"], _notes(rule, design, elastic, synthetic_rig, base_design)) if n]
                if not np.isfinite(value):
                    notes.insert(0, "not computed")
                quantity = p["quantity"] + (ELASTIC_PART if elastic else "")
                out.append(dict(key=p["key"], quantity=quantity, design=design, condition=p["condition"],
                                ours=float(value), paper=p["paper"], unit=p["unit"], source=p["source"],
                                note="; ".join(notes)))
    df = pd.DataFrame(out)
    df["difference"] = df["ours"] - df["paper"]
    df["difference_percent"] = 100.0 * df["difference"] / df["paper"]
    return df[COMPARISON_COLUMNS]
