"""Figures of the dynamics results (matplotlib, Agg backend): paper Figure 12 layout.

- :func:`rms_figure`: RMS of acceleration (m/s^2) over pinion speed (rpm), one panel per
  condition, one line per design (up sweep solid, down sweep dashed), top axis in mesh
  frequency (Hz), the natural frequency marked.
- :func:`dte_history_figure`: DTE and STE (um) over time (ms) at each case's peak speed.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402


def rms_figure(response: pd.DataFrame, pinion_teeth: int, summary: pd.DataFrame | None = None):
    """RMS acceleration over speed from a dynamic_response table; with the dynamic_summary
    table the natural frequency is marked at n = 60 f_n / z1."""
    conds = list(dict.fromkeys(response["condition"]))
    fig, axes = plt.subplots(len(conds), 1, figsize=(8, 3.2 * len(conds)), squeeze=False, sharex=True)
    colors = {}
    for ax, cond in zip(axes[:, 0], conds):
        sub = response[response.condition == cond]
        for design, g in sub.groupby("design", sort=False):
            col = colors.setdefault(design, f"C{len(colors)}")
            for dr, ls in (("up", "-"), ("down", "--")):
                h = g[g.direction == dr].sort_values("speed_rpm")
                if len(h):
                    ax.plot(h.speed_rpm, h.rms_acceleration_mps2, ls, color=col, lw=1.2,
                            label=f"{design} ({dr})")
            if summary is not None:
                s = summary[(summary.design == design) & (summary.condition == cond)]
                if len(s):
                    ax.axvline(60 * s.natural_frequency_hz.iloc[0] / pinion_teeth, color=col, lw=0.6, ls=":")
        ax.set_title(f"condition: {cond}")
        ax.set_ylabel("RMS acceleration (m/s$^2$)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
        top = ax.secondary_xaxis("top", functions=(lambda n: n * pinion_teeth / 60.0,
                                                   lambda f: f * 60.0 / pinion_teeth))
        top.set_xlabel("mesh frequency (Hz)")
    axes[-1, 0].set_xlabel("pinion speed (rpm)")
    fig.tight_layout()
    return fig


def dte_history_figure(histories: pd.DataFrame):
    """DTE and STE over time, one panel per design / condition of a histories table."""
    keys = list(dict.fromkeys(zip(histories.design, histories.condition)))
    fig, axes = plt.subplots(len(keys), 1, figsize=(8, 2.6 * max(len(keys), 1)), squeeze=False)
    for ax, (d, c) in zip(axes[:, 0], keys):
        h = histories[(histories.design == d) & (histories.condition == c)]
        t = h.time_s.to_numpy() * 1e3
        ax.plot(t, h.dte_um, lw=1.0, label="DTE y")
        ax.plot(t, h.ste_um, lw=0.8, label="STE e")
        ax.set_title(f"{d} / {c} at {h.speed_rpm.iloc[0]:.0f} rpm ({h.direction.iloc[0]} sweep)", fontsize=9)
        ax.set_ylabel("TE (um)")
        ax.set_xlabel("time (ms)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    return fig

