"""Adding a mount is writing Modelica: the README's "Adding a mount", end to end.

A copy of the repository (its git files) gets two mounts it does not contain, written
as Modelica text only:

* "sls", a standard linear solid (Zener) mount: a spring K beside a Maxwell branch (spring
  Kd in series with damper C), k(s) = K + Kd C s / (Kd + C s) -- the three classes of
  examples/new_mount/, which the handbook's example builds too;
* "hardening", a progressive spring f = K (z + z^3 / d0^2) beside a damper C: not linear.

Then the documented commands run in the copy -- `python -m mountfmi build` (the full build,
every platform: the regression suite's freshness check compares every binary with a
rebuild, so a host-only build would not pass it), `run`, `sweep` and `fit` with
--mount sls / hardening on the monolithic and stitched assemblies, an SSP file and the
container FMU of the new mount, and the regression suite (tests/regression) plus the
catalogue's and the library's tests. Everything succeeds; the derived k(s) and T(s)
match the closed forms written here to 1e-10; the nonlinear mount runs and every output
says it has no closed form; and `git status` in the copy shows changes under modelica/,
fmus/ and tests/regression/references/ only: no Python, C or test edit.

Measured on the 2-core machine (warm zig cache): about 6 minutes in all, the build about
1 minute of it.
"""
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from mountfmi.export import transfer

pytestmark = pytest.mark.slow

REPO = Path(__file__).resolve().parents[1]

INFO = 'annotation(Documentation(info="<html>\n<p>{}</p>\n</html>"));'

HARDENING_SPRING = '''within MountFMI.Components;
model HardeningSpring "Progressive 1D translational spring, f = c (s_rel + s_rel^3/d0^2)"
  extends MountFMI.Interfaces.PartialCompliant;
  parameter Real c(unit="N/m", min=0) = 16000 "Stiffness at rest";
  parameter Real d0(unit="m", min=0) = 0.02 "Deflection at which the cubic term equals the linear one";
equation
  f = c*(s_rel + s_rel^3/d0^2);
  ''' + INFO.format("A hardening spring: its stiffness grows with the deflection.") + '''
end HardeningSpring;
'''

HARDENING_MOUNT = '''within MountFMI.Mounts;
model HardeningMount "Progressive spring K beside the damper C"
  extends MountFMI.Interfaces.PartialMount;
  parameter Real K(unit="N/m", min=0) = 16000 "Spring stiffness at rest";
  parameter Real C(unit="N.s/m", min=0) = 1000 "Damper coefficient";
  parameter Real d0(unit="m", min=0) = 0.02 "Progression length of the spring";
  MountFMI.Components.HardeningSpring springK(c=K, d0=d0) "Progressive spring between base and body";
  MountFMI.Components.Damper damperC(d=C) "Damper between base and body";
equation
  connect(flange_a, springK.flange_a);
  connect(springK.flange_b, flange_b);
  connect(flange_a, damperC.flange_a);
  connect(damperC.flange_b, flange_b);
  ''' + INFO.format("f = K (z + z^3/d0^2) + C z': not linear.") + '''
end HardeningMount;
'''

FORCE_ELEMENT = '''within MountFMI.FMUs;
model {cls} "{title} as a force element: flange motion in, forces out"
{params}
  input Real s_a(unit="m") "Position of the base flange";
  input Real v_a(unit="m/s") "Velocity of the base flange, der(s_a)";
  input Real s_b(unit="m") "Position of the body flange";
  input Real v_b(unit="m/s") "Velocity of the body flange, der(s_b)";
  output Real f_a(unit="N") "Force the mount applies to the base";
  output Real f_b(unit="N") "Force the mount applies to the body";
  MountFMI.Mounts.{mount_cls} mount({binding}) "The mount";
  MountFMI.Sources.Position base "Moves the base flange to s_a";
  MountFMI.Sources.Position body "Moves the body flange to s_b";
equation
  base.s_ref = s_a;
  body.s_ref = s_b;
  connect(base.flange, mount.flange_a);
  connect(mount.flange_b, body.flange);
  f_a = -mount.flange_a.f;
  f_b = -mount.flange_b.f;
  annotation(__MountFMI(mount="{mount}", role="forceElement", inputDerivatives(s_a = v_a, s_b = v_b)),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>{title} as a force element for co-simulation.</p>
</html>"));
end {cls};
'''

QUARTER_CAR = '''within MountFMI.FMUs;
model {cls} "Quarter car with the {title}: road motion in, body motion out"
  parameter Real M(unit="kg", min=0) = 250 "Sprung (body) mass";
{params}
  input Real s_base(unit="m") "Road (base) position";
  input Real v_base(unit="m/s") "Road (base) velocity, der(s_base)";
  output Real s_body(unit="m") "Body position";
  output Real v_body(unit="m/s") "Body velocity";
  output Real a_body(unit="m/s2") "Body acceleration";
  output Real f_mount(unit="N") "Force the mount applies to the body";
  MountFMI.Vehicles.QuarterCar car(M=M, redeclare model Mount = MountFMI.Mounts.{mount_cls}({binding})) "Quarter car";
  MountFMI.Sources.Position road "Moves the base of the mount to s_base";
equation
  road.s_ref = s_base;
  connect(road.flange, car.flange_base);
  s_body = car.body.s;
  v_body = car.body.v;
  a_body = car.body.a;
  f_mount = car.f_body;
  annotation(__MountFMI(mount="{mount}", role="quarterCar", inputDerivatives(s_base = v_base)),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>The quarter car with the {title}.</p>
</html>"));
end {cls};
'''

HARDENING_PARAMS = '''  parameter Real K(unit="N/m", min=0) = 16000 "Spring stiffness at rest";
  parameter Real C(unit="N.s/m", min=0) = 1000 "Damper coefficient";
  parameter Real d0(unit="m", min=0) = 0.02 "Progression length of the spring";'''

#: The standard linear solid mount is the handbook's example of a new mount: its three
#: classes are the files of examples/new_mount/, read from there.
NEW_MOUNT = REPO / "examples" / "new_mount"


def _example(package: str, cls: str) -> tuple:
    return cls, (NEW_MOUNT / package / f"{cls}.mo").read_text()


CLASSES = {   # package -> [(class, text)]
    "Components": [("HardeningSpring", HARDENING_SPRING)],
    "Mounts": [_example("Mounts", "StandardLinearSolid"), ("HardeningMount", HARDENING_MOUNT)],
    "FMUs": [
        _example("FMUs", "StandardLinearSolidMount"),
        _example("FMUs", "QuarterCarSLS"),
        ("HardeningMount", FORCE_ELEMENT.format(
            cls="HardeningMount", title="Hardening mount", params=HARDENING_PARAMS,
            mount_cls="HardeningMount", binding="K=K, C=C, d0=d0", mount="hardening")),
        ("QuarterCarHardening", QUARTER_CAR.format(
            cls="QuarterCarHardening", title="hardening mount", params=HARDENING_PARAMS,
            mount_cls="HardeningMount", binding="K=K, C=C, d0=d0", mount="hardening")),
    ],
}


def k_sls(s, K, Kd, C, **_):
    """The closed form of the new linear mount, by hand."""
    return K + Kd * C * s / (Kd + C * s)


def _git(*args, cwd):
    return subprocess.run(["git", *args], cwd=cwd, check=True, capture_output=True,
                          text=True).stdout


@pytest.fixture(scope="module")
def copy(tmp_path_factory):
    """The repository's files (tracked and not ignored) in a fresh git repository."""
    if shutil.which("git") is None or not (REPO / ".git").exists():
        pytest.skip("needs git and the repository's .git")
    root = tmp_path_factory.mktemp("adding-a-mount") / "repo"
    names = _git("ls-files", "-z", "--cached", "--others", "--exclude-standard", cwd=REPO)
    for rel in filter(None, names.split("\0")):
        src = REPO / rel
        if src.is_file():
            (root / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, root / rel)
    _git("init", "-q", cwd=root)
    _git("add", "-A", cwd=root)
    _git("-c", "user.name=test", "-c", "user.email=test@example.org", "commit", "-q", "-m",
         "copy", cwd=root)
    return root


def _run(copy, *args, timeout=1800, check=True):
    env = dict(os.environ, PYTHONPATH=str(copy / "python"))
    env.pop("MOUNTFMI_FMU_DIR", None)
    r = subprocess.run([sys.executable, *args], cwd=copy, env=env, capture_output=True,
                       text=True, timeout=timeout)
    if check:
        assert r.returncode == 0, f"{' '.join(args)}\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
    return r


def _mountfmi(copy, *args, **kw):
    return _run(copy, "-m", "mountfmi", *args, **kw)


def _csv(path):
    lines = Path(path).read_text().splitlines()
    header = lines[0].split(",")
    return [dict(zip(header, ln.split(","))) for ln in lines[1:]]


def test_a_mount_written_in_modelica_only_works_everywhere(copy, tmp_path):
    t0 = time.perf_counter()
    lib = copy / "modelica" / "MountFMI"
    for pkg, classes in CLASSES.items():
        order = lib / pkg / "package.order"
        names = order.read_text().split()
        for cls, text in classes:
            (lib / pkg / f"{cls}.mo").write_text(text)
            names.append(cls)
        order.write_text("\n".join(names) + "\n")

    # -- the documented command: the FMUs (FMI 2 and 3), the catalogue, the references
    build = _mountfmi(copy, "build")
    t_build = time.perf_counter() - t0
    assert "regression references written" in build.stdout
    manifest = json.loads((copy / "fmus" / "manifest.json").read_text())
    assert manifest["mounts"]["sls"] == {
        "description": "Standard linear solid mount as a force element: flange motion in, "
                       "forces out", "forceElement": "StandardLinearSolidMount",
        "quarterCar": "QuarterCarSLS", "twoMassQuarterCar": None, "rig": None}
    assert manifest["mounts"]["hardening"]["forceElement"] == "HardeningMount"
    for ident in ("StandardLinearSolidMount", "QuarterCarSLS", "HardeningMount",
                  "QuarterCarHardening"):
        assert (copy / "fmus" / f"{ident}.fmu").is_file()
        assert (copy / "fmus" / "fmi3" / f"{ident}.fmu").is_file()
        assert (copy / "tests" / "regression" / "references" / f"{ident}_ref.csv").is_file()
    curves = copy / "tests" / "regression" / "references" / "transmissibility"
    for name in ("sls_monolithic_multisine", "sls_stitched_stepped-sine",
                 "hardening_monolithic_multisine", "hardening_stitched_stepped-sine"):
        assert (curves / f"{name}.csv").is_file(), name

    # -- the derived reference against the closed form written above
    k_stored = manifest["models"]["StandardLinearSolidMount"]["transfer"]
    T_stored = manifest["models"]["QuarterCarSLS"]["transfer"]
    assert manifest["models"]["HardeningMount"]["linear"] is False
    assert manifest["models"]["QuarterCarHardening"]["transfer"] is None
    rng = np.random.default_rng(3)
    s = 2j * np.pi * np.logspace(-2, 3, 400)
    for _ in range(6):
        p = {"M": 250 * 10 ** rng.uniform(-1, 1), "K": 12000 * 10 ** rng.uniform(-1, 1),
             "Kd": 9000 * 10 ** rng.uniform(-1, 1), "C": 1200 * 10 ** rng.uniform(-1, 1)}
        k = k_sls(s, **p)
        T = k / (p["M"] * s ** 2 + k)
        assert np.max(np.abs(transfer.evaluate(k_stored, s, **p) / k - 1)) < 1e-10
        assert np.max(np.abs(transfer.evaluate(T_stored, s, **p) / T - 1)) < 1e-10

    # -- run, on every assembly
    out = tmp_path / "out"
    out.mkdir()
    r = _mountfmi(copy, "run", "--mount", "sls", "--set", "C=1500", "--set", "Kd=5000",
                  "--out", str(out / "sls.csv"))
    assert "largest error against the exact T(s) derived from QuarterCarSLS" in r.stdout
    rows = _csv(out / "sls.csv")
    assert len(rows) == 200 and all(row["closed_form_magnitude"] for row in rows)
    err = max(abs(float(row["magnitude"]) / float(row["closed_form_magnitude"]) - 1)
              for row in rows)
    assert err < 1e-4, err
    for assembly, method in (("stitched", "stepped-sine"), ("stitched-external", "multisine")):
        r = _mountfmi(copy, "run", "--mount", "sls", "--assembly", assembly, "--method", method,
                      "--freq", "0.5:20:6:log", "--out", str(out / f"sls-{assembly}.csv"))
        rows = _csv(out / f"sls-{assembly}.csv")
        assert max(abs(float(row["magnitude"]) / float(row["closed_form_magnitude"]) - 1)
                   for row in rows) < 2e-3, (assembly, r.stdout)
    r = _mountfmi(copy, "run", "--mount", "hardening", "--out", str(out / "hard.csv"),
                  "--plot", str(out / "hard.png"))
    assert "no closed form: hardening is not linear" in r.stdout
    rows = _csv(out / "hard.csv")
    assert rows and all(row["closed_form_magnitude"] == "" for row in rows)
    assert all(float(row["magnitude"]) > 0 for row in rows)
    r = _mountfmi(copy, "run", "--mount", "hardening", "--assembly", "stitched", "--method",
                  "stepped-sine", "--freq", "0.5:20:4:log", "--out", str(out / "hard-st.csv"))
    assert "no closed form: hardening is not linear" in r.stdout

    # -- sweep: both new mounts at their defaults, and a grid of the linear one
    r = _mountfmi(copy, "sweep", "--mount", "sls", "hardening", "--freq", "0.1:100:60:log",
                  "--jobs", "2", "--out", str(out / "sweep"))
    assert "no closed form: hardening is not linear" in r.stdout
    table = _csv(out / "sweep" / "transmissibility.csv")
    assert {row["mount"] for row in table} == {"sls", "hardening"}
    assert all(bool(row["closed_form_magnitude"]) == (row["mount"] == "sls") for row in table)
    summary = json.loads((out / "sweep" / "summary.json").read_text())
    assert summary["no_closed_form"] == ["no closed form: hardening is not linear"]
    by_mount = {c["mount"]: c for c in summary["curves"]}
    assert by_mount["sls"]["max_magnitude_rel_error"] < 1e-4
    assert by_mount["sls"]["static_stiffness_N_per_m"] == pytest.approx(12000.0)
    assert "no closed form: hardening is not linear" in (out / "sweep" / "summary.md").read_text()
    assert (out / "sweep" / "transmissibility_sls.png").is_file()
    _mountfmi(copy, "sweep", "--mount", "sls", "--vary", "C=600,2400", "--set", "M=300",
              "--method", "linearize", "--no-plots", "--out", str(out / "grid"))
    assert len(_csv(out / "grid" / "transmissibility.csv")) == 2 * 200

    # -- fit: the "measurement" is the run above (C = 1500, Kd = 5000)
    meas = out / "measured.csv"
    meas.write_text("frequency_hz,magnitude,phase_deg\n" + "".join(
        f"{row['frequency_hz']},{row['magnitude']},{row['phase_deg']}\n"
        for row in _csv(out / "sls.csv")))
    _mountfmi(copy, "fit", "--measured", str(meas), "--mount", "sls", "--band", "0.2", "50",
              "--no-plot", "--out", str(out / "fit"))
    fitted = json.loads((out / "fit" / "fit.json").read_text())
    values = fitted["fitted"]
    assert values["C"] == pytest.approx(1500.0, rel=1e-3)
    assert values["Kd"] == pytest.approx(5000.0, rel=1e-3)
    assert values["K"] == pytest.approx(12000.0, rel=1e-3)
    r = _mountfmi(copy, "fit", "--measured", str(meas), "--mount", "hardening",
                  "--out", str(out / "fit-hard"), check=False)
    assert r.returncode == 2 and "no closed form: hardening is not linear" in r.stderr

    # -- SSP and the container FMU of the new mount
    script = f'''
import numpy as np
from pathlib import Path
from mountfmi.cosim import quarter_car, simulate
from mountfmi.cosim.ssp import read_ssp, write_ssp
from mountfmi.excitation import Sine
from mountfmi.cosim import container
a = quarter_car("sls", "stitched", params={{"M": 280.0, "Kd": 7000.0}}, base=Sine(0.01, 2.0))
assert a.component("body").parameters == {{"M": 280.0}}
assert a.component("mount").parameters == {{"Kd": 7000.0}}
p = write_ssp(a, Path({str(out)!r}) / "sls.ssp")
b = read_ssp(p)
r1 = simulate(a, 0.5, ["body.s"], step=1e-3)
r2 = simulate(b, 0.5, ["body.s"], step=1e-3)
assert np.array_equal(r1["body.s"], r2["body.s"]) and np.abs(r1["body.s"]).max() > 1e-4
assert quarter_car("hardening", "monolithic", params={{"d0": 0.05}}).components[0].parameters == {{"d0": 0.05}}
if container.container_available() is None:
    c = container.quarter_car_container(Path({str(out)!r}) / "sls-container.fmu", "sls")
    import fmpy
    res = fmpy.simulate_fmu(str(c), stop_time=0.5, output_interval=0.01)
    assert np.abs(res["body.s"]).max() > 1e-4
print("ssp and container ok")
'''
    assert "ssp and container ok" in _run(copy, "-c", script).stdout

    # -- the test suite in the copy: every regression check that depends on which FMUs
    #    and mounts there are (freshness of every FMU and of the manifest, every FMU's
    #    reference, every mount's reference curves, `regress` on fmus/), and the
    #    catalogue's and the library's tests (they read the catalogue, they list no mount
    #    of their own).  The regression tests that do not depend on the catalogue (a
    #    tampered binary, determinism, rebuilds with fmpy's builder, K off in a rebuild)
    #    run on the repository itself; run again here they would only double the time.
    _run(copy, "-m", "pytest", "tests/regression/test_references.py",
         "tests/regression/test_freshness.py::test_checked_in_fmus_are_fresh",
         "tests/regression/test_regress.py::test_the_checked_in_fmus_pass_fmi2_and_fmi3",
         "tests/test_mounts.py", "tests/modelica/test_library.py",
         "-n", "2", "-p", "no:cacheprovider", "-q", timeout=3600)

    # -- what changed: the library, the FMUs and their references, nothing else
    status = _git("status", "--porcelain", "--untracked-files=all", cwd=copy)
    paths = [line[3:] for line in status.splitlines() if line.strip()]
    assert paths
    allowed = ("modelica/", "fmus/", "tests/regression/references/")
    assert all(p.startswith(allowed) for p in paths), [p for p in paths if not p.startswith(allowed)]
    assert any(p.startswith("modelica/") for p in paths) and "fmus/manifest.json" in paths
    print(f"\nadding a mount end to end: {time.perf_counter() - t0:.0f} s "
          f"(build {t_build:.0f} s)")
