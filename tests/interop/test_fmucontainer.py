"""A master that is not ours: Renault's FMU Manipulation Toolbox (PyPI, pinned in the
`test` extra).

* `fmucontainer` builds the stitched quarter car (BaseExcitation -> mount -> Body, the
  links of `mountfmi.cosim.container.QUARTER_CAR_CONNECTIONS`) of every mount of the catalogue
  into one container FMU, FMI 2 from fmus/ and FMI 3 from fmus/fmi3/, at two internal steps
  h = 2 ms and 1 ms.  Its container is a Jacobi master without input derivatives, so the
  coupling is first order in h.  fmpy runs each container; |T| is the body's steady-state
  amplitude over the base's at 2 Hz, and the Richardson extrapolation 2 |T|(1 ms) -
  |T|(2 ms) must match the catalogue's closed form within BOUND.  K one percent off (a
  container parameter, `-auto-parameter`) must leave it.
* `fmutool -check` (the toolbox's XSD and semantic checks) finds every FMU compliant.

Measured here (relative error of |T| against the closed form, identical for the FMI 2 and
FMI 3 containers):

    mount     h = 2 ms    h = 1 ms    extrapolated   K + 1 %, extrapolated
    parallel  +2.672e-2   +1.328e-2   -1.72e-4       +1.14e-2
    series    -8.367e-3   -4.117e-3   +1.33e-4       +3.10e-3
    typeI     +1.086e-2   +5.420e-3   -2.47e-5       +3.43e-3
    typeII    -6.583e-3   -3.233e-3   +1.16e-4       +5.43e-3
    typeIII   +9.546e-3   +4.785e-3   +2.41e-5       +3.73e-3

BOUND = 5e-4: 2.9 times the largest extrapolated error, 6 times below the smallest
error K + 1 % makes (the series mount's |T| moves by only 3e-3 per 1 % of K at 2 Hz).

The builder warns once per container: "Loop of links through the embedded FMU
'Body.fmu': it is initialized without the values its inputs get from the loop."
fmucontainer 2.0 finds loops in the graph of FMUs (an edge for every link, whatever the
ModelStructure says: `container/builder.py`, `_link_graph`, `initialization_order`), so
mount <-> body is a loop there for any FMU, and the warning cannot go.  What the
InitialUnknowns dependencies decide is whether the cut is harmless: listed first, Body is
cut, and its coupling outputs s and v depend at initialization on no input (only on their
start values), so nothing the loop would deliver is missing.  That is asserted.
"""
from __future__ import annotations

import functools
import logging
import shutil
import subprocess
import sys
from pathlib import Path

import fmpy
import pytest
from interop_helpers import edited_copy

from mountfmi import data, mounts
from mountfmi.cosim.container import QUARTER_CAR_CONNECTIONS
from mountfmi.estimate import sine_fit

fmt = pytest.importorskip("fmu_manipulation_toolbox")
from fmu_manipulation_toolbox import checker as fmt_checker  # noqa: E402
from fmu_manipulation_toolbox.assembly import Assembly  # noqa: E402
from fmu_manipulation_toolbox.checker import get_checkers  # noqa: E402
from fmu_manipulation_toolbox.operations import FMU  # noqa: E402

FMU_DIR = data.fmu_dir()
FREQ = 2.0            # Hz: |T| moves by >= 3e-3 per 1 % of K for every mount
FADE = 1.0            # s: the base sine fades in (C^3), a small start-up transient
STOP = 12.0           # s: type II's slowest pole, -0.92 1/s, has decayed by 1e-4 at 10 s
WINDOW = 2.0          # s fitted at the end (four periods)
STEPS = (2e-3, 1e-3)  # the containers' fixed internal steps
OUTPUT_INTERVAL = 2e-2  # a multiple of both: the container steps inside a doStep
BOUND = 5e-4
LOOP_WARNING = "Loop of links through the embedded FMU"

VERSIONS = {2: FMU_DIR, 3: FMU_DIR / "fmi3"}
CASES = [(m, v) for v in VERSIONS for m in mounts.names(FMU_DIR)]


class _Records(logging.Handler):
    def __init__(self, level):
        super().__init__(level)
        self.messages: list[str] = []

    def emit(self, record):
        self.messages.append(record.getMessage())


def _capture(level=logging.WARNING):
    handler = _Records(level)
    logging.getLogger("fmu_manipulation_toolbox").addHandler(handler)
    return handler


def _release(handler):
    logging.getLogger("fmu_manipulation_toolbox").removeHandler(handler)


def _description(files: dict[str, str], k: float | None = None) -> str:
    """fmucontainer's CSV for the stitched quarter car: Body listed first (it is where
    the builder cuts the mount <-> body loop), every output of the FMUs either linked or
    exposed, the base sine at FREQ fading in over FADE."""
    base, element, body = files["base"], files["mount"], files["body"]
    rows = ["rule;from_fmu;from_port;to_fmu;to_port",
            f"FMU;{body};;;", f"FMU;{element};;;", f"FMU;{base};;;"]
    for src, dst in QUARTER_CAR_CONNECTIONS:
        (sc, sv), (dc, dv) = src.split("."), dst.split(".")
        rows.append(f"LINK;{files[sc]};{sv};{files[dc]};{dv}")
    rows += [f"OUTPUT;{body};s;;body_s", f"OUTPUT;{base};s;;base_s",
             f"OUTPUT;{body};a;;body_a", f"OUTPUT;{base};a;;base_a",
             f"OUTPUT;{element};f_a;;mount_f_a",
             f"START;{base};frequency;{FREQ!r};", f"START;{base};fade_in;{FADE!r};"]
    return "\n".join(rows) + "\n"


def build(mount: str, version: int, step: float, work: Path) -> tuple[Path, list[str], dict]:
    """(container FMU, the builder's warnings, component role -> FMU file name)."""
    d = VERSIONS[version]
    names = mounts.get(mount, d).fmus("stitched")
    files = dict(zip(("base", "mount", "body"), (f"{n}.fmu" for n in names)))
    work.mkdir(parents=True)
    for f in files.values():
        shutil.copy(d / f, work / f)
    (work / "QuarterCar.csv").write_text(_description(files))
    handler = _capture()
    try:
        Assembly("QuarterCar.csv", default_step_size=step, default_auto_link=False,
                 default_auto_input=False, default_auto_output=False,
                 default_auto_parameter=True, fmu_directory=work).make_fmu(fmi_version=version)
    finally:
        _release(handler)
    return work / "QuarterCar.fmu", handler.messages, files


def transmissibility(path: Path, start_values: dict | None = None) -> float:
    """|T| of a container run by fmpy: body over base amplitude, last WINDOW seconds."""
    r = fmpy.simulate_fmu(str(path), stop_time=STOP, output_interval=OUTPUT_INTERVAL,
                          output=["body_s", "base_s"], start_values=start_values or {})
    last = r["time"] >= STOP - WINDOW - 1e-9
    t = r["time"][last]
    return (sine_fit(t, r["body_s"][last], FREQ).amplitude
            / sine_fit(t, r["base_s"][last], FREQ).amplitude)


def _loop_inputs_of_cut(files: dict, work: Path) -> list[str]:
    """The Body's coupling outputs (s, v) that depend at initialization on one of its
    inputs (should be none: then cutting the loop at the Body loses nothing)."""
    md = fmpy.read_model_description(str(work / files["body"]))
    coupled = {src.split(".")[1] for src, _ in QUARTER_CAR_CONNECTIONS
               if src.startswith("body.")}
    bad = []
    for u in md.initialUnknowns:
        if u.variable.name in coupled:
            if u.dependencies is None or any(d.causality == "input" for d in u.dependencies):
                bad.append(u.variable.name)
    return bad


@pytest.mark.parametrize("mount, version", CASES, ids=lambda x: str(x))
def test_fmucontainer_quarter_car_matches_the_closed_form(tmp_path, mount, version):
    m = mounts.get(mount, VERSIONS[version])
    p = m.defaults
    exact = abs(m.transmissibility(FREQ, **p))
    T, T_off = {}, {}
    for h in STEPS:
        path, warnings, files = build(mount, version, h, tmp_path / f"h{h:g}")
        loops = [w for w in warnings if LOOP_WARNING in w]
        assert warnings == loops and len(loops) == 1, warnings
        assert f"'{files['body']}'" in loops[0]            # cut at the Body ...
        assert not _loop_inputs_of_cut(files, tmp_path / f"h{h:g}")   # ... harmlessly
        T[h] = transmissibility(path)
        T_off[h] = transmissibility(path, {f"{Path(files['mount']).stem.lower()}.K":
                                           1.01 * p["K"]})
    extrapolated = 2 * T[STEPS[1]] - T[STEPS[0]]
    off = 2 * T_off[STEPS[1]] - T_off[STEPS[0]]
    print(f"\n{mount} FMI {version}: " + ", ".join(f"h={h:g}: {T[h] / exact - 1:+.3e}"
                                                     for h in STEPS)
          + f", extrapolated {extrapolated / exact - 1:+.3e}, K+1%: {off / exact - 1:+.3e}")
    # first order: halving h halves the error
    assert 1.9 < (T[STEPS[0]] - exact) / (T[STEPS[1]] - exact) < 2.1
    assert abs(extrapolated / exact - 1) < BOUND
    assert abs(off / exact - 1) > BOUND


# -------------------------------------------------------------------- fmutool -check

class _SchemasOnce:
    """xmlschema for the toolbox's checker, each XSD read once for all FMUs (the
    checks are unchanged; reading the FMI schemas anew was two thirds of their time)."""
    import xmlschema as _xs
    XMLSchema = staticmethod(functools.lru_cache(maxsize=None)(_xs.XMLSchema))


def fmutool_check(path: Path) -> list[str]:
    """The errors `fmutool -input <path> -check` logs: the same checkers, in process."""
    handler = _capture(logging.ERROR)
    try:
        with FMU(str(path)) as fmu:
            for check in get_checkers():
                fmu.apply_operation(check(), None)
    finally:
        _release(handler)
    return handler.messages


FMUS = sorted(FMU_DIR.glob("*.fmu")) + sorted((FMU_DIR / "fmi3").glob("*.fmu"))


@pytest.mark.parametrize("path", FMUS, ids=lambda p: f"{p.parent.name}-{p.stem}")
def test_fmutool_check_passes(monkeypatch, path):
    monkeypatch.setattr(fmt_checker, "xmlschema", _SchemasOnce)
    assert fmutool_check(path) == []


@pytest.mark.parametrize("sub", ["", "fmi3"])
def test_the_fmutool_command_passes(sub):
    """The command line itself, once per FMI version (exit status 0, "compliant")."""
    exe = Path(sys.executable).with_name("fmutool")
    r = subprocess.run([str(exe), "-input", str(FMU_DIR / sub / "SeriesMount.fmu"), "-check"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "seems to be compliant" in r.stdout + r.stderr


def test_fmutool_check_bites(tmp_path, monkeypatch):
    """Two variables of one name are an error to it (FMI 2.0 2.2.7)."""
    monkeypatch.setattr(fmt_checker, "xmlschema", _SchemasOnce)
    bad = edited_copy(FMU_DIR / "Body.fmu", tmp_path / "Body.fmu",
                      lambda md: md.replace(b'name="mass.flange_a.s"', b'name="mass.s"', 1))
    errors = fmutool_check(bad)
    assert any("Name 'mass.s' is used by several variables" in e for e in errors), errors
