"""What the master steps: one unit per FMU instance and the groups of its inputs, over
ctypes buffers the master preallocates (its Y / Yd / V / R arrays, viewed, not copied).

A unit (`_Unit`) holds the instance, its fmi2 functions and its coupling outputs
Y[y0:y0+n]; a `_Group` is the inputs set with one fmi2SetReal (plus their input
derivatives): "early" ones after the unit's doStep, "late" ones after all of them.
Two kinds of inputs are re-shaped over a step before the doStep:

* `_Interp`, Gauss-Seidel only: inputs whose source has already stepped, interpolated
  through its new value (the master's module docstring, step 1);
* `_Pre`: inputs of FMUs that hold their inputs over a step (FMI 3 CS, or FMI 2
  without input derivatives), which cannot be given the extrapolations.  With
  extrapolation 1 or "max" they are held at step means instead: (y(t_k) + y(t_k+1)) / 2
  for sources that stepped before them (`_Interp`, order -1), y_k + (y_k - y_k-1) / 2
  for later ones (two points, not the source's output derivative, which an FMU that
  holds its own inputs reports without their rates).  External signals into such FMUs
  are held at the mean of their cubic Taylor polynomial over the step (derivatives
  captured at the communication point).  The FMI 3 quarter car then couples at second
  order (measured at 10 Hz for h = 2, 1, 0.5 ms: 5.5e-3, 1.4e-3, 3.4e-4, stitched and
  stitched-external alike, against 6.6e-2, 3.3e-2, 1.6e-2 with the zero-order hold of
  extrapolation 0).

Each FMI call a unit makes is checked, a failure raised as `CosimError` with the FMU's
last log messages.  The compiled loop (mountfmi.cosim.program) runs the same calls
and the same arithmetic from these buffers.
"""
from __future__ import annotations

import ctypes

from fmpy import fmi2

from ..fmu import FMUError, Logger, instantiate
from .errors import CosimError, CosimInputError


def _uint_array(values):
    return (ctypes.c_uint * max(1, len(values)))(*values)


def _view(buf, offset: int, n: int):
    """A ctypes double array sharing memory with buf[offset:offset+n]."""
    return (ctypes.c_double * max(1, n)).from_buffer(buf, offset * 8) if n else None


class _Unit:
    """One FMU instance with its preallocated buffers (master: the `Master` that owns
    them; not imported here, the master imports its units)."""

    def __init__(self, master, name: str):
        self.master, self.name = master, name
        a = master.assembly
        self.loaded = a.fmu(name)
        self.info = a.info(name)
        self.logger = Logger()
        self.seen = 0
        try:
            self.inst = instantiate(self.loaded, "cs", name, self.logger)
        except FMUError as exc:
            raise CosimInputError(name, "fmi2Instantiate", master.start_time,
                                  str(exc)) from None
        f = self.inst._functions
        self.c = self.inst.component
        self.f_do, self.f_set, self.f_get = f["fmi2DoStep"], f["fmi2SetReal"], f["fmi2GetReal"]
        self.f_sid = f["fmi2SetRealInputDerivatives"]
        self.f_god = f["fmi2GetRealOutputDerivatives"]
        self.f_gst, self.f_sst = f["fmi2GetFMUstate"], f["fmi2SetFMUstate"]
        self.state = fmi2.fmi2FMUstate()
        cs = self.loaded.md.coSimulation
        self.can_state = bool(cs.canGetAndSetFMUstate)
        self.can_vary = bool(cs.canHandleVariableCommunicationStepSize)
        self.max_in = self.info.max_input_derivative_order
        self.max_out = self.info.max_output_derivative_order
        self.outputs: list[str] = []  # coupling outputs, Y[y0:y0+n]
        self.need_rod = False
        self.early = self.late = self.interp = self.pre = None
        self.extra_vr = None
        self.extra_names: list[str] = []

    def fail(self, call: str, t: float, status=None):
        """Raise CosimError with the messages the FMU logged since the last one."""
        msgs = self.logger.messages[self.seen:][-5:]
        self.seen = len(self.logger.messages)
        text = " | ".join(msgs) if msgs else self.logger.last()
        raise CosimError(self.name, call, t, text, status)

    def get(self, t: float):
        if self.n_out:
            st = self.f_get(self.c, self.out_vr, self.n_out, self.y)
            if st > 1:
                self.fail("fmi2GetReal", t, st)
            if self.need_rod:
                st = self.f_god(self.c, self.out_vr, self.n_out, self.rod_order, self.yd)
                if st > 1:
                    self.fail("fmi2GetRealOutputDerivatives", t, st)

    def read_extras(self, t: float):
        if self.extra_vr is not None:
            st = self.f_get(self.c, self.extra_vr, len(self.extra_names), self.extra_buf)
            if st > 1:
                self.fail("fmi2GetReal", t, st)


class _Group:
    """Inputs of one unit that are set together: values (+ input derivatives).

    entries: list of (vr, source, derivative_sources) where source is ("y", g) or
    ("e", col) and derivative_sources a list of (order, ("yd", g) | ("e", col)).
    """

    def __init__(self, unit: _Unit, names, entries, vbuf, voff, rbuf, roff):
        self.unit, self.names = unit, list(names)
        self.n = len(entries)
        self.vr = _uint_array([e[0] for e in entries])
        self.vals = _view(vbuf, voff, self.n)
        self.copy_y = [(k, src[1]) for k, (_, src, _) in enumerate(entries) if src[0] == "y"]
        self.copy_e = [(k, src[1]) for k, (_, src, _) in enumerate(entries) if src[0] == "e"]
        rid = [(e[0], order, dsrc) for e in entries for order, dsrc in e[2]]
        self.nr = len(rid)
        self.r_vr = _uint_array([r[0] for r in rid])
        self.r_ord = (ctypes.c_int * max(1, self.nr))(*[r[1] for r in rid])
        self.r_vals = _view(rbuf, roff, self.nr)
        self.rcopy_y = [(k, d[1]) for k, (_, _, d) in enumerate(rid) if d[0] == "yd"]
        self.rcopy_e = [(k, d[1]) for k, (_, _, d) in enumerate(rid) if d[0] == "e"]
        self.rcopy_dd = [(k, d[1]) for k, (_, _, d) in enumerate(rid) if d[0] == "ydd"]
        self.rid_y = {d[1] for _, _, d in rid if d[0] in ("yd", "ydd")}  # Y indices used
        # where each input's value and order-1 derivative live (for interpolation)
        self.value_index = {e[0]: k for k, e in enumerate(entries)}
        self.d1_index = {r[0]: k for k, r in enumerate(rid) if r[1] == 1}
        self.calls = 1 + (1 if self.nr else 0)

    def set(self, ev, t: float, copy_connections: bool = True):
        u = self.unit
        vals, Y = self.vals, u.master._Y
        if copy_connections:
            for k, g in self.copy_y:
                vals[k] = Y[g]
        for k, col in self.copy_e:
            vals[k] = ev[col]
        st = u.f_set(u.c, self.vr, self.n, vals)
        if st > 1:
            u.fail("fmi2SetReal", t, st)
        if self.nr and (copy_connections or self.rcopy_e):
            r = self.r_vals
            if copy_connections:
                m = u.master
                Yd, Ydp, inv_h = m._Yd, m._Ydp, m._inv_h
                for k, g in self.rcopy_y:
                    r[k] = Yd[g]
                for k, g in self.rcopy_dd:
                    r[k] = (Yd[g] - Ydp[g]) * inv_h
            else:
                for k, _ in self.rcopy_y + self.rcopy_dd:
                    r[k] = 0.0
            for k, col in self.rcopy_e:
                r[k] = ev[col]
            st = u.f_sid(u.c, self.r_vr, self.nr, self.r_ord, r)
            if st > 1:
                u.fail("fmi2SetRealInputDerivatives", t, st)


def _set_rid_only(grp: _Group, ev, t: float):
    """Re-set a group's input derivatives (values unchanged) from refreshed sources."""
    u, m, r = grp.unit, grp.unit.master, grp.r_vals
    Yd, Ydp, inv_h = m._Yd, m._Ydp, m._inv_h
    for k, g in grp.rcopy_y:
        r[k] = Yd[g]
    for k, g in grp.rcopy_dd:
        r[k] = (Yd[g] - Ydp[g]) * inv_h
    for k, col in grp.rcopy_e:
        r[k] = ev[col]
    st = u.f_sid(u.c, grp.r_vr, grp.nr, grp.r_ord, r)
    if st > 1:
        u.fail("fmi2SetRealInputDerivatives", t, st)


def _get_rod_only(u: _Unit, t: float):
    st = u.f_god(u.c, u.out_vr, u.n_out, u.rod_order, u.yd)
    if st > 1:
        u.fail("fmi2GetRealOutputDerivatives", t, st)


class _Interp:
    """Gauss-Seidel re-shaping of inputs whose source stepped earlier in the macro step."""

    def __init__(self, unit: _Unit, entries, group: _Group):
        # entries: list of (vr, g, order) with order 0 (latest value), 1, 2, 3
        self.unit, self.group = unit, group
        # held inputs: the source's new value (o = 0), or (o = -1, an FMU that cannot
        # interpolate its inputs) the step mean (y(t_k) + y(t_k+1)) / 2
        held = [(vr, g, o) for vr, g, o in entries if o <= 0]
        self.hold = [(k, g, group.value_index[vr] if o < 0 else None)
                     for k, (vr, g, o) in enumerate(held)]
        hold_vr = [vr for vr, g, o in held]
        self.n_hold = len(hold_vr)
        self.hold_vr = _uint_array(hold_vr)
        self.hold_vals = (ctypes.c_double * max(1, self.n_hold))()
        rid, self.lin, self.poly = [], [], []
        for vr, g, o in entries:
            if o <= 0:
                continue
            kv = group.value_index[vr]
            if o == 1:
                self.lin.append((len(rid), g, kv))
                rid.append((vr, 1))
            else:
                kd = group.d1_index[vr]
                self.poly.append((len(rid), g, kv, kd, o))
                rid += [(vr, n) for n in range(1, o + 1)]
        self.nr = len(rid)
        self.r_vr = _uint_array([r[0] for r in rid])
        self.r_ord = (ctypes.c_int * max(1, self.nr))(*[r[1] for r in rid])
        self.r_vals = (ctypes.c_double * max(1, self.nr))()
        self.calls = (1 if self.n_hold else 0) + (1 if self.nr else 0)

    def apply(self, t: float, h: float):
        u = self.unit
        Y = u.master._Y
        if self.n_hold:
            hv, vals = self.hold_vals, self.group.vals
            for k, g, kv in self.hold:
                hv[k] = Y[g] if kv is None else 0.5 * (Y[g] + vals[kv])
            st = u.f_set(u.c, self.hold_vr, self.n_hold, hv)
            if st > 1:
                u.fail("fmi2SetReal", t, st)
        if self.nr:
            r, vals = self.r_vals, self.group.vals
            for k, g, kv in self.lin:
                r[k] = (Y[g] - vals[kv]) / h
            if self.poly:
                Yd, d0s = u.master._Yd, self.group.r_vals
                for k, g, kv, kd, o in self.poly:
                    y0, d0 = vals[kv], d0s[kd]
                    big = Y[g] - y0 - d0 * h
                    r[k] = d0
                    if o == 2:
                        r[k + 1] = 2.0 * big / (h * h)
                    else:
                        small = Yd[g] - d0
                        b = (6.0 * small * h - 12.0 * big) / (h * h * h)
                        r[k + 1] = small / h - 0.5 * b * h
                        r[k + 2] = b
            st = u.f_sid(u.c, self.r_vr, self.nr, self.r_ord, r)
            if st > 1:
                u.fail("fmi2SetRealInputDerivatives", t, st)


class _Pre:
    """Inputs of an FMU that holds them over a step, set before its doStep to their step
    means (the point values are set again after the step, for consistent outputs):
    * from sources that step later: the mean of the linear extrapolation through the
      source's last two values, y_k + (y_k - y_k-1) / 2 -- not from the source's output
      derivative, which an FMU that holds its own inputs reports without their rates;
    * from external signals: the mean of the cubic Taylor polynomial at t_k,
      s + h/2 s' + h^2/6 s'' + h^3/24 s^(3) (the derivatives captured at t_k).
    With the mean of the interpolation for sources that stepped before it (_Interp,
    o = -1) the coupling of such FMUs is second order, not first."""

    def __init__(self, unit: _Unit, entries, ext_entries=()):
        self.unit = unit
        self.entries = [(k, g) for k, (vr, g) in enumerate(entries)]
        nc = len(entries)
        self.ext = [(nc + k, cols) for k, (vr, cols) in enumerate(ext_entries)]
        self.n = nc + len(ext_entries)
        self.vr = _uint_array([vr for vr, g in entries] + [vr for vr, c in ext_entries])
        self.vals = (ctypes.c_double * max(1, self.n))()
        self.prev = (ctypes.c_double * max(1, nc))()                     # y_k-1
        self.ders = (ctypes.c_double * max(1, 4 * len(ext_entries)))()   # s .. s^(3)
        self.calls = 1

    def start(self, ev0):
        """At initialization: no earlier value (the first step holds y_0), and the
        external signals' derivatives at the start."""
        Y = self.unit.master._Y
        for k, g in self.entries:
            self.prev[k] = Y[g]
        self.capture(ev0)

    def capture(self, ev):
        """At a communication point: the external signals' derivatives for the next step."""
        d = self.ders
        for j, (_, cols) in enumerate(self.ext):
            for r, c in enumerate(cols):
                d[4 * j + r] = ev[c]

    def apply(self, t: float, h: float):
        u = self.unit
        Y, vals, prev, d = u.master._Y, self.vals, self.prev, self.ders
        for k, g in self.entries:
            y = Y[g]
            vals[k] = y + 0.5 * (y - prev[k])
            prev[k] = y
        for j, (k, _) in enumerate(self.ext):
            i = 4 * j
            vals[k] = d[i] + h * (0.5 * d[i + 1] + h * (d[i + 2] / 6.0 + h * d[i + 3] / 24.0))
        st = u.f_set(u.c, self.vr, self.n, vals)
        if st > 1:
            u.fail("fmi2SetReal", t, st)
