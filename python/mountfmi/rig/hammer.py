"""The article's impact-hammer test (section 4, Figures 6 to 8) as a virtual test.

The rig (Modelica `Vehicles.ImpactRig`; its FMUs are the catalogue's "rig" role,
`RigParallel` and `RigSeries`, one per mount with a rig: `configs()`): a 285 g
plate, rigid below 100 Hz, on four coil springs (one spring K) and a Sylodamp SP10 pad,
the pad either beside the springs (parallel, Figure 7a) or under them (series,
Figure 7b). The hammer strikes a 2 kg base that rests on a soft support; accelerometers
on the base and the plate give the transmissibility T = A_plate / A_base.

    pad_stiffness(s, **p)              k_pad(s) of the Prony pad (Mounts.PronyPad)
    loss_factor(f), storage_stiffness(f)
    fit_prony(eta=0.61, band=(10, 100))   how the pad defaults were obtained
    transmissibility(config, f, s_real=0, **p)     closed form of the rig
    linearized_transmissibility(config, f, ...)    from the FMU's directional derivatives
    virtual_test(config, params, HammerTest(...))  FMU time simulation of several hits,
                                                   sensor noise, exponential window, H1
    plot_figure8(results, path)        the article's Figure 8 for both modules

Choice of the rig parameters (documented in the Modelica classes too):
  * pad: generalized Maxwell model, k_inf and three Maxwell branches, fitted to a
    constant loss factor 0.61 over 10-100 Hz with the storage stiffness k_pad = 8000 N/m
    at 31.62 Hz. Achieved loss factor 0.6086-0.6108 over 10-100 Hz; storage 0.655 k_pad
    at 10 Hz to 1.53 k_pad at 100 Hz (a constant storage stiffness together with a
    constant loss factor is not causal, Kramers-Kronig).
  * coil springs K = 7000 N/m (4 x 1750 N/m).
  * results: parallel peak 36.9 Hz (|T| = 3.16; |T| > peak/sqrt(2) from 29 to 43 Hz),
    |T| < 1 above 54.5 Hz; series peak 18.1 Hz (|T| = 3.9), the pad's stiffness acting as
    the type II sub-mount spring Kd; |T(100 Hz)| = 0.22 (parallel), 0.045 (series).
    With a causal constant-eta pad the parallel module's crossover is about three times
    the series module's peak frequency, so the article's "below 1 above 50 Hz" and
    "peak near 20 Hz" cannot both hold exactly; these values split the difference.

The virtual test (`virtual_test`, `python -m mountfmi rig`):
  * hammer: sin^4 force pulse (excitation.Pulse) of contact time `contact_time` (3 ms:
    within 1 dB up to 180 Hz, 3 dB at 310 Hz, first spectral zero at 1 kHz), 20 N peak;
    peak force (+-20 %) and contact time (+-10 %) scattered from hit to hit, as by hand;
  * the FMU (co-simulation interface) is stepped at `oversample` x fs with the force
    passed as the cubic through the exact pulse at four points of each step (input
    derivatives of orders 1..3); both accelerations are anti-alias filtered and
    decimated to fs (scipy.signal.resample_poly: the same linear-phase FIR filter on both
    channels, so it cancels in T), then white sensor noise of `noise_rms` is added;
  * every record (duration, 2 s: 0.5 Hz resolution) gets the exponential window
    exp(-t/decay) on both channels (decay = duration/4 by default). No force window: the
    reference is the base accelerometer, which keeps ringing after the impact;
  * H1 = sum conj(U) Y / sum |U|^2 over the hits (U base, Y plate spectra), H2 and the
    coherence gamma^2 = |sum conj(U) Y|^2 / (sum |U|^2 sum |Y|^2).

The exponential window's damping correction: windowing both channels by exp(-a t),
a = 1/decay, makes the estimate exactly T(a + j w) instead of T(j w) (y = h * u becomes
(h e^{-at}) * (u e^{-at})): every pole moves left by a, so a mode identified from the
windowed FRF shows the damping ratio zeta + a / w_n (to first order); subtract that
(`estimate.exponential_window_correction` does it exactly). The FRF returned records
s_real = a, and `mountfmi.rig.fit` evaluates its models at s = a + j w, which is the exact
correction for a parametric fit. At the default decay of 0.5 s, a = 2 1/s: Delta zeta =
0.018 at the series peak (18 Hz) and 0.009 at the parallel peak (37 Hz); the windowed
peaks read |T| = 3.49 instead of 3.88 (series) and 3.02 instead of 3.16 (parallel).
The price of the window for a fit: it correlates neighbouring bins, see mountfmi.fit.

Accuracy (tests/rig/test_rig.py): without noise H1 equals the linearised FMU at a + j w to
2e-6 over 10-100 Hz (coherence 1 - 1e-8); without the window it equals T(j w) to 1e-5
(the rig's response dies out within the 2 s record by itself). With the default noise
(0.01 m/s^2 rms) the coherence stays above 0.99 up to 60 Hz and drops to about 0.9 near
100 Hz for the series module, whose plate signal is weakest there.
"""
from __future__ import annotations

import ctypes
import json
import math
import sys
import time
from dataclasses import dataclass, asdict
from pathlib import Path
from types import MappingProxyType
from typing import Mapping, Optional, Sequence

import numpy as np

from .. import estimate as est
from .. import excitation as ex
from .. import mounts
from .. import parameters

__all__ = ["configs", "fmu_name", "PAD_SHAPE", "DEFAULTS", "ETA_TARGET", "BAND", "F_REF",
           "validate_params", "pad_stiffness", "loss_factor", "storage_stiffness",
           "suspension_stiffness", "transmissibility", "transmissibility_s",
           "PronyFit", "fit_prony", "linearized_transmissibility", "lti_response",
           "HammerTest", "RigTestResult", "virtual_test", "hammer_h1", "peak",
           "plot_figure8", "default_fmu_dir", "register_cli"]



def configs(fmu_dir=None) -> tuple:
    """The rig modules: the catalogue's mounts with an FMU of role "rig"."""
    return mounts.catalogue(fmu_dir).with_role("rig")


def fmu_name(config: str, fmu_dir=None) -> str:
    """The rig FMU of a module (the catalogue's, e.g. RigSeries for "series")."""
    _check_config(config, fmu_dir)
    return mounts.get(config, fmu_dir).fmu("rig")


#: Prony coefficients of the Sylodamp pad (Mounts.PronyPad defaults; from fit_prony,
#: rounded to 4 digits): k_pad(s) = k_pad [g_inf + sum g_i tau_i s / (1 + tau_i s)].
PAD_SHAPE: Mapping[str, float] = MappingProxyType({
    "g_inf": 0.4117, "g_1": 0.3991, "tau_1": 0.01687, "g_2": 0.4846, "tau_2": 0.003984,
    "g_3": 2.040, "tau_3": 0.0006665})

#: Parameters of the FMUs RigParallel / RigSeries (SI units).
DEFAULTS: Mapping[str, float] = MappingProxyType({
    "M": 0.285, "K": 7000.0, "k_pad": 8000.0, **PAD_SHAPE,
    "m_base": 2.0, "k_support": 1300.0, "d_support": 30.0})

ETA_TARGET = 0.61                 # Sylodamp SP10 loss factor (article, section 4)
BAND = (10.0, 100.0)              # the article's test band [Hz]
F_REF = math.sqrt(BAND[0] * BAND[1])   # 31.62 Hz: k_pad is the storage stiffness here


def default_fmu_dir() -> Path:
    """The project's FMUs (MOUNTFMI_FMU_DIR overrides): mounts.default_fmu_dir()."""
    return mounts.default_fmu_dir()


#: The rig's limits (mountfmi.parameters): every parameter finite and > 0.
_LIMITS = MappingProxyType({name: parameters.Limit(value) for name, value in DEFAULTS.items()})
_MESSAGES = {"name": "unknown rig parameter {name!r}; the rig takes {allowed}",
             "number": "rig parameter {name!r} must be a number, got {value!r}",
             "finite": "rig parameter {name!r} must be finite and {bound}, got {value!r}",
             "range": "rig parameter {name!r} must be finite and {bound}, got {value!r}"}


def validate_params(params: Optional[Mapping] = None) -> dict:
    """DEFAULTS with `params` applied; names checked, values finite and > 0."""
    return parameters.check("rig", params, table=_LIMITS, messages=_MESSAGES)


def _check_config(config: str, fmu_dir=None) -> None:
    known = configs(fmu_dir)
    if config not in known:
        raise ValueError(f"unknown rig configuration {config!r}; expected one of "
                         f"{', '.join(known)}")


# ------------------------------------------------------------------ pad and closed form

def _pad(params):
    p = {k: params.get(k, DEFAULTS[k]) for k in ("k_pad", *PAD_SHAPE)}
    return p["k_pad"], p["g_inf"], [(p[f"g_{i}"], p[f"tau_{i}"]) for i in (1, 2, 3)]


def pad_stiffness(s, **params):
    """Complex k_pad(s) = k_pad [g_inf + sum_i g_i tau_i s / (1 + tau_i s)] [N/m].

    Array-valued parameters broadcast against s (numpy rules)."""
    s = np.asarray(s, dtype=complex)
    k_pad, g_inf, branches = _pad(params)
    k = g_inf + 0.0 * s
    for g, tau in branches:
        k = k + g * tau * s / (1.0 + tau * s)
    return k_pad * k


def loss_factor(freq_hz, **params):
    """eta(f) = k''/k' of the pad at real frequencies."""
    k = pad_stiffness(2j * np.pi * np.asarray(freq_hz, float), **params)
    return k.imag / k.real


def storage_stiffness(freq_hz, **params):
    """k'(f) = Re k_pad(j 2 pi f) [N/m]."""
    return pad_stiffness(2j * np.pi * np.asarray(freq_hz, float), **params).real


#: The closed forms of the article's two rig modules (Figure 7), written by hand: the
#: springs K beside the pad (Mounts.SpringsBesidePad) or on it (Mounts.SpringsOnPad).
_MODULES = {"parallel": lambda K, kp: K + kp, "series": lambda K, kp: K * kp / (K + kp)}


def suspension_stiffness(config: str, s, **params):
    """k(s) of the module: K + k_pad(s) (parallel), K k_pad / (K + k_pad) (series)."""
    _check_config(config)
    if config not in _MODULES:
        raise ValueError(f"the rig module of {config} has no closed form here (the "
                         "article's are parallel and series): use "
                         "linearized_transmissibility (its FMU)")
    K = params.get("K", DEFAULTS["K"])
    return _MODULES[config](K, pad_stiffness(s, **params))


def transmissibility_s(config: str, s, **params):
    """T(s) = A_plate / A_base = k(s) / (M s^2 + k(s)) at complex s."""
    s = np.asarray(s, dtype=complex)
    k = suspension_stiffness(config, s, **params)
    return k / (params.get("M", DEFAULTS["M"]) * s**2 + k)


def transmissibility(config: str, freq_hz, s_real: float = 0.0, **params):
    """T(s_real + j 2 pi f); s_real = 1/decay reproduces an exponentially windowed estimate."""
    return transmissibility_s(config, s_real + 2j * np.pi * np.asarray(freq_hz, float),
                              **params)


def peak(freq_hz, magnitude):
    """(f, |T|) of the largest value, refined by a parabola through 3 samples (log-log)."""
    f = np.asarray(freq_hz, float)
    m = np.asarray(magnitude, float)
    i = int(np.argmax(m))
    if 0 < i < m.size - 1:
        c = np.polyfit(np.log(f[i - 1:i + 2]), np.log(m[i - 1:i + 2]), 2)
        if c[0] < 0:
            xv = -c[1] / (2 * c[0])
            return float(np.exp(xv)), float(np.exp(np.polyval(c, xv)))
    return float(f[i]), float(m[i])


@dataclass(frozen=True)
class PronyFit:
    """A Prony (generalized Maxwell) pad normalized to unit storage stiffness at f_ref."""
    g_inf: float
    g: tuple
    tau: tuple
    f_ref: float
    band: tuple
    eta_target: float
    eta_range: tuple       # achieved min/max loss factor over band
    storage_range: tuple   # min/max k'/k_pad over band

    def params(self, digits: Optional[int] = None) -> dict:
        """{'g_inf':..., 'g_1':..., 'tau_1':...}, optionally rounded to `digits` digits."""
        r = (lambda v: float(f"{v:.{digits}g}")) if digits else float
        out = {"g_inf": r(self.g_inf)}
        for i, (g, t) in enumerate(zip(self.g, self.tau), 1):
            out[f"g_{i}"], out[f"tau_{i}"] = r(g), r(t)
        return out


def fit_prony(eta: float = ETA_TARGET, band: tuple = BAND, n_branches: int = 3,
              n_points: int = 61, f_ref: Optional[float] = None) -> PronyFit:
    """Least-squares Prony fit to a constant loss factor `eta` over `band` [Hz].

    Residuals ln(eta(f)/eta) at n_points log-spaced frequencies plus ln k'(f_ref) (the
    normalization k'(f_ref) = 1, f_ref default the geometric band centre); parameters
    in log space (all positive); start: relaxation frequencies spread over the band.
    The storage stiffness is left free across the band (see the module docstring).
    """
    if not (0 < eta and band[0] > 0 and band[1] > band[0] and n_branches >= 1):
        raise ValueError("need eta > 0, 0 < band[0] < band[1] and n_branches >= 1")
    f_ref = math.sqrt(band[0] * band[1]) if f_ref is None else float(f_ref)
    f = np.geomspace(band[0], band[1], n_points)

    def kn(x, ff):
        s = 2j * np.pi * np.asarray(ff, float)
        k = np.exp(x[0]) + 0.0 * s
        for i in range(n_branches):
            g, tau = np.exp(x[1 + 2 * i]), np.exp(x[2 + 2 * i])
            k = k + g * tau * s / (1 + tau * s)
        return k

    def res(x):
        k = kn(x, f)
        return np.concatenate([np.log(k.imag / k.real / eta), [np.log(kn(x, [f_ref])[0].real)]])

    taus = 1.0 / (2 * np.pi * np.geomspace(band[0], band[1], n_branches))
    from scipy import optimize   # lazily, as every scipy import here: `rig --help` needs none
    x0 = [math.log(0.4)] + sum([[math.log(0.5), math.log(t)] for t in taus], [])
    sol = optimize.least_squares(res, x0, xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=20000)
    x = sol.x
    scale = kn(x, [f_ref])[0].real
    g_inf = math.exp(x[0]) / scale
    g = tuple(math.exp(x[1 + 2 * i]) / scale for i in range(n_branches))
    tau = tuple(math.exp(x[2 + 2 * i]) for i in range(n_branches))
    fd = np.geomspace(band[0], band[1], 2001)
    k = kn(x, fd) / scale
    e = k.imag / k.real
    return PronyFit(g_inf, g, tau, f_ref, tuple(band), eta, (float(e.min()), float(e.max())),
                    (float(k.real.min()), float(k.real.max())))


# ------------------------------------------------------------------ FMU linearisation

def lti_response(lin, s, input_name: str, output_name: str):
    """C (sI - A)^-1 B + D of a fmu.Linearization at complex s (one input, one output)."""
    s = np.asarray(s, dtype=complex)
    j = lin.inputs.index(input_name)
    i = lin.outputs.index(output_name)
    n = lin.A.shape[0]
    out = np.empty(s.size, dtype=complex)
    for k, sk in enumerate(s.ravel()):
        x = np.linalg.solve(sk * np.eye(n) - lin.A, lin.B[:, j]) if n else np.zeros(0)
        out[k] = (lin.C[i] @ x if n else 0.0) + lin.D[i, j]
    return out.reshape(s.shape)


def linearized_transmissibility(config: str, freq_hz, params: Optional[Mapping] = None,
                                fmu_dir=None, s_real: float = 0.0, lin=None):
    """A_plate / A_base of the rig FMU, linearised (directional derivatives) at s_real + j w."""
    from .. import fmu as fmu_mod
    _check_config(config)
    if lin is None:
        path = Path(fmu_dir or default_fmu_dir()) / f"{fmu_name(config, fmu_dir)}.fmu"
        lin = fmu_mod.linearize(path, {k: v for k, v in (params or {}).items()})
    s = s_real + 2j * np.pi * np.asarray(freq_hz, float)
    return (lti_response(lin, s, "f_hammer", "a_plate")
            / lti_response(lin, s, "f_hammer", "a_base"))


# ------------------------------------------------------------------ the virtual test

@dataclass(frozen=True)
class HammerTest:
    """Settings of the virtual impact test (the analyst's choices)."""
    hits: int = 5                  # averages
    contact_time: float = 0.003    # s, hammer tip (sin^4 pulse length)
    peak_force: float = 20.0       # N, nominal
    scatter: float = 0.2           # relative hit-to-hit spread of the peak force (uniform);
    #                                half of it on the contact time
    fs: float = 1024.0             # Hz, sample rate of the analysed records
    duration: float = 2.0          # s, record length (resolution 1/duration)
    oversample: int = 4            # FMU communication steps per sample (anti-alias filter)
    pretrigger: float = 0.02       # s before the hit
    noise_rms: float = 0.01        # m/s^2, white noise of each accelerometer
    decay: Optional[float] = None  # s, exponential window time constant (duration/4)
    window: str = "exponential"    # or "none" (rectangular: the record as it is)
    seed: int = 0
    tolerance: float = 1e-8        # FMU integrator tolerance

    def __post_init__(self):
        for name in ("contact_time", "peak_force", "fs", "duration", "tolerance"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        if not (isinstance(self.hits, int) and self.hits >= 1):
            raise ValueError(f"hits must be an integer >= 1, got {self.hits!r}")
        if not (isinstance(self.oversample, int) and self.oversample >= 1):
            raise ValueError(f"oversample must be an integer >= 1, got {self.oversample!r}")
        if not (0 <= self.scatter < 1):
            raise ValueError(f"scatter must be in [0, 1), got {self.scatter!r}")
        if not (self.noise_rms >= 0 and math.isfinite(self.noise_rms)):
            raise ValueError(f"noise_rms must be >= 0, got {self.noise_rms!r}")
        if not (0 <= self.pretrigger < self.duration / 2):
            raise ValueError("pretrigger must be >= 0 and shorter than half the record")
        if self.decay is not None and not (math.isfinite(self.decay) and self.decay > 0):
            raise ValueError(f"decay must be > 0, got {self.decay!r}")
        if self.window not in ("exponential", "none"):
            raise ValueError(f"window must be 'exponential' or 'none', got {self.window!r}")
        if self.contact_time > self.duration / 4:
            raise ValueError("contact_time must be shorter than a quarter of the record")

    @property
    def window_decay(self) -> Optional[float]:
        """Time constant of the exponential window, None without window."""
        if self.window == "none":
            return None
        return self.decay if self.decay is not None else self.duration / 4.0

    @property
    def n_samples(self) -> int:
        return int(round(self.fs * self.duration))


_VINV = np.linalg.inv(np.vander(np.array([0.0, 1 / 3, 2 / 3, 1.0]), 4, increasing=True))


def _cubic_derivatives(w, h):
    """Derivatives 1..3 at each step start of the cubic through w at 0, h/3, 2h/3, h
    (w sampled every h/3: 3n + 1 values) -> three arrays of n."""
    n = (w.size - 1) // 3
    W = np.stack([w[0:3 * n:3], w[1:3 * n:3], w[2:3 * n:3], w[3::3]], axis=1)
    c = W @ _VINV.T
    return c[:, 1] / h, 2.0 * c[:, 2] / h**2, 6.0 * c[:, 3] / h**3


class _RigDriver:
    """One rig FMU (CS) stepped with a force input and its derivatives of orders 1..3."""

    def __init__(self, path: Path, params: Mapping[str, float], tolerance: float):
        from fmpy import fmi2
        from .. import fmu as fmu_mod
        self._fmu = fmu_mod
        self.path = Path(path)
        if not self.path.is_file():
            raise FileNotFoundError(
                f"{self.path} not found; build it with `python -m mountfmi build "
                f"{self.path.stem} --out {self.path.parent}` or pass --fmu-dir")
        self.lf = fmu_mod.open_fmu(self.path, "cs")
        self.inst = fmu_mod.instantiate(self.lf, "cs", "rig")
        self.params = dict(params)
        self.tolerance = tolerance
        vr = self.lf.vr
        self._uvr = (fmi2.fmi2ValueReference * 1)(vr["f_hammer"])
        self._dvr = (fmi2.fmi2ValueReference * 3)(*([vr["f_hammer"]] * 3))
        self._dord = (fmi2.fmi2Integer * 3)(1, 2, 3)
        self._yvr = (fmi2.fmi2ValueReference * 2)(vr["a_base"], vr["a_plate"])
        self._u = (fmi2.fmi2Real * 1)()
        self._d = (fmi2.fmi2Real * 3)()
        self._y = (fmi2.fmi2Real * 2)()
        dll = self.inst.dll
        self._doStep = dll.fmi2DoStep
        self._doStep.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
        self._doStep.restype = ctypes.c_int
        self._setReal, self._getReal = dll.fmi2SetReal, dll.fmi2GetReal
        self._setDer = dll.fmi2SetRealInputDerivatives
        self._fresh = True

    def run(self, force: ex.Excitation, h: float, n_steps: int):
        """(a_base, a_plate) at t = 0, h, ..., n_steps h for the force signal."""
        inst = self.inst
        if not self._fresh:
            inst.reset()
        self._fresh = False
        self._fmu.initialize(inst, self.lf, self.params, self.tolerance)
        tt = np.arange(3 * n_steps + 1) * (h / 3.0)
        w = force.s(tt)
        d1, d2, d3 = _cubic_derivatives(w, h)
        fk = w[0::3]
        comp = inst.component
        ab, ap = np.empty(n_steps + 1), np.empty(n_steps + 1)
        u, d, y = self._u, self._d, self._y
        setReal, getReal, setDer, doStep = self._setReal, self._getReal, self._setDer, self._doStep
        uvr, dvr, dord, yvr = self._uvr, self._dvr, self._dord, self._yvr
        u[0] = fk[0]
        setReal(comp, uvr, 1, u)
        getReal(comp, yvr, 2, y)
        ab[0], ap[0] = y[0], y[1]
        for i in range(n_steps):
            d[0], d[1], d[2] = d1[i], d2[i], d3[i]
            if setDer(comp, dvr, 3, dord, d) > 1:
                self._fail("fmi2SetRealInputDerivatives", i * h)
            if doStep(comp, i * h, h, 1) > 1:
                self._fail("fmi2DoStep", i * h)
            u[0] = fk[i + 1]
            setReal(comp, uvr, 1, u)
            getReal(comp, yvr, 2, y)
            ab[i + 1], ap[i + 1] = y[0], y[1]
        return ab, ap

    def _fail(self, what, t):
        raise self._fmu.FMICallError(f"{self.path.name}: {what} failed at t={t:g}: "
                                 f"{self.inst.mountfmi_logger.last()}")

    def close(self):
        for call in (self.inst.terminate, self.inst.freeInstance):
            try:
                call()
            except Exception:
                pass


def hammer_h1(u_records: Sequence, y_records: Sequence, fs: float, decay: Optional[float],
              fmax: Optional[float] = None):
    """(H1, H2) over several impact records with the exponential window exp(-t/decay).

    u: reference (base acceleration), y: response (plate acceleration), one row a hit,
    t = 0 at the first sample. decay None: no window. Both FRFs carry the coherence and
    s_real = 1/decay (the estimate is T(s_real + j w), see the module docstring).
    DC is dropped; fmax limits the bins returned.
    """
    U = np.asarray(u_records, float)
    Y = np.asarray(y_records, float)
    if U.ndim != 2 or U.shape != Y.shape:
        raise ValueError("u and y must be (hits, samples) arrays of equal shape")
    n = U.shape[1]
    t = np.arange(n) / fs
    a = 0.0 if decay is None else 1.0 / decay
    w = np.exp(-a * t)
    Uf = np.fft.rfft(U * w, axis=1)
    Yf = np.fft.rfft(Y * w, axis=1)
    f = np.fft.rfftfreq(n, 1.0 / fs)
    Suu = np.sum(np.abs(Uf) ** 2, axis=0)
    Syy = np.sum(np.abs(Yf) ** 2, axis=0)
    Suy = np.sum(np.conj(Uf) * Yf, axis=0)
    keep = (f > 0) & (Suu > 0)
    if fmax is not None:
        keep &= f <= fmax
    f, Suu, Syy, Suy = f[keep], Suu[keep], Syy[keep], Suy[keep]
    coh = np.clip(np.abs(Suy) ** 2 / (Suu * Syy), 0.0, 1.0)
    H1 = Suy / Suu
    H2 = Syy / np.conj(Suy)
    method = (f"impact H1 ({U.shape[0]} hits, "
              + ("no window)" if decay is None else f"exponential window decay {decay:g} s)"))
    return (est.FRF(f, H1, coh, method, None, a),
            est.FRF(f, H2, coh, method.replace("H1", "H2"), None, a))


@dataclass(frozen=True, eq=False)
class RigTestResult:
    """One configuration's virtual test.

    frf: H1 with coherence and s_real = 1/decay (up to the analysis bandwidth fs/2.56);
    h2: H2; model: the linearised FMU at j w (what an ideal test would show);
    model_windowed: at s_real + j w (what the windowed estimate converges to);
    records: (t, force, a_base, a_plate) arrays of (hits, samples), noise included.
    """
    config: str
    params: dict
    test: HammerTest
    frf: est.FRF
    h2: est.FRF
    model: np.ndarray
    model_windowed: np.ndarray
    records: Optional[tuple] = None
    seconds: float = 0.0
    fmu: str = ""       # the rig FMU (model identifier) the test ran

    def in_band(self, band=BAND):
        f = self.frf.frequency_hz
        return (f >= band[0]) & (f <= band[1])

    def summary(self) -> dict:
        m = self.in_band()
        f = self.frf.frequency_hz[m]
        pk_f, pk_m = peak(f, self.frf.magnitude[m])
        mk_f, mk_m = peak(f, np.abs(self.model[m]))
        err_w = np.abs(self.frf.response[m] / self.model_windowed[m] - 1)
        err = np.abs(self.frf.response[m] / self.model[m] - 1)
        above = f[(f > pk_f) & (self.frf.magnitude[m] < 1)]
        return {
            "config": self.config, "fmu": self.fmu, "hits": self.test.hits,
            "peak_hz": pk_f, "peak_magnitude": pk_m,
            "model_peak_hz": mk_f, "model_peak_magnitude": mk_m,
            "crossing_hz": float(above[0]) if above.size else None,
            "magnitude_100hz": float(np.interp(100.0, f, self.frf.magnitude[m])),
            "coherence_min_10_100hz": float(self.frf.coherence[m].min()),
            "max_rel_error_vs_windowed_model": float(err_w.max()),
            "max_rel_error_vs_model": float(err.max()),
            "window_decay_s": self.test.window_decay,
            "window_s_real": self.frf.s_real,
            "window_delta_zeta_at_peak": self.frf.s_real / (2 * math.pi * mk_f),
            "window": self.test.window,
            "seconds": self.seconds,
        }


def virtual_test(config: str, params: Optional[Mapping] = None,
                 test: HammerTest = HammerTest(), fmu_dir=None,
                 keep_records: bool = True) -> RigTestResult:
    """Simulate test.hits hammer hits on the rig FMU, add sensor noise, estimate H1."""
    from scipy import signal
    from .. import fmu as fmu_mod
    _check_config(config)
    p = validate_params(params)
    t0 = time.perf_counter()
    path = Path(fmu_dir or default_fmu_dir()) / f"{fmu_name(config, fmu_dir)}.fmu"
    rng = np.random.default_rng(test.seed)
    n = test.n_samples
    q = test.oversample
    h = 1.0 / (test.fs * q)
    n_steps = n * q + (8 * q if q > 1 else 0)   # a little extra for the filter's end
    changed = {k: v for k, v in p.items() if v != DEFAULTS[k]}
    driver = _RigDriver(path, changed, test.tolerance)
    try:
        ab, ap, ff = [], [], []
        for _ in range(test.hits):
            amp = test.peak_force * (1 + test.scatter * rng.uniform(-1, 1))
            tau = test.contact_time * (1 + 0.5 * test.scatter * rng.uniform(-1, 1))
            start = test.pretrigger + rng.uniform(0, 1.0 / test.fs)
            pulse = ex.Pulse(amp, tau, start)
            a_b, a_p = driver.run(pulse, h, n_steps)
            force = pulse.s(np.arange(n_steps + 1) * h)
            if q > 1:
                a_b, a_p, force = (signal.resample_poly(x, 1, q)[:n] for x in (a_b, a_p, force))
            else:
                a_b, a_p, force = a_b[:n], a_p[:n], force[:n]
            ab.append(a_b + test.noise_rms * rng.standard_normal(n))
            ap.append(a_p + test.noise_rms * rng.standard_normal(n))
            ff.append(force)
    finally:
        driver.close()
    fmax = test.fs / 2.56
    h1, h2 = hammer_h1(ab, ap, test.fs, test.window_decay, fmax=fmax)
    lin = fmu_mod.linearize(path, changed)
    f = h1.frequency_hz
    model = linearized_transmissibility(config, f, lin=lin)
    model_w = linearized_transmissibility(config, f, lin=lin, s_real=h1.s_real)
    records = None
    if keep_records:
        records = (np.arange(n) / test.fs, np.array(ff), np.array(ab), np.array(ap))
    return RigTestResult(config, p, test, h1, h2, model, model_w, records,
                         time.perf_counter() - t0, path.stem)


# ------------------------------------------------------------------ output

def plot_figure8(results: Sequence[RigTestResult], path, band=BAND) -> None:
    """The article's Figure 8: measured transmissibility of both modules (log magnitude
    over linear frequency, 10-100 Hz), the linearised model dashed, coherence below."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    colors = {"parallel": "tab:blue", "series": "tab:red"}
    fig, (ax, axc) = plt.subplots(2, 1, figsize=(7.5, 6.2), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 1]})
    for r in results:
        m = r.in_band(band)
        f = r.frf.frequency_hz[m]
        c = colors.get(r.config, None)
        ax.semilogy(f, r.frf.magnitude[m], color=c, lw=1.6,
                    label=f"{r.config}-type (virtual test, H1, {r.test.hits} hits)")
        ax.semilogy(f, np.abs(r.model[m]), color=c, lw=1.0, ls="--",
                    label=f"{r.config}-type (linearised FMU)")
        axc.plot(f, r.frf.coherence[m], color=c, lw=1.2)
    ax.axhline(1.0, color="0.5", lw=0.8)
    ax.set_ylabel("Transmissibility |A_plate / A_base|")
    ax.set_title("Transmissibility from accelerations (virtual impact test, cf. article Fig. 8)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    axc.set_ylabel("Coherence")
    axc.set_xlabel("Frequency [Hz]")
    axc.set_ylim(0, 1.05)
    axc.set_xlim(band)
    axc.grid(True, alpha=0.3)
    fig.tight_layout()
    from ..plots import save_figure
    try:
        save_figure(fig, path, dpi=130)
    finally:
        plt.close(fig)


def write_result_csv(result: RigTestResult, path) -> None:
    """The H1 estimate in the measured-data CSV format of mountfmi.rig.measured (frequency,
    magnitude, phase, coherence; s_real in the header) plus the model columns."""
    from . import measured
    extra = {"model_magnitude": np.abs(result.model),
             "model_phase_deg": measured.unwrapped_phase_deg(result.model),
             "model_windowed_magnitude": np.abs(result.model_windowed),
             "model_windowed_phase_deg": measured.unwrapped_phase_deg(result.model_windowed)}
    meta = {"source": f"mountfmi virtual impact test, {result.config} module "
                      f"({result.fmu}.fmu)",
            "hits": result.test.hits, "contact_time_s": result.test.contact_time,
            "noise_rms_m_s2": result.test.noise_rms, "seed": result.test.seed,
            "params": " ".join(f"{k}={v:g}" for k, v in result.params.items())}
    measured.write_csv(path, result.frf, extra=extra, meta=meta)


# ------------------------------------------------------------------ command line

def _parse_set(items) -> dict:
    out = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise ValueError(f"--set {item!r}: expected NAME=VALUE, e.g. --set K=7000")
        try:
            out[name] = float(value)
        except ValueError:
            raise ValueError(f"--set {item!r}: {value.strip()!r} is not a number") from None
    return out


def register_cli(sub) -> None:
    """`python -m mountfmi rig` (called by mountfmi.cli)."""
    from ..cli import VERBS
    p = sub.add_parser(
        "rig", help=VERBS["rig"].help,
        description="Simulate hammer hits on the rig FMUs (RigParallel, RigSeries), add "
                    "accelerometer noise, estimate H1 transmissibility and coherence with an "
                    "exponential window, and write CSV, UFF 58 and a Figure-8-style PNG. "
                    "Example: python -m mountfmi rig --hits 5 --noise 0.01 --out /tmp/rig")
    try:
        known = configs()
    except mounts.CatalogueError:
        known = ()
    p.add_argument("--config", nargs="+", default=None, metavar="|".join(known) or "CONFIG",
                   help="which rig modules, of the catalogue's mounts with a rig FMU: "
                        f"{mounts.help_list(role='rig')} (default all). "
                        "Example: --config series")
    p.add_argument("--hits", type=int, default=HammerTest.hits, help="hits averaged (default 5)")
    p.add_argument("--contact-time", type=float, default=HammerTest.contact_time, metavar="S",
                   help="hammer contact time in s (default 0.003)")
    p.add_argument("--peak-force", type=float, default=HammerTest.peak_force, metavar="N",
                   help="nominal peak hammer force in N (default 20)")
    p.add_argument("--noise", type=float, default=HammerTest.noise_rms, metavar="M/S2",
                   help="rms accelerometer noise in m/s^2 (default 0.01; 0 = none)")
    p.add_argument("--decay", type=float, default=None, metavar="S",
                   help="exponential window time constant in s (default duration/4)")
    p.add_argument("--no-window", action="store_true",
                   help="no exponential window (the estimate is then T(j w) itself)")
    p.add_argument("--duration", type=float, default=HammerTest.duration, metavar="S",
                   help="record length in s (default 2)")
    p.add_argument("--fs", type=float, default=HammerTest.fs, metavar="HZ",
                   help="sample rate in Hz (default 1024)")
    p.add_argument("--seed", type=int, default=0, help="random seed (hit scatter, noise)")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="rig parameter, e.g. --set K=7000 --set k_pad=8000 (names: "
                        + ", ".join(DEFAULTS) + ")")
    p.add_argument("--fmu-dir", default=None, metavar="DIR",
                   help="folder with RigParallel.fmu and RigSeries.fmu (default fmus/)")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="output folder (default results/rig-YYYYmmdd-HHMMSS)")
    p.add_argument("--no-plot", action="store_true", help="skip the PNG")
    p.set_defaults(func=_cmd_rig)


def _cmd_rig(args) -> int:
    from ..cli import UsageError
    from . import measured
    try:
        if args.config is None:
            args.config = list(configs())
        for c in args.config:
            _check_config(c)
        if len(set(args.config)) != len(args.config):
            raise ValueError("--config lists a module twice")
        params = validate_params(_parse_set(args.set))
        test = HammerTest(hits=args.hits, contact_time=args.contact_time,
                          peak_force=args.peak_force, noise_rms=args.noise, decay=args.decay,
                          duration=args.duration, fs=args.fs, seed=args.seed,
                          window="none" if args.no_window else "exponential")
    except ValueError as exc:
        raise UsageError(f"rig: {exc}") from None
    fmu_dir = Path(args.fmu_dir) if args.fmu_dir else default_fmu_dir()
    missing = [fmu_name(c) for c in args.config if not (fmu_dir / f"{fmu_name(c)}.fmu").is_file()]
    if missing:
        raise UsageError(f"rig: {', '.join(m + '.fmu' for m in missing)} not in {fmu_dir}; "
                         f"build with `python -m mountfmi build {' '.join(missing)} --out DIR` "
                         "and pass --fmu-dir DIR")
    from ..cli import check_out_dir
    out = check_out_dir(args.out if args.out else
                        Path("results") / f"rig-{time.strftime('%Y%m%d-%H%M%S')}", "rig")
    out.mkdir(parents=True, exist_ok=True)
    results, summary = [], []
    for c in args.config:
        r = virtual_test(c, params, test, fmu_dir)
        results.append(r)
        write_result_csv(r, out / f"rig-{c}.csv")
        try:
            measured.write_uff(out / f"rig-{c}.uff", r.frf)
        except measured.MissingDependency as exc:
            print(f"rig: UFF not written ({exc})", file=sys.stderr)
        s = r.summary()
        summary.append(s)
        print(f"{c:9s} peak {s['peak_hz']:6.2f} Hz |T| {s['peak_magnitude']:5.2f} "
              f"(model {s['model_peak_hz']:6.2f} Hz {s['model_peak_magnitude']:5.2f}); "
              f"|T(100 Hz)| {s['magnitude_100hz']:.3f}; coherence >= "
              f"{s['coherence_min_10_100hz']:.3f} over 10-100 Hz; "
              f"max |H1/T(a+jw) - 1| {s['max_rel_error_vs_windowed_model']:.2e}")
    if not args.no_plot:
        plot_figure8(results, out / "figure8.png")
    from ..atomic import atomic_path
    with atomic_path(out / "summary.json") as tmp, open(tmp, "w") as fh:
        json.dump({"params": params, "test": asdict(test), "results": summary}, fh, indent=2)
    print(f"written to {out}")
    return 0
