"""A new mount written in Modelica and used at once.

A standard linear solid (Zener) mount — a spring K beside a Maxwell branch, a spring Kd
in series with a damper C, so k(s) = K + Kd C s / (Kd + C s) — is three Modelica
classes and nothing else, the files of `examples/new_mount/`: the mount
(`Mounts/StandardLinearSolid.mo`, extending `MountFMI.Interfaces.PartialMount`), its
force-element wrapper (`FMUs/StandardLinearSolidMount.mo`) and its quarter car
(`FMUs/QuarterCarSLS.mo`), the wrappers declaring what they are with
`__MountFMI(mount="sls", role=...)`. They go into a copy of the library (each added to
its folder's `package.order`), and

    python -m mountfmi build StandardLinearSolidMount QuarterCarSLS Body BaseExcitation \
        --library COPY --out FMUS --fmi 2 --platforms host

makes the four FMUs the quarter car needs (this machine's binary only, so it takes
seconds), with the catalogue in `FMUS/manifest.json`: the exporter derived the new
mount's exact T(s) from its equations. The new mount then runs through the same API as
the article's, on the monolithic and the stitched assemblies.

The checks: the derived T(s) equals the closed form written here by hand to 1e-10, the
monolithic multisine and the stitched stepped sine are within their methods' tolerances
of it, and the static stiffness is K (the Maxwell branch carries no static load).
"""
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from _example import main, require, setup

from mountfmi import data, mounts
from mountfmi.experiment import tolerance_of, transmissibility

#: The three classes, as a user writes them: examples/new_mount/<package>/<class>.mo
#: (the handbook's page of this example shows them too).
SHOWN_FILES = ("new_mount/*/*.mo",)


def T_by_hand(f_hz, M, K, Kd, C):
    """The new mount's transmissibility, written by hand: T = k / (M s^2 + k)."""
    s = 2j * np.pi * np.asarray(f_hz)
    k = K + Kd * C * s / (Kd + C * s)
    return k / (M * s ** 2 + k)


def run():
    png, _ = setup(__file__, __doc__)
    with tempfile.TemporaryDirectory() as tmp:
        library, fmus = Path(tmp) / "MountFMI", Path(tmp) / "fmus"
        shutil.copytree(data.modelica_library(), library)
        here = Path(__file__).resolve().parent
        for source in sorted(p for pattern in SHOWN_FILES for p in here.glob(pattern)):
            package = library / source.parent.name
            shutil.copy(source, package / source.name)
            order = package / "package.order"
            order.write_text(order.read_text().rstrip("\n") + f"\n{source.stem}\n")
        build = [sys.executable, "-m", "mountfmi", "build", "StandardLinearSolidMount",
                 "QuarterCarSLS", "Body", "BaseExcitation", "--library", str(library),
                 "--out", str(fmus), "--fmi", "2", "--platforms", "host"]
        done = subprocess.run(build, capture_output=True, text=True)
        print(done.stdout + done.stderr)
        require(done.returncode == 0, "the four FMUs build from the Modelica text")

        sls = mounts.get("sls", fmus)
        p = {**sls.defaults, "M": 300.0, "C": 1500.0}
        f = np.geomspace(0.05, 50.0, 400)
        derived = sls.transmissibility(f, **p)
        exact = T_by_hand(f, p["M"], p["K"], p["Kd"], p["C"])
        worst = float(np.max(np.abs(derived / exact - 1)))
        require(worst < 1e-10, f"the derived T(s) equals the hand-written one ({worst:.1e})")
        require(abs(sls.static_stiffness(**p) - p["K"]) < 1e-9 * p["K"],
                f"static stiffness k(0) = K = {p['K']:g} N/m")
        runs = {}
        for method, assembly, freqs in (("multisine", "monolithic", np.geomspace(0.1, 50, 40)),
                                        ("stepped-sine", "stitched", np.geomspace(0.2, 20, 8))):
            res = transmissibility("sls", freqs, params=p, method=method, assembly=assembly,
                                   fmu_dir=fmus)
            err = float(np.max(np.abs(res.response / T_by_hand(res.frequency_hz, p["M"], p["K"],
                                                               p["Kd"], p["C"]) - 1)))
            runs[(method, assembly)] = (res.frequency_hz, np.abs(res.response), err)
            tol = tolerance_of(method, "direct" if assembly == "monolithic" else "master")
            require(err < tol, f"{method} on the {assembly} assembly within {tol:g} of the "
                               f"hand-written T(s) ({err:.1e})")

    fig = Figure(figsize=(7, 4.5), layout="constrained")
    ax = fig.subplots()
    ax.loglog(f, np.abs(exact), "k-", lw=1, label="k(s) = K + Kd C s / (Kd + C s), by hand")
    for (method, assembly), (fr, mag, err) in runs.items():
        ax.loglog(fr, mag, "o", ms=4, label=f"{method}, {assembly} (error {err:.0e})")
    ax.axhline(1.0, color="0.5", lw=0.6, ls=":")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("|T|")
    ax.set_title("a standard linear solid mount, written in Modelica and built at once")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", lw=0.3)
    fig.savefig(png, dpi=90)
    print(f"figure -> {png}")


if __name__ == "__main__":
    main(run)
