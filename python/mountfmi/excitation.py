"""Base-motion signals with exact derivatives.

A co-simulation master that passes input derivatives (FMI 2 setRealInputDerivatives,
up to 3rd order here) needs s, v, a and jerk of the base at any time, not finite
differences; and the estimators need to know which frequencies were excited. Every
signal is a small frozen dataclass with

    s(t), v(t), a(t)          position, velocity, acceleration (vectorised over t)
    derivatives(t, order)     array (order + 1, *t.shape) of d^n s/dt^n, n = 0..order
    band_hz                   (fmin, fmax) of the excited band

Each signal (and each wrapper below) is also a base-motion source FMU of the library
(MountFMI.FMUs.BaseExcitation, BaseMultisine, BaseRandom, BaseRoad, BaseLogChirp,
BaseLinearChirp, BasePulse, BaseTable): the FMU evaluates the same formula, term by term,
so the stitched assembly drives the mount with the signal the estimators are told about.
The ISO 8608 road's FMU makes its lines itself from class, speed, band and seed: its
phases come from a generator both can state exactly (park_miller_states).

Line-spectrum signals (Sine, Multisine, BandLimitedRandom, ISO8608Road) are sums of
cosines A_k cos(w_k t + phi_k) and also expose frequencies_hz, amplitudes, phases
(cosine convention) and, when the lines sit on a harmonic grid, `period`.

Wrappers build the experiments' signals from these: Faded (a C^3 fade in/out, so the
mount's slow modes start quietly), Shifted (delayed), Repeated (a burst, periodically)
and Tabulated (a line spectrum on its sampling grid, one table lookup a sample); Slot
stands for a signal swapped between runs.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np

_CHUNK = 4_000_000  # elements of the (time x line) matrix evaluated at once


class Excitation:
    """Common interface; subclasses implement _nth(t, n) (n-th derivative)."""

    band_hz: tuple

    def _nth(self, t: np.ndarray, n: int) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError

    def s(self, t):
        """Base displacement [m]."""
        return self._nth(np.asarray(t, dtype=float), 0)

    def v(self, t):
        """Base velocity [m/s]."""
        return self._nth(np.asarray(t, dtype=float), 1)

    def a(self, t):
        """Base acceleration [m/s^2]."""
        return self._nth(np.asarray(t, dtype=float), 2)

    def derivatives(self, t, order: int = 3):
        """Stacked position derivatives 0..order, shape (order + 1, *t.shape)."""
        if order < 0:
            raise ValueError("order must be >= 0")
        t = np.asarray(t, dtype=float)
        return np.stack([self._nth(t, n) for n in range(order + 1)])


def _freeze(a) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.flags.writeable = False
    return a


class _Lines(Excitation):
    """sum_k A_k cos(w_k t + phi_k); d^n/dt^n = sum_k A_k w_k^n cos(w_k t + phi_k + n pi/2)."""

    def _set_lines(self, f, amp, phase):
        object.__setattr__(self, "_f", _freeze(f))
        object.__setattr__(self, "_amp", _freeze(amp))
        object.__setattr__(self, "_phase", _freeze(phase))

    @property
    def frequencies_hz(self) -> np.ndarray:
        return self._f

    @property
    def amplitudes(self) -> np.ndarray:
        """Displacement amplitude of each line [m]."""
        return self._amp

    @property
    def phases(self) -> np.ndarray:
        """Phase of each line [rad], cosine convention."""
        return self._phase

    @property
    def total_rms(self) -> float:
        """RMS displacement of the whole signal, sqrt(sum A_k^2 / 2)."""
        return float(np.sqrt(np.sum(self._amp**2) / 2.0))

    @property
    def band_hz(self) -> tuple:
        return (float(self._f.min()), float(self._f.max()))

    def _nth(self, t, n):
        # d^n/dt^n cos(th) = +-w^n cos(th) (n even) or +-w^n sin(th) (n odd), th = w t + phi:
        # the formula the source FMUs evaluate (MountFMI.FMUs.BaseMultisine), term by term
        w = 2 * np.pi * self._f
        coef = self._amp * w**n * (1.0 if n % 4 in (0, 3) else -1.0)
        trig = np.cos if n % 2 == 0 else np.sin
        flat = t.reshape(-1)
        out = np.empty(flat.shape)
        step = max(1, _CHUNK // max(1, w.size))
        for i in range(0, flat.size, step):
            tt = flat[i:i + step, None]
            out[i:i + step] = trig(tt * w + self._phase) @ coef
        return out.reshape(t.shape)


# ---------------------------------------------------------------------------- signals

@dataclass(frozen=True)
class Sine(_Lines):
    """s(t) = amplitude sin(2 pi f t + phase): the stepped-sine building block."""
    amplitude: float
    frequency_hz: float
    phase: float = 0.0

    def __post_init__(self):
        _positive(amplitude=self.amplitude, frequency_hz=self.frequency_hz)
        self._set_lines([self.frequency_hz], [self.amplitude], [self.phase - np.pi / 2])

    @property
    def period(self) -> float:
        return 1.0 / self.frequency_hz


def schroeder_phases(amplitudes) -> np.ndarray:
    """Schroeder (1970) phases phi_k = -2 pi sum_{l<k} (k - l) p_l, p_l = relative power.

    Keeps the crest factor of a multisine low (for equal amplitudes phi_k = -pi k(k-1)/N),
    so the mount sees the largest signal for a given peak base travel.
    """
    a = np.asarray(amplitudes, float)
    p = a**2 / np.sum(a**2)
    k = np.arange(1, a.size + 1)
    return np.array([-2 * np.pi * np.sum((kk - k[:kk - 1]) * p[:kk - 1]) for kk in k])


@dataclass(frozen=True)
class Multisine(_Lines):
    """Periodic multisine on exact FFT bins: line k at harmonics[k] / period.

    Because every line is an integer harmonic of 1/period, an FFT over an integer number
    of periods (with an integer number of samples per period, i.e. fs * period integer)
    puts each line exactly in one bin: no leakage, no window needed, and the
    period-to-period spread of the spectra is a direct noise estimate.
    Phases default to Schroeder's (cosine convention). amplitudes: displacement per
    line, or one scalar for all; both fields are stored as tuples.
    """
    period: float
    harmonics: tuple
    amplitudes: object = 1e-3
    phases: Optional[tuple] = None

    def __post_init__(self):
        _positive(period=self.period)
        h = tuple(int(k) for k in np.atleast_1d(self.harmonics))
        if not h or min(h) < 1 or len(set(h)) != len(h):
            raise ValueError("harmonics must be distinct integers >= 1")
        object.__setattr__(self, "harmonics", h)
        amp = np.broadcast_to(np.asarray(self.amplitudes, float), (len(h),)).copy()
        if not np.all(np.isfinite(amp) & (amp > 0)):
            raise ValueError("amplitudes must be finite and > 0")
        object.__setattr__(self, "amplitudes", tuple(float(a) for a in amp))
        if self.phases is None:
            ph = schroeder_phases(amp)
        else:
            ph = np.asarray(self.phases, float)
            if ph.shape != (len(h),):
                raise ValueError("one phase per harmonic")
        object.__setattr__(self, "phases", tuple(float(p) for p in ph))
        self._set_lines(np.array(h) / self.period, amp, ph)

    @classmethod
    def for_band(cls, fmin: float, fmax: float, n_lines: int, period: float,
                 amplitude: float = 1e-3, flat: str = "displacement") -> "Multisine":
        """n_lines harmonics of 1/period covering a log-spaced grid from fmin to fmax.

        Each target frequency is rounded to the nearest harmonic; where rounding would
        repeat a harmonic (dense low end) the next free one is taken. Raises ValueError
        if the period is too short to fit n_lines distinct lines below fmax.
        flat: which quantity has equal amplitude across lines -- "displacement"
        (amplitude on every line), "velocity" (amplitude f_1/f_k) or "acceleration"
        (amplitude (f_1/f_k)^2), amplitude being the lowest line's displacement.
        """
        _positive(fmin=fmin, fmax=fmax, period=period, amplitude=amplitude)
        if fmax <= fmin or n_lines < 1:
            raise ValueError("need fmin < fmax and n_lines >= 1")
        if round(fmin * period) < 1:
            raise ValueError(f"fmin={fmin} Hz is below the first bin 1/period={1/period} Hz")
        targets = np.geomspace(fmin, fmax, n_lines) if n_lines > 1 else np.array([fmin])
        ks = []
        for ft in targets:
            k = int(round(ft * period))
            if ks and k <= ks[-1]:
                k = ks[-1] + 1
            ks.append(k)
        if ks[-1] > fmax * period + 0.5:
            raise ValueError(f"{n_lines} distinct lines do not fit in [{fmin}, {fmax}] Hz "
                             f"with period {period} s; lengthen the period")
        f = np.array(ks) / period
        power = {"displacement": 0, "velocity": 1, "acceleration": 2}
        if flat not in power:
            raise ValueError(f"flat must be one of {tuple(power)}")
        amp = amplitude * (f[0] / f) ** power[flat]
        return cls(period, tuple(ks), tuple(amp))

    def samples_per_period(self, fs: float) -> int:
        """fs * period, checked to be an integer (needed for leakage-free FFTs)."""
        n = fs * self.period
        if abs(n - round(n)) > 1e-9 * max(1.0, n):
            raise ValueError(f"fs * period = {n} is not an integer")
        return int(round(n))


@dataclass(frozen=True)
class BandLimitedRandom(_Lines):
    """Random-phase multisine: equal-amplitude lines every df Hz in [fmin, fmax].

    Deterministic for a given seed and exactly differentiable (a finite sum of
    cosines), unlike filtered noise; statistically close to Gaussian noise with a flat
    displacement PSD rms^2/(fmax - fmin). Periodic with period 1/df.
    """
    rms: float
    fmin: float
    fmax: float
    df: float = 0.01
    seed: int = 0

    def __post_init__(self):
        _positive(rms=self.rms, fmin=self.fmin, fmax=self.fmax, df=self.df)
        k = np.arange(math.ceil(self.fmin / self.df - 1e-9),
                      math.floor(self.fmax / self.df + 1e-9) + 1)
        if k.size == 0:
            raise ValueError("no line of the df grid falls in [fmin, fmax]")
        rng = np.random.default_rng(self.seed)
        ph = rng.uniform(0.0, 2 * np.pi, k.size)
        self._set_lines(k * self.df, np.full(k.size, self.rms * np.sqrt(2.0 / k.size)), ph)

    @property
    def period(self) -> float:
        return 1.0 / self.df


#: ISO 8608 displacement PSD at n0 = 0.1 cycles/m (geometric mean of each class) [m^3].
ISO8608_GD0 = {c: 16e-6 * 4**i for i, c in enumerate("ABCDEFGH")}


def iso8608_psd(n, road_class: str = "A", waviness: float = 2.0, n0: float = 0.1):
    """One-sided displacement PSD Gd(n) = Gd(n0) (n / n0)^-w [m^3], n in cycles/m."""
    if road_class not in ISO8608_GD0:
        raise ValueError(f"road_class must be one of {tuple(ISO8608_GD0)}")
    return ISO8608_GD0[road_class] * (np.asarray(n, float) / n0) ** (-waviness)


#: The Park-Miller "minimal standard" generator x_(i+1) = 16807 x_i mod (2^31 - 1).
PARK_MILLER_A, PARK_MILLER_M = 16807, 2**31 - 1
#: States skipped after seed + 1: the first, 16807 (seed + 1), is below 1e-5 M for every
#: seed under 1000, and would give an ISO 8608 road's largest line the phase 0.
PARK_MILLER_SKIP = 10_000


def park_miller_states(seed: int, n: int) -> np.ndarray:
    """x_1..x_n of the Park-Miller generator from x_0 = 16807^10000 (seed + 1) mod M (its
    10,000th state from seed + 1; seed an integer 0..2^31 - 3), in integer arithmetic.

    The road's phases x_i (2 pi / M): the BaseRoad source FMU computes the same states in
    IEEE double (every product below 2^48, so exact on every platform), so a seed gives
    one road in the harness and in the FMU; unlike numpy's generators this one is a
    formula a Modelica model can state.
    """
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) \
            or not 0 <= seed <= PARK_MILLER_M - 2:
        raise ValueError(f"seed must be an integer 0..{PARK_MILLER_M - 2}, got {seed!r}")
    out = np.empty(int(n))
    x = pow(PARK_MILLER_A, PARK_MILLER_SKIP, PARK_MILLER_M) * (int(seed) + 1) % PARK_MILLER_M
    for i in range(out.size):
        x = x * PARK_MILLER_A % PARK_MILLER_M
        out[i] = x
    return out


@dataclass(frozen=True)
class ISO8608Road(_Lines):
    """ISO 8608 road profile under a vehicle at constant speed, as a sum of cosines.

    z(x) = sum_k sqrt(2 Gd(n_k) dn) cos(2 pi n_k x + phi_k), n_k = k dn in
    [n_min, n_max] (ISO 8608 range 0.011 .. 2.83 cycles/m); x = speed t, so line k is at
    f_k = speed n_k Hz and the time-domain one-sided PSD is Gd(f / speed) / speed. The
    profile repeats every 1/dn metres (period 1/(dn speed)). The i-th line from the bottom
    has the phase x_i (2 pi / M) of `park_miller_states(seed, ...)`: the road the BaseRoad
    source FMU makes from the same class, speed, band and seed.
    """
    road_class: str
    speed_mps: float
    n_min: float = 0.011
    n_max: float = 2.83
    dn: float = 0.002
    seed: int = 0
    waviness: float = 2.0

    def __post_init__(self):
        if self.road_class not in ISO8608_GD0:
            raise ValueError(f"road_class must be one of {tuple(ISO8608_GD0)}")
        _positive(speed_mps=self.speed_mps, n_min=self.n_min, n_max=self.n_max, dn=self.dn)
        k = np.arange(math.ceil(self.n_min / self.dn - 1e-9),
                      math.floor(self.n_max / self.dn + 1e-9) + 1)
        if k.size == 0:
            raise ValueError("no spatial line falls in [n_min, n_max]")
        n = k * self.dn
        amp = np.sqrt(2.0 * self.psd_formula(n) * self.dn)
        ph = park_miller_states(self.seed, k.size) * (2 * np.pi / PARK_MILLER_M)
        self._set_lines(n * self.speed_mps, amp, ph)

    def psd_formula(self, n):
        """Gd(n) [m^3] of this road class, n in cycles/m."""
        return iso8608_psd(n, self.road_class, self.waviness)

    def psd_time(self, f_hz):
        """One-sided PSD of the time signal [m^2/Hz]: Gd(f / v) / v."""
        return self.psd_formula(np.asarray(f_hz, float) / self.speed_mps) / self.speed_mps

    @property
    def spatial_frequencies(self) -> np.ndarray:
        return self._f / self.speed_mps

    @property
    def period(self) -> float:
        return 1.0 / (self.dn * self.speed_mps)


def _sine_of_phase(A, ph, d1, d2, d3, n, name):
    """The n-th time derivative of A sin(ph(t)), from the phase's first three time
    derivatives d1, d2, d3 (the chirps' closed forms)."""
    sn, cs = np.sin(ph), np.cos(ph)
    if n == 0:
        return A * sn
    if n == 1:
        return A * cs * d1
    if n == 2:
        return A * (cs * d2 - sn * d1**2)
    if n == 3:
        return A * (cs * d3 - 3 * sn * d1 * d2 - cs * d1**3)
    raise ValueError(f"{name} provides derivatives up to order 3")


@dataclass(frozen=True)
class _Chirp(Excitation):
    """What both sweeps share: A sin(phi(t) + phase) from f0 to f1 in `duration`."""
    f0: float
    f1: float
    duration: float
    amplitude: float = 1e-3
    phase: float = 0.0

    def __post_init__(self):
        _positive(f0=self.f0, f1=self.f1, duration=self.duration, amplitude=self.amplitude)
        if self.f1 == self.f0:
            raise ValueError("f1 must differ from f0")

    @property
    def band_hz(self) -> tuple:
        return (min(self.f0, self.f1), max(self.f0, self.f1))


@dataclass(frozen=True)
class LogChirp(_Chirp):
    """Exponential sweep s = A sin(phi(t) + phase), f(t) = f0 exp(t / L), L = D/ln(f1/f0).

    phi(t) = 2 pi f0 L (exp(t/L) - 1); every derivative is closed form since
    phi^(m) = w(t) / L^(m-1). Equal time per octave, so low frequencies (where the mount
    resonates) get as many cycles per octave as high ones. Defined by the formula for
    all t; the caller simulates [0, duration]. Note v(0) = A w0 != 0: starting from rest
    the body sees a velocity step, i.e. a transient, as with any sine started at t = 0.
    """

    @property
    def L(self) -> float:
        return self.duration / math.log(self.f1 / self.f0)

    def instantaneous_frequency_hz(self, t):
        return self.f0 * np.exp(np.asarray(t, float) / self.L)

    def _nth(self, t, n):
        L = self.L
        w = 2 * np.pi * self.f0 * np.exp(t / L)
        ph = 2 * np.pi * self.f0 * L * (np.exp(t / L) - 1.0) + self.phase
        return _sine_of_phase(self.amplitude, ph, w, w / L, w / L**2, n, "LogChirp")


@dataclass(frozen=True)
class LinearChirp(_Chirp):
    """Linear sweep s = A sin(phi(t) + phase), f(t) = f0 + (f1 - f0) t / duration.

    phi(t) = 2 pi (f0 t + k t^2 / 2), k = (f1 - f0) / duration: equal time per hertz, so
    the high frequencies get most of the sweep (the log chirp's equal time per octave
    suits a mount's wide band better; this one is the shaker tables' other classic).
    """

    def instantaneous_frequency_hz(self, t):
        return self.f0 + (self.f1 - self.f0) / self.duration * np.asarray(t, float)

    def _nth(self, t, n):
        k = (self.f1 - self.f0) / self.duration
        w = 2 * np.pi * (self.f0 + k * t)
        ph = 2 * np.pi * (self.f0 * t + 0.5 * k * (t * t)) + self.phase
        return _sine_of_phase(self.amplitude, ph, w, 2 * np.pi * k, 0.0, n, "LinearChirp")


@dataclass(frozen=True)
class Pulse(Excitation):
    """Hammer-like base pulse p(t) = amplitude sin^4(pi (t - start) / contact_time).

    kind="displacement": p is the base displacement (it returns to 0).
    kind="velocity": p is the base velocity; the displacement is its integral and ends
    at the offset 3/8 amplitude contact_time (estimate from accelerations then).
    Why sin^4 and not a half-sine: a half-sine displacement has a velocity jump and a
    Dirac acceleration at contact; sin^4 is zero with its first three derivatives
    continuous at both ends (C^3), so s, v, a and jerk passed to the master are finite
    and continuous. Like a half-sine it has compact support (the contact time) and a
    flat spectrum up to ~1/contact_time; the first spectral zero is at 3/contact_time.
    sin^4 x = 3/8 - cos(2x)/2 + cos(4x)/8 gives exact derivatives and spectrum.
    """
    amplitude: float
    contact_time: float
    start: float = 0.0
    kind: str = "displacement"

    _C = ((0, 3 / 8), (1, -1 / 2), (2, 1 / 8))  # (m, c_m): sum c_m cos(2 pi m u / tau)

    def __post_init__(self):
        _positive(amplitude=self.amplitude, contact_time=self.contact_time)
        if self.kind not in ("displacement", "velocity"):
            raise ValueError("kind must be 'displacement' or 'velocity'")

    @property
    def band_hz(self) -> tuple:
        """(0, f) where the pulse spectrum is 10 dB below its DC value."""
        f = np.linspace(0, 3 / self.contact_time, 3001)
        m = np.abs(self.spectrum(f)) / abs(self.spectrum(0.0))
        return (0.0, float(f[np.argmax(m < 10 ** (-10 / 20))]))

    def _shape(self, u, n):
        """n-th derivative of sin^4(pi u / tau) inside the contact, n >= 0."""
        tau = self.contact_time
        out = np.zeros_like(u)
        for m, c in self._C:
            if m == 0:
                if n == 0:
                    out = out + c
                continue
            w = 2 * np.pi * m / tau
            out = out + c * w**n * np.cos(w * u + n * np.pi / 2)
        return out

    def _integral(self, u):
        """integral_0^u sin^4(pi u'/tau) du' (for the velocity pulse)."""
        tau = self.contact_time
        out = 3 / 8 * u
        for m, c in self._C[1:]:
            w = 2 * np.pi * m / tau
            out = out + c * np.sin(w * u) / w
        return out

    def _nth(self, t, n):
        tau = self.contact_time
        u = t - self.start
        inside = (u > 0) & (u < tau)
        uc = np.clip(u, 0.0, tau)
        if self.kind == "displacement":
            return self.amplitude * np.where(inside, self._shape(uc, n), 0.0)
        if n == 0:
            return self.amplitude * self._integral(uc)
        return self.amplitude * np.where(inside, self._shape(uc, n - 1), 0.0)

    def spectrum(self, f_hz):
        """Fourier transform of the pulse quantity p(t) (displacement or velocity).

        P(f) = amplitude sum_m c_m/2 [E(w - w_m) + E(w + w_m)] e^{-j w start},
        E(b) = tau e^{-j b tau/2} sinc(b tau / 2 pi).
        """
        tau = self.contact_time
        w = 2 * np.pi * np.asarray(f_hz, float)
        E = lambda b: tau * np.exp(-0.5j * b * tau) * np.sinc(b * tau / (2 * np.pi))
        out = np.zeros(w.shape, complex)
        for m, c in self._C:
            wm = 2 * np.pi * m / tau
            out = out + (c * E(w) if m == 0 else 0.5 * c * (E(w - wm) + E(w + wm)))
        return self.amplitude * out * np.exp(-1j * w * self.start)


class Table(Excitation):
    """A displacement record (times [s], displacements [m]) as the natural cubic spline
    through its rows (s'' = 0 at the first and last time), continued along its end
    tangents outside them (s'' = 0 there too): C^2 everywhere, so v and a are the exact
    derivatives of s and the mounts get v = der(s). The BaseTable source FMU plays the
    same record (its runtime's mf_table.c, the same formulas in the same order of
    operations, so the two agree to round-off); `csv_text` is the file it reads.

    At least 4 rows, strictly increasing finite times, finite values; `from_csv` reads the
    FMU's format (one optional header line, `#` comments, comma, semicolon or tab)."""

    def __init__(self, times, values):
        t = np.array(times, dtype=float).ravel()
        y = np.array(values, dtype=float).ravel()
        if t.size != y.size:
            raise ValueError(f"Table: {t.size} times but {y.size} values")
        if t.size < 4:
            raise ValueError(f"Table: {t.size} rows; the table needs at least 4")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(y))):
            raise ValueError("Table: times and values must be finite")
        bad = np.nonzero(~(np.diff(t) > 0))[0]
        if bad.size:
            raise ValueError(f"Table: times must increase strictly (row {bad[0] + 2}: "
                             f"{t[bad[0] + 1]!r} after {t[bad[0]]!r})")
        self.times, self.values = _freeze(t), _freeze(y)
        self.M = _freeze(self._second_derivatives(t.tolist(), y.tolist()))

    @staticmethod
    def _second_derivatives(t, y):
        """s'' at the knots: the tridiagonal system by the Thomas algorithm, the runtime's
        loop (mf_table.c spline()) in Python floats, so the same IEEE operations."""
        n = len(t)
        M, c = [0.0] * n, [0.0] * n
        for i in range(1, n - 1):
            h0, h1 = t[i] - t[i - 1], t[i + 1] - t[i]
            r = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0)
            d = 2.0 * (h0 + h1) - h0 * c[i - 1]
            c[i] = h1 / d
            M[i] = (r - h0 * M[i - 1]) / d
        for i in range(n - 2, 0, -1):
            M[i] = M[i] - c[i] * M[i + 1]
        return M

    @classmethod
    def from_csv(cls, path) -> "Table":
        """The table of a CSV file in the BaseTable FMU's format; ValueError naming the
        line that is not two numbers."""
        times, values, header_ok = [], [], True
        with open(path, encoding="utf-8-sig") as f:   # a spreadsheet's byte order mark
            for lineno, line in enumerate(f, 1):
                text = line.strip()
                if not text or text.startswith("#"):
                    continue
                parts = [p.strip() for p in text.replace(";", ",").replace("\t", ",").split(",")]
                try:
                    if len(parts) != 2:
                        raise ValueError
                    t, v = float(parts[0]), float(parts[1])
                except ValueError:
                    if header_ok:
                        header_ok = False
                        continue
                    raise ValueError(f"{path} line {lineno} is not two numbers "
                                     f"\"time, displacement\": {text[:60]!r}") from None
                header_ok = False
                times.append(t)
                values.append(v)
        return cls(times, values)

    def csv_text(self) -> str:
        """The record as the BaseTable FMU reads it (every double written exactly); made
        once (a million rows take seconds)."""
        if getattr(self, "_csv", None) is None:
            rows = "".join(f"{t!r},{v!r}\n"
                           for t, v in zip(self.times.tolist(), self.values.tolist()))
            self._csv = "time [s],displacement [m]\n" + rows
        return self._csv

    @property
    def digest(self) -> str:
        """Content hash of the record (which copy of the source FMU plays it)."""
        import hashlib
        return hashlib.sha256(self.csv_text().encode()).hexdigest()[:16]

    @property
    def band_hz(self):
        return (0.0, 0.5 / float(np.min(np.diff(self.times))))

    def _nth(self, t, n):
        tk, y, M = self.times, self.values, self.M
        t = np.asarray(t, dtype=float)
        lo = np.clip(np.searchsorted(tk, t, side="right") - 1, 0, tk.size - 2)
        hi = lo + 1
        h = tk[hi] - tk[lo]
        A, B = (tk[hi] - t) / h, (t - tk[lo]) / h
        if n == 0:
            out = A * y[lo] + B * y[hi] + ((A * A * A - A) * M[lo] + (B * B * B - B) * M[hi]) * (h * h) / 6.0
        elif n == 1:
            out = (y[hi] - y[lo]) / h + (-(3.0 * A * A - 1.0) * M[lo] + (3.0 * B * B - 1.0) * M[hi]) * h / 6.0
        elif n == 2:
            out = A * M[lo] + B * M[hi]
        elif n == 3:
            out = (M[hi] - M[lo]) / h
        else:
            out = np.zeros_like(t)
        # outside: the end tangents (mf_table.c table_eval)
        h0, h1 = tk[1] - tk[0], tk[-1] - tk[-2]
        slope0 = (y[1] - y[0]) / h0 - h0 * (2.0 * M[0] + M[1]) / 6.0
        slope1 = (y[-1] - y[-2]) / h1 + h1 * (M[-2] + 2.0 * M[-1]) / 6.0
        before, after = t < tk[0], t > tk[-1]
        if n == 0:
            out = np.where(before, y[0] + slope0 * (t - tk[0]), out)
            out = np.where(after, y[-1] + slope1 * (t - tk[-1]), out)
        elif n == 1:
            out = np.where(before, slope0, np.where(after, slope1, out))
        else:
            out = np.where(before | after, 0.0, out)
        return np.asarray(out, dtype=float)


# ------------------------------------------------------------------ wrappers
# Signals made from a signal: faded, delayed, repeated or tabulated. They keep the
# exact derivatives, so a master can pass them as input derivatives like the rest.

def _smoothstep_poly():
    # C^3 smoothstep x^4 (35 - 84 x + 70 x^2 - 20 x^3): 0 -> 1 with 3 derivatives 0 at ends
    return np.polynomial.Polynomial([0, 0, 0, 0, 35, -84, 70, -20])


_SMOOTH = _smoothstep_poly()
_SMOOTH_D = [_SMOOTH.deriv(k) for k in range(5)]


class Faded(Excitation):
    """signal(t) times a C^3 envelope: 0 before t_on, rising over fade_in, 1, then
    falling over fade_out from t_off (None: never). Exact derivatives (Leibniz rule).

    A smooth fade-in keeps the start-up transient of the mount's slow modes small, so a
    sine or multisine settles in a few periods instead of the ~40 s the lightly damped
    type II pole would need after an abrupt start.
    """

    def __init__(self, signal, fade_in: float, t_on: float = 0.0,
                 t_off: Optional[float] = None, fade_out: Optional[float] = None):
        self.signal = signal
        self.fade_in = float(fade_in)
        self.t_on = float(t_on)
        self.t_off = None if t_off is None else float(t_off)
        self.fade_out = self.fade_in if fade_out is None else float(fade_out)
        for attr in ("frequencies_hz", "amplitudes", "phases", "period"):
            if hasattr(signal, attr):
                setattr(self, attr, getattr(signal, attr))

    @property
    def band_hz(self):
        return self.signal.band_hz

    @staticmethod
    def _ramp(t, t0, T, n):
        """n-th time derivative of S((t - t0) / T), S the C^3 smoothstep (0 -> 1)."""
        if T <= 0:
            return (t >= t0).astype(float) if n == 0 else np.zeros_like(t)
        x = (t - t0) / T
        out = np.zeros_like(t)
        inside = (x > 0) & (x < 1)
        out[inside] = _SMOOTH_D[n](x[inside]) / T ** n
        if n == 0:
            out[x >= 1] = 1.0
        return out

    def _env(self, t, n):
        a = [self._ramp(t, self.t_on, self.fade_in, k) for k in range(n + 1)]
        if self.t_off is None:
            return a[n]
        b = [(1.0 if k == 0 else 0.0) - self._ramp(t, self.t_off, self.fade_out, k)
             for k in range(n + 1)]
        return sum(math.comb(n, k) * a[k] * b[n - k] for k in range(n + 1))

    def _nth(self, t, n):
        g = self.signal.derivatives(t, n) if n else self.signal.derivatives(t, 0)
        total = np.zeros_like(t)
        for k in range(n + 1):
            total = total + math.comb(n, k) * self._env(t, k) * g[n - k]
        return total


class Shifted(Excitation):
    """signal(t - delay)."""

    def __init__(self, signal, delay):
        self.signal, self.delay = signal, float(delay)

    @property
    def band_hz(self):
        return self.signal.band_hz

    def _nth(self, t, n):
        return self.signal.derivatives(t - self.delay, n)[n]


class Repeated(Excitation):
    """signal(t mod period): a burst repeated (the burst must start and end at rest)."""

    def __init__(self, signal, period):
        self.signal, self.period = signal, float(period)

    @property
    def band_hz(self):
        return self.signal.band_hz

    def _nth(self, t, n):
        return self.signal.derivatives(np.mod(t, self.period), n)[n]


class Tabulated(Excitation):
    """A periodic line-spectrum signal tabulated over one period on the grid dt (one
    inverse FFT per derivative order): the same values as the line sum, to round-off,
    at O(1) cost a sample instead of O(lines). Off-grid times fall back to the sum."""

    def __init__(self, signal, dt, orders=4):
        self.signal = signal
        self.period = float(signal.period)
        n = int(round(self.period / dt))
        if abs(n * dt - self.period) > 1e-9 * self.period:
            raise ValueError("the table step must divide the period")
        self.dt, self.n = self.period / n, n
        for attr in ("frequencies_hz", "amplitudes", "phases"):
            setattr(self, attr, getattr(signal, attr))
        self._m = np.rint(np.asarray(signal.frequencies_hz) * self.period).astype(int)
        if self._m.max() >= n // 2:
            raise ValueError("table too coarse for the highest line")
        self.orders = orders
        self._tab = None

    @property
    def tables(self) -> list:
        """The tables of s and its derivatives, made on first use: an engine that never
        samples the signal (the stitched assembly's source FMU makes it) pays nothing."""
        if self._tab is None:
            n = self.n
            sig = self.signal
            base = 0.5 * n * np.asarray(sig.amplitudes) * np.exp(1j * np.asarray(sig.phases))
            w = 2 * np.pi * self._m / self.period
            tab = []
            for k in range(self.orders + 1):
                X = np.zeros(n // 2 + 1, complex)
                np.add.at(X, self._m, base * (1j * w) ** k)
                tab.append(np.fft.irfft(X, n))
            self._tab = tab
        return self._tab

    @property
    def band_hz(self):
        return self.signal.band_hz

    def _nth(self, t, n):
        x = t / self.dt
        j = np.rint(x)
        if n <= self.orders and np.all(np.abs(x - j) <= 1e-6):
            return self.tables[n][np.mod(j.astype(np.int64), self.n)]
        return self.signal.derivatives(t, n)[n]


class Slot(Excitation):
    """Stands for `target`, which can be swapped between runs: a master built once on a
    Slot (and its FMU instances) then serves every signal of an experiment."""

    def __init__(self, target=None):
        self.target = target

    @property
    def band_hz(self):
        return self.target.band_hz

    def derivatives(self, t, order=3):
        return self.target.derivatives(t, order)

    def _nth(self, t, n):
        return self.target.derivatives(t, n)[n]


def _positive(**values):
    for name, v in values.items():
        if not (isinstance(v, (int, float, np.floating, np.integer)) and math.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
