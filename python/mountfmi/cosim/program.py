"""The master's fixed-step runs in the compiled loop (mountfmi.cosim.kernel, kernel.c).

Why: a communication step of the stitched quarter car is 14-18 FMI calls and a few
dozen float copies.  Through ctypes from Python that is ~25 us a step, the FMUs' own
work ~2 us; so fixed-step runs are handed to a compiled loop: `_step_program`
translates `Master._macro` once into a list of operations (the same calls in the same
order, the same float expressions, from the same buffers of mountfmi.cosim.units),
which the loop runs for whole runs, ~1 us a step of overhead.  Results are bitwise
those of the Python loop (tests/cosim/test_cosim_kernel.py), which stays the fallback:
no C compiler, variable steps, or ``kernel="python"``.  FMI 3 units run in it through
their raw fmi3 functions (the calls the adapter's fmi2-style shims make).

A change to the Python step (`Master._macro`, `_Group.set`, `_Interp.apply`,
`_Pre.apply`) needs the same change here, or the two loops differ.
"""
from __future__ import annotations

import ctypes

import numpy as np

from .errors import CosimError
from .units import _Group, _Unit, _set_rid_only


def _cval(c) -> int:
    """The address of an fmi2Component (fmpy keeps an int or a c_void_p)."""
    return int(c) if isinstance(c, int) else int(c.value)


def _kernel_entries(u: _Unit):
    """{role: (kernel operation, C function)} of a unit for the compiled loop, or None.
    FMI 2: the fmi2 functions the Python loop calls; FMI 3: the raw fmi3 functions under
    the adapter's fmi2-style shims (the same calls the shims make; FMI 3 has no input
    derivatives, so no "sid")."""
    if getattr(u.inst, "fmi_version", 2) == 3:
        raw = u.inst._fmu._functions
        e = {"dostep": ("dostep3", raw.get("fmi3DoStep")),
             "set": ("set3", raw.get("fmi3SetFloat64")),
             "get": ("get3", raw.get("fmi3GetFloat64")),
             "god": ("god3", raw.get("fmi3GetOutputDerivatives")), "sid": (None, None)}
    else:
        e = {"dostep": ("dostep", u.f_do), "set": ("set", u.f_set), "get": ("get", u.f_get),
             "god": ("god", u.f_god), "sid": ("sid", u.f_sid)}
    need = ("dostep", "set", "get") + (("god",) if u.need_rod else ())
    if not all(isinstance(e[r][1], ctypes._CFuncPtr) for r in need):
        return None
    return e


class _CompiledLoop:
    """The `Master` methods that build and run its step as kernel operations (a mixin:
    they read the master's buffers and units, set up by Master._build)."""

    def _step_program(self):
        """_macro as a list of kernel operations (same calls, same arithmetic, same
        order), built once: every buffer it points into lives as long as the master."""
        if self._program is not None:
            return self._program
        from .kernel import OP, WIDTH
        ops: list[tuple] = []
        ad = ctypes.addressof
        Y, Yd, Ydp = self._Y, self._Yd, self._Ydp

        def a(buf, i=0):
            return ad(buf) + 8 * i

        def fn(f):
            return ctypes.cast(f, ctypes.c_void_p).value

        def emit(code, tsel, *p):
            ops.append((OP[code], tsel) + tuple(int(x) for x in p))

        def emit_call(u, role, tsel, *p):
            """The unit's function for role (fmi2 or fmi3 operation) with arguments p."""
            code, f = self._kentries[u.name][role]
            if code is None:
                raise RuntimeError(f"{u.name}: no {role} entry point for the compiled loop")
            emit(code, tsel, fn(f), *p)

        def group_set(g, tsel=1):
            u = g.unit
            c = _cval(u.c)
            for k, gi in g.copy_y:
                emit("copy", tsel, a(g.vals, k), a(Y, gi))
            for k, col in g.copy_e:
                emit("ext", tsel, a(g.vals, k), col)
            emit_call(u, "set", tsel, c, ad(g.vr), g.n, ad(g.vals))
            if g.nr:
                rid_only(g, tsel)

        def rid_only(g, tsel=1):
            u = g.unit
            for k, gi in g.rcopy_y:
                emit("copy", tsel, a(g.r_vals, k), a(Yd, gi))
            for k, gi in g.rcopy_dd:
                emit("diff", tsel, a(g.r_vals, k), a(Yd, gi), a(Ydp, gi))
            for k, col in g.rcopy_e:
                emit("ext", tsel, a(g.r_vals, k), col)
            emit_call(u, "sid", tsel, _cval(u.c), ad(g.r_vr), g.nr, ad(g.r_ord),
                      ad(g.r_vals))

        def unit_get(u):
            emit_call(u, "get", 1, _cval(u.c), ad(u.out_vr), u.n_out, ad(u.y))
            if u.need_rod:
                rod_only(u)

        def rod_only(u):
            emit_call(u, "god", 1, _cval(u.c), ad(u.out_vr), u.n_out, ad(u.rod_order),
                      ad(u.yd))

        def group_like_set(obj):
            if isinstance(obj, _Group):
                group_set(obj)
            else:  # _Both: a re-set spanning both groups of a unit
                for g in (obj.unit.early, obj.unit.late):
                    if g is not None:
                        group_set(g)

        if self._use_ydd:
            emit("memmove", 0, ad(Ydp), ad(Yd), ctypes.sizeof(Yd))
            emit("invh", 0)
        consistent = self.consistent_outputs
        for u in self._units:
            c = _cval(u.c)
            it = u.interp if self._gs else None
            if it is not None:
                if it.n_hold:
                    for k, gi, kv in it.hold:
                        if kv is None:
                            emit("copy", 0, a(it.hold_vals, k), a(Y, gi))
                        else:
                            emit("mean2", 0, a(it.hold_vals, k), a(Y, gi),
                                 a(it.group.vals, kv))
                    emit_call(u, "set", 0, c, ad(it.hold_vr), it.n_hold, ad(it.hold_vals))
                if it.nr:
                    vals, d0s = it.group.vals, it.group.r_vals
                    for k, gi, kv in it.lin:
                        emit("lin", 0, a(it.r_vals, k), a(Y, gi), a(vals, kv))
                    for k, gi, kv, kd, o in it.poly:
                        if o == 2:
                            emit("poly2", 0, a(it.r_vals, k), a(Y, gi), a(vals, kv),
                                 a(d0s, kd))
                        else:
                            emit("poly3", 0, a(it.r_vals, k), a(Y, gi), a(vals, kv),
                                 a(d0s, kd), a(Yd, gi))
                    emit_call(u, "sid", 0, c, ad(it.r_vr), it.nr, ad(it.r_ord),
                              ad(it.r_vals))
            if u.pre is not None:
                for k, gi in u.pre.entries:
                    emit("extrap2", 0, a(u.pre.vals, k), a(Y, gi), a(u.pre.prev, k))
                for j, (k, _) in enumerate(u.pre.ext):
                    emit("tmean", 0, a(u.pre.vals, k), a(u.pre.ders, 4 * j))
                emit_call(u, "set", 0, c, ad(u.pre.vr), u.pre.n, ad(u.pre.vals))
            emit_call(u, "dostep", 0, c, 1)
            if u.early is not None and consistent:
                group_set(u.early)
            if u.n_out:
                unit_get(u)
            if u.early is not None and not consistent:
                group_set(u.early)
        for kind, obj in self._fixup:
            if kind == "get":
                if consistent:
                    unit_get(obj)
            else:
                group_like_set(obj)
        if self._dfix and consistent:
            for f, obj in self._dfix:
                if f is _set_rid_only:
                    rid_only(obj)
                else:
                    rod_only(obj)
        for pre in self._capture:
            for j, (_, cols) in enumerate(pre.ext):
                for r, col in enumerate(cols):
                    emit("ext", 1, a(pre.ders, 4 * j + r), col)
        arr = np.zeros((len(ops), WIDTH), dtype=np.uint64)
        for i, op in enumerate(ops):
            arr[i, :len(op)] = op
        self._program = (arr, self._program_owners(ops))
        return self._program

    def _program_owners(self, ops):
        """For each operation: the unit (by DoStep/Set/Get function pointer and
        component) and the FMI call name it reports on failure."""
        from .kernel import CALL_NAMES as names
        by_c = {_cval(u.c): u for u in self._units}
        return [(by_c.get(op[3]) if op[0] in names else None, names.get(op[0], "kernel"),
                 op[1]) for op in ops]

    def _record_program(self, plan):
        """Master._record as kernel operations: read the extra outputs, then copy the
        recorded values (plan: Master._record_plan's (buffer, index) pairs)."""
        from .kernel import OP, WIDTH
        ops = []
        for u in self._extra_units:
            code, f = self._kentries[u.name]["get"]
            ops.append((OP[code], 1, ctypes.cast(f, ctypes.c_void_p).value, _cval(u.c),
                        ctypes.addressof(u.extra_vr), len(u.extra_names),
                        ctypes.addressof(u.extra_buf)))
        for slot, (buf, i) in enumerate(plan):
            ops.append((OP["rec"], 1, slot, ctypes.addressof(buf) + 8 * i))
        arr = np.zeros((max(1, len(ops)), WIDTH), dtype=np.uint64)
        for i, op in enumerate(ops):
            arr[i, :len(op)] = op
        return arr, len(ops), self._program_owners(ops)

    def _kernel_ready(self) -> bool:
        """Whether the step compiles to kernel operations (else the Python loop, or an
        error with kernel='c')."""
        try:
            self._step_program()
            return True
        except RuntimeError:
            if self.kernel == "c":
                raise
            self._klib = None
            return False

    def _run_kernel(self, grid, k0, n, h, stop, every, plan, chunk):
        """Steps k0 .. n-1 in the compiled loop (see kernel.c); the same external-signal
        chunks as the Python loop, so the same numbers."""
        from .kernel import run as krun
        ops, owners = self._step_program()
        rops, nrops, rowners = self._record_program(plan)
        width = max(1, len(plan))
        ks = np.arange(k0 + 1, n + 1)
        rec_k = ks[(ks % every == 0) | (ks == n)]
        out = np.empty((len(rec_k), width))
        written = 0
        ext = bool(self._ext_cols)
        # external signals: the Python loop's chunks (same numbers); otherwise pieces
        # of 64 k steps, so Ctrl-C is seen between them
        step_chunk = chunk if ext else 1 << 16
        for kb in range(k0, n, step_chunk):
            ke = min(kb + step_chunk, n)
            ev = (np.ascontiguousarray(self._ev_array(grid[kb + 1 - k0:kb + 1 - k0 + chunk]))
                  if ext else None)
            st, nr, self._inv_h, k, i = krun(self._klib, ops, len(ops), rops, nrops,
                                             self._seg[0], h, stop, kb, ke, n, every, False,
                                             ev, kb + 1, out[written:], self._inv_h)
            written += nr
            if st != 0:
                unit, call, tsel = (owners + rowners)[i] if 0 <= i < len(owners) + nrops \
                    else (None, "kernel", 0)
                t = float(grid[k - k0 + tsel])
                if unit is None:
                    raise CosimError("master", "kernel", t, f"operation {i} failed ({st})")
                unit.fail(call, t, st)
        return grid[rec_k - k0], out[:written]
