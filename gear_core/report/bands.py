"""Is our base design within a band of the paper's original design?

Two numbers of the paper's original design are set beside those of our base design (the
experiment's base design, ``Experiment.base_design_name``: the paper's original) under each
condition. The figures are the rows of :func:`gear_core.report.paper.paper_comparison` (the
report's side by side; total LTE reading), so the check and the report show the same numbers:

- PPLTE, paper Table 3: ratio = ours / paper, inside when
  1 / PPLTE_FACTOR <= ratio <= PPLTE_FACTOR.
- natural frequency, paper section 4, Figure 12 ("approximately" 7500 Hz):
  difference_percent = 100 (ours - paper) / paper, inside when
  |difference_percent| <= NATURAL_FREQUENCY_BAND_PERCENT.

The bands are wide on purpose: they flag a result that disagrees with the paper by more than
the differences between our models and the paper's explain. A warning, never a target
(docs/report.md). Only the conditions the table holds for the base design are compared.
"""

from __future__ import annotations

import pandas as pd

from .paper import ELASTIC_PART, paper_comparison

__all__ = ["PPLTE_FACTOR", "NATURAL_FREQUENCY_BAND_PERCENT", "pplte_band_rows", "natural_frequency_rows"]

#: PPLTE of the base design inside paper / 2 .. paper x 2
PPLTE_FACTOR = 2.0
#: natural frequency of the base design within 20 percent of the paper's
NATURAL_FREQUENCY_BAND_PERCENT = 20.0


def _base_rows(key: str, table: pd.DataFrame, base_design: str, **tables) -> pd.DataFrame:
    """The paper_comparison rows of ``key`` for ``base_design`` (total LTE reading), at the
    conditions ``table`` holds for it."""
    cmp = paper_comparison(base_design=base_design, **tables)
    have = set(table.loc[table["design"] == base_design, "condition"])
    sel = (cmp["key"] == key) & (cmp["design"] == base_design) & cmp["condition"].isin(have)
    return cmp[sel & ~cmp["quantity"].str.endswith(ELASTIC_PART)].reset_index(drop=True)


def pplte_band_rows(ltca: pd.DataFrame, base_design: str = "original") -> pd.DataFrame:
    """PPLTE (um) of ``base_design`` against the paper's original design (Table 3), from the
    LTCA summary ``ltca`` (design, condition, pplte_um). One row per condition: condition, ours_um,
    paper_um, ratio = ours / paper, inside (1 / PPLTE_FACTOR <= ratio <= PPLTE_FACTOR)."""
    cmp = _base_rows("pplte_original", ltca, base_design, ltca=ltca)
    ratio = cmp["ours"] / cmp["paper"]
    return pd.DataFrame({"condition": cmp["condition"], "ours_um": cmp["ours"], "paper_um": cmp["paper"],
                         "ratio": ratio, "inside": ratio.between(1.0 / PPLTE_FACTOR, PPLTE_FACTOR)})


def natural_frequency_rows(dynamic_summary: pd.DataFrame, base_design: str = "original") -> pd.DataFrame:
    """Natural frequency (Hz) of ``base_design`` against the paper's original design (section 4,
    Figure 12), from ``dynamic_summary`` (design, condition, natural_frequency_hz). One row per
    condition: condition, ours_hz, paper_hz, difference_percent = 100 (ours - paper) / paper,
    inside (|difference_percent| <= NATURAL_FREQUENCY_BAND_PERCENT)."""
    cmp = _base_rows("natural_frequency_original", dynamic_summary, base_design, dynamic_summary=dynamic_summary)
    diff = cmp["difference_percent"]
    return pd.DataFrame({"condition": cmp["condition"], "ours_hz": cmp["ours"], "paper_hz": cmp["paper"],
                         "difference_percent": diff, "inside": diff.abs() <= NATURAL_FREQUENCY_BAND_PERCENT})
