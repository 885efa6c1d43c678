"""Ride comfort: ISO 2631-1 Wk and RMS responses to ISO 8608 roads.

* Wk against the weighting factors printed in ISO 2631-1:1997 Table 3 (principal
  weighting Wk, one-third-octave band centres 0.1-400 Hz; transcribed here, the
  standard's reference values) to one unit of the table's last digit, plus the
  defining properties of the band-limiting Butterworth sections and the step;
* the time-domain Wk filter (weight_signal) against |Wk| on sines;
* the exact frequency-domain RMS (integral of |H|^2 G) against an independent
  computation: the steady-state covariance of a hand-derived state-space model driven by
  the road's white velocity (Lyapunov equation, no frequency integral), weighted
  acceleration included by appending Wk's state space;
* the FMU driven by a generated ISO 8608 road in the time domain (co-simulation master,
  exact input derivatives) against the line sum (Parseval over one road period, 1e-3)
  and the exact integral (5 %: a finite record of a line spectrum with 0.2 Hz spacing);
  the same road made by the road source FMU (BaseRoad) gives the same run;
* the road's time-signal PSD against the ISO 8608 formula is tested in
  tests/test_excitation.py::test_iso8608_welch_matches_formula (not repeated here).
"""
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import linalg, signal

from mountfmi import fmu
from mountfmi.vehicle import comfort, twomass
from mountfmi.cosim.assembly import AssemblyError
from mountfmi.excitation import ISO8608_GD0, ISO8608Road, Sine
from test_twomass import two_mass_fmus

# ISO 2631-1:1997 Table 3, Wk, factors x 1000, at the nominal band centres [Hz]
TABLE3 = [(0.1, "31.2"), (0.125, "48.6"), (0.16, "79.0"), (0.2, "121"), (0.25, "182"),
          (0.315, "263"), (0.4, "352"), (0.5, "418"), (0.63, "459"), (0.8, "477"),
          (1.0, "482"), (1.25, "484"), (1.6, "494"), (2.0, "531"), (2.5, "631"),
          (3.15, "804"), (4.0, "967"), (5.0, "1039"), (6.3, "1054"), (8.0, "1036"),
          (10.0, "988"), (12.5, "902"), (16.0, "768"), (20.0, "636"), (25.0, "513"),
          (31.5, "405"), (40.0, "314"), (50.0, "246"), (63.0, "186"), (80.0, "132"),
          (100.0, "88.7"), (125.0, "54.0"), (160.0, "28.5"), (200.0, "15.2"),
          (250.0, "7.90"), (315.0, "3.98"), (400.0, "1.95")]


@pytest.mark.parametrize("f,printed", TABLE3)
def test_wk_equals_iso_2631_table(f, printed):
    unit = 10.0 ** -(len(printed.split(".")[1]) if "." in printed else 0)
    assert abs(abs(comfort.wk(f)) * 1000 - float(printed)) <= unit


def test_wk_shape():
    f = np.geomspace(0.5, 50, 20001)
    w = np.abs(comfort.wk(f))
    i = int(np.argmax(w))
    assert 5.5 < f[i] < 7.0 and 1.04 < w[i] < 1.06  # peak near 6 Hz
    Hh, Hl, Ht, Hs = comfort.wk_sections()
    val = lambda sec, fr: abs(np.polyval(sec[0], 2j * np.pi * fr) / np.polyval(sec[1], 2j * np.pi * fr))
    assert val(Hh, 0.4) == pytest.approx(2**-0.5, rel=1e-12)  # Butterworth -3 dB points
    assert val(Hl, 100.0) == pytest.approx(2**-0.5, rel=1e-12)
    assert val(Hs, 1e-6) == pytest.approx((2.37 / 3.35) ** 2, rel=1e-9)  # step 0.5 -> 1
    assert val(Hs, 1e6) == pytest.approx(1.0, rel=1e-6)
    assert val(Ht, 1e-6) == pytest.approx(1.0, rel=1e-9)
    assert val(Ht, 1e4) * 1e4 == pytest.approx(12.5, rel=1e-3)  # 1/f above 12.5 Hz
    num, den = comfort.wk_polynomials()
    s = 2j * np.pi * f
    assert np.max(np.abs(np.polyval(num, s) / np.polyval(den, s) / comfort.wk(f) - 1)) < 1e-9


@pytest.mark.parametrize("f", [0.5, 1.0, 6.3, 16.0])
def test_time_domain_weighting_of_a_sine(f):
    dt = 1e-3
    t = np.arange(0.0, 20.0, dt)
    y = comfort.weight_signal(np.sin(2 * np.pi * f * t), dt)
    sel = t > 8.0
    A = np.column_stack([np.sin(2 * np.pi * f * t[sel]), np.cos(2 * np.pi * f * t[sel])])
    c = np.linalg.lstsq(A, y[sel], rcond=None)[0]
    # linear interpolation of the input between samples: error ~ (w dt)^2 / 12
    bound = 2 * (2 * np.pi * f * dt) ** 2 / 12 + 1e-6
    assert abs(complex(c[0], c[1]) / comfort.wk(f) - 1) < bound


def test_comfort_reaction():
    assert comfort.comfort_reaction(0.2) == "not uncomfortable"
    assert comfort.comfort_reaction(0.55) == "a little uncomfortable / fairly uncomfortable"
    assert comfort.comfort_reaction(3.0) == "extremely uncomfortable"


# ----------------------------------------------------------------- exact RMS vs Lyapunov

def _state_space(mount, M=250.0, K=16000.0, C=1000.0, Kd=8000.0, m_u=40.0, kt=200000.0):
    """Hand-derived model with the road velocity u as input (tyre damping 0), states
    relative to the road. Outputs: a_body, travel, f_tyre."""
    if mount == "parallel":  # z = [x - r, x', w - r, w']
        A = np.array([[0, 1, 0, 0],
                      [-K / M, -C / M, K / M, C / M],
                      [0, 0, 0, 1],
                      [K / m_u, C / m_u, -(K + kt) / m_u, -C / m_u]])
        B = np.array([[-1.0], [0], [-1.0], [0]])
        Cy = np.array([A[1], [1, 0, -1, 0], [0, 0, -kt, 0]])
    else:  # type II, z = [x - r, x', xd - r, w - r, w']
        A = np.array([[0, 1, 0, 0, 0],
                      [-K / M, 0, K / M, 0, 0],
                      [K / C, 0, -(K + Kd) / C, Kd / C, 1],
                      [0, 0, 0, 0, 1],
                      [K / m_u, 0, -K / m_u, -kt / m_u, 0]])
        B = np.array([[-1.0], [0], [-1.0], [-1.0], [0]])
        Cy = np.array([A[1], [1, 0, 0, -1, 0], [0, 0, 0, -kt, 0]])
    return A, B, Cy


def _lyapunov_rms(A, B, Cy, G_u):
    """RMS of each output for white u with one-sided PSD G_u (intensity G_u / 2); the
    weighted acceleration from the Wk state space appended to output 0."""
    aw, bw, cw, dw = signal.tf2ss(*comfort.wk_polynomials())
    assert np.allclose(dw, 0)
    n, nw = A.shape[0], aw.shape[0]
    Aa = np.block([[A, np.zeros((n, nw))], [bw @ Cy[:1], aw]])
    Ba = np.vstack([B, np.zeros((nw, 1))])
    P = linalg.solve_continuous_lyapunov(Aa, -Ba @ Ba.T * (G_u / 2))
    Ca = np.vstack([np.hstack([Cy, np.zeros((3, nw))]), np.hstack([np.zeros((1, n)), cw])])
    return np.sqrt(np.diag(Ca @ P @ Ca.T))


@pytest.mark.parametrize("mount", ["parallel", "typeII"])
def test_exact_rms_equals_lyapunov(mount):
    v, cls = 20.0, "C"
    # a very wide band: the n^-2 road is white in velocity, G_u = 4 pi^2 Gd(n0) n0^2 v
    road = ISO8608Road(cls, v, n_min=1e-5, n_max=1000.0, dn=1.0)
    G_u = 4 * math.pi**2 * ISO8608_GD0[cls] * 0.1**2 * v
    params = dict(C=1000.0, ct=0.0) if mount == "parallel" else dict(C=1000.0, Kd=8000.0, ct=0.0)
    got = comfort.ride_metrics(road, mount=mount, points=400001, **params)
    ref = _lyapunov_rms(*_state_space(mount), G_u)
    assert got.rms_acceleration == pytest.approx(ref[0], rel=1e-4)
    assert got.rms_travel == pytest.approx(ref[1], rel=1e-4)
    assert got.rms_tyre_load == pytest.approx(ref[2], rel=1e-4)
    assert got.weighted_rms_acceleration == pytest.approx(ref[3], rel=1e-4)
    assert got.tyre_load_ratio == pytest.approx(ref[2] / (290.0 * 9.81), rel=1e-4)


# ----------------------------------------------------------------- FMU, time domain

@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    return two_mass_fmus(tmp_path_factory, [twomass.fmu_name(m) for m in twomass.two_mass_mounts()])


def test_fmu_frf_gives_the_closed_form_metrics(fmus):
    road = ISO8608Road("D", 15.0)
    p = dict(C=1500.0, Kd=4000.0)
    a = comfort.ride_metrics(road, comfort.frf_from_linearization(
        fmu.linearize(fmus["TwoMassQuarterCarTypeII"], p)))
    b = comfort.ride_metrics(road, mount="typeII", **p)
    for name in ("weighted_rms_acceleration", "rms_travel", "rms_tyre_load", "rms_body"):
        assert getattr(a, name) == pytest.approx(getattr(b, name), rel=1e-10)
    assert "FMU" in a.method and "closed form" in b.method


METRICS = ("weighted_rms_acceleration", "rms_acceleration", "rms_travel", "rms_tyre_load")


@pytest.mark.parametrize("mount", twomass.two_mass_mounts())
def test_time_domain_equals_frequency_domain(fmus, mount):
    # dn = 0.01 cycles/m: 282 lines, road period 5 s at 20 m/s (a short test record)
    road = ISO8608Road("C", 20.0, dn=0.01, seed=1)
    t, values, window = comfort.simulate_road(fmus[twomass.fmu_name(mount)], road,
                                              settle=8.0, periods=1, step=1e-3)
    td = comfort.time_metrics(t, values, window)
    frf = comfort.closed_form_frf(mount)
    lines = comfort.line_metrics(road, frf)
    exact = comfort.ride_metrics(road, frf)
    for name in METRICS:
        # Parseval over one period of the periodic steady state: the weighted
        # acceleration carries the (w dt)^2/12 error of the sampled Wk filter
        assert getattr(td, name) == pytest.approx(getattr(lines, name), rel=1e-3), name
        # a finite line spectrum (df = 0.2 Hz) against the continuous PSD
        assert getattr(td, name) == pytest.approx(getattr(exact, name), rel=0.05), name


def test_the_road_source_fmu_drives_the_car_with_the_same_road(fmus):
    """simulate_road(road_fmu=BaseRoad.fmu): the road is a second FMU of the co-simulation
    (its s, v into s_road, v_road), made from class, speed, band and seed: the car's
    outputs are those of the harness road as an external input to 1e-6 of each range
    (measured 4.0e-7: the two ways of following the road over a 1 ms step, the exact
    Taylor polynomial of the harness road and the cubic through the source FMU's s, v
    and output derivatives, differ by (w h)^4 terms of its 57 Hz lines: 1.5e-9 at a
    quarter of the step), the metrics to
    1e-6; a signal that is not a road is refused."""
    road = ISO8608Road("C", 20.0, dn=0.01, seed=1)
    car = fmus[twomass.fmu_name("typeII")]
    road_fmu = Path(__file__).resolve().parents[2] / "fmus" / "BaseRoad.fmu"
    t, ext, window = comfort.simulate_road(car, road, settle=8.0, periods=1, step=1e-3)
    t2, own, window2 = comfort.simulate_road(car, road, settle=8.0, periods=1, step=1e-3,
                                             road_fmu=road_fmu)
    assert np.array_equal(t, t2) and window == window2
    for name in ext:
        span = np.ptp(ext[name])
        assert np.max(np.abs(own[name] - ext[name])) <= 1e-6 * span, name
    a, b = comfort.time_metrics(t, ext, window), comfort.time_metrics(t2, own, window2)
    for name in METRICS:
        assert getattr(b, name) == pytest.approx(getattr(a, name), rel=1e-6), name
    with pytest.raises(AssemblyError, match="Sine is not one"):
        comfort.simulate_road(car, Sine(1e-3, 1.0), road_fmu=road_fmu)
