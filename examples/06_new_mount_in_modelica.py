"""A new mount written in Modelica and used at once.

A standard linear solid (Zener) mount — a spring K beside a Maxwell branch, a spring Kd
in series with a damper C, so k(s) = K + Kd C s / (Kd + C s) — is three Modelica
classes and nothing else: the mount (extending `MountFMI.Interfaces.PartialMount`), its
force-element wrapper and its quarter car, each declaring what it is with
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

MOUNT = '''within MountFMI.Mounts;
model StandardLinearSolid "Standard linear solid: spring K beside a Maxwell branch (spring Kd in series with damper C)"
  extends MountFMI.Interfaces.PartialMount;
  parameter Real K(unit="N/m", min=0) = 12000 "Spring beside the Maxwell branch";
  parameter Real Kd(unit="N/m", min=0) = 9000 "Spring of the Maxwell branch";
  parameter Real C(unit="N.s/m", min=0) = 1200 "Damper of the Maxwell branch";
  MountFMI.Components.Spring springK(c=K) "Spring K between base and body";
  MountFMI.Components.MaxwellBranch branch(c=Kd, d=C) "Maxwell branch between base and body";
equation
  connect(flange_a, springK.flange_a);
  connect(springK.flange_b, flange_b);
  connect(flange_a, branch.flange_a);
  connect(branch.flange_b, flange_b);
end StandardLinearSolid;
'''
PARAMETERS = '''  parameter Real K(unit="N/m", min=0) = 12000 "Spring beside the Maxwell branch";
  parameter Real Kd(unit="N/m", min=0) = 9000 "Spring of the Maxwell branch";
  parameter Real C(unit="N.s/m", min=0) = 1200 "Damper of the Maxwell branch";'''
FORCE_ELEMENT = f'''within MountFMI.FMUs;
model StandardLinearSolidMount "Standard linear solid mount as a force element: flange motion in, forces out"
{PARAMETERS}
  input Real s_a(unit="m") "Position of the base flange";
  input Real v_a(unit="m/s") "Velocity of the base flange, der(s_a)";
  input Real s_b(unit="m") "Position of the body flange";
  input Real v_b(unit="m/s") "Velocity of the body flange, der(s_b)";
  output Real f_a(unit="N") "Force the mount applies to the base";
  output Real f_b(unit="N") "Force the mount applies to the body";
  MountFMI.Mounts.StandardLinearSolid mount(K=K, Kd=Kd, C=C) "The mount";
  MountFMI.Sources.Position base "Moves the base flange to s_a";
  MountFMI.Sources.Position body "Moves the body flange to s_b";
equation
  base.s_ref = s_a;
  body.s_ref = s_b;
  connect(base.flange, mount.flange_a);
  connect(mount.flange_b, body.flange);
  f_a = -mount.flange_a.f;
  f_b = -mount.flange_b.f;
  annotation(__MountFMI(mount="sls", role="forceElement", inputDerivatives(s_a = v_a, s_b = v_b)),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001));
end StandardLinearSolidMount;
'''
QUARTER_CAR = f'''within MountFMI.FMUs;
model QuarterCarSLS "Quarter car with the standard linear solid mount: road motion in, body motion out"
  parameter Real M(unit="kg", min=0) = 250 "Sprung (body) mass";
{PARAMETERS}
  input Real s_base(unit="m") "Road (base) position";
  input Real v_base(unit="m/s") "Road (base) velocity, der(s_base)";
  output Real s_body(unit="m") "Body position";
  output Real v_body(unit="m/s") "Body velocity";
  output Real a_body(unit="m/s2") "Body acceleration";
  output Real f_mount(unit="N") "Force the mount applies to the body";
  MountFMI.Vehicles.QuarterCar car(M=M, redeclare model Mount = MountFMI.Mounts.StandardLinearSolid(K=K, Kd=Kd, C=C)) "Quarter car";
  MountFMI.Sources.Position road "Moves the base of the mount to s_base";
equation
  road.s_ref = s_base;
  connect(road.flange, car.flange_base);
  s_body = car.body.s;
  v_body = car.body.v;
  a_body = car.body.a;
  f_mount = car.f_body;
  annotation(__MountFMI(mount="sls", role="quarterCar", inputDerivatives(s_base = v_base)),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001));
end QuarterCarSLS;
'''
CLASSES = {"Mounts": {"StandardLinearSolid": MOUNT},
           "FMUs": {"StandardLinearSolidMount": FORCE_ELEMENT, "QuarterCarSLS": QUARTER_CAR}}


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
        for package, classes in CLASSES.items():
            order = library / package / "package.order"
            names = order.read_text().split()
            for name, text in classes.items():
                (library / package / f"{name}.mo").write_text(text)
                names.append(name)
            order.write_text("\n".join(names) + "\n")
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
