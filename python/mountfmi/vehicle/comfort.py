"""Ride comfort: ISO 2631-1 weighting Wk and RMS responses to an ISO 8608 road.

Frequency weighting Wk (vertical whole-body vibration, seated), ISO 2631-1:1997 Annex A
with the filter parameters of ISO 8041 / ISO 2631-1 Table A.2:

    f1 = 0.4 Hz, f2 = 100 Hz                       band limits
    f3 = f4 = 12.5 Hz, Q4 = 0.63                   acceleration-velocity transition
    f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91   upward step
    (w_i = 2 pi f_i, p = j 2 pi f)

    Hh(p) = 1 / (1 + sqrt(2) w1/p + (w1/p)^2)            high pass, 2nd-order Butterworth
          = p^2 / (p^2 + sqrt(2) w1 p + w1^2)            (Q = 1/sqrt(2))
    Hl(p) = 1 / (1 + sqrt(2) p/w2 + (p/w2)^2)            low pass, 2nd-order Butterworth
          = w2^2 / (p^2 + sqrt(2) w2 p + w2^2)
    Ht(p) = (1 + p/w3) / (1 + p/(Q4 w4) + (p/w4)^2)      a-v transition
          = (w4^2/w3) (p + w3) / (p^2 + (w4/Q4) p + w4^2)
    Hs(p) = (1 + p/(Q5 w5) + (p/w5)^2) / (1 + p/(Q6 w6) + (p/w6)^2) (w5/w6)^2   upward step
          = (p^2 + (w5/Q5) p + w5^2) / (p^2 + (w6/Q6) p + w6^2)
    Wk(p) = Hh Hl Ht Hs

Hs rises from (w5/w6)^2 = 0.50 below 2 Hz to 1 above 4 Hz, so Wk is about 0.48 at 1 Hz
and peaks at about 1.05 near 6 Hz; it falls as 1/f above 12.5 Hz (0.77 at 16 Hz, 0.51 at
25 Hz). tests/vehicle/test_comfort.py checks |Wk| against the values printed in ISO 2631-1
Table 3 (one-third-octave band centres 0.1 to 400 Hz) to the table's rounding.

RMS responses (all linear, road displacement R -> output Y with H(f) = Y/R):

* exact, frequency domain: sigma_Y^2 = integral |H(f)|^2 G_r(f) df over the road band,
  G_r(f) = Gd(f/v)/v the one-sided time-domain PSD of the ISO 8608 road
  (`excitation.ISO8608Road.psd_time`); the weighted acceleration uses |Wk H_a|^2.
  The band is the road model's [n_min v, n_max v] (0.011 .. 2.83 cycles/m, ISO 8608's
  range): the n^-2 PSD has no finite variance down to n = 0, so the band is part of the
  definition of every number. Integrated with Simpson's rule on a log-frequency grid.
* line sum: a generated road is a sum of cosines A_k cos(w_k t + phi_k); over one road
  period its steady-state response has exactly sigma^2 = sum |H(f_k)|^2 A_k^2 / 2 (a
  Riemann sum of the integral above, with df = dn v).
* time domain: the FMU driven by the generated road (`simulate_road`, through the
  co-simulation master with exact input derivatives; or by the road source FMU BaseRoad
  making the same road), transient discarded, the record
  weighted by Wk in the time domain (`weight_signal`: the state-space Wk filter
  discretised with a first-order hold, exact for piecewise-linear input), the mean
  removed (the series mount and type I have a free drift mode that leaves an offset),
  RMS over whole road periods.
"""
from __future__ import annotations

import functools
import math
from dataclasses import asdict, dataclass
from types import MappingProxyType
from typing import Callable, Mapping, Optional, Sequence

import numpy as np

from . import twomass

__all__ = ["WK_PARAMETERS", "wk_sections", "wk_polynomials", "wk", "weight_signal",
           "RideMetrics", "road_band_hz", "ride_metrics", "line_metrics", "time_metrics",
           "frf_from_linearization", "closed_form_frf", "simulate_road", "comfort_reaction",
           "rms_integral"]

#: ISO 2631-1 / ISO 8041 parameters of Wk (Hz and quality factors).
WK_PARAMETERS: Mapping[str, float] = MappingProxyType({
    "f1": 0.4, "f2": 100.0, "f3": 12.5, "f4": 12.5, "Q4": 0.63,
    "f5": 2.37, "Q5": 0.91, "f6": 3.35, "Q6": 0.91})


def wk_sections(params: Mapping[str, float] = WK_PARAMETERS):
    """The four factors of Wk as (num, den) polynomials in s, highest power first:
    Hh, Hl, Ht, Hs (see the module docstring)."""
    w = {k: 2 * math.pi * params[k] for k in ("f1", "f2", "f3", "f4", "f5", "f6")}
    r2 = math.sqrt(2.0)
    Hh = ([1.0, 0.0, 0.0], [1.0, r2 * w["f1"], w["f1"] ** 2])
    Hl = ([w["f2"] ** 2], [1.0, r2 * w["f2"], w["f2"] ** 2])
    Ht = ([w["f4"] ** 2 / w["f3"], w["f4"] ** 2], [1.0, w["f4"] / params["Q4"], w["f4"] ** 2])
    Hs = ([1.0, w["f5"] / params["Q5"], w["f5"] ** 2], [1.0, w["f6"] / params["Q6"], w["f6"] ** 2])
    return [Hh, Hl, Ht, Hs]


def wk_polynomials(params: Mapping[str, float] = WK_PARAMETERS):
    """(num, den) of the whole Wk(s) (numerator order 5, denominator order 8)."""
    num, den = np.array([1.0]), np.array([1.0])
    for n, d in wk_sections(params):
        num, den = np.polymul(num, n), np.polymul(den, d)
    return num, den


def wk(freq_hz, params: Mapping[str, float] = WK_PARAMETERS):
    """Complex Wk(j 2 pi f); |Wk| is the weighting factor of ISO 2631-1 Table 3."""
    s = 2j * np.pi * np.asarray(freq_hz, dtype=float)
    out = np.ones_like(s)
    for n, d in wk_sections(params):
        out = out * np.polyval(n, s) / np.polyval(d, s)
    return out


def _wk_state_space(params: Mapping[str, float] = WK_PARAMETERS):
    """Cascade of the four sections as one well-conditioned state space (8 states)."""
    from scipy import signal   # lazily, as every scipy import here: `design --help` needs none
    A = np.zeros((0, 0))
    B = np.zeros((0, 1))
    C = np.zeros((1, 0))
    D = np.ones((1, 1))
    for n, d in wk_sections(params):
        a, b, c, dd = signal.tf2ss(n, d)
        # series connection: u -> (A, B, C, D) -> (a, b, c, dd) -> y
        nA, na = A.shape[0], a.shape[0]
        A2 = np.zeros((nA + na, nA + na))
        A2[:nA, :nA] = A
        A2[nA:, :nA] = b @ C
        A2[nA:, nA:] = a
        B2 = np.vstack([B, b @ D])
        C2 = np.hstack([dd @ C, c])
        D2 = dd @ D
        A, B, C, D = A2, B2, C2, D2
    return A, B, C, D


def weight_signal(accel, dt: float, params: Mapping[str, float] = WK_PARAMETERS) -> np.ndarray:
    """Wk-weighted acceleration from samples at the constant interval dt (time domain).

    The continuous Wk filter, started at rest, is integrated exactly for the input
    linearly interpolated between the samples (first-order-hold discretisation of its
    state space). Discard the filter's start-up transient (a few seconds: the 0.4 Hz
    high pass decays with e^(-1.8 t)) before taking an RMS.
    """
    u = np.asarray(accel, dtype=float)
    if u.ndim != 1 or u.size < 2:
        raise ValueError("accel must be 1-D with at least 2 samples")
    if not (dt > 0 and math.isfinite(dt)):
        raise ValueError("dt must be positive")
    from scipy import signal
    A, B, C, D = _wk_state_space(params)
    Ad, Bd, Cd, Dd, _ = signal.cont2discrete((A, B, C, D), dt, method="foh")
    # foh form: x[k+1] = Ad x[k] + Bd u[k], y[k] = Cd x[k] + Dd u[k]
    Bd = Bd.ravel()
    Cd = Cd.ravel()
    x = np.zeros(A.shape[0])
    y = np.empty_like(u)
    dd = float(Dd.ravel()[0])
    for k, uk in enumerate(u):
        y[k] = Cd @ x + dd * uk
        x = Ad @ x + Bd * uk
    return y


def comfort_reaction(a_w: float) -> str:
    """ISO 2631-1:1997 Annex C.2.3 (public transport): likely reaction to the overall
    weighted RMS acceleration a_w [m/s^2]; the standard's ranges overlap."""
    ranges = [(0.0, 0.315, "not uncomfortable"), (0.315, 0.63, "a little uncomfortable"),
              (0.5, 1.0, "fairly uncomfortable"), (0.8, 1.6, "uncomfortable"),
              (1.25, 2.5, "very uncomfortable"), (2.0, math.inf, "extremely uncomfortable")]
    hits = [name for lo, hi, name in ranges if lo <= a_w < hi]
    return " / ".join(hits)


# --------------------------------------------------------------------------- metrics

@dataclass(frozen=True)
class RideMetrics:
    """RMS responses to a road. Units: m/s^2, m, N; tyre_load_ratio = rms_tyre_load over
    the static wheel load (M + m_u) g (>~ 1/3: the tyre is likely to lift off now and
    then, which the linear tyre model does not represent)."""
    weighted_rms_acceleration: float
    rms_acceleration: float
    rms_travel: float
    rms_tyre_load: float
    tyre_load_ratio: float
    rms_body: float
    band_hz: tuple
    method: str

    def as_dict(self) -> dict:
        return asdict(self)


def road_band_hz(road) -> tuple:
    """(f_min, f_max) of the road model: [n_min v, n_max v]."""
    return (float(road.n_min * road.speed_mps), float(road.n_max * road.speed_mps))


def rms_integral(power, freq_hz) -> float:
    """sqrt(integral power(f) df) on a log-spaced grid: Simpson's rule in ln f."""
    from scipy import integrate
    f = np.asarray(freq_hz, float)
    return float(math.sqrt(integrate.simpson(np.asarray(power, float) * f, x=np.log(f))))


FRF = Callable[[np.ndarray, str], np.ndarray]


def closed_form_frf(mount: str, **params) -> FRF:
    """FRF callable (f, output) -> H(f) from the closed forms of `twomass`."""
    twomass.split_parameters(mount, **dict(params))  # validate now
    last = {}

    def frf(f, output):
        if output not in twomass.OUTPUTS:
            raise ValueError(f"unknown output {output!r}; expected one of {twomass.OUTPUTS}")
        f = np.asarray(f, dtype=float)
        key = (f.shape, f.tobytes())
        if last.get("key") != key:  # every output from one evaluation of the closed form
            if not np.all(np.isfinite(f) & (f > 0)):
                raise ValueError("frequencies must be finite and > 0")
            last["key"] = key
            last["r"] = twomass.responses_s(mount, 2j * np.pi * f, **params)
        return last["r"][output]
    frf.method = "closed form (mountfmi.vehicle.twomass)"
    return frf


def frf_from_linearization(lin, road_input: str = "s_road") -> FRF:
    """FRF callable from `mountfmi.fmu.linearize` of a two-mass FMU.

    Same semantics as `Linearization.frequency_response` (the declared derivative
    inputs driven as j w, (j w)^2 ... times `road_input`), evaluated for every output at
    once with one batched solve of (sI - A) X = B u per frequency grid.
    """
    if road_input not in lin.inputs:
        raise ValueError(f"the linearisation has no input {road_input!r}")
    last = {}

    def frf(f, output):
        if output not in lin.outputs:
            raise ValueError(f"the linearisation has no output {output!r}")
        f = np.asarray(f, dtype=float)
        key = (f.shape, f.tobytes())
        if last.get("key") != key:
            s = 2j * np.pi * f.ravel()
            u = np.zeros((s.size, len(lin.inputs)), dtype=complex)
            cur, w = road_input, np.ones_like(s)
            u[:, lin.inputs.index(cur)] = w
            while cur in lin.input_derivatives:
                cur, w = lin.input_derivatives[cur], w * s
                if cur in lin.inputs:
                    u[:, lin.inputs.index(cur)] = w
            n = lin.A.shape[0]
            y = u @ lin.D.T
            if n:
                lhs = s[:, None, None] * np.eye(n) - lin.A[None, :, :]
                x = np.linalg.solve(lhs, (u @ lin.B.T)[:, :, None])[:, :, 0]
                y = y + x @ lin.C.T
            last["key"] = key
            last["y"] = y.reshape(f.shape + (len(lin.outputs),))
        return last["y"][..., lin.outputs.index(output)]
    frf.method = "linearised FMU (directional derivatives)"
    return frf


def _metrics(var: Callable[[str, bool], float], M: float, m_u: float, g: float, band, method):
    a_w = var("a_body", True)
    tyre = var("f_tyre", False)
    return RideMetrics(
        weighted_rms_acceleration=a_w, rms_acceleration=var("a_body", False),
        rms_travel=var("travel", False), rms_tyre_load=tyre,
        tyre_load_ratio=(tyre / twomass.static_wheel_load(M, m_u, g) if g > 0 else math.nan),
        rms_body=var("s_body", False), band_hz=tuple(band), method=method)


@functools.lru_cache(maxsize=16)
def _grid(road, points: int):
    """Log-frequency grid over the road band, road PSD and |Wk|^2 on it (read-only)."""
    band = road_band_hz(road)
    f = np.geomspace(band[0], band[1], points)
    out = (f, road.psd_time(f), np.abs(wk(f)) ** 2)
    for a in out:
        a.flags.writeable = False
    return out


def ride_metrics(road, frf: Optional[FRF] = None, mount: Optional[str] = None,
                 points: int = 8001, g: float = 9.81, **params) -> RideMetrics:
    """Exact RMS responses: sigma^2 = integral |H(f)|^2 G_r(f) df over the road band.

    Give either `frf` (e.g. `frf_from_linearization(lin)`; then pass M and m_u when
    they differ from the defaults, for the tyre-load ratio) or `mount` and its
    parameters (closed form).
    """
    if frf is None:
        if mount is None:
            raise ValueError("give an frf or a mount")
        frf = closed_form_frf(mount, **params)
    M = float(params.get("M", twomass.DEFAULTS["M"]))
    m_u = float(params.get("m_u", twomass.DEFAULTS["m_u"]))
    band = road_band_hz(road)
    f, G, wk2 = _grid(road, points)

    def var(output, weighted):
        H2 = np.abs(frf(f, output)) ** 2
        return rms_integral(H2 * G * (wk2 if weighted else 1.0), f)
    return _metrics(var, M, m_u, g, band, "frequency domain, " + getattr(frf, "method", "FRF"))


def line_metrics(road, frf: FRF, g: float = 9.81, **params) -> RideMetrics:
    """RMS responses of the periodic steady state to the generated road's lines:
    sigma^2 = sum |H(f_k)|^2 A_k^2 / 2 (what one road period of a time simulation gives)."""
    M = float(params.get("M", twomass.DEFAULTS["M"]))
    m_u = float(params.get("m_u", twomass.DEFAULTS["m_u"]))
    f, A = road.frequencies_hz, road.amplitudes
    wk2 = np.abs(wk(f)) ** 2

    def var(output, weighted):
        H2 = np.abs(frf(f, output)) ** 2
        return float(math.sqrt(np.sum(H2 * (wk2 if weighted else 1.0) * A**2 / 2.0)))
    return _metrics(var, M, m_u, g, road.band_hz, "line sum, " + getattr(frf, "method", "FRF"))


def time_metrics(t, values: Mapping[str, np.ndarray], window: tuple, M: float = 250.0,
                 m_u: float = 40.0, g: float = 9.81, method: str = "time domain") -> RideMetrics:
    """RMS responses from recorded outputs (a_body, travel, f_tyre, s_body) sampled at a
    constant interval from t[0]; `window` = (t_start, t_end) of the evaluation, whole
    road periods after the transient. a_body is Wk-weighted over the whole record
    first (so the filter has settled by t_start); means are removed in the window."""
    t = np.asarray(t, float)
    dt = float(np.median(np.diff(t)))
    if not np.allclose(np.diff(t), dt, rtol=1e-6, atol=1e-12):
        raise ValueError("time_metrics needs a constant sample interval")
    sel = (t > window[0] - 0.5 * dt) & (t < window[1] - 0.5 * dt)  # half-open window
    if sel.sum() < 10:
        raise ValueError("the evaluation window holds fewer than 10 samples")
    weighted = weight_signal(values["a_body"], dt)

    def rms(x):
        x = np.asarray(x, float)[sel]
        return float(np.sqrt(np.mean((x - x.mean()) ** 2)))

    def var(output, w):
        return rms(weighted if (w and output == "a_body") else values[output])
    return _metrics(var, M, m_u, g, (float("nan"), float("nan")), method)


def simulate_road(fmu_path, road, params: Optional[Mapping[str, float]] = None,
                  settle: float = 10.0, periods: int = 1, step: float = 1e-3,
                  outputs: Sequence[str] = ("a_body", "travel", "f_tyre", "s_body"),
                  road_fmu=None):
    """Run a two-mass FMU (Co-Simulation) on the generated road through the
    co-simulation master: s_road is an external input with the signal's exact
    derivatives (v_road follows from the FMU's input-derivative declaration), or, with
    `road_fmu` (the road source FMU, e.g. fmus/BaseRoad.fmu), the output s, v of that FMU
    making the same road from its class, speed, band and seed (two FMUs: the road is
    then part of the co-simulation, as an importer without the harness would run it).

    Returns (t, {output: array}, window) with window = (settle, settle + periods P),
    P the road period; the record is sampled every `step` from 0.
    """
    from ..cosim.assembly import (Assembly, AssemblyError, Component, Connection,
                                  ExternalInput, SOURCE_ENVELOPE, base_source)
    from ..cosim.master import Master

    period = road.period
    stop = settle + periods * period
    car = Component("car", fmu_path, dict(params or {}))
    options: dict = {}
    if road_fmu is None:
        asm = Assembly([car], [], [ExternalInput("car.s_road", road)])
    else:
        # the road steps first: the car's s_road, v_road follow the cubic through the road
        # FMU's s, v and their exact output derivatives v, a (held constant otherwise)
        options["extrapolation"] = "max"
        kind, values = base_source(road)
        if kind != "road":
            raise AssemblyError(f"road_fmu makes an ISO 8608 road; {type(road).__name__} is "
                                "not one (pass it without road_fmu)")
        asm = Assembly([Component("road", road_fmu, {**SOURCE_ENVELOPE, **values}), car],
                       [Connection("road.s", "car.s_road"), Connection("road.v", "car.v_road")])
    with Master(asm, step=step, **options) as m:
        res = m.run(stop, record=[f"car.{o}" for o in outputs])
    return res.t, {o: res[f"car.{o}"] for o in outputs}, (settle, stop)
