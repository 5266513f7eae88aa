"""The paper bands (gear_core.report.bands) on hand-made tables."""

import math

import pandas as pd
import pytest

from gear_core import report as R

CONDITIONS = ["ideal", "horizontal", "vertical"]


def test_pplte_band_ratio_and_verdict_per_condition():
    # paper Table 3: 0.721, 0.721, 0.720 um; ours 2.0 (ratio 2.77, outside), 0.721 (1), 0.36 (0.5, on the edge)
    ltca = pd.DataFrame({"design": ["original"] * 3 + ["optimum"] * 3, "condition": CONDITIONS * 2,
                         "pplte_um": [2.0, 0.721, 0.36, 0.2, 0.2, 0.2]})
    rows = R.pplte_band_rows(ltca)
    assert list(rows.columns) == ["condition", "ours_um", "paper_um", "ratio", "inside"]
    assert list(rows["condition"]) == CONDITIONS
    assert list(rows["paper_um"]) == [0.721, 0.721, 0.720]
    assert rows["ratio"].tolist() == pytest.approx([2.0 / 0.721, 1.0, 0.5])
    assert rows["inside"].tolist() == [False, True, True]


def test_pplte_band_is_the_report_comparison():
    """The band's ratio is ours / paper of the report's paper_comparison row (total LTE)."""
    ltca = pd.DataFrame({"design": ["original"] * 3, "condition": CONDITIONS, "pplte_um": [0.9, 0.8, 0.7],
                         "pplte_elastic_um": [0.1, 0.1, 0.1]})
    cmp = R.paper_comparison(ltca=ltca)
    total = cmp[(cmp["key"] == "pplte_original") & (cmp["quantity"] == "PPLTE")]
    rows = R.pplte_band_rows(ltca)
    assert rows["ours_um"].tolist() == total["ours"].tolist() == [0.9, 0.8, 0.7]   # not the elastic part


def test_natural_frequency_band_compares_only_the_conditions_the_table_has():
    # paper: about 7500 Hz; 9000 Hz is +20 percent (on the edge), 5000 Hz is -33 percent, NaN fails
    dyn = pd.DataFrame({"design": ["base"] * 3, "condition": ["ideal", "vertical", "horizontal"],
                        "natural_frequency_hz": [9000.0, 5000.0, math.nan]})
    rows = R.natural_frequency_rows(dyn, "base")
    assert list(rows["condition"]) == CONDITIONS
    assert rows["difference_percent"].tolist()[::2] == pytest.approx([20.0, -100 / 3])
    assert rows["inside"].tolist() == [True, False, False]
    only = R.natural_frequency_rows(dyn[dyn["condition"] == "ideal"], "base")
    assert list(only["condition"]) == ["ideal"] and bool(only["inside"].all())
    assert R.natural_frequency_rows(dyn, "original").empty                          # no rows of that design
