"""The FMUs under a generic importer's plain Jacobi loop, not the project's master.

The loop below is what a generic FMI 2 importer does (PyFMI's Master, for one), written
with fmpy's low-level FMU2Slave and nothing from `mountfmi.cosim`:

    for every macro step t_k -> t_k + h:
        for each connection: fmi2SetReal(destination input, source output read at t_k)
            and, with extrapolation order 1, fmi2SetRealInputDerivatives(order 1) from the
            source's fmi2GetRealOutputDerivatives(order 1) read at t_k
        fmi2DoStep on every FMU
        read every coupling output and its output derivative (at t_k + h)

on the stitched quarter car BaseExcitation -> <mount> -> Body (base s, v -> mount s_a, v_a;
body s, v -> mount s_b, v_b; mount f_b -> body f).  Every input uses the previous
communication point's values, so the body -> mount -> body loop is no algebraic loop.

The reference is independent of every FMU's numerics: the exact zero-state response of
the closed-form T(s) = k(s)/(M s^2 + k(s)) (the catalogue's, derived by the exporter from
each linear mount's equations; tests/test_mounts.py checks it against the article's hand
forms) to the base sine switched on at t = 0,
computed with the matrix exponential of the transfer function's state space augmented by
the sine's oscillator (exact on the grid, repeated poles such as the series mount's
critically damped double pole at -8 1/s included).  That this is the system the FMUs model
is checked against the monolithic QuarterCar<Mount> FMUs, driven by the exact sine.

Error measure: max over the grid t in [0, 3 s] of |s_body - s_exact| / amplitude, at
h = 4, 2, 1 ms; observed order log2(e(h) / e(h/2)).  Asserted: extrapolation order 1 is
second order (>= 1.8) and order 0 first order (0.8 ... 1.2) for all five mounts at the
article's parameters (the FMUs' defaults: M = 250 kg, K = 16 kN/m, C = Cd = 1000 N s/m,
Kd = 8 kN/m) at 1.27 Hz (natural frequency) and 5 Hz.

Before the runtime re-expanded the inputs at the end of a doStep (outputs after doStep came
from the held input value), order 1 coupled at first order only and at 1.27 Hz was no
better than order 0 (series mount: 1.11e-2 against 8.43e-3 at h = 1 ms); with it,
2.0e-4.  `pytest -s` prints the figures.
"""
from __future__ import annotations

import functools

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.signal import tf2ss

from mountfmi import mounts
from mountfmi.export import package
from mountfmi.fmu import instantiate, open_fmu

FMUS = package.DEFAULT_OUT
AMP = 0.01          # m, the BaseExcitation default
STOP = 3.0          # s: the transient from rest and a few periods
STEPS = (4e-3, 2e-3, 1e-3)
TOLERANCE = 1e-10   # fmi2SetupExperiment; the FMUs' own integration error is far below the
                    # coupling error (the errors agree to 9 digits for 1e-8 ... 1e-12)
FREQS = (1.27, 5.0)
ORDER_1_MIN = 1.8
ORDER_0_BAND = (0.8, 1.2)

#: The linear mounts of the catalogue (the reference is their exact T(s)) -> force element.
MOUNT_FMU = {m.name: m.force_element for m in mounts.catalogue(FMUS)
             if not m.no_closed_form and m.force_element}

# (source FMU, output) -> (destination FMU, input); "mount" is the mount FMU
CONNECTIONS = [("base", "s", "mount", "s_a"), ("base", "v", "mount", "v_a"),
               ("body", "s", "mount", "s_b"), ("body", "v", "mount", "v_b"),
               ("mount", "f_b", "body", "f")]


# --------------------------------------------------------------------- the reference

def transfer_function(mount: str):
    """(num, den) of T(s) at the FMUs' defaults: the exact T(s) of the catalogue."""
    m = mounts.get(mount, FMUS)
    return m.polynomials(**m.defaults)


def exact_body_position(mount: str, f: float, t: np.ndarray) -> np.ndarray:
    """Zero-state response of T(s) to AMP sin(2 pi f t), t >= 0, on the uniform grid t."""
    a, b, c, d = tf2ss(*transfer_function(mount))
    n, w = a.shape[0], 2 * np.pi * f
    big = np.zeros((n + 2, n + 2))
    big[:n, :n], big[:n, n] = a, b[:, 0]
    big[n, n + 1], big[n + 1, n] = 1.0, -w * w   # (y, y'): the sine's oscillator
    x = np.zeros(n + 2)
    x[n + 1] = AMP * w                           # y(0) = 0, y'(0) = AMP w
    row = np.concatenate([c[0], [d[0, 0], 0.0]])
    phi = expm(big * (t[1] - t[0]))
    out = np.empty(len(t))
    for k in range(len(t)):
        out[k] = row @ x
        x = phi @ x
    return out


# ------------------------------------------------------------ the generic importer

def _start(name: str, instance_name: str):
    loaded = open_fmu(FMUS / f"{name}.fmu")
    inst = instantiate(loaded, "cs", instance_name)
    inst.setupExperiment(tolerance=TOLERANCE, startTime=0.0)
    inst.enterInitializationMode()
    return loaded, inst


def jacobi(mount: str, f: float, h: float, order: int) -> tuple[np.ndarray, np.ndarray]:
    """(t, body s) of the plain Jacobi loop with input extrapolation `order` (0 or 1)."""
    fmus = {"base": _start("BaseExcitation", "base"), "mount": _start(MOUNT_FMU[mount], "mount"),
            "body": _start("Body", "body")}
    vr = {key: loaded.vr for key, (loaded, _) in fmus.items()}
    inst = {key: i for key, (_, i) in fmus.items()}
    inst["base"].setReal([vr["base"]["frequency"]], [f])
    for i in inst.values():
        i.exitInitializationMode()
    outputs = {key: [o for s, o, _, _ in CONNECTIONS if s == key] for key in inst}

    def read():
        """{(fmu, output): (value, first derivative or None)} at the current time."""
        got = {}
        for key, names in outputs.items():
            refs = [vr[key][n] for n in names]
            values = inst[key].getReal(refs)
            ders = (inst[key].getRealOutputDerivatives(refs, [1] * len(refs)) if order
                    else [None] * len(refs))
            got.update({(key, n): (v, dv) for n, v, dv in zip(names, values, ders)})
        return got

    def set_inputs(got, connections):
        """Per destination FMU: its inputs, then (order 1) their first derivatives."""
        for dst in inst:
            mine = [(got[(src, out)], vr[dst][inp]) for src, out, d, inp in connections
                    if d == dst]
            if not mine:
                continue
            refs = [ref for _, ref in mine]
            inst[dst].setReal(refs, [value for (value, _), _ in mine])
            if order:
                inst[dst].setRealInputDerivatives(refs, [1] * len(refs),
                                                  [der for (_, der), _ in mine])

    # consistent values at t = 0 (what an importer's initialization does): the mount's
    # inputs from base and body, then the body's force from the mount
    set_inputs(read(), CONNECTIONS[:4])
    set_inputs(read(), CONNECTIONS[4:])
    n = int(round(STOP / h))
    t = np.arange(n + 1) * h
    s = np.empty(n + 1)
    got = read()
    s[0] = got[("body", "s")][0]
    for k in range(n):
        set_inputs(got, CONNECTIONS)
        for i in inst.values():
            i.doStep(t[k], h)
        got = read()
        s[k + 1] = got[("body", "s")][0]
    for i in inst.values():
        i.terminate()
        i.freeInstance()
    return t, s


@functools.lru_cache(maxsize=None)
def errors(mount: str, f: float, order: int) -> np.ndarray:
    """max |s_body - exact| / AMP at each of STEPS."""
    e = []
    for h in STEPS:
        t, s = jacobi(mount, f, h, order)
        e.append(np.max(np.abs(s - exact_body_position(mount, f, t))) / AMP)
    e = np.array(e)
    print(f"\n{MOUNT_FMU[mount]} {f} Hz extrapolation {order}: errors "
          + ", ".join(f"h={h * 1e3:g} ms {v:.3e}" for h, v in zip(STEPS, e))
          + f"; orders {np.round(observed_orders(e), 3).tolist()}")
    return e


def observed_orders(e: np.ndarray) -> np.ndarray:
    return np.log2(e[:-1] / e[1:])


# ------------------------------------------------------------------------- the tests

@pytest.mark.parametrize("mount", list(MOUNT_FMU))
def test_reference_is_the_monolithic_quarter_car(mount):
    """The exact response is the system of the FMUs: QuarterCar<Mount>, one FMU, driven by
    the exact sine (value and derivatives up to order 3 at every step), agrees to 1e-7 of
    AMP (measured <= 3e-9), 260 times below the smallest coupling error measured (2.6e-5,
    type I at 1.27 Hz, h = 1 ms, order 1)."""
    h = 1e-3
    for f in FREQS:
        loaded, qc = _start(mounts.get(mount, FMUS).quarter_car, "quarter-car")
        qc.exitInitializationMode()
        w = 2 * np.pi * f
        n = int(round(STOP / h))
        t = np.arange(n + 1) * h
        s = np.empty(n + 1)
        refs = [loaded.vr["s_base"], loaded.vr["v_base"]]
        for k in range(n + 1):
            ph = w * t[k]
            y = AMP * np.array([np.sin(ph), w * np.cos(ph), -w * w * np.sin(ph),
                                -w ** 3 * np.cos(ph), w ** 4 * np.sin(ph)])
            qc.setReal(refs, [y[0], y[1]])
            s[k] = qc.getReal([loaded.vr["s_body"]])[0]
            if k == n:
                break
            for o in (1, 2, 3):
                qc.setRealInputDerivatives(refs, [o, o], [y[o], y[o + 1]])
            qc.doStep(t[k], h)
        qc.terminate()
        qc.freeInstance()
        err = np.max(np.abs(s - exact_body_position(mount, f, t))) / AMP
        assert err < 1e-7, (mount, f, err)


@pytest.mark.parametrize("f", FREQS)
@pytest.mark.parametrize("mount", list(MOUNT_FMU))
def test_jacobi_with_first_derivatives_is_second_order(mount, f):
    e = errors(mount, f, 1)
    orders = observed_orders(e)
    assert np.all(orders >= ORDER_1_MIN), (MOUNT_FMU[mount], f, e, orders)


@pytest.mark.parametrize("f", FREQS)
@pytest.mark.parametrize("mount", list(MOUNT_FMU))
def test_jacobi_without_derivatives_is_first_order(mount, f):
    """The reference point: held inputs couple at first order."""
    e = errors(mount, f, 0)
    orders = observed_orders(e)
    assert np.all((orders >= ORDER_0_BAND[0]) & (orders <= ORDER_0_BAND[1])), \
        (MOUNT_FMU[mount], f, e, orders)


def test_series_mount_derivatives_help_at_the_natural_frequency():
    """The issue's configuration (series mount, 1.27 Hz, h = 1 ms): order 1 must beat
    order 0 by far, not lose to it (measured 2.0e-4 against 8.4e-3; 1.1e-2 with the
    runtime that computed the outputs after doStep from the held inputs)."""
    e0, e1 = errors("series", 1.27, 0), errors("series", 1.27, 1)
    assert e1[-1] < e0[-1] / 10, (e0, e1)
