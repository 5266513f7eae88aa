"""Matplotlib without a display (the Agg backend), and the one way a figure of gear_core becomes
a PNG (:func:`png_bytes`: the resolution and bounding box of every stored or written figure;
:func:`save_png` writes it to a file). The figure functions of the domain packages return
matplotlib Figures (docs/conventions.md, "Figures")."""

from __future__ import annotations

import io
from pathlib import Path


def pyplot():
    """matplotlib.pyplot on the Agg backend, imported when a figure is first drawn."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


#: resolution of every PNG figure (dots per inch)
DPI = 120


def png_bytes(fig, dpi: int = DPI) -> bytes:
    """The figure as PNG bytes (tight bounding box, no software stamp, so the same figure gives
    the same bytes); the figure is closed."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight", metadata={"Software": None})
    pyplot().close(fig)
    return buf.getvalue()


def save_png(fig, path) -> Path:
    """Write the figure as PNG (:func:`png_bytes`) to ``path``, its folder made; the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(png_bytes(fig))
    return path
