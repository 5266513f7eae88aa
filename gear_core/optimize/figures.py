"""Figures of the optimisation (matplotlib Agg, PNG bytes): landscape, Pareto front, convergence."""

from __future__ import annotations

import io
import itertools

import numpy as np
import pandas as pd


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    _plt().close(fig)
    return buf.getvalue()


def landscape_png(grid: pd.DataFrame, best: dict[str, tuple[float, float]] | None = None,
                  paper: tuple[float, float] | None = (6.0, 0.83)) -> bytes:
    """Eq. (1) over (C_a, L_a) from the grid, with the optimisers' best points marked."""
    plt = _plt()
    per = grid.drop_duplicates(["tip_relief_amount_um", "la_index"])
    piv = per.pivot(index="tip_relief_length_mm", columns="tip_relief_amount_um", values="objective")
    fig, ax = plt.subplots(figsize=(7, 5))
    ca, la = piv.columns.to_numpy(float), piv.index.to_numpy(float)
    z = piv.to_numpy(float)
    mesh = ax.pcolormesh(ca, la, z, shading="nearest", cmap="viridis",
                         norm=_lognorm(z))
    fig.colorbar(mesh, ax=ax, label="objective f, eq. (1) (-)")
    try:
        ax.contour(ca, la, z, levels=12, colors="white", linewidths=0.4, alpha=0.6)
    except (ValueError, TypeError):
        pass
    g = per[per["feasible"] & per["objective"].notna()]
    if not g.empty:
        gb = g.loc[g["objective"].idxmin()]
        ax.plot(gb["tip_relief_amount_um"], gb["tip_relief_length_mm"], "w*", ms=16, mec="k",
                label=f"grid best f = {gb['objective']:.4f}")
    markers = itertools.cycle(["o", "s", "^", "D", "v"])
    for label, (bca, bla) in (best or {}).items():
        ax.plot(bca, bla, next(markers), ms=9, mfc="none", mew=2, label=label)
    if paper is not None:
        ax.plot(*paper, "rx", ms=10, mew=2, label="paper Table 4")
    ax.set_xlabel("tip relief amount $C_a$ (um)")
    ax.set_ylabel("tip relief length $L_a$ (mm)")
    ax.set_title("Objective landscape (weighted PPLTE, eq. 1)")
    ax.legend(loc="upper right", fontsize=8)
    return _png(fig)


def _lognorm(z):
    from matplotlib.colors import LogNorm

    finite = z[np.isfinite(z) & (z > 0)]
    if finite.size == 0:
        return None
    return LogNorm(vmin=finite.min(), vmax=finite.max())


def pareto_png(pareto: pd.DataFrame, trials: pd.DataFrame | None = None) -> bytes:
    """Pairwise projections of the Pareto front over the conditions' PPLTEs (um)."""
    plt = _plt()
    conds = list(dict.fromkeys(pareto["condition"])) if not pareto.empty else []
    pairs = list(itertools.combinations(conds, 2)) or [(None, None)]
    fig, axes = plt.subplots(1, len(pairs), figsize=(4.6 * len(pairs), 4.2), squeeze=False)
    wide = pareto.pivot(index="trial", columns="condition", values="pplte_um") if conds else None
    allw = None
    if trials is not None and not trials.empty:
        ok = trials[trials["state"] == "COMPLETE"]
        allw = ok.pivot_table(index="trial", columns="condition", values="pplte_um")
    for ax, (a, b) in zip(axes[0], pairs):
        if a is None:
            ax.text(0.5, 0.5, "no Pareto front", ha="center", transform=ax.transAxes)
            continue
        if allw is not None:
            ax.scatter(allw[a], allw[b], s=6, c="0.75", label="all trials")
        ax.scatter(wide[a], wide[b], s=22, c="C3", label="Pareto front")
        ax.set_xlabel(f"PPLTE {a} (um)")
        ax.set_ylabel(f"PPLTE {b} (um)")
        ax.legend(fontsize=8)
    fig.suptitle("NSGA-II Pareto front (pairwise projections)")
    fig.tight_layout()
    return _png(fig)


def convergence_png(trials: dict[str, pd.DataFrame], grid_best: float | None = None) -> bytes:
    """Running best of eq. (1) over trials for each optimiser (and the grid's best)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for label, df in trials.items():
        per = df.drop_duplicates("trial").sort_values("trial")
        ax.plot(per["trial"] + 1, per["best_objective"], label=label)
    if grid_best is not None:
        ax.axhline(grid_best, color="k", ls="--", lw=1, label=f"grid best {grid_best:.4f}")
        ax.axhline(grid_best * 1.01, color="k", ls=":", lw=1, label="grid best + 1 %")
    ax.set_xscale("log")
    ax.set_xlabel("trial (-)")
    ax.set_ylabel("best objective so far, eq. (1) (-)")
    ax.set_title("Convergence")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    return _png(fig)
