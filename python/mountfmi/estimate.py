"""Transmissibility estimators from sampled base (u) and body (y) signals.

u and y may be displacements or accelerations: for a linear mount the ratio is the same
T = X/Y (the article's test used accelerations). Each estimator returns an `FRF`.

    sine_fit / stepped_sine_response / stepped_sine_frf   one frequency per run
    steady_state_reached                                  is the run long enough?
    multisine_frf                                         periodic excitation, exact bins
    h1_h2                                                 random excitation, Welch
    impulse_frf                                           pulse, FFT ratio with windows
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Optional

import numpy as np

from .closedform import magnitude_phase


@dataclass(frozen=True, eq=False)
class FRF:
    """An estimated frequency response.

    response is the complex T at frequency_hz. coherence: gamma^2 where the method
    gives one (H1/H2), else None. noise: standard error of response where the method
    gives one (multisine period-to-period spread), else None. s_real: the estimate is
    T(s_real + j 2 pi f); non-zero only after exponential windowing (= 1/decay).
    """
    frequency_hz: np.ndarray
    response: np.ndarray
    coherence: Optional[np.ndarray] = None
    method: str = ""
    noise: Optional[np.ndarray] = None
    s_real: float = 0.0

    @property
    def magnitude(self) -> np.ndarray:
        return np.abs(self.response)

    @property
    def phase_deg(self) -> np.ndarray:
        """Phase unwrapped along frequency, starting in (-180, 180] (see magnitude_phase)."""
        return magnitude_phase(self.response)[1]


# ------------------------------------------------------------------------ sine fitting

@dataclass(frozen=True)
class SineFit:
    """y ~ offset + amplitude cos(2 pi f t + phase) in the least-squares sense."""
    amplitude: float
    phase: float
    offset: float
    residual_rms: float

    @property
    def phasor(self) -> complex:
        return self.amplitude * complex(math.cos(self.phase), math.sin(self.phase))


def sine_fit(t, y, freq_hz: float, offset: bool = True) -> SineFit:
    """Least-squares fit of a sinusoid of known frequency (plus offset).

    Linear in (a, b, c) for y = a cos wt - b sin wt + c, so exact and robust for any
    sampling (non-uniform, non-integer number of periods), unlike an FFT bin.
    """
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    if t.shape != y.shape or t.ndim != 1:
        raise ValueError("t and y must be 1-D of equal length")
    w = 2 * np.pi * freq_hz
    cols = [np.cos(w * t), -np.sin(w * t)] + ([np.ones_like(t)] if offset else [])
    A = np.column_stack(cols)
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    res = y - A @ coef
    p = complex(coef[0], coef[1])
    return SineFit(abs(p), math.atan2(p.imag, p.real), float(coef[2]) if offset else 0.0,
                   float(np.sqrt(np.mean(res**2))))


def _last_periods(t, freq_hz, t_start):
    """Mask of the samples in the largest whole number of periods ending at t[-1]."""
    period = 1.0 / freq_hz
    if t_start is None:
        t_start = t[0] + 0.5 * (t[-1] - t[0])
    n = math.floor((t[-1] - t_start) / period + 1e-9)
    if n < 1:
        raise ValueError("less than one period of data after t_start")
    return t >= t[-1] - n * period - 1e-12 * max(1.0, abs(t[-1]))


def stepped_sine_response(t, u, y, freq_hz: float, t_start: Optional[float] = None) -> complex:
    """Complex T = phasor(y) / phasor(u) from sine fits over whole periods at the end.

    t_start: discard data before it (the transient); default the first half of the
    record. Fitting u as well (rather than trusting the nominal input) cancels any
    input amplitude/phase error, e.g. a master's input interpolation delay.
    """
    t = np.asarray(t, float)
    m = _last_periods(t, freq_hz, t_start)
    pu = sine_fit(t[m], np.asarray(u, float)[m], freq_hz).phasor
    py = sine_fit(t[m], np.asarray(y, float)[m], freq_hz).phasor
    return py / pu


def stepped_sine_frf(records: Iterable, t_start: Optional[float] = None) -> FRF:
    """FRF from stepped-sine runs: records of (freq_hz, t, u, y), sorted by frequency."""
    rows = sorted(((float(f), stepped_sine_response(t, u, y, f, t_start))
                   for f, t, u, y in records), key=lambda r: r[0])
    f = np.array([r[0] for r in rows])
    return FRF(f, np.array([r[1] for r in rows]), None, "stepped-sine")


def steady_state_reached(t, y, freq_hz: float, rtol: float = 1e-3, n_periods: int = 3) -> bool:
    """True if the last n_periods single-period sine fits each agree with the previous
    one within rtol (phasor and offset, relative to the last amplitude).

    Judged from the data itself, so it works for any mount and damping: the slowest
    pole (e.g. type II's drift at small Kd) shows up as period-to-period change.
    """
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    period = 1.0 / freq_hz
    fits = []
    for k in range(n_periods + 1, 0, -1):
        lo, hi = t[-1] - k * period, t[-1] - (k - 1) * period
        if lo < t[0] - 1e-12:
            return False
        m = (t >= lo - 1e-12) & (t <= hi + 1e-12)
        if m.sum() < 4:
            return False
        fits.append(sine_fit(t[m], y[m], freq_hz))
    scale = fits[-1].amplitude
    if scale == 0:
        return False
    return all(abs(b.phasor - a.phasor) <= rtol * scale
               and abs(b.offset - a.offset) <= rtol * scale
               for a, b in zip(fits[:-1], fits[1:]))


# -------------------------------------------------------------------------- multisine

def _uniform_fs(t):
    t = np.asarray(t, float)
    dt = np.diff(t)
    if t.ndim != 1 or t.size < 2 or np.ptp(dt) > 1e-6 * dt.mean():
        raise ValueError("t must be uniformly sampled")
    return 1.0 / dt.mean()


def multisine_frf(t, u, y, period: float, lines, transient_periods: int = 1) -> FRF:
    """T at the excited bins of a periodic multisine (see excitation.Multisine).

    Skips `transient_periods` periods, then takes every remaining whole period; each
    period's FFT has the line `k` (harmonic index, frequency k/period) exactly in bin k,
    so no window is needed. T = mean_p Y_p[k] / mean_p U_p[k]; noise is the standard
    error std_p(Y_p/U_p)/sqrt(P) from the period-to-period spread (None if P < 2).
    Needs fs * period to be an integer.
    """
    t = np.asarray(t, float)
    u = np.asarray(u, float)
    y = np.asarray(y, float)
    fs = _uniform_fs(t)
    npp = fs * period
    if abs(npp - round(npp)) > 1e-6 * npp:
        raise ValueError(f"fs * period = {npp} is not an integer: bins would leak")
    npp = int(round(npp))
    start = transient_periods * npp
    P = (t.size - start) // npp
    if P < 1:
        raise ValueError("no whole period left after the transient")
    lines = np.asarray(lines, int)
    if lines.min() < 1 or lines.max() >= npp // 2:
        raise ValueError("harmonic indices must be in 1 .. samples_per_period/2 - 1")
    sl = slice(t.size - P * npp, t.size)     # the last P whole periods
    U = np.fft.rfft(u[sl].reshape(P, npp), axis=1)[:, lines]
    Y = np.fft.rfft(y[sl].reshape(P, npp), axis=1)[:, lines]
    H = Y.mean(axis=0) / U.mean(axis=0)
    noise = np.abs((Y / U).std(axis=0, ddof=1)) / np.sqrt(P) if P >= 2 else None
    return FRF(lines / period, H, None, f"multisine({P} periods)", noise)


# --------------------------------------------------------------------------- H1 / H2

def cross_spectra(u, y, fs: float, nperseg: int, noverlap: Optional[int] = None,
                  window="hann", detrend="constant"):
    """(f, P_uu, P_yy, P_uy) by Welch averaging, on every bin (none dropped): what H1, H2
    and the coherence are made of. P_uy = E[conj(U) Y]."""
    kw = dict(fs=fs, window=window, nperseg=nperseg, noverlap=noverlap, detrend=detrend)
    from scipy import signal  # lazily: 0.8 s of import only the Welch estimators need
    f, Puu = signal.welch(u, **kw)
    _, Pyy = signal.welch(y, **kw)
    _, Puy = signal.csd(u, y, **kw)
    return f, Puu, Pyy, Puy


def h1_h2(u, y, fs: float, nperseg: int, noverlap: Optional[int] = None,
          window: str = "hann", detrend: str = "constant"):
    """(H1, H2) by Welch averaging, both carrying the coherence gamma^2.

    H1 = P_uy / P_uu is unbiased by noise on the output y (the usual case: a clean
    commanded base motion, a noisy body sensor); H2 = P_yy / P_yu by noise on the input.
    With output noise |H2| >= |H1| and H1/H2 = gamma^2, so low coherence flags the bins
    where noise dominates (e.g. the series mount's -40 dB/decade tail).
    """
    f, Puu, Pyy, Puy = cross_spectra(u, y, fs, nperseg, noverlap, window, detrend)
    with np.errstate(invalid="ignore", divide="ignore"):
        coh = np.abs(Puy) ** 2 / Puu / Pyy   # scipy.signal.coherence's formula, on the
                                             # spectra above (it would compute them again)
    keep = Puu > 0
    f, Puu, Pyy, Puy, coh = f[keep], Puu[keep], Pyy[keep], Puy[keep], coh[keep]
    H1 = Puy / Puu
    H2 = Pyy / np.conj(Puy)             # P_yu = conj(P_uy)
    return FRF(f, H1, coh, "H1"), FRF(f, H2, coh, "H2")


# --------------------------------------------------------------------------- impulse

def impulse_frf(t, u, y, window: str = "exponential", decay: Optional[float] = None,
                force_width: Optional[float] = None, fmax: Optional[float] = None,
                rel_floor: float = 1e-8) -> FRF:
    """T from one pulse record by the FFT ratio Y_w(f) / U_w(f).

    window: "none", "force", "exponential" or "force+exponential".
    - force: u is kept only around the pulse and zeroed elsewhere, rejecting the input
      sensor's noise outside the impact. The pulse core is where |u| >= 5 % of its peak
      (duration d); the window opens d/2 before the core and lasts force_width seconds
      (default 2.5 d), with a 10 % cosine taper at its end.
    - exponential: both u and y are multiplied by exp(-(t - t[0]) / decay) (default
      decay = record length / 4), forcing a lightly damped response to die out within
      the record so the FFT does not leak.
    Damping correction: windowing both signals by exp(-a t), a = 1/decay, turns the
    convolution y = h * u into (h e^{-at}) * (u e^{-at}), so the estimate is exactly
    T(a + j w), not T(j w): every pole moves left by a. The FRF records s_real = a;
    `exponential_window_correction` undoes the shift on identified modal parameters.
    Bins where |U_w| < rel_floor max|U_w| (e.g. DC for an acceleration pulse) are
    dropped. Needs uniform sampling.
    """
    t = np.asarray(t, float)
    u = np.asarray(u, float).copy()
    y = np.asarray(y, float).copy()
    fs = _uniform_fs(t)
    if window not in ("none", "force", "exponential", "force+exponential"):
        raise ValueError("window must be 'none', 'force', 'exponential' or 'force+exponential'")
    a = 0.0
    if "force" in window:
        au = np.abs(u)
        on = np.nonzero(au >= 0.05 * au.max())[0]      # the pulse core, above the noise
        n_core = on[-1] - on[0] + 1
        i0 = max(on[0] - n_core // 2, 0)                # pulse tails start before the core
        n = int(round(force_width * fs)) if force_width is not None else int(2.5 * n_core)
        seg = np.ones(max(1, min(n, u.size - i0)))
        nt = max(int(0.1 * seg.size), 1)
        seg[-nt:] = 0.5 * (1 + np.cos(np.pi * np.arange(1, nt + 1) / nt))
        w = np.zeros_like(u)
        w[i0:i0 + seg.size] = seg
        u = u * w
    if "exponential" in window:
        if decay is None:
            decay = (t[-1] - t[0]) / 4.0
        if not decay > 0:
            raise ValueError("decay must be > 0")
        a = 1.0 / decay
        ew = np.exp(-(t - t[0]) * a)
        u, y = u * ew, y * ew
    U = np.fft.rfft(u)
    Y = np.fft.rfft(y)
    f = np.fft.rfftfreq(u.size, 1.0 / fs)
    keep = np.abs(U) >= rel_floor * np.abs(U).max()
    if fmax is not None:
        keep &= f <= fmax
    H = Y[keep] / U[keep]
    return FRF(f[keep], H, None, f"impulse({window})", None, a)


def exponential_window_correction(zeta_measured: float, fn_measured_hz: float, decay: float):
    """(zeta, fn_hz) of a mode identified from an exponentially windowed FRF.

    The window exp(-t/decay) moves the pole p = -sigma + j w_d to -(sigma + 1/decay) + j w_d;
    this inverts it exactly: sigma = zeta' w_n' - 1/decay, w_d = w_n' sqrt(1 - zeta'^2).
    (First order: zeta = zeta' - 1/(decay w_n).)
    """
    wn = 2 * np.pi * fn_measured_hz
    sigma = zeta_measured * wn - 1.0 / decay
    wd = wn * np.sqrt(1.0 - zeta_measured**2)
    wn_true = np.hypot(sigma, wd)
    return sigma / wn_true, wn_true / (2 * np.pi)
