"""One experiment = assembly + base signal + estimator -> a transmissibility curve.

    transmissibility(mount, freq_hz, params=None, method="multisine",
                     assembly="monolithic", fmu_dir=None, **options)
        -> TransmissibilityResult

is the single entry point used by `python -m mountfmi run` and by the sweep. The mount
is one of MOUNTS, the assembly one of ASSEMBLIES and the method one of METHODS:

    linearize     exact T from the FMUs' directional derivatives (no time simulation)
    stepped-sine  one sine per frequency (faded in, except on the stitched assembly
                  whose BaseExcitation FMU starts a plain sine), settling judged from
                  the data (estimate.steady_state_reached on the output less its
                  one-period moving average, so the slow start-up transient of the
                  mount's own modes does not hide a settled high-frequency response),
                  input and output fitted over the last whole periods by least squares
                  with a cubic trend (the slow transient cannot leak into the sine)
    multisine     Schroeder-phase periodic multisines, one per frequency band (each band
                  its own period and communication step), transient discarded by
                  period-to-period convergence, T by estimate.multisine_frf
    chirp         faded log chirp per band, Welch H1 (and H2) with coherence
    impulse       hammer-like sin^4 base displacement pulse, zero-padded FFT ratio
    random        band-limited random (or ISO 8608 road) base, Welch H1 + coherence

Where the frequencies of a result come from: linearize and stepped-sine give T at the
requested frequencies exactly. A periodic multisine only excites harmonics of its
period, so each requested frequency is replaced by the nearest free harmonic of its
band's period (no interpolation: `frequency_hz` of the result are the excited lines;
info["requested_hz"] keeps the request, info["max_frequency_offset"] says how far the
lines moved: at most max_offset, 0.5 % by default, 1 % through the master; pass
``at="requested"`` to excite the two harmonics bracketing each requested frequency and
interpolate between them instead, 1/period apart). chirp, impulse and random estimate on an FFT grid and interpolate
(complex, linear) to the requested frequencies; info says so.

Engines: the monolithic assembly is run by a small single-FMU driver here (engine
"direct", the default) that feeds the FMU the base motion over each communication
step as the cubic through the exact signal at 4 points of the step (passed as input
derivatives of orders 1..3), so the input is exact to ~ (omega h)^4 / 2000 instead of
the (omega h)^4 / 24 of a Taylor expansion. The stitched assemblies are run by
mountfmi.cosim (Master); engine="master" runs the monolithic assembly through it too.
"""
from __future__ import annotations

import ctypes
import math
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

import numpy as np

from .atomic import atomic_path
from . import closedform as cf
from . import estimate as est
from . import excitation as ex

__all__ = ["METHODS", "ASSEMBLIES", "MOUNTS", "PARAMETERS", "TransmissibilityResult",
           "transmissibility", "validate_params", "parse_freq", "parse_set",
           "default_fmu_dir", "register_cli", "Faded", "CSV_COLUMNS", "FMI_VERSIONS",
           "check_fmi", "fmu_folder"]

METHODS = ("linearize", "stepped-sine", "multisine", "chirp", "impulse", "random")
ASSEMBLIES = ("monolithic", "stitched", "stitched-external")
MOUNTS = ("parallel", "series", "typeI", "typeII", "typeIII")

#: Parameter names per mount (typeIII: both sub-mount elements, Cd and Kd).
PARAMETERS = {
    "parallel": ("M", "K", "C"),
    "series": ("M", "K", "C"),
    "typeI": ("M", "K", "C", "Cd"),
    "typeII": ("M", "K", "C", "Kd"),
    "typeIII": ("M", "K", "C", "Cd", "Kd"),
}

MONOLITHIC_FMU = {"parallel": "QuarterCarParallel", "series": "QuarterCarSeries",
                  "typeI": "QuarterCarTypeI", "typeII": "QuarterCarTypeII",
                  "typeIII": "QuarterCarTypeIII"}
MOUNT_FMU = {"parallel": "ParallelMount", "series": "SeriesMount",
             "typeI": "ExtendedSeriesTypeI", "typeII": "ExtendedSeriesTypeII",
             "typeIII": "ExtendedSeriesTypeIII"}

CSV_COLUMNS = ("frequency_hz", "magnitude", "phase_deg", "coherence",
               "closed_form_magnitude", "closed_form_phase_deg")


def default_fmu_dir() -> Path:
    """fmus/ of the repository (MOUNTFMI_FMU_DIR overrides)."""
    env = os.environ.get("MOUNTFMI_FMU_DIR")
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[2] / "fmus"


# ------------------------------------------------------------------------ parameters

def validate_params(mount: str, params: Optional[dict] = None) -> dict:
    """Defaults (closedform.DEFAULTS) filled in; names and values checked.

    ValueError naming the mount or the offending parameter: unknown mount, a name the
    mount does not use, a value that is not a finite number > 0.
    """
    if mount not in PARAMETERS:
        raise ValueError(f"unknown mount {mount!r}; expected one of {', '.join(MOUNTS)}")
    params = dict(params or {})
    allowed = PARAMETERS[mount]
    for name in params:
        if name not in allowed:
            raise ValueError(f"parameter {name!r} is not used by the {mount} mount "
                             f"(it takes {', '.join(allowed)})")
    out = {}
    for name in allowed:
        value = params.get(name, cf.DEFAULTS[name])
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise ValueError(f"parameter {name!r} must be a real number, got {value!r}") from None
        if not math.isfinite(v) or v <= 0:
            raise ValueError(f"parameter {name!r} must be a finite number > 0, got {value!r}")
        out[name] = v
    return out


def parse_freq(text: str) -> np.ndarray:
    """'START:STOP:N:log|lin' -> N frequencies in Hz (log: geometric, lin: uniform).

    '10' alone is one frequency. ValueError with a message saying what is wrong.
    """
    if not isinstance(text, str) or not text.strip():
        raise ValueError("--freq must look like START:STOP:N:log (e.g. 0.1:100:200:log)")
    parts = text.strip().split(":")
    if len(parts) == 1:
        parts = [parts[0], parts[0], "1", "lin"]
    if len(parts) == 3:
        parts.append("log")
    if len(parts) != 4:
        raise ValueError(f"--freq {text!r}: expected START:STOP:N:log|lin, e.g. 0.1:100:200:log")
    try:
        start, stop = float(parts[0]), float(parts[1])
    except ValueError:
        raise ValueError(f"--freq {text!r}: START and STOP must be numbers in Hz") from None
    try:
        n = int(parts[2])
    except ValueError:
        raise ValueError(f"--freq {text!r}: N must be a whole number of points") from None
    spacing = parts[3].strip().lower()
    if spacing not in ("log", "lin"):
        raise ValueError(f"--freq {text!r}: spacing must be 'log' or 'lin', not {parts[3]!r}")
    if not (math.isfinite(start) and math.isfinite(stop)) or start <= 0:
        raise ValueError(f"--freq {text!r}: START must be a finite frequency > 0 Hz")
    if n < 1:
        raise ValueError(f"--freq {text!r}: N must be >= 1")
    if n == 1:
        if stop != start:
            raise ValueError(f"--freq {text!r}: one point needs START = STOP")
        return np.array([start])
    if not stop > start:
        raise ValueError(f"--freq {text!r}: STOP must be greater than START")
    return np.geomspace(start, stop, n) if spacing == "log" else np.linspace(start, stop, n)


def parse_set(items) -> dict:
    """['K=16000', 'C=1e3'] -> {'K': 16000.0, 'C': 1000.0}; ValueError if malformed."""
    out = {}
    for item in items or []:
        if not isinstance(item, str) or "=" not in item:
            raise ValueError(f"--set {item!r}: expected NAME=VALUE, e.g. --set K=16000")
        name, _, value = item.partition("=")
        name, value = name.strip(), value.strip()
        if not name or not name.isidentifier():
            raise ValueError(f"--set {item!r}: {name!r} is not a parameter name")
        try:
            v = float(value)
        except ValueError:
            raise ValueError(f"--set {item!r}: value {value!r} of {name} is not a number") from None
        if name in out:
            raise ValueError(f"--set {item!r}: parameter {name} is set twice")
        out[name] = v
    return out


# -------------------------------------------------------------------------- result

def _phase_deg(T):
    return cf.magnitude_phase(np.asarray(T, complex))[1]


@dataclass(eq=False)
class TransmissibilityResult:
    """One transmissibility curve T = X_body / Y_base and how it was obtained.

    frequency_hz: where T was estimated (see the module doc for multisine lines).
    closed_form: the reference at the same frequencies (closedform for the article's
    four mounts; the FMU linearisation for typeIII, info["closed_form_source"] says
    which). info: method details, timings ("seconds"), settling, warnings.
    """
    mount: str
    params: dict
    method: str
    assembly: str
    frequency_hz: np.ndarray
    response: np.ndarray
    coherence: Optional[np.ndarray] = None
    closed_form: Optional[np.ndarray] = None
    info: dict = field(default_factory=dict)

    @property
    def magnitude(self) -> np.ndarray:
        return np.abs(self.response)

    @property
    def phase_deg(self) -> np.ndarray:
        """Phase in degrees, continuous along frequency from (-180, 180] at the first."""
        return _phase_deg(self.response)

    @property
    def closed_form_magnitude(self):
        return None if self.closed_form is None else np.abs(self.closed_form)

    @property
    def closed_form_phase_deg(self):
        return None if self.closed_form is None else _phase_deg(self.closed_form)

    @property
    def magnitude_error(self):
        """Relative magnitude error |T| / |T_ref| - 1 (signed), per frequency."""
        if self.closed_form is None:
            return None
        return np.abs(self.response) / np.abs(self.closed_form) - 1.0

    @property
    def phase_error_deg(self):
        """Phase error in degrees, angle(T / T_ref): free of unwrapping ambiguity."""
        if self.closed_form is None:
            return None
        return np.degrees(np.angle(self.response / self.closed_form))

    @property
    def max_magnitude_error(self):
        e = self.magnitude_error
        return None if e is None else float(np.max(np.abs(e)))

    @property
    def max_phase_error_deg(self):
        e = self.phase_error_deg
        return None if e is None else float(np.max(np.abs(e)))

    def rows(self) -> list:
        """One dict a frequency with the CSV_COLUMNS (None where not available)."""
        mag, ph = self.magnitude, self.phase_deg
        cm, cp = self.closed_form_magnitude, self.closed_form_phase_deg
        coh = self.coherence
        out = []
        for i, f in enumerate(self.frequency_hz):
            out.append({
                "frequency_hz": float(f),
                "magnitude": float(mag[i]),
                "phase_deg": float(ph[i]),
                "coherence": None if coh is None else float(coh[i]),
                "closed_form_magnitude": None if cm is None else float(cm[i]),
                "closed_form_phase_deg": None if cp is None else float(cp[i]),
            })
        return out

    def write_csv(self, path) -> None:
        """Write rows() as CSV atomically (temporary file in the same folder, then
        os.replace): a reader never sees a half-written file."""
        path = Path(path)
        with atomic_path(path) as tmp:
            with open(tmp, "w", newline="") as fh:
                fh.write(",".join(CSV_COLUMNS) + "\n")
                for row in self.rows():
                    fh.write(",".join("" if row[c] is None else repr(row[c])
                                      for c in CSV_COLUMNS) + "\n")


# -------------------------------------------------------------------- signal helpers

def _smoothstep_poly():
    # C^3 smoothstep x^4 (35 - 84 x + 70 x^2 - 20 x^3): 0 -> 1 with 3 derivatives 0 at ends
    return np.polynomial.Polynomial([0, 0, 0, 0, 35, -84, 70, -20])


_SMOOTH = _smoothstep_poly()
_SMOOTH_D = [_SMOOTH.deriv(k) for k in range(5)]


class Faded(ex.Excitation):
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


# ------------------------------------------------------------------------- engines

def _cubic_coefficients(w, h):
    """Input 'derivatives' d1, d2, d3 of the cubic through w at tau = 0, h/3, 2h/3, h of
    every step (w sampled every h/3: 3n+1 values) -> arrays of n."""
    n = (w.size - 1) // 3
    W = np.stack([w[0:3 * n:3], w[1:3 * n:3], w[2:3 * n:3], w[3::3]], axis=1)
    c = W @ _VINV.T
    return c[:, 1] / h, 2.0 * c[:, 2] / h**2, 6.0 * c[:, 3] / h**3


_VINV = np.linalg.inv(np.vander(np.array([0.0, 1 / 3, 2 / 3, 1.0]), 4, increasing=True))


class _DirectMonolithic:
    """Single-FMU driver for the monolithic quarter car (CS interface, fmpy low level).

    Four FMI calls a communication step (setReal, setRealInputDerivatives with orders
    1..3 at once, getReal, doStep) on preallocated ctypes buffers: ~12 us a step here.
    """

    engine = "direct"

    def __init__(self, mount, params, fmu_dir, tolerance, substeps=None):
        from . import fmu as fmu_mod
        from fmpy import fmi2
        self._fmu = fmu_mod
        self.path = Path(fmu_dir) / f"{MONOLITHIC_FMU[mount]}.fmu"
        self.lf = fmu_mod.open_fmu(self.path, "cs")
        self.fmi = self.lf.fmi_major
        self.inst = fmu_mod.instantiate(self.lf, "cs", "experiment")
        self.params = params
        self.tolerance = tolerance
        self.substeps = None
        if self.fmi == 3:
            # FMI 3 CS has no input derivatives: the inputs are held over each doStep.
            # Every communication step is split into `substeps` FMU steps, each holding
            # the exact mean of the base motion over it (see _DirectSession3).
            self.substeps = int(_DEFAULT_SUBSTEPS3 if substeps is None else substeps)
            if self.substeps < 1:
                raise ValueError(f"option substeps must be >= 1, not {substeps!r}")
            self._init_fmi3()
            return
        vr = self.lf.vr
        self._uvr = (fmi2.fmi2ValueReference * 2)(vr["s_base"], vr["v_base"])
        self._dvr = (fmi2.fmi2ValueReference * 6)(*([vr["s_base"], vr["v_base"]] * 3))
        self._dord = (fmi2.fmi2Integer * 6)(1, 1, 2, 2, 3, 3)
        self._yvr = (fmi2.fmi2ValueReference * 1)(vr["s_body"])
        self._val2 = (fmi2.fmi2Real * 2)()
        self._val6 = (fmi2.fmi2Real * 6)()
        self._y = (fmi2.fmi2Real * 1)()
        dll = self.inst.dll
        self._doStep = dll.fmi2DoStep
        self._doStep.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
        self._doStep.restype = ctypes.c_int
        self._setReal = dll.fmi2SetReal
        self._getReal = dll.fmi2GetReal
        self._setDer = dll.fmi2SetRealInputDerivatives
        self._fresh = True
        self.steps = 0
        self._kernel = self._kernel_program()

    def _kernel_program(self):
        """The FMI 2 step of _DirectSession.advance as a program for the compiled loop
        of mountfmi.cosim.kernel (None: not available, the Python loop runs): input
        derivatives and the next inputs from a per-step table, doStep, getReal."""
        try:
            from .cosim import kernel as K
        except ImportError:
            return None
        lib = K.load()
        if lib is None or not all(isinstance(f, ctypes._CFuncPtr) for f in (
                self._doStep, self._setReal, self._getReal, self._setDer)):
            return None
        a, c = K.address, K.address(self.inst.component)
        v6, v2, y = self._val6, self._val2, self._y
        ops = [("ext", 0, a(v6) + 8 * j, j) for j in range(6)]
        ops += [("sid", 0, a(self._setDer), c, a(self._dvr), 6, a(self._dord), a(v6)),
                ("dostep", 0, a(self._doStep), c, 1),
                ("ext", 1, a(v2), 6), ("ext", 1, a(v2) + 8, 7),
                ("set", 1, a(self._setReal), c, a(self._uvr), 2, a(v2)),
                ("get", 1, a(self._getReal), c, a(self._yvr), 1, a(y))]
        rec = [("rec", 1, 0, a(y))]
        return lib, K.program(ops), len(ops), K.program(rec), len(rec), K.CALL_NAMES

    def _init_fmi3(self):
        from fmpy import fmi3
        vr = self.lf.vr
        self._uvr = (fmi3.fmi3ValueReference * 2)(vr["s_base"], vr["v_base"])
        self._yvr = (fmi3.fmi3ValueReference * 1)(vr["s_body"])
        self._val2 = (fmi3.fmi3Float64 * 2)()
        self._y = (fmi3.fmi3Float64 * 1)()
        self._flags = [fmi3.fmi3Boolean() for _ in range(3)]
        self._last = fmi3.fmi3Float64()
        dll = self.inst.dll
        self._doStep = dll.fmi3DoStep
        self._doStep.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double,
                                 ctypes.c_bool] + [ctypes.c_void_p] * 4
        self._doStep.restype = ctypes.c_int
        self._setReal = dll.fmi3SetFloat64
        self._getReal = dll.fmi3GetFloat64
        self._setDer = None
        self._fresh = True
        self.steps = 0

    def describe(self):
        d = {"engine": "direct", "fmus": [self.path.name], "fmu_tolerance": self.tolerance}
        if self.fmi == 3:
            d["fmi"] = 3
            d["substeps"] = self.substeps
            d["inputs"] = ("held over each of the substeps FMU steps of a communication "
                           "step at u(mid) - d^2 u''(mid) / 24 (hold-compensated)")
        return d

    def start(self, signal, h):
        inst = self.inst
        if not self._fresh:
            inst.reset()
        self._fresh = False
        self._fmu.initialize(inst, self.lf, self.params, self.tolerance)
        if self.fmi == 3:
            return _DirectSession3(self, signal, h)
        return _DirectSession(self, signal, h)

    def close(self):
        try:
            self.inst.terminate()
        except Exception:
            pass
        try:
            self.inst.freeInstance()
        except Exception:
            pass

    def _fail(self, what, t):
        raise self._fmu.FMUError(f"{self.path.name}: {what} failed at t={t:g}: "
                                 f"{self.inst.mountfmi_logger.last()}")


class _DirectSession:
    def __init__(self, runner, signal, h):
        self.r, self.signal, self.h = runner, signal, float(h)
        self.k = 0               # index of the current communication point
        self._t, self._u, self._y = [], [], []
        self._sample_current()

    def _sample_current(self):
        r = self.r
        t = self.k * self.h
        s, v = self.signal.derivatives(np.array([t]), 1)[:, 0]
        r._val2[0], r._val2[1] = s, v
        if r._setReal(r.inst.component, r._uvr, 2, r._val2) > 1:
            r._fail("fmi2SetReal", t)
        r._getReal(r.inst.component, r._yvr, 1, r._y)
        self._t.append(np.array([t]))
        self._u.append(np.array([s]))
        self._y.append(np.array([r._y[0]]))

    def _store(self, n, u, y):
        """Keep the n new samples (communication points k+1 .. k+n) and move on."""
        self.r.steps += n
        self._t.append((self.k + 1 + np.arange(n)) * self.h)
        self._u.append(u)
        self._y.append(y)
        self.k += n

    def advance(self, n):
        """Simulate n more communication steps."""
        n = int(n)
        if n <= 0:
            return
        r, h = self.r, self.h
        k0 = self.k
        tt = (k0 + np.arange(3 * n + 1) / 3.0) * h
        D = self.signal.derivatives(tt, 1)
        s, v = D[0], D[1]
        s1, s2, s3 = _cubic_coefficients(s, h)
        v1, v2, v3 = _cubic_coefficients(v, h)
        sS, sV = s[3::3], v[3::3]
        if r._kernel is not None:
            self._store(n, sS, self._advance_compiled(n, k0, h, (s1, v1, s2, v2, s3, v3, sS,
                                                                 sV)))
            return
        comp = r.inst.component
        uvr, dvr, dord, yvr = r._uvr, r._dvr, r._dord, r._yvr
        val2, val6, ybuf = r._val2, r._val6, r._y
        setReal, setDer, getReal, doStep = r._setReal, r._setDer, r._getReal, r._doStep
        y = np.empty(n)
        for i in range(n):
            val6[0] = s1[i]; val6[1] = v1[i]
            val6[2] = s2[i]; val6[3] = v2[i]
            val6[4] = s3[i]; val6[5] = v3[i]
            if setDer(comp, dvr, 6, dord, val6) > 1:
                r._fail("fmi2SetRealInputDerivatives", (k0 + i) * h)
            if doStep(comp, (k0 + i) * h, h, 1) > 1:
                r._fail("fmi2DoStep", (k0 + i) * h)
            val2[0] = sS[i]; val2[1] = sV[i]
            setReal(comp, uvr, 2, val2)
            getReal(comp, yvr, 1, ybuf)
            y[i] = ybuf[0]
        self._store(n, sS, y)

    def _advance_compiled(self, n, k0, h, columns):
        """The loop below in mountfmi.cosim.kernel: the same calls with the same values
        (the table holds what the Python loop copies into its buffers), so the same
        numbers; setReal and getReal statuses are checked too."""
        from .cosim.kernel import OP, run
        r = self.r
        lib, ops, nops, rops, nrops, names = r._kernel
        table = np.ascontiguousarray(np.column_stack(columns))
        out = np.empty((n, 1))
        st, nrec, _, k, i = run(lib, ops, nops, rops, nrops, 0.0, h, 0.0, k0, k0 + n, -1, 1,
                                True, table, k0 + 1, out)
        if st != 0:
            t = (k + (1 if i < nops and ops[i, 1] else 0)) * h
            r._fail(names.get(int(ops[i, 0]) if i < nops else OP["get"], "kernel"), t)
        return out[:, 0]

    def arrays(self, last: Optional[int] = None):
        """(t, u, y) of all samples so far (or of the last `last` samples)."""
        if len(self._t) > 1:
            self._t = [np.concatenate(self._t)]
            self._u = [np.concatenate(self._u)]
            self._y = [np.concatenate(self._y)]
        t, u, y = self._t[0], self._u[0], self._y[0]
        if last is not None:
            t, u, y = t[-last:], u[-last:], y[-last:]
        return t, u, y


#: FMU steps per communication step of the FMI 3 direct driver (held inputs).
_DEFAULT_SUBSTEPS3 = 3


class _DirectSession3(_DirectSession):
    """The direct driver's session for an FMI 3 FMU, which holds its inputs over a
    doStep: each communication step h is m = runner.substeps FMU steps of h/m.

    A held value c over a step of length d passes a sine of angular frequency w to the
    model with gain sinc(w d / 2) (zero-order hold) on top of the sampling of c; holding
    the step mean would give sinc^2 = 1 - (w d)^2 / 12, 0.36 % at 30 FMU steps a period.
    So each input is held at u(mid) - d^2 / 24 u''(mid) (= u(mid) / sinc to O(d^4)),
    computed from s, v, a, j at the step ends (quintic Hermite: (u_a + u_b) / 2
    + 5 d (u'_a - u'_b) / 32 - d^2 (u''_a + u''_b) / 192, for u = s and u = v): the
    base motion then reaches the model with a gain error of O((w d)^4) and a phase error
    only from the images of the hold, like the FMI 2 driver's (omega h)^4 / 2000. With
    m = 3 the samples are the FMI 2 driver's (every h/3), so tabulated signals stay
    tabulated. Recorded: u and y at the communication points, as for FMI 2."""

    def _sample_current(self):
        r = self.r
        t = self.k * self.h
        s, v = self.signal.derivatives(np.array([t]), 1)[:, 0]
        r._val2[0], r._val2[1] = s, v
        if r._setReal(r.inst.component, r._uvr, 2, r._val2, 2) > 1:
            r._fail("fmi3SetFloat64", t)
        r._getReal(r.inst.component, r._yvr, 1, r._y, 1)
        self._t.append(np.array([t]))
        self._u.append(np.array([s]))
        self._y.append(np.array([r._y[0]]))

    def advance(self, n):
        """Simulate n more communication steps (m held-input FMU steps each)."""
        n = int(n)
        if n <= 0:
            return
        r, h = self.r, self.h
        m = r.substeps
        hs = h / m
        k0 = self.k
        tt = (k0 + np.arange(m * n + 1) / m) * h
        D = self.signal.derivatives(tt, 3)
        s, v = D[0], D[1]
        held = []
        for u, du, ddu in ((D[0], D[1], D[2]), (D[1], D[2], D[3])):
            held.append(0.5 * (u[:-1] + u[1:]) + (5.0 * hs / 32.0) * (du[:-1] - du[1:])
                        - (hs * hs / 192.0) * (ddu[:-1] + ddu[1:]))
        s_mean, v_mean = held
        ts = tt[:-1]
        sS = s[m::m]
        comp = r.inst.component
        uvr, yvr, val2, ybuf = r._uvr, r._yvr, r._val2, r._y
        setReal, getReal, doStep = r._setReal, r._getReal, r._doStep
        fl = [ctypes.byref(f) for f in r._flags] + [ctypes.byref(r._last)]
        y = np.empty(n)
        j = 0
        for i in range(n):
            for _ in range(m):
                val2[0] = s_mean[j]; val2[1] = v_mean[j]
                if setReal(comp, uvr, 2, val2, 2) > 1:
                    r._fail("fmi3SetFloat64", ts[j])
                if doStep(comp, ts[j], hs, True, *fl) > 1:
                    r._fail("fmi3DoStep", ts[j])
                j += 1
            val2[0] = sS[i]; val2[1] = v[m * (i + 1)]
            setReal(comp, uvr, 2, val2, 2)
            getReal(comp, yvr, 1, ybuf, 1)
            y[i] = ybuf[0]
        self._store(n, sS, y)


class _SignalSlot(ex.Excitation):
    """The base signal the master sees; swapped between runs so one Master (and its
    FMU instances) serves every frequency of an experiment."""

    def __init__(self, target=None):
        self.target = target

    @property
    def band_hz(self):
        return self.target.band_hz

    def derivatives(self, t, order=3):
        return self.target.derivatives(t, order)

    def _nth(self, t, n):
        return self.target.derivatives(t, n)[n]


class _MasterEngine:
    """The stitched (or monolithic) assembly run by mountfmi.cosim's Master.

    One Master for the whole experiment: between runs it is reset, the base signal is
    swapped (stitched-external, monolithic) or the BaseExcitation FMU's sine parameters
    changed (stitched), and the communication step set for the next run.
    """

    engine = "master"

    def __init__(self, mount, assembly, params, fmu_dir, tolerance, master_options):
        try:
            from .cosim import assembly as asm_mod
            from .cosim import master as master_mod
        except ImportError as exc:
            raise RuntimeError(f"the {assembly} assembly needs mountfmi.cosim, which is not "
                               f"available: {exc}") from None
        self._asm_mod, self._master_mod = asm_mod, master_mod
        self.mount, self.assembly, self.params = mount, assembly, params
        self.fmu_dir, self.tolerance = fmu_dir, tolerance
        self.options = dict(master_options)
        self.options.setdefault("extrapolation", "max")
        self.master = None
        self.slot = _SignalSlot()
        self.steps = 0
        self.masters_built = 0

    def describe(self):
        d = {"engine": "master", "assembly": self.assembly, "fmu_tolerance": self.tolerance,
             "masters_built": self.masters_built}
        d.update({k: v for k, v in self.options.items()})
        return d

    def _build(self, signal, h):
        base = signal if self.assembly == "stitched" else self.slot
        asm = self._asm_mod.quarter_car(self.mount, assembly=self.assembly,
                                        params=self.params, fmu_dir=self.fmu_dir, base=base)
        opts = dict(self.options)
        opts["step"] = h
        opts.setdefault("fmu_tolerance", self.tolerance)
        self.master = self._master_mod.Master(asm, **opts)
        self.masters_built += 1

    def start(self, signal, h):
        if self.assembly == "stitched" and not isinstance(signal, ex.Sine):
            raise ValueError("the stitched assembly's BaseExcitation FMU makes sines only")
        self.slot.target = signal
        if self.master is None:
            self._build(signal, h)
        else:
            m = self.master
            m.reset({"base.amplitude": signal.amplitude, "base.frequency": signal.frequency_hz,
                     "base.phase": signal.phase} if self.assembly == "stitched" else None)
            if m.step != h:
                m.step = float(h)
                if hasattr(m, "_inv_h"):     # cached 1/h of the master's interpolation
                    m._inv_h = 1.0 / float(h)
        return _MasterSession(self, signal, h)

    def close(self):
        m = self.master
        if m is not None and hasattr(m, "close"):
            try:
                m.close()
            except Exception:
                pass


class _MasterSession:
    """One record through the master: each advance continues the run (Master.advance,
    no re-run from t = 0); the samples of all pieces are kept on the grid k h."""

    def __init__(self, eng, signal, h):
        self.e, self.signal, self.h = eng, signal, float(h)
        self.k = 0
        self._t, self._y, self._u = [], [], []
        self._cache = None

    def advance(self, n):
        n = int(n)
        if n <= 0:
            return
        m = self.e.master
        rec = ["body.s"] + (["base.s"] if self.e.assembly == "stitched" else [])
        res = m.advance((self.k + n) * self.h, record=rec, record_interval=self.h)
        skip = 1 if self._t else 0   # the first row repeats the current point
        t_new = np.asarray(res.t[skip:], float)
        y_new = np.asarray(res.values["body.s"][skip:], float)
        if "base.s" in res.values:   # the BaseExcitation FMU's own output
            u_new = np.asarray(res.values["base.s"][skip:], float)
            self._u.append(u_new)
        else:
            u_new = self.signal.s(t_new)
        self._t.append(t_new)
        self._y.append(y_new)
        self.k += n
        self.e.steps += n
        self._cache = None
        self._check_bounded(t_new, u_new, y_new)

    #: a base-excited quarter car's body moves a few times the base at most (|T| peaks
    #: at ~3 for the lightest damping studied); far beyond means the explicit coupling
    #: diverged, and its numbers must not reach a result
    DIVERGED = 1e4

    def _check_bounded(self, t, u, y):
        self._umax = max(getattr(self, "_umax", 0.0), float(np.max(np.abs(u))) if u.size else 0.0)
        ymax = float(np.max(np.abs(y))) if y.size else 0.0
        if not np.isfinite(ymax) or ymax > self.DIVERGED * max(self._umax, 1e-300):
            k = int(np.argmax(~np.isfinite(y) | (np.abs(y) > self.DIVERGED * self._umax)))
            raise RuntimeError(
                f"the co-simulation diverged: body.s = {y[k]:.3g} m at t = {t[k]:.6g} s is "
                f"more than {self.DIVERGED:g} times the base amplitude {self._umax:.3g} m "
                f"(communication step {self.h:.4g} s too large for the coupling; lower "
                "h_limit / h_max or use extrapolation 0 or 1)")

    def arrays(self, last: Optional[int] = None):
        if not self._t:
            t = np.array([0.0])
            return t, self.signal.s(t), np.array([0.0])
        if self._cache is None:
            t = np.concatenate(self._t)
            grid = np.arange(self.k + 1) * self.h
            if t.size != grid.size or np.max(np.abs(t - grid)) > 1e-6 * self.h:
                raise RuntimeError("the master did not record on the communication grid k h")
            y = np.concatenate(self._y)
            u = np.concatenate(self._u) if self._u else self.signal.s(grid)
            self._t, self._y = [grid], [y]
            self._u = [u] if self._u else []
            self._cache = (grid, u, y)
        t, u, y = self._cache
        if last is not None:
            t, u, y = t[-last:], u[-last:], y[-last:]
        return t, u, y


def _make_engine(mount, assembly, params, fmu_dir, tolerance, engine, master_options,
                 substeps=None):
    if engine is None:
        engine = "direct" if assembly == "monolithic" else "master"
    if engine == "direct":
        if assembly != "monolithic":
            raise ValueError("engine='direct' runs the monolithic assembly only")
        return _DirectMonolithic(mount, params, fmu_dir, tolerance, substeps)
    if engine == "master":
        return _MasterEngine(mount, assembly, params, fmu_dir, tolerance, master_options)
    raise ValueError(f"engine must be 'direct' or 'master', not {engine!r}")


# ------------------------------------------------------------------- frequency bands

def _bands(freqs, ratio):
    """Split ascending frequencies into bands [f_lo, f_hi] with f_hi / f_lo <= ratio."""
    out, cur = [], [0]
    for i in range(1, freqs.size):
        if freqs[i] > freqs[cur[0]] * ratio * (1 + 1e-12):
            out.append(np.array(cur))
            cur = [i]
        else:
            cur.append(i)
    out.append(np.array(cur))
    return out


def _min_gap(f):
    return float(np.min(np.diff(f))) if f.size > 1 else float(f[0])


def _harmonics(f, period):
    """Nearest distinct harmonics k of 1/period to ascending f (bumped up if taken)."""
    ks = []
    for fi in f:
        k = max(1, int(round(fi * period)))
        if ks and k <= ks[-1]:
            k = ks[-1] + 1
        ks.append(k)
    return np.array(ks)


def _interp_complex(f_from, H, f_to):
    """Linear interpolation of complex H (real and imaginary parts) in frequency."""
    return np.interp(f_to, f_from, H.real) + 1j * np.interp(f_to, f_from, H.imag)


# --------------------------------------------------------------------------- methods

_DEFAULTS = {
    # shared
    "tolerance": None,           # FMU integrator rtol, atol = 1e-6 rtol [m] (None:
                                 # 1e-10 direct; 1e-8 master, whose coupling error
                                 # is ~1e-3: a tighter FMU tolerance buys nothing)
    "amplitude": 1e-3,           # base displacement amplitude [m] (per line: total rms)
    "spp": None,                 # samples per period of the highest frequency of a run
                                 # (None: 10 direct; 32 master, whose default
                                 # extrapolation "max" is third order: ~(w h)^3/24;
                                 # 64 master with FMI 3, whose inputs are held)
    "h_limit": None,             # master: absolute cap on the step [s] whatever the
                                 # relaxation of h_max below 1 Hz (None: 0.05 s, the
                                 # coupling's stability: omega_n h = 0.4 at the
                                 # quarter car's 8 rad/s; 0.2 s diverges)
    "h_max": None,               # largest communication step [s] (None: 0.05 direct
                                 # for stepped sine only; 0.016 master, every method,
                                 # relaxed to h_max / f_top below 1 Hz up to h_limit;
                                 # 0.004 master with FMI 3)
    # stepped sine
    "fade_periods": 10.0, "fade_max": 5.0, "check_periods": 3,
    "settle_tol": None,          # None: 1e-6 direct, 1e-5 master
    "fit_periods": 4, "max_time": 400.0, "trend_degree": 3,
    "settle_guess": 0.0,         # master: optional minimum first piece [s] (or 40
                                 # periods); 0: settling judged from the data alone
    # multisine
    "band_ratio": 2.0, "max_periods": 12,
    "conv_tol": None,            # period-to-period change accepted (None: 1e-5 direct,
                                 # 1e-4 master, whose coupling error is ~1e-3 anyway)
    "max_offset": None,          # largest line offset from a requested frequency
                                 # (None: 0.005 direct, 0.01 master)
    "at": "lines",
    # chirp / random (Welch) / impulse
    "bursts": 2, "segments": 4, "record": 30.0, "window": "force", "signal": "blr",
    "road_class": "A", "seed": 0, "decade_bands": 10.0,
    # FMI 3 direct driver: FMU steps (inputs held at their means) per communication step
    "substeps": None,            # None: 3
}


#: numeric options and what they must be: "pos" a finite number > 0, "nonneg" >= 0,
#: "int1" an integer >= 1, "int0" an integer >= 0, ">1" a finite number > 1
_OPTION_KINDS = {
    "tolerance": "pos", "amplitude": "pos", "spp": "int1", "h_limit": "pos", "h_max": "pos",
    "fade_periods": "nonneg", "fade_max": "nonneg", "check_periods": "int1",
    "settle_tol": "pos", "fit_periods": "int1", "max_time": "pos", "trend_degree": "int0",
    "settle_guess": "nonneg", "band_ratio": ">1", "max_periods": "int1", "conv_tol": "pos",
    "max_offset": "pos", "bursts": "int1", "segments": "int1", "record": "pos",
    "decade_bands": ">1", "seed": "int0",
}


def _check_options(o: dict) -> None:
    """A clear ValueError for a numeric option of the wrong kind (not a crash later)."""
    for key, kind in _OPTION_KINDS.items():
        v = o.get(key)
        if v is None:
            continue
        if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
            raise ValueError(f"option {key} must be a number, not {v!r}")
        if not math.isfinite(float(v)):
            raise ValueError(f"option {key} must be finite, not {v!r}")
        if kind.startswith("int") and float(v) != int(v):
            raise ValueError(f"option {key} must be an integer, not {v!r}")
        low_ok = {"pos": v > 0, "nonneg": v >= 0, "int1": v >= 1, "int0": v >= 0,
                  ">1": v > 1}[kind]
        if not low_ok:
            need = {"pos": "> 0", "nonneg": ">= 0", "int1": ">= 1", "int0": ">= 0",
                    ">1": "> 1"}[kind]
            raise ValueError(f"option {key} must be {need}, not {v!r}")


def _detrended_phasor(t, y, f, degree):
    """Complex amplitude of the f component by least squares with a polynomial trend
    of `degree` (a slow start-up transient of the mount's own modes is a smooth trend
    over a few excitation periods; fitted with the sine it cannot leak into it)."""
    x = (t - t.mean()) / max(np.ptp(t), 1e-300) * 2.0
    w = 2 * np.pi * f
    cols = [np.cos(w * t), -np.sin(w * t)] + [x ** d for d in range(degree + 1)]
    coef, *_ = np.linalg.lstsq(np.column_stack(cols), y, rcond=None)
    return complex(coef[0], coef[1])


def _method_stepped_sine(eng, freqs, o, info):
    out = np.empty(freqs.size, complex)
    settle = []
    fade_ok = not (eng.engine == "master" and eng.assembly == "stitched")
    for i, f in enumerate(freqs):
        h_cap = o["h_max"] if eng.engine != "master" else 1.0 / _fs(eng, o, f)
        n_pp = max(int(o["spp"]), int(math.ceil(1.0 / (f * h_cap))))
        h = 1.0 / (f * n_pp)
        sine = ex.Sine(o["amplitude"], f)
        if fade_ok:
            t_fade = min(o["fade_periods"] / f, o["fade_max"])
            sig = Faded(sine, t_fade)
        else:   # the BaseExcitation FMU makes a plain sine from t = 0
            t_fade, sig = 0.0, sine
        sess = eng.start(sig, h)
        nchk = (o["check_periods"] + 1) * n_pp
        first = int(math.ceil(t_fade / h)) + max(nchk + n_pp, o["fit_periods"] * n_pp)
        if eng.engine == "master" and o["settle_guess"]:   # optional longer first piece
            first = max(first, int(min(o["settle_guess"], 40.0 / f) / h))
        sess.advance(first)
        settled = False
        while True:
            t, u, y = sess.arrays(last=nchk + n_pp)
            # the sine minus the slow start-up transient of the mount's own modes: a
            # boxcar over exactly one period removes the sine and keeps the trend
            trend = np.convolve(y, np.ones(n_pp) / n_pp, mode="valid")
            yc = y[n_pp // 2:n_pp // 2 + trend.size] - trend
            tc = t[n_pp // 2:n_pp // 2 + trend.size]
            if est.steady_state_reached(tc, yc, f, rtol=o["settle_tol"],
                                        n_periods=o["check_periods"]):
                settled = True
                break
            if t[-1] >= o["max_time"]:
                break
            sess.advance(max(4 * n_pp, int(math.ceil(1.0 / h))))
        t, u, y = sess.arrays(last=o["fit_periods"] * n_pp + 1)
        out[i] = (_detrended_phasor(t, y, f, o["trend_degree"])
                  / _detrended_phasor(t, u, f, o["trend_degree"]))
        settle.append((float(f), float(t[-1]), settled))
    unsettled = [f for f, _, ok in settle if not ok]
    info["run_length_s"] = [s for _, s, _ in settle]
    info["longest_run_s"] = max(s for _, s, _ in settle)
    info["fade_in"] = ("C^3 smoothstep over min(fade_periods periods, fade_max s)" if fade_ok
                       else "none (the BaseExcitation FMU starts a plain sine at t = 0)")
    info["fit"] = (f"least squares over the last {o['fit_periods']} periods: sine + "
                   f"polynomial trend of degree {o['trend_degree']}, input and output")
    if unsettled:
        info.setdefault("warnings", []).append(
            f"not settled within max_time={o['max_time']} s at {len(unsettled)} "
            f"frequencies (first {unsettled[0]:g} Hz)")
    return freqs, out, None


def _multisine_design(freqs, o, fs_of):
    bands = []
    for idx in _bands(freqs, o["band_ratio"]):
        f = freqs[idx]
        f_lo, f_hi = float(f[0]), float(f[-1])
        period = max(0.5 / (o["max_offset"] * f_lo), 1.5 / _min_gap(f) if f.size > 1 else 0,
                     4.0 / f_lo)
        n_pp = int(math.ceil(period * fs_of(f_hi)))
        n_pp = max(n_pp, 2 * int(math.ceil(f_hi * period)) + 4)
        h = period / n_pp
        if o["at"] == "requested":   # the two harmonics bracketing each frequency
            ks = np.unique(np.concatenate([np.floor(f * period), np.ceil(f * period) +
                                           (np.floor(f * period) == np.ceil(f * period))]))
            ks = ks[ks >= 1].astype(int)
            n_pp = max(n_pp, 2 * int(ks.max()) + 4)
            h = period / n_pp
        else:
            ks = _harmonics(f, period)
        bands.append({"idx": idx, "period": period, "n_pp": n_pp, "h": h, "harmonics": ks,
                      "f_lo": f_lo, "f_hi": f_hi})
    return bands


def _method_multisine(eng, freqs, o, info):
    bands = _multisine_design(freqs, o, lambda f_top: _fs(eng, o, f_top))
    f_out = np.empty(freqs.size)
    H_out = np.empty(freqs.size, complex)
    binfo = []
    for b in bands:
        P, n_pp, h, ks = b["period"], b["n_pp"], b["h"], b["harmonics"]
        amp = o["amplitude"] / math.sqrt(len(ks))
        ms = ex.Multisine(P, tuple(int(k) for k in ks), amp)
        t_fade = min(P, max(3.0 / b["f_lo"], 2.0))
        n_fade = int(math.ceil(t_fade / h))
        sess = eng.start(Faded(_Tabulated(ms, h / 3.0), t_fade), h)
        sess.advance(n_fade + 2 * n_pp)
        n_periods, converged, change = 2, False, np.inf
        while True:
            t, u, y = sess.arrays(last=2 * n_pp)
            Y = np.fft.rfft(y.reshape(2, n_pp), axis=1)[:, ks]
            U = np.fft.rfft(u.reshape(2, n_pp), axis=1)[:, ks]
            Hp = Y / U
            change = float(np.max(np.abs(Hp[1] - Hp[0]) / np.abs(Hp[1])))
            if change <= o["conv_tol"]:
                converged = True
                break
            if n_periods >= o["max_periods"]:
                break
            sess.advance(n_pp)
            n_periods += 1
        t, u, y = sess.arrays(last=2 * n_pp)
        frf = est.multisine_frf(t, u, y, P, ks, transient_periods=0)
        if o["at"] == "requested":
            fr = freqs[b["idx"]]
            mag = np.interp(fr, frf.frequency_hz, np.log(np.abs(frf.response)))
            ph = np.interp(fr, frf.frequency_hz, np.unwrap(np.angle(frf.response)))
            f_out[b["idx"]] = fr
            H_out[b["idx"]] = np.exp(mag + 1j * ph)
        else:
            f_out[b["idx"]] = frf.frequency_hz
            H_out[b["idx"]] = frf.response
        binfo.append({"f_lo": b["f_lo"], "f_hi": b["f_hi"], "period_s": P, "step_s": h,
                      "lines": int(len(ks)), "fade_s": t_fade, "periods": n_periods,
                      "converged": converged, "last_change": change})
    info["bands"] = binfo
    info["requested_hz"] = freqs.tolist()
    info["max_frequency_offset"] = float(np.max(np.abs(f_out / freqs - 1.0)))
    if not all(b["converged"] for b in binfo):
        info.setdefault("warnings", []).append(
            "multisine: period-to-period change above conv_tol in some band "
            f"(largest {max(b['last_change'] for b in binfo):.2e})")
    if o["at"] == "requested":
        info["interpolated"] = ("each requested frequency from the two excited harmonics "
                                "bracketing it (1/period apart), linear in log|T| and phase")
        return freqs, H_out, None
    info["frequencies"] = "excited multisine lines (nearest harmonic to each requested frequency)"
    return f_out, H_out, None


def _fs(eng, o, f_top):
    """Sample rate of a run whose highest frequency is f_top. The master's coupling
    error also grows with h at the mount's own modes (~1 Hz): h <= h_max, relaxed to
    h_max * (1 Hz / f_top) for runs that stay below 1 Hz."""
    fs = o["spp"] * f_top
    if eng.engine == "master":
        fs = max(fs, 1.0 / min(max(o["h_max"], o["h_max"] / f_top), o["h_limit"]))
    return fs


def _welch_bands(freqs, o, resolution):
    """Bands of `decade_bands` ratio with a Welch resolution df fine enough to
    interpolate: df <= gap / resolution."""
    bands = []
    for idx in _bands(freqs, o["decade_bands"]):
        f = freqs[idx]
        f_lo, f_hi = float(f[0]), float(f[-1])
        gap = min(_min_gap(f), f_lo * 0.1) if f.size > 1 else f_lo * 0.1
        df = gap / resolution
        bands.append({"idx": idx, "f_lo": f_lo, "f_hi": f_hi, "df": df})
    return bands


def _method_chirp(eng, freqs, o, info):
    H_out = np.empty(freqs.size, complex)
    coh_out = np.empty(freqs.size)
    H2_out = np.empty(freqs.size, complex)
    binfo = []
    for b in _welch_bands(freqs, o, 4.0):
        f0, f1 = b["f_lo"] / 1.5, b["f_hi"] * 1.5
        fs_needed = _fs(eng, o, f1)
        burst = max(1.0 / b["df"], 20.0)
        n_seg = int(math.ceil(burst * fs_needed))
        h = burst / n_seg
        tail = max(0.3 * burst, min(15.0, 0.5 * burst))
        sweep = burst - tail
        fade = 0.05 * sweep
        chirp = ex.LogChirp(f0, f1, sweep - 2 * fade, o["amplitude"])
        shifted = _Shifted(chirp, fade)
        one = Faded(shifted, fade, t_on=0.0, t_off=sweep - fade, fade_out=fade)
        sig = _Repeated(one, burst)
        if eng.engine == "master":   # LogChirp has derivatives up to order 3 only
            eng.options.setdefault("signal_order", 2)
        sess = eng.start(sig, h)
        nb = int(o["bursts"])
        sess.advance(nb * n_seg)
        t, u, y = sess.arrays(last=nb * n_seg)
        with np.errstate(invalid="ignore", divide="ignore"):   # empty bins off the band
            H1, H2 = est.h1_h2(u, y, 1.0 / h, nperseg=n_seg, noverlap=0, window="boxcar",
                               detrend=False)
        fsel = b["idx"]
        H_out[fsel] = _interp_complex(H1.frequency_hz, H1.response, freqs[fsel])
        H2_out[fsel] = _interp_complex(H2.frequency_hz, H2.response, freqs[fsel])
        coh_out[fsel] = np.interp(freqs[fsel], H1.frequency_hz, H1.coherence)
        binfo.append({"f_lo": b["f_lo"], "f_hi": b["f_hi"], "sweep_hz": [f0, f1],
                      "burst_s": burst, "sweep_s": sweep, "step_s": h, "bursts": nb})
    info["bands"] = binfo
    info["estimator"] = ("H1 = Puy/Puu over burst-long segments (one faded log sweep and "
                         "a quiet tail each, boxcar), linearly interpolated to the "
                         "requested frequencies")
    info["h2_h1_max_deviation"] = float(np.max(np.abs(H2_out / H_out - 1.0)))
    return freqs, H_out, coh_out


class _Shifted(ex.Excitation):
    """signal(t - delay)."""

    def __init__(self, signal, delay):
        self.signal, self.delay = signal, float(delay)

    @property
    def band_hz(self):
        return self.signal.band_hz

    def _nth(self, t, n):
        return self.signal.derivatives(t - self.delay, n)[n]


class _Repeated(ex.Excitation):
    """signal(t mod period): a burst repeated (the burst must start and end at rest)."""

    def __init__(self, signal, period):
        self.signal, self.period = signal, float(period)

    @property
    def band_hz(self):
        return self.signal.band_hz

    def _nth(self, t, n):
        return self.signal.derivatives(np.mod(t, self.period), n)[n]


class _Tabulated(ex.Excitation):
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
        m = np.rint(np.asarray(signal.frequencies_hz) * self.period).astype(int)
        if m.max() >= n // 2:
            raise ValueError("table too coarse for the highest line")
        base = 0.5 * n * np.asarray(signal.amplitudes) * np.exp(1j * np.asarray(signal.phases))
        w = 2 * np.pi * m / self.period
        self._tab = []
        for k in range(orders + 1):
            X = np.zeros(n // 2 + 1, complex)
            np.add.at(X, m, base * (1j * w) ** k)
            self._tab.append(np.fft.irfft(X, n))

    @property
    def band_hz(self):
        return self.signal.band_hz

    def _nth(self, t, n):
        x = t / self.dt
        j = np.rint(x)
        if n < len(self._tab) and np.all(np.abs(x - j) <= 1e-6):
            return self._tab[n][np.mod(j.astype(np.int64), self.n)]
        return self.signal.derivatives(t, n)[n]


def _pulse_contact_time(f_max):
    # the sin^4 pulse is 10 dB down at c / contact_time; put that at 1.5 f_max
    c = ex.Pulse(1.0, 1.0).band_hz[1]
    return c / (1.5 * f_max)


def _method_impulse(eng, freqs, o, info):
    f_max = float(freqs[-1])
    tau = _pulse_contact_time(f_max)
    h = min(1.0 / _fs(eng, o, f_max), tau / 20.0)
    start = 0.1
    pulse = ex.Pulse(o["amplitude"], tau, start=start, kind="displacement")
    n = int(math.ceil(o["record"] / h))
    sess = eng.start(pulse, h)
    sess.advance(n)
    t, u, y = sess.arrays()
    gap = min(_min_gap(freqs), 0.1 * float(freqs[0])) if freqs.size > 1 else 0.1 * freqs[0]
    n_pad = max(t.size, int(2 ** math.ceil(math.log2(8.0 / (gap * h)))))
    tp = np.arange(n_pad) * h
    up = np.zeros(n_pad); up[:t.size] = u
    yp = np.zeros(n_pad); yp[:t.size] = y
    frf = est.impulse_frf(tp, up, yp, window=o["window"], fmax=1.2 * f_max)
    H = _interp_complex(frf.frequency_hz, frf.response, freqs)
    tail = float(np.max(np.abs(y[-max(1, int(1.0 / h)):])) / max(np.max(np.abs(y)), 1e-300))
    info.update({"contact_time_s": tau, "step_s": h, "record_s": float(t[-1]),
                 "zero_padded_to": n_pad, "window": o["window"], "s_real": frf.s_real,
                 "tail_level": tail,
                 "estimator": "Y/U of the zero-padded record (impulse_frf), bins "
                              f"{1 / (n_pad * h):.3g} Hz apart, linearly interpolated"})
    if tail > 1e-6:
        info.setdefault("warnings", []).append(
            f"impulse: response not decayed by the end of the record (last second at "
            f"{tail:.1e} of the peak); lengthen record")
    return freqs, H, None


def _method_random(eng, freqs, o, info):
    H_out = np.empty(freqs.size, complex)
    coh_out = np.empty(freqs.size)
    binfo = []
    for b in _welch_bands(freqs, o, 4.0):
        fmin, fmax = b["f_lo"] / 1.2, b["f_hi"] * 1.2
        period = 1.0 / b["df"]
        n_seg = int(math.ceil(period * _fs(eng, o, fmax)))
        h = period / n_seg
        if o["signal"] == "iso8608":
            speed = 20.0
            sig = ex.ISO8608Road(o["road_class"], speed, n_min=fmin / speed,
                                 n_max=fmax / speed, dn=b["df"] / speed, seed=o["seed"])
        elif o["signal"] == "blr":
            sig = ex.BandLimitedRandom(o["amplitude"], fmin, fmax, df=b["df"], seed=o["seed"])
        else:
            raise ValueError("option signal must be 'blr' or 'iso8608'")
        t_fade = min(period, max(3.0 / fmin, 2.0))
        n_fade = int(math.ceil(t_fade / h))
        segs = int(o["segments"])
        sess = eng.start(Faded(_Tabulated(sig, h / 3.0), t_fade), h)
        sess.advance(n_fade + n_seg * (segs + 1) // 2 + n_seg // 2)
        n_rec = n_seg * (segs + 1) // 2
        t, u, y = sess.arrays(last=n_rec)
        with np.errstate(invalid="ignore", divide="ignore"):   # empty bins off the band
            H1, _ = est.h1_h2(u, y, 1.0 / h, nperseg=n_seg, noverlap=n_seg // 2,
                              window="hann")
        sel = b["idx"]
        H_out[sel] = _interp_complex(H1.frequency_hz, H1.response, freqs[sel])
        coh_out[sel] = np.interp(freqs[sel], H1.frequency_hz, H1.coherence)
        binfo.append({"f_lo": b["f_lo"], "f_hi": b["f_hi"], "df_hz": b["df"], "step_s": h,
                      "segments": segs, "signal": o["signal"]})
    info["bands"] = binfo
    info["estimator"] = ("Welch H1 (Hann, 50 % overlap, segment = one period of the "
                         "random-phase line spectrum), linearly interpolated")
    return freqs, H_out, coh_out


# ---------------------------------------------------------------------- linearize

def _linearize_monolithic(mount, params, fmu_dir, freqs):
    from . import fmu as fmu_mod
    lin = fmu_mod.linearize(Path(fmu_dir) / f"{MONOLITHIC_FMU[mount]}.fmu", params)
    return lin.frequency_response(freqs, "s_base", "s_body")


def _linearize_stitched(mount, params, fmu_dir, freqs):
    """Mount and Body FMUs linearised separately and coupled in the frequency domain:
    X = G_body F_b, F_b = G_a Y + G_b X  ->  X / Y = G_body G_a / (1 - G_body G_b)."""
    from . import fmu as fmu_mod
    mp = {k: v for k, v in params.items() if k != "M"}
    lm = fmu_mod.linearize(Path(fmu_dir) / f"{MOUNT_FMU[mount]}.fmu", mp)
    lb = fmu_mod.linearize(Path(fmu_dir) / "Body.fmu", {"M": params["M"]})
    Ga = lm.frequency_response(freqs, "s_a", "f_b")
    Gb = lm.frequency_response(freqs, "s_b", "f_b")
    Gm = lb.frequency_response(freqs, "f", "s")
    return Gm * Ga / (1.0 - Gm * Gb)


def _reference(mount, params, fmu_dir, freqs, info):
    if mount in cf.MOUNTS:
        info["closed_form_source"] = "closedform.transmissibility"
        return cf.transmissibility(mount, freqs, **params)
    info["closed_form_source"] = (f"linearization of {MONOLITHIC_FMU[mount]}.fmu "
                                  "(typeIII has no closed form in closedform.py)")
    return _linearize_monolithic(mount, params, fmu_dir, freqs)


# ----------------------------------------------------------------------- entry point

_RUNNERS = {"stepped-sine": _method_stepped_sine, "multisine": _method_multisine,
            "chirp": _method_chirp, "impulse": _method_impulse, "random": _method_random}


FMI_VERSIONS = (2, 3)


def check_fmi(fmi) -> int:
    """2 or 3 (ints, or the strings '2', '3'); ValueError otherwise."""
    if isinstance(fmi, str) and fmi.strip() in ("2", "3"):
        return int(fmi.strip())
    if isinstance(fmi, (int, np.integer)) and not isinstance(fmi, bool) and int(fmi) in FMI_VERSIONS:
        return int(fmi)
    raise ValueError(f"fmi must be 2 or 3 (the FMI version of the FMUs), not {fmi!r}")


def fmu_folder(fmu_dir=None, fmi=2) -> Path:
    """Where the FMUs of FMI version `fmi` are: fmu_dir (default fmus/) for FMI 2, its
    fmi3/ subfolder for FMI 3."""
    root = Path(fmu_dir) if fmu_dir is not None else default_fmu_dir()
    return root / "fmi3" if check_fmi(fmi) == 3 else root


def transmissibility(mount: str, freq_hz, params: Optional[dict] = None,
                     method: str = "multisine", assembly: str = "monolithic",
                     fmu_dir=None, fmi=2, **options) -> TransmissibilityResult:
    """T = X_body / Y_base of one mount over freq_hz by one method on one assembly.

    params: mount parameters (defaults from closedform.DEFAULTS; names checked against
    the mount, values > 0). options (all optional): tolerance (FMU rtol; 1e-10 direct,
    1e-8 master), spp (samples per period of the highest frequency of a run; 10 direct,
    32 master), h_max, h_limit, amplitude [m]; engine ("direct" for monolithic,
    "master"); master={...} passed to cosim.Master (e.g. algorithm, extrapolation --
    "max" by default here --, kernel); stepped sine: settle_tol, check_periods,
    fit_periods, fade_periods, fade_max, settle_guess, max_time; multisine: band_ratio, max_offset,
    conv_tol, max_periods, at ("lines" | "requested"); chirp: bursts; random: segments,
    signal ("blr" | "iso8608"), road_class, seed; impulse: record [s], window.

    fmi: 2 (default) or 3: the FMI version of the FMUs; FMI 3 FMUs are taken from the
    fmi3/ subfolder of fmu_dir (default fmus/fmi3). FMI 3 Co-Simulation holds inputs
    over a step (no input derivatives): the direct driver then makes `substeps` (3)
    held-input FMU steps a communication step, inputs at their exact step means; the
    master passes no signal or coupling derivatives to FMI 3 FMUs but holds their inputs
    at step means (second-order coupling; 64 samples a period, h_max 4 ms by default).
    info["fmi"] says which.
    """
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; expected one of {', '.join(METHODS)}")
    if assembly not in ASSEMBLIES:
        raise ValueError(f"unknown assembly {assembly!r}; expected one of {', '.join(ASSEMBLIES)}")
    p = validate_params(mount, params)
    freqs = np.atleast_1d(np.asarray(freq_hz, dtype=float))
    if freqs.ndim != 1 or freqs.size == 0:
        raise ValueError("freq_hz must be a non-empty 1-D sequence of frequencies")
    if not np.all(np.isfinite(freqs)) or np.any(freqs <= 0):
        raise ValueError("frequencies must be finite and > 0 Hz")
    if np.any(np.diff(freqs) <= 0):
        raise ValueError("frequencies must be strictly increasing")
    fmi = check_fmi(fmi)
    fmu_dir = fmu_folder(fmu_dir, fmi)
    if not fmu_dir.is_dir():
        raise ValueError(f"FMU folder {fmu_dir} does not exist")
    engine = options.pop("engine", None)
    master_options = dict(options.pop("master", {}) or {})
    unknown = [k for k in options if k not in _DEFAULTS]
    if unknown:
        raise ValueError(f"unknown option {unknown[0]!r} for transmissibility; known: "
                         + ", ".join(sorted(_DEFAULTS)))
    o = dict(_DEFAULTS)
    o.update(options)
    direct = (engine or ("direct" if assembly == "monolithic" else "master")) == "direct"
    # FMI 3 through the master: no input derivatives; the inputs are held at step means
    # (second order, not the third of extrapolation "max"), so smaller steps
    held = fmi == 3 and not direct
    if o["spp"] is None:
        o["spp"] = 10 if direct else (64 if held else 32)
    if o["h_max"] is None:
        o["h_max"] = 0.05 if direct else (0.004 if held else 0.016)
    if o["h_limit"] is None:
        o["h_limit"] = 0.05
    if o["tolerance"] is None:
        o["tolerance"] = 1e-10 if direct else 1e-8
    if o["max_offset"] is None:
        o["max_offset"] = 0.005 if direct else 0.01
    if o["settle_tol"] is None:
        o["settle_tol"] = 1e-6 if direct else 1e-5
    if o["conv_tol"] is None:
        o["conv_tol"] = 1e-5 if direct else 1e-4
    _check_options(o)
    if o["at"] not in ("lines", "requested"):
        raise ValueError(f"option at must be 'lines' or 'requested', not {o['at']!r}")
    if o["signal"] not in ("blr", "iso8608"):
        raise ValueError(f"option signal must be 'blr' or 'iso8608', not {o['signal']!r}")
    if o["window"] not in ("none", "force", "exponential", "force+exponential"):
        raise ValueError(f"option window {o['window']!r}: use none, force, exponential or "
                         "force+exponential")
    if assembly == "stitched" and method not in ("linearize", "stepped-sine"):
        raise ValueError(f"method {method!r} needs a base signal the stitched assembly's "
                         "BaseExcitation FMU cannot make (it makes a sine only): use "
                         "assembly='stitched-external' (mount + body FMUs, base signal from "
                         "the master) or method 'stepped-sine'")
    if o["substeps"] is not None and (not isinstance(o["substeps"], (int, np.integer))
                                      or isinstance(o["substeps"], bool)
                                      or o["substeps"] < 1):
        raise ValueError(f"option substeps must be an integer >= 1, not {o['substeps']!r}")
    info: dict = {"fmi": fmi}
    t0 = time.perf_counter()
    coherence = None
    if method == "linearize":
        if assembly == "monolithic":
            H = _linearize_monolithic(mount, p, fmu_dir, freqs)
            info["linearized"] = f"{MONOLITHIC_FMU[mount]}.fmu directional derivatives"
        else:
            H = _linearize_stitched(mount, p, fmu_dir, freqs)
            info["linearized"] = (f"{MOUNT_FMU[mount]}.fmu and Body.fmu linearised "
                                  "separately, coupled in the frequency domain (the base "
                                  "is a source and needs no linearisation)")
        f_out = freqs
    else:
        eng = _make_engine(mount, assembly, p, fmu_dir, o["tolerance"], engine, master_options,
                           o["substeps"])
        try:
            f_out, H, coherence = _RUNNERS[method](eng, freqs, o, info)
        finally:
            eng.close()
        info["engine"] = eng.describe()
        info["communication_steps"] = int(eng.steps)
    info["seconds"] = time.perf_counter() - t0
    ref = _reference(mount, p, fmu_dir, f_out, info)
    return TransmissibilityResult(mount, p, method, assembly, np.asarray(f_out, float),
                                  np.asarray(H, complex), coherence, ref, info)


# ----------------------------------------------------------------------- command line

def register_cli(subparsers) -> None:
    """The `run` verb: one experiment, CSV out (called by mountfmi.cli)."""
    p = subparsers.add_parser(
        "run", help="run one transmissibility experiment and write a CSV",
        description="Run one experiment (assembly + base signal + estimator) and write "
                    "the transmissibility as CSV. Example: python -m mountfmi run --mount "
                    "series --assembly monolithic --method multisine --set C=1000 "
                    "--freq 0.1:100:200:log --out series.csv --plot series.png")
    p.add_argument("--mount", required=True, choices=MOUNTS)
    p.add_argument("--assembly", default="monolithic", choices=ASSEMBLIES)
    p.add_argument("--method", default="multisine", choices=METHODS)
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="mount parameter (M, K, C, Cd, Kd), repeatable")
    p.add_argument("--freq", default="0.1:100:200:log", metavar="START:STOP:N:log|lin",
                   help="frequency grid in Hz (default 0.1:100:200:log)")
    p.add_argument("--out", required=True, help="CSV file to write")
    p.add_argument("--plot", default=None, help="also draw a Bode figure (PNG, PDF, SVG)")
    p.add_argument("--fmu-dir", default=None, help="folder with the FMUs (default fmus/)")
    p.add_argument("--tolerance", type=float, default=None,
                   help="FMU integrator relative tolerance (default 1e-10)")
    p.add_argument("--fmi", default="2", metavar="2|3",
                   help="FMI version of the FMUs: 2 (default, fmus/) or 3 (fmus/fmi3/)")
    p.set_defaults(func=_cmd_run)


def _cmd_run(args) -> int:
    from .cli import UsageError
    try:
        fmi = check_fmi(args.fmi)
    except ValueError:
        raise UsageError(f"run: --fmi {args.fmi!r}: expected 2 or 3") from None
    try:
        freqs = parse_freq(args.freq)
        params = validate_params(args.mount, parse_set(args.set))
    except ValueError as exc:
        raise UsageError(f"run: {exc}") from None
    out = Path(args.out)
    if not out.parent.is_dir():
        raise UsageError(f"run: --out {out}: folder {out.parent} does not exist")
    if args.plot is not None:
        pp = Path(args.plot)
        if pp.suffix.lower() not in (".png", ".pdf", ".svg"):
            raise UsageError(f"run: --plot {pp}: use a .png, .pdf or .svg file name")
    options = {}
    fmu_dir = Path(args.fmu_dir) if args.fmu_dir else default_fmu_dir()
    if not fmu_dir.is_dir():
        raise UsageError(f"run: --fmu-dir {fmu_dir} is not a folder")
    if fmi == 3 and not fmu_folder(fmu_dir, 3).is_dir():
        raise UsageError(f"run: --fmi 3: {fmu_folder(fmu_dir, 3)} (the FMI 3 FMUs) is not a folder")
    if fmi == 3:
        options["fmi"] = 3
    if args.tolerance is not None:
        if not args.tolerance > 0:
            raise UsageError("run: --tolerance must be > 0")
        options["tolerance"] = args.tolerance
    try:
        res = transmissibility(args.mount, freqs, params, method=args.method,
                               assembly=args.assembly, fmu_dir=fmu_dir, **options)
    except ValueError as exc:
        raise UsageError(f"run: {exc}") from None
    except Exception as exc:   # an FMU or co-simulation failure: not a usage error
        print(f"run failed: {str(exc).splitlines()[0] if str(exc) else type(exc).__name__}",
              file=sys.stderr)
        return 1
    try:
        res.write_csv(out)
        if args.plot:
            from .plots import bode_figure
            bode_figure([res], args.plot, f"{args.mount} mount, {args.method} on "
                                          f"{args.assembly} ({_param_text(params)})")
    except OSError as exc:
        print(f"run failed: cannot write {exc.filename or out}: {exc.strerror or exc}",
              file=sys.stderr)
        return 1
    print(f"{args.mount} {args.method} {args.assembly}: {res.frequency_hz.size} points "
          f"{res.frequency_hz[0]:g}-{res.frequency_hz[-1]:g} Hz in "
          f"{res.info['seconds']:.2f} s -> {out}")
    if res.closed_form is not None:
        print(f"largest error against {res.info.get('closed_form_source', 'the reference')}: "
              f"|T| {100 * res.max_magnitude_error:.4f} %, phase "
              f"{res.max_phase_error_deg:.4f} deg")
    for w in res.info.get("warnings", []):
        print(f"warning: {w}", file=sys.stderr)
    return 0


def _param_text(params):
    return ", ".join(f"{k}={v:g}" for k, v in params.items())
