"""Figures. `bode_figure`: magnitude and phase of transmissibility results.

matplotlib with the Agg backend (no display needed). The figure is drawn only from the
results passed in, and the function returns the data of every line it drew so a test
can check the picture shows the data.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .atomic import atomic_path

__all__ = ["bode_figure", "save_figure"]


def save_figure(fig, path, dpi: int = 120, mkdir: bool = False) -> Path:
    """Write a matplotlib figure to `path` atomically (no half-written image if it
    fails), in the format of its suffix (PNG without one); `mkdir` creates the folder."""
    path = Path(path)
    with atomic_path(path, mkdir=mkdir) as tmp:
        fig.savefig(tmp, format=path.suffix.lstrip(".").lower() or "png", dpi=dpi)
    return path


def bode_figure(results, path, title: str = "") -> dict:
    """Bode plot of results (TransmissibilityResult): |T| log-log on top, phase in
    degrees semilog-x below; each estimate as markers on a solid line, its closed form
    (reference) dashed in the same colour. Written to `path` (format from the suffix)
    atomically. Returns {"magnitude": [lines], "phase": [lines]}, each line a dict
    label, x, y, linestyle, marker (the arrays as drawn)."""
    import matplotlib
    matplotlib.use("Agg", force=True)
    from matplotlib.figure import Figure

    results = list(results)
    if not results:
        raise ValueError("bode_figure needs at least one result")
    fig = Figure(figsize=(8.0, 7.0), layout="constrained")
    ax_m, ax_p = fig.subplots(2, 1, sharex=True)
    colors = [f"C{i % 10}" for i in range(len(results))]
    for r, c in zip(results, colors):
        label = f"{r.mount} {r.method} ({r.assembly})"
        params = ", ".join(f"{k}={v:g}" for k, v in r.params.items())
        n = r.frequency_hz.size
        mark = "o" if n <= 60 else "."
        ax_m.loglog(r.frequency_hz, r.magnitude, color=c, marker=mark, markersize=3,
                    linestyle="-", linewidth=0.8, alpha=0.6, label=f"{label}: {params}")
        ax_p.semilogx(r.frequency_hz, r.phase_deg, color=c, marker=mark, markersize=3,
                      linestyle="-", linewidth=0.8, alpha=0.6, label=label)
        if r.closed_form is None and r.info.get("no_closed_form"):
            ax_m.plot([], [], " ", label=r.info["no_closed_form"])   # said in the legend
        if r.closed_form is not None:
            ref = "closed form"
            ax_m.loglog(r.frequency_hz, r.closed_form_magnitude, color=c, linestyle="--",
                        linewidth=1.5, zorder=3, label=f"{r.mount} {ref}")
            ax_p.semilogx(r.frequency_hz, r.closed_form_phase_deg, color=c, linestyle="--",
                          linewidth=1.5, zorder=3, label=f"{r.mount} {ref}")
    ax_m.set_ylabel("transmissibility |X/Y| [-]")
    ax_p.set_ylabel("phase of X/Y [deg]")
    ax_p.set_xlabel("frequency [Hz]")
    ax_m.grid(True, which="both", alpha=0.3)
    ax_p.grid(True, which="both", alpha=0.3)
    ax_m.legend(fontsize=7, loc="lower left")
    if title:
        ax_m.set_title(title)
    save_figure(fig, path, dpi=120)
    return {name: [{"label": ln.get_label(), "x": np.asarray(ln.get_xdata(), float),
                    "y": np.asarray(ln.get_ydata(), float), "linestyle": ln.get_linestyle(),
                    "marker": ln.get_marker()} for ln in ax.get_lines()]
            for name, ax in (("magnitude", ax_m), ("phase", ax_p))}
