"""Engines: what advances an assembly in time and records base and body motion.

Both give sessions with the same two calls, advance(n) (n more communication steps)
and arrays(last) (t, u, y on the grid k h), so the methods do not care which runs.

The monolithic assembly is run by a small single-FMU driver here (engine "direct", the
default) that feeds the FMU the base motion over each communication step as the cubic
through the exact signal at 4 points of the step (passed as input derivatives of orders
1..3), so the input is exact to ~ (omega h)^4 / 2000 instead of the (omega h)^4 / 24 of
a Taylor expansion. The stitched assemblies are run by mountfmi.cosim (Master);
engine="master" runs the monolithic assembly through it too.
"""
from __future__ import annotations

import ctypes
from pathlib import Path
from typing import Optional

import numpy as np

from .. import excitation as ex
from .. import mounts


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
        from .. import fmu as fmu_mod
        from fmpy import fmi2
        self._fmu = fmu_mod
        self.path = Path(fmu_dir) / f"{mounts.get(mount, fmu_dir).fmu('quarterCar')}.fmu"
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
            from ..cosim import kernel as K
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
        raise self._fmu.FMICallError(f"{self.path.name}: {what} failed at t={t:g}: "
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
        from ..cosim.kernel import OP, run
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


class _MasterEngine:
    """The stitched (or monolithic) assembly run by mountfmi.cosim's Master.

    One Master for the whole experiment: between runs it is reset, the base signal is
    swapped (stitched-external, monolithic) or the source FMU's parameters set to the
    next signal (stitched: cosim.assembly.base_source finds the catalogue's source FMU
    for each signal; a master is rebuilt only when the next signal needs another FMU),
    and the communication step set for the next run.
    """

    engine = "master"

    def __init__(self, mount, assembly, params, fmu_dir, tolerance, master_options):
        try:
            from ..cosim import assembly as asm_mod
            from ..cosim import master as master_mod
        except ImportError as exc:
            raise RuntimeError(f"the {assembly} assembly needs mountfmi.cosim, which is not "
                               f"available: {exc}") from None
        self._asm_mod, self._master_mod = asm_mod, master_mod
        self.mount, self.assembly, self.params = mount, assembly, params
        self.fmu_dir, self.tolerance = fmu_dir, tolerance
        self.options = dict(master_options)
        self.options.setdefault("extrapolation", "max")
        self.master = None
        self._source = None      # signal of the stitched assembly's source FMU
        self.slot = ex.Slot()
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
        self.close()
        self.master = self._master_mod.Master(asm, **opts)
        self.masters_built += 1

    def start(self, signal, h):
        self.slot.target = signal
        source = None
        if self.assembly == "stitched":   # the catalogue's source FMU of this signal
            kind, values = self._asm_mod.base_source(signal, self.fmu_dir)
            source = self._asm_mod.source_key(signal, self.fmu_dir)   # a table: also its record
            values = {**self._asm_mod.SOURCE_ENVELOPE, **values}
        if self.master is None or source != self._source:
            self._build(signal, h)
            self._source = source
        else:
            m = self.master
            m.reset({f"base.{k}": v for k, v in values.items()} if source else None)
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
        if "base.s" in res.values:   # the source FMU's own output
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


def make_engine(mount, assembly, params, fmu_dir, tolerance, engine, master_options,
                substeps=None):
    """The engine for an assembly: "direct" (monolithic only, the default there) or
    "master" (the default for the stitched assemblies)."""
    if engine is None:
        engine = "direct" if assembly == "monolithic" else "master"
    if engine == "direct":
        if assembly != "monolithic":
            raise ValueError("engine='direct' runs the monolithic assembly only")
        return _DirectMonolithic(mount, params, fmu_dir, tolerance, substeps)
    if engine == "master":
        return _MasterEngine(mount, assembly, params, fmu_dir, tolerance, master_options)
    raise ValueError(f"engine must be 'direct' or 'master', not {engine!r}")
