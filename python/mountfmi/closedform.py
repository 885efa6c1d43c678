"""The article's closed forms, written by hand: the independent check of the derived ones.

The reference every output compares against is the exact transfer function the exporter
derives from each mount's own equations (mountfmi.mounts, stored in fmus/manifest.json);
this module keeps the article's equations as an *independent* check of that derivation
(tests/test_mounts.py: the two agree to 1e-12 from 0.01 to 1000 Hz at random parameters),
plus the article's data (Tables 1 and 2, the parameter sweeps of its figures, landmark
formulas) and the curve analysis every summary uses (magnitude_phase, curve_features,
exact_features_of).

Every mount is a massless two-port between base (y) and body (x, mass M): the force
depends only on z = x - y through the dynamic stiffness k(s), so T(s) = X/Y =
k(s) / (M s^2 + k(s)). Written by hand (HAND_WRITTEN):

    parallel  k = K + C s                          T1      (article Eq. 6)
    series    k = K C s / (K + C s)                T2      (Eq. 7)
    typeI     k = (K + Cd s) C s / (K + (Cd+C) s)  T2e_I   (Eq. 14)
    typeII    k = K (Kd + C s) / (K + Kd + C s)    T2e_II  (Eq. 15)
    typeIII   k = (K + Cd s)(Kd + C s) / (K + Cd s + Kd + C s)   (not in the article)

Numerics: `transmissibility` evaluates the *cancelled* rational form (the series and
type I mounts carry a removable pole/zero at s = 0, the rigid drift of the mass and the
separator node), so T(0) = 1 exactly instead of 0/0. Every function broadcasts its
frequency argument against array-valued parameters with normal numpy rules, e.g.
``transmissibility("series", f[None, :], C=np.array([400, 1000, 2000])[:, None])``.
"""
from __future__ import annotations

from dataclasses import dataclass, asdict
from types import MappingProxyType
from typing import Callable, Mapping, Optional

import numpy as np

from . import parameters as _parameters

#: The mounts whose k(s) and T(s) are written out by hand below (the check's scope).
HAND_WRITTEN = ("parallel", "series", "typeI", "typeII", "typeIII")

#: The article's values, Tables 1 and 2 (SI units: kg, N/m, N s/m).
ARTICLE_VALUES: Mapping[str, float] = MappingProxyType(
    {"M": 250.0, "K": 16000.0, "C": 1000.0, "Cd": 1000.0, "Kd": 8000.0})

#: The parameter sweeps plotted in the article (Tables 1 and 2), per mount: the default
#: study of `python -m mountfmi sweep`.
ARTICLE_SWEEPS: Mapping[str, Mapping[str, tuple]] = MappingProxyType({
    "parallel": {"C": (400.0, 1000.0, 2000.0)},
    "series": {"C": (400.0, 1000.0, 2000.0)},
    "typeI": {"Cd": (200.0, 1000.0, 2000.0)},
    "typeII": {"Kd": (1600.0, 8000.0, 16000.0)},
})


def parameters_of(mount: str) -> tuple:
    """Names of the parameters the mount uses, e.g. ("M", "K", "C", "Kd")."""
    return tuple(_parameters.table_of(mount, HAND_WRITTEN))


def validate_parameters(mount: str, **params) -> dict:
    """Defaults filled in and every value checked (mountfmi.parameters.check): finite
    and > 0, names known. Zero Cd or Kd is rejected too: those limits are the series
    mount, use it instead. Returns a dict of float or float arrays (arrays are kept for
    broadcasting)."""
    return _parameters.check(mount, params, models=HAND_WRITTEN, arrays=True)


# --------------------------------------------------------------------------- k(s), T(s)

def dynamic_stiffness(mount: str, s, **params):
    """Complex k(s) = F/Z of the mount (force per relative displacement z = x - y)."""
    p = validate_parameters(mount, **params)
    s = np.asarray(s, dtype=complex)
    K, C = p["K"], p["C"]
    if mount == "parallel":
        return K + C * s
    if mount == "series":
        return K * C * s / (K + C * s)
    if mount == "typeI":
        Cd = p["Cd"]
        return (K + Cd * s) * C * s / (K + (Cd + C) * s)
    Kd = p["Kd"]
    if mount == "typeIII":
        Cd = p["Cd"]
        return (K + Cd * s) * (Kd + C * s) / (K + Cd * s + Kd + C * s)
    return K * (Kd + C * s) / (K + Kd + C * s)


def static_stiffness(mount: str, **params):
    """k(0): K (parallel), 0 (series, type I: a Maxwell chain), K Kd/(K+Kd) (type II, III)."""
    p = validate_parameters(mount, **params)
    K = p["K"]
    if mount == "parallel":
        return K
    if mount in ("series", "typeI"):
        return 0.0 * K
    return K * p["Kd"] / (K + p["Kd"])


def _coefficients(mount: str, p: dict):
    """Numerator/denominator coefficients of the cancelled T(s), highest power first.

    Derived by hand from k(s)/(M s^2 + k(s)); the common factor s of series and type I
    is cancelled. Entries may be arrays (broadcasting parameters).
    """
    M, K, C = p["M"], p["K"], p["C"]
    if mount == "parallel":
        return [C, K], [M, C, K]
    if mount == "typeIII":
        Cd, Kd = p["Cd"], p["Kd"]
        return ([Cd * C, K * C + Cd * Kd, K * Kd],
                [M * (Cd + C), M * (K + Kd) + Cd * C, K * C + Cd * Kd, K * Kd])
    if mount == "series":
        return [C * K], [M * C, M * K, C * K]
    if mount == "typeI":
        Cd = p["Cd"]
        return [C * Cd, C * K], [M * (Cd + C), M * K + C * Cd, C * K]
    Kd = p["Kd"]
    return [K * C, K * Kd], [M * C, M * (K + Kd), C * K, K * Kd]


def _horner(coeffs, s):
    out = np.zeros_like(s) + coeffs[0]
    for c in coeffs[1:]:
        out = out * s + c
    return out


def _polyder(coeffs):
    n = len(coeffs) - 1
    return [c * (n - i) for i, c in enumerate(coeffs[:-1])] or [0.0]


def tf_polynomials(mount: str, **params):
    """(num, den) of the cancelled T(s) as 1-D float arrays (scalar parameters only).

    Ready for scipy.signal (lti, freqs, lsim). Orders num/den: parallel 1/2, series 0/2,
    type I 1/2 (one of its three states cancels: the rigid drift), type II 1/3,
    type III 2/3.
    """
    p = validate_parameters(mount, **params)
    if any(np.ndim(v) for v in p.values()):
        raise ValueError("tf_polynomials needs scalar parameters")
    num, den = _coefficients(mount, p)
    return np.array(num, dtype=float), np.array(den, dtype=float)


def transmissibility_s(mount: str, s, **params):
    """Complex T(s) = X/Y at complex s (broadcast against array parameters)."""
    p = validate_parameters(mount, **params)
    s = np.asarray(s, dtype=complex)
    num, den = _coefficients(mount, p)
    return _horner(num, s) / _horner(den, s)


def transmissibility(mount: str, freq_hz, **params):
    """Complex T(j 2 pi f) = X/Y (= body/base acceleration ratio) at frequencies in Hz."""
    f = np.asarray(freq_hz, dtype=float)
    if not np.all(np.isfinite(f)):
        raise ValueError("freq_hz must be finite")
    return transmissibility_s(mount, 2j * np.pi * f, **params)


def slope_db_per_decade(mount: str, freq_hz, **params):
    """Exact local slope d(20 log10|T|)/d(log10 f) = 20 Re[s N'/N - s D'/D] at s = j w.

    Tends to -20 dB/decade for parallel and type I (a damper path at high frequency) and
    -40 dB/decade for series and type II (a spring path in series with the mass).
    """
    p = validate_parameters(mount, **params)
    s = 2j * np.pi * np.asarray(freq_hz, dtype=float)
    num, den = _coefficients(mount, p)
    r = (s * _horner(_polyder(num), s) / _horner(num, s)
         - s * _horner(_polyder(den), s) / _horner(den, s))
    return 20.0 * r.real


def magnitude_phase(T, axis: int = -1):
    """(|T|, phase in degrees) with the phase unwrapped along `axis` (the frequency axis).

    The unwrapped curve is shifted by a multiple of 360 deg so that its first
    (lowest-frequency) sample lies in (-180, 180]: T -> 1 at low frequency, so the phase
    starts near 0 and the whole curve is continuous from there. Needs a grid fine enough
    that the phase changes < 180 deg between samples.
    """
    T = np.asarray(T, dtype=complex)
    mag = np.abs(T)
    if T.ndim == 0:
        return mag, np.degrees(np.angle(T))
    ph = np.unwrap(np.angle(T), axis=axis)
    first = np.take(ph, [0], axis=axis)
    ph = ph - 2 * np.pi * np.round(first / (2 * np.pi) - 1e-12)
    return mag, np.degrees(ph)


# ------------------------------------------------------ the article's explicit equations

def T1(s, M, K, C):
    """Parallel mount, Eq. 6: (C s + K) / (M s^2 + C s + K)."""
    s = np.asarray(s, dtype=complex)
    return (C * s + K) / (M * s**2 + C * s + K)


def T2(s, M, K, C):
    """Series mount, Eq. 7: C K / (M C s^2 + M K s + C K)."""
    s = np.asarray(s, dtype=complex)
    return C * K / (M * C * s**2 + M * K * s + C * K)


def T2e_I(s, M, K, C, Cd):
    """Extended series type I, Eq. 14 (uncancelled: 0/0 at s = 0)."""
    s = np.asarray(s, dtype=complex)
    return C * s * (Cd * s + K) / (((Cd + C) * s + K) * (M * s**2 + Cd * s + K)
                                   - (Cd * s + K) ** 2)


def T2e_II(s, M, K, C, Kd):
    """Extended series type II, Eq. 15: K (C s + Kd) / ((C s + K + Kd)(M s^2 + K) - K^2)."""
    s = np.asarray(s, dtype=complex)
    return K * (C * s + Kd) / ((C * s + K + Kd) * (M * s**2 + K) - K**2)


ARTICLE_EQUATIONS = {"parallel": T1, "series": T2, "typeI": T2e_I, "typeII": T2e_II}
#: Where each of the article's transmissibilities is (figure titles).
ARTICLE_EQUATION_NUMBERS = {"parallel": "Eq. 6", "series": "Eq. 7", "typeI": "Eq. 14",
                            "typeII": "Eq. 15"}


# ------------------------------------------------------------------- scalar landmarks

def natural_frequency_hz(M=ARTICLE_VALUES["M"], K=ARTICLE_VALUES["K"]):
    """Undamped natural frequency sqrt(K/M)/(2 pi): 1.273 Hz for the article's values."""
    validate_parameters("parallel", M=M, K=K)
    return np.sqrt(np.asarray(K, float) / M) / (2 * np.pi)


def series_peak_free_limit(M=ARTICLE_VALUES["M"], K=ARTICLE_VALUES["K"]):
    """Largest C with |T2| <= 1 at every frequency: sqrt(M K / 2) (1414 N s/m here).

    |T2|^2 <= 1  <=>  w^2 (M^2 C^2 w^2 + M^2 K^2 - 2 M K C^2) >= 0 for all w.
    """
    validate_parameters("series", M=M, K=K)
    return np.sqrt(np.asarray(M, float) * K / 2.0)


def crossover_frequency_hz(M=ARTICLE_VALUES["M"], K=ARTICLE_VALUES["K"]):
    """Parallel mount |T1| = 1 at sqrt(2) f_n, whatever C (|K + jCw| = |K - Mw^2 + jCw|)."""
    return np.sqrt(2.0) * natural_frequency_hz(M, K)


# -------------------------------------------------------------------- curve features

@dataclass(frozen=True)
class CurveFeatures:
    """The numbers a sweep summary reports for one |T| curve.

    peak_hz/peak_magnitude: global maximum over the analysed range; peak_at_edge is True
    when it sits on the lowest/highest frequency (a monotone curve such as the series
    mount below sqrt(MK/2): no resonance peak). crossing_hz: first frequency at or after
    the peak where |T| falls from >= 1 to < 1 (None if it never does in the range, e.g.
    when |T| < 1 everywhere). peaks: every local maximum (f, |T|), ascending f.
    """
    peak_hz: float
    peak_magnitude: float
    peak_at_edge: bool
    crossing_hz: Optional[float]
    magnitude_10hz: Optional[float]
    magnitude_100hz: Optional[float]
    peaks: tuple = ()

    def as_dict(self) -> dict:
        return asdict(self)


def interp_loglog(freq_hz, magnitude, f):
    """|T| at f by linear interpolation of log|T| against log f; None outside the data."""
    fr = np.asarray(freq_hz, float)
    m = np.asarray(magnitude, float)
    if not (fr[0] <= f <= fr[-1]):
        return None
    return float(np.exp(np.interp(np.log(f), np.log(fr), np.log(m))))


def _parabola_vertex(x, y):
    """Vertex of the parabola through three points (x non-uniform allowed)."""
    (a, b, c), (fa, fb, fc) = x, y
    den = (b - a) * (fb - fc) - (b - c) * (fb - fa)
    if den == 0:
        return b, fb
    xv = b - 0.5 * ((b - a) ** 2 * (fb - fc) - (b - c) ** 2 * (fb - fa)) / den
    xv = min(max(xv, a), c)
    # value of the Lagrange parabola at xv
    la = (xv - b) * (xv - c) / ((a - b) * (a - c))
    lb = (xv - a) * (xv - c) / ((b - a) * (b - c))
    lc = (xv - a) * (xv - b) / ((c - a) * (c - b))
    return xv, fa * la + fb * lb + fc * lc


def _local_maxima(m):
    i = np.arange(1, len(m) - 1)
    return i[(m[i] > m[i - 1]) & (m[i] >= m[i + 1])]


def curve_features(freq_hz, magnitude) -> CurveFeatures:
    """Features of a sampled |T| curve (e.g. from FMU runs), ascending positive freq_hz.

    Peaks are refined by a parabola through the three samples around each discrete
    maximum in (log f, log|T|), where a resonance is close to parabolic; the crossing is
    interpolated in log-log between the bracketing samples.
    """
    f = np.asarray(freq_hz, float)
    m = np.asarray(magnitude, float)
    if f.ndim != 1 or f.shape != m.shape or f.size < 3:
        raise ValueError("freq_hz and magnitude must be 1-D of equal length >= 3")
    if not (np.all(f > 0) and np.all(np.diff(f) > 0)):
        raise ValueError("freq_hz must be positive and strictly increasing")
    if not np.all(np.isfinite(m) & (m > 0)):
        raise ValueError("magnitude must be finite and > 0")
    x, lm = np.log(f), np.log(m)
    peaks = []
    for i in _local_maxima(m):
        xv, yv = _parabola_vertex(x[i - 1:i + 2], lm[i - 1:i + 2])
        peaks.append((float(np.exp(xv)), float(np.exp(yv))))
    ig = int(np.argmax(m))
    if 0 < ig < len(m) - 1:
        xv, yv = _parabola_vertex(x[ig - 1:ig + 2], lm[ig - 1:ig + 2])
        peak_hz, peak_mag, edge = float(np.exp(xv)), float(np.exp(yv)), False
    else:
        peak_hz, peak_mag, edge = float(f[ig]), float(m[ig]), True
    crossing = None
    for i in range(ig, len(m) - 1):
        if m[i] >= 1.0 > m[i + 1]:
            w = (0.0 - lm[i]) / (lm[i + 1] - lm[i])
            crossing = float(np.exp(x[i] + w * (x[i + 1] - x[i])))
            break
    return CurveFeatures(peak_hz, peak_mag, edge, crossing,
                         interp_loglog(f, m, 10.0), interp_loglog(f, m, 100.0),
                         tuple(peaks))


def exact_features(mount: str, fmin: float = 0.01, fmax: float = 100.0,
                   **params) -> CurveFeatures:
    """`exact_features_of` the hand-written closed form of `mount` (scalar parameters)."""
    p = validate_parameters(mount, **params)
    if any(np.ndim(v) for v in p.values()):
        raise ValueError("exact_features needs scalar parameters")
    return exact_features_of(lambda f: transmissibility(mount, f, **p), fmin, fmax)


def exact_features_of(T: Callable, fmin: float = 0.01, fmax: float = 100.0) -> CurveFeatures:
    """The features of `curve_features` from an exact T(f) (f in Hz -> complex, numpy
    arrays in and out; e.g. a catalogue mount's transmissibility), to solver precision.

    A dense log grid brackets each local maximum and the crossing; maxima are then
    refined with minimize_scalar (bounded, on -|T| against log f) and the crossing with
    brentq on |T| - 1.
    """
    if not (0 < fmin < fmax):
        raise ValueError("need 0 < fmin < fmax")

    from scipy import optimize  # lazily: 0.4 s of import a sweep worker rarely needs

    def mag_x(xx):
        return float(np.abs(T(np.exp(xx))))

    x = np.linspace(np.log(fmin), np.log(fmax), 4001)
    m = np.abs(T(np.exp(x)))
    peaks = []
    for i in _local_maxima(m):
        r = optimize.minimize_scalar(lambda xx: -mag_x(xx), bounds=(x[i - 1], x[i + 1]),
                                     method="bounded", options={"xatol": 1e-12})
        peaks.append((float(np.exp(r.x)), -float(r.fun)))
    edges = [(float(fmin), float(m[0])), (float(fmax), float(m[-1]))]
    best = max(peaks + edges, key=lambda fp: fp[1])
    edge = best in edges and best not in peaks
    peak_hz, peak_mag = best
    ig = int(np.searchsorted(np.exp(x), peak_hz))
    crossing = None
    for i in range(max(ig - 1, 0), len(m) - 1):
        if m[i] >= 1.0 > m[i + 1]:
            xc = optimize.brentq(lambda xx: mag_x(xx) - 1.0, x[i], x[i + 1], xtol=1e-14)
            crossing = float(np.exp(xc))
            break
    at = {fq: (mag_x(np.log(fq)) if fmin <= fq <= fmax else None) for fq in (10.0, 100.0)}
    return CurveFeatures(float(peak_hz), float(peak_mag), bool(edge), crossing,
                         at[10.0], at[100.0], tuple(peaks))
