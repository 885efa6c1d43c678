"""The checked-in FMUs against the closed forms of MODELS.md.

- frequency domain: the FMU's own directional derivatives (linearisation) give the
  transmissibility and dynamic stiffness to 1e-8 relative, at the article's parameters
  and at others set through the FMU;
- time domain: a CS steady-state sine response (inputs driven with their exact
  derivatives up to order 3) within 1e-6 of the closed form, and ME through fmpy's
  CVode within 1e-5.
"""
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from mountfmi import closedform, fmu

FMUS = Path(__file__).resolve().parents[2] / "fmus"
QUARTER = {"parallel": "QuarterCarParallel", "series": "QuarterCarSeries",
           "typeI": "QuarterCarTypeI", "typeII": "QuarterCarTypeII"}
ELEMENT = {"parallel": "ParallelMount", "series": "SeriesMount",
           "typeI": "ExtendedSeriesTypeI", "typeII": "ExtendedSeriesTypeII"}
FREQ = np.logspace(-2, 2, 120)
OTHER = {"parallel": dict(M=310.0, K=21000.0, C=650.0),
         "series": dict(M=180.0, K=9000.0, C=2500.0),
         "typeI": dict(M=300.0, K=20000.0, C=800.0, Cd=450.0),
         "typeII": dict(M=220.0, K=12000.0, C=1500.0, Kd=3000.0)}


def _rel(a, b):
    return np.max(np.abs(a - b) / np.abs(b))


@pytest.mark.parametrize("path", sorted(FMUS.glob("*.fmu")) + sorted(FMUS.glob("fmi3/*.fmu")),
                         ids=lambda p: p.relative_to(FMUS).as_posix())
def test_every_fmu_validates(path):
    assert validate_fmu(str(path)) == []


@pytest.mark.parametrize("mount", list(QUARTER))
@pytest.mark.parametrize("which", ["article", "other"])
def test_quarter_car_linearisation_equals_closed_form(mount, which):
    params = {} if which == "article" else OTHER[mount]
    lin = fmu.linearize(FMUS / f"{QUARTER[mount]}.fmu", params)
    T = lin.frequency_response(FREQ, "s_base", "s_body")
    assert _rel(T, closedform.transmissibility(mount, FREQ, **params)) < 1e-8


@pytest.mark.parametrize("mount", list(ELEMENT))
def test_force_element_dynamic_stiffness(mount):
    params = {k: v for k, v in OTHER[mount].items() if k != "M"}
    lin = fmu.linearize(FMUS / f"{ELEMENT[mount]}.fmu", params)
    s = 2j * np.pi * FREQ
    k = closedform.dynamic_stiffness(mount, s, **params)
    # f_a / (s_b - s_a): drive the body flange, base fixed; and the base with body fixed
    assert _rel(lin.frequency_response(FREQ, "s_b", "f_a"), k) < 1e-8
    assert _rel(lin.frequency_response(FREQ, "s_a", "f_a"), -k) < 1e-8
    assert _rel(lin.frequency_response(FREQ, "s_b", "f_b"), -k) < 1e-8


def _settle_time(lin):
    """25 time constants of the slowest decaying mode (e^-25 ~ 1e-11).  The series mount
    and type I have a zero eigenvalue (no static stiffness: body and node float
    together); it only adds a constant offset, which the fit removes."""
    rates = -np.linalg.eigvals(lin.A).real
    rates = rates[rates > 1e-9]
    return 25.0 / rates.min() if rates.size else 0.0


def _fit(t, y, w):
    A = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)])
    c = np.linalg.lstsq(A, y, rcond=None)[0]
    return complex(c[0], c[1])


def _cs_sine_response(path, freq, settle, n_per_period=200, periods=4, amplitude=0.01):
    """Steady-state complex response s_body/s_base from a CS run whose inputs carry their
    exact Taylor coefficients (orders 1..3) over each communication step."""
    loaded = fmu.open_fmu(path)
    inst = fmu.instantiate(loaded, "cs", "sine")
    vr = loaded.vr
    w = 2 * np.pi * freq
    h = 1.0 / (freq * n_per_period)
    n_settle = int(np.ceil(settle / h / n_per_period)) * n_per_period
    n = n_settle + periods * n_per_period
    inst.setupExperiment(tolerance=1e-12, startTime=0.0)
    inst.enterInitializationMode()
    inst.exitInitializationMode()
    y = np.empty(periods * n_per_period)
    for k in range(n):
        t = k * h
        d = [amplitude * w**j * np.sin(w * t + j * np.pi / 2) for j in range(5)]
        inst.setReal([vr["s_base"], vr["v_base"]], [d[0], d[1]])
        for order in (1, 2, 3):
            inst.setRealInputDerivatives([vr["s_base"], vr["v_base"]], [order, order],
                                         [d[order], d[order + 1]])
        inst.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        if k >= n_settle:
            y[k - n_settle] = inst.getReal([vr["s_body"]])[0]
    inst.terminate()
    inst.freeInstance()
    t = (np.arange(n_settle, n) + 1) * h
    return _fit(t, y, w) / amplitude


@pytest.mark.parametrize("mount", list(QUARTER))
def test_cs_steady_state_sine_within_1e6(mount):
    path = FMUS / f"{QUARTER[mount]}.fmu"
    settle = _settle_time(fmu.linearize(path))
    for f in (0.5, 1.27, 5.0, 20.0):
        T = _cs_sine_response(path, f, settle)
        ref = complex(closedform.transmissibility(mount, f))
        assert abs(T - ref) / abs(ref) < 1e-6, (mount, f, abs(T), abs(ref))


class _NoTable:
    def apply(self, t):
        pass


@pytest.mark.parametrize("mount", list(QUARTER))
def test_me_with_cvode_within_1e5(mount):
    """ME through fmpy's CVode, with the inputs evaluated exactly at every right-hand-side
    call (fmpy.simulate_fmu would hold them per output interval: TOOLCHAIN.md)."""
    from fmpy.sundials import CVodeSolver

    path = FMUS / f"{QUARTER[mount]}.fmu"
    f, amp = 1.27, 0.01
    w = 2 * np.pi * f
    settle = _settle_time(fmu.linearize(path))
    loaded = fmu.open_fmu(path, need="me")
    model = fmu.instantiate(loaded, "me", "cvode")
    vr = loaded.vr
    nx = len(loaded.md.derivatives)
    model.setupExperiment(startTime=0.0)
    model.enterInitializationMode()
    model.exitInitializationMode()
    model.enterContinuousTimeMode()

    def set_time(t):
        model.setTime(t)
        model.setReal([vr["s_base"], vr["v_base"]], [amp * np.sin(w * t), amp * w * np.cos(w * t)])

    def nominals(ptr, n):
        np.ctypeslib.as_array(ptr, (n,))[:] = 1e-4  # states are ~1e-2 m: tight absolute tolerance

    solver = CVodeSolver(nx=nx, nz=0, get_x=model.getContinuousStates,
                         set_x=model.setContinuousStates, get_dx=model.getDerivatives,
                         get_z=model.getEventIndicators, get_nominals=nominals,
                         set_time=set_time, input=_NoTable(), startTime=0.0,
                         maxStep=0.01, relativeTolerance=1e-10, maxNumSteps=100000)
    n_per, periods = 100, 4
    n_settle = int(np.ceil(settle * f)) * n_per
    t_out = (n_settle + np.arange(1, periods * n_per + 1)) / (f * n_per)
    y = []
    t = 0.0
    for t_next in np.concatenate([[n_settle / (f * n_per)], t_out]):
        _, _, t = solver.step(t, t_next)
        set_time(t)
        y.append(model.getReal([vr["s_body"]])[0])
    T = _fit(t_out, np.array(y[1:]), w) / amp
    ref = complex(closedform.transmissibility(mount, f))
    assert abs(T - ref) / abs(ref) < 1e-5, (abs(T), abs(ref))
    del solver
    model.terminate()
    model.freeInstance()


def test_parameter_change_before_initialisation_changes_every_dependent_equation():
    # K appears in the spring of the mount *and* in the guards; a changed K must move the
    # resonance, which it only does if every use of K follows the parameter.
    path = FMUS / "QuarterCarParallel.fmu"
    lin = fmu.linearize(path, {"K": 4 * 16000.0})
    fn = np.abs(np.linalg.eigvals(lin.A)).max() / (2 * np.pi)
    assert abs(fn - 2 * np.sqrt(16000 / 250) / (2 * np.pi)) < 1e-9


def test_binaries_need_only_the_c_library(tmp_path):
    import subprocess
    import zipfile
    for path in sorted(FMUS.glob("*.fmu")):
        with zipfile.ZipFile(path) as z:
            so = [n for n in z.namelist() if n.endswith(".so")]
            assert so == [f"binaries/linux64/{path.stem}.so"]
            target = tmp_path / f"{path.stem}.so"
            target.write_bytes(z.read(so[0]))
        out = subprocess.run(["readelf", "-d", str(target)], capture_output=True, text=True).stdout
        needed = {line.split("[")[1].split("]")[0] for line in out.splitlines() if "(NEEDED)" in line}
        assert needed <= {"libm.so.6", "libc.so.6"}, (path.name, needed)
