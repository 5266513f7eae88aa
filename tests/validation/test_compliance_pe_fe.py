"""Potential-energy tooth compliance vs the 2D FE model along the profile (paper pair)."""

import os
import warnings

import numpy as np
import pytest

from gear_core import geometry as g
from gear_core.compliance import active_roll_range_m, tooth_compliance_fe, tooth_compliance_pe
from gear_core.config import load_experiment

E, NU = 206e9, 0.3


@pytest.fixture(scope="module")
def curves():
    pair = g.pair_from_experiment(load_experiment("experiments/paper_2022/gear_set.toml"))
    out = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for name in ("pinion", "gear"):
            lo, hi = active_roll_range_m(pair, name)
            roll = np.linspace(lo, hi, 9)
            pe = tooth_compliance_pe(getattr(pair, name), E, NU, roll)
            fe = tooth_compliance_fe(getattr(pair, name), E, NU, roll)
            out[name] = (pe, fe)
    return out


def test_pe_vs_fe_table_and_figure(curves, tmp_path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, (pe, fe) in curves.items():
        print(f"\n{name}: roll_mm  q_pe  q_fe (1e-11 m^2/N)  fe/pe  neighbour/fe")
        for r, a, b, nb in zip(pe.roll_m, pe.total, fe.total, fe[["neighbour_same_roll_left", "neighbour_same_roll_right"]].max(axis=1)):
            print(f"  {r * 1e3:.3f}  {a * 1e11:.3f}  {b * 1e11:.3f}  {b / a:.3f}  {nb / b:.3f}")
        ax.plot(pe.roll_m * 1e3, pe.total * 1e11, "-", label=f"{name} PE (Sainsot foundation)")
        ax.plot(fe.roll_m * 1e3, fe.total * 1e11, "o--", label=f"{name} 2D FE (P2, plane strain)")
    ax.set_xlabel("roll length (mm)")
    ax.set_ylabel("compliance per unit width q (1e-11 m$^2$/N)")
    ax.legend()
    ax.grid(alpha=0.3)
    out = os.environ.get("GEARCORE_FIGURES_DIR", str(tmp_path))
    os.makedirs(out, exist_ok=True)
    fig.savefig(os.path.join(out, "compliance_pe_vs_fe.png"), dpi=120, bbox_inches="tight")
    assert os.path.exists(os.path.join(out, "compliance_pe_vs_fe.png"))


@pytest.mark.xfail(strict=True, reason="measured: FE/PE = 0.80-0.86 (pinion), 0.69-0.82 (gear); the PE "
                   "model with the Sainsot foundation is 15-30 % softer than the 9-tooth clamped 2D FE")
@pytest.mark.parametrize("name", ["pinion", "gear"])
def test_pe_within_10_percent_of_fe(curves, name):
    pe, fe = curves[name]
    ratio = fe.total.to_numpy() / pe.total.to_numpy()
    print(f"{name}: FE/PE from {ratio.min():.3f} to {ratio.max():.3f}")
    assert np.all(np.abs(ratio - 1) < 0.10), f"{name}: FE/PE ratio {np.round(ratio, 3)}"
