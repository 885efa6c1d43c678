"""The article's figures and tables.

Runs the article's study (Tables 1 and 2: parallel and series at C = 400, 1000,
2000 N·s/m, type I at Cd = 200, 1000, 2000, type II at Kd = 1600, 8000, 16000) through
the quarter-car FMUs with `mountfmi.sweep.run_sweep`, exactly as
`python -m mountfmi sweep` does, and draws Figures 2a, 2b, 3, 5a and 5b side by side:
the FMU result (markers) against the article's own closed forms, written by hand in
`mountfmi.closedform` (lines).

It checks every curve against those hand-written equations (within the multisine's
stated tolerance, 1e-3), every one of the article's eight statements as the sweep's
summary judges them, and Table 1's landmarks computed here from M and K: the natural
frequency sqrt(K/M)/2π, the crossover at √2 times it, and the series mount's peak
2/√3 at C = 2000. With `--front-page` it also refreshes the README's picture
(`docs/images/fig3_parallel_vs_series.png`, the sweep's own Figure 3, shrunk to a
64-colour PNG).
"""
import math
import tempfile
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from _example import REPO, main, require, setup

from mountfmi import closedform as cf
from mountfmi.sweep import article_study, run_sweep

PANELS = [("Figure 2a: parallel", "parallel", "C"), ("Figure 2b: series", "series", "C"),
          ("Figure 3: C = 1000", None, None), ("Figure 5a: type I", "typeI", "Cd"),
          ("Figure 5b: type II", "typeII", "Kd")]


def run():
    png, args = setup(__file__, __doc__, {"--front-page": "also refresh the README's picture"})
    with tempfile.TemporaryDirectory() as tmp:
        res = run_sweep(article_study(), out_dir=Path(tmp) / "sweep", jobs=2)
        print(res.summary_line)
        if args.front_page:
            from PIL import Image
            target = REPO / "docs" / "images" / "fig3_parallel_vs_series.png"
            Image.open(res.out_dir / "fig3_parallel_vs_series.png").convert("RGB").quantize(
                colors=64).save(target, optimize=True)
            print(f"front page figure -> {target}")
    curves = {}
    for row in res.rows:
        p = {k: float(row[k]) for k in ("M", "K", "C", "Cd", "Kd") if row[k] not in ("", None)}
        key = (row["mount"], tuple(sorted(p.items())))
        curves.setdefault(key, []).append((float(row["frequency_hz"]), float(row["magnitude"])))
    require(len(curves) == 12, f"the article's 12 curves ({len(curves)})")

    fig = Figure(figsize=(12, 7), layout="constrained")
    axes = fig.subplots(2, 3).ravel()
    worst = 0.0
    for (mount, params), points in curves.items():
        p = dict(params)
        f, mag = np.array(points).T
        exact = np.abs(cf.ARTICLE_EQUATIONS[mount](2j * np.pi * f, **p))
        worst = max(worst, float(np.max(np.abs(mag / exact - 1))))
        for ax, (title, which, varied) in zip(axes, PANELS):
            if which == mount or (which is None and mount in ("parallel", "series")
                                  and p["C"] == 1000 and "Cd" not in p and "Kd" not in p):
                label = f"{mount}" if which is None else f"{varied} = {p[varied]:g}"
                line, = ax.loglog(f, exact, lw=1)
                ax.loglog(f[::8], mag[::8], "o", ms=3, color=line.get_color(), label=label)
                ax.set_title(title)
    for ax in axes[:5]:
        ax.axhline(1.0, color="0.5", lw=0.6, ls=":")
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel("|T|")
        ax.legend(fontsize=7)
        ax.grid(True, which="both", lw=0.3)
    axes[5].axis("off")
    axes[5].text(0, 0.95, "The article's statements (sweep summary)", fontsize=9, weight="bold",
                 va="top")
    for i, check in enumerate(res.summary["checks"]):
        axes[5].text(0, 0.85 - 0.1 * i, f"{'holds' if check['holds'] else 'FAILS'}: "
                     f"{check['id'].replace('_', ' ')}", fontsize=8, va="top")
    fig.suptitle("The article's transmissibilities: FMU co-simulation (markers) and the "
                 "article's equations (lines)")
    fig.savefig(png, dpi=90)
    print(f"figure -> {png}")

    require(worst < 1e-3, f"every FMU curve within 1e-3 of the article's equations "
                          f"(largest {worst:.2e})")
    for check in res.summary["checks"]:
        require(check["holds"], f"statement holds: {check['statement']}")
    M, K = cf.ARTICLE_VALUES["M"], cf.ARTICLE_VALUES["K"]
    fn = math.sqrt(K / M) / (2 * math.pi)
    by_key = {(c["mount"], c["params"].get("C"), c["params"].get("Kd"), c["params"].get("Cd")): c
              for c in res.summary["curves"]}
    crossing = by_key[("parallel", 1000.0, None, None)]["crossing_hz"]
    require(abs(crossing / (math.sqrt(2) * fn) - 1) < 1e-3,
            f"parallel |T| = 1 at sqrt(2) f_n = {math.sqrt(2) * fn:.4f} Hz ({crossing:.4f})")
    peak = by_key[("series", 2000.0, None, None)]["peak_magnitude"]
    require(abs(peak - 2 / math.sqrt(3)) < 1e-3,
            f"series peak at C = 2000 is 2/sqrt(3) = {2 / math.sqrt(3):.4f} ({peak:.4f})")


if __name__ == "__main__":
    main(run)
