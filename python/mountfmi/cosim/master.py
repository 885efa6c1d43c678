"""Co-simulation master for FMI 2 Co-Simulation FMUs (fmpy's low-level FMU2Slave).

What one communication step from t_k to t_k+1 = t_k + h does
----------------------------------------------------------------
Invariant at a communication point: every FMU has its inputs set to their values at that
time (plus input derivatives, see below) and its coupling outputs have been read *after*
the inputs were set, so outputs with direct feedthrough are consistent.  (The MountFMI
runtime computes outputs after doStep from its inputs extrapolated to t_k+1 by the input
derivatives; exact values set before reading make them exact, not extrapolated, and the
master does not depend on what an FMU does there.)

Components are visited in `Assembly.gauss_seidel_order()` (both algorithms):

1. Gauss-Seidel only -- inputs whose source FMU has already stepped in this macro step
   are re-shaped with the source's new value y(t_k+1):
   * extrapolation 0: the input is set to y(t_k+1) and held over the step (classic GS);
   * extrapolation 1: linear *interpolation*: value y(t_k) (already set), derivative
     (y(t_k+1) - y(t_k)) / h via fmi2SetRealInputDerivatives;
   * extrapolation "max": cubic Hermite interpolation through y(t_k), y'(t_k),
     y(t_k+1), y'(t_k+1) (the source's output derivatives), passed as the derivatives
     1..3 of the cubic at t_k (quadratic through y(t_k), y'(t_k), y(t_k+1) when the FMU
     accepts order 2 only; linear when it accepts 1).
   Inputs from sources that step later are extrapolated (below).  Jacobi skips this.
2. fmi2DoStep(t_k, h).
3. Communication at t_k+1 for this FMU: inputs whose sources are already at t_k+1
   ("early": earlier in the order, or external signals) are set with fmi2SetReal (plus
   input derivatives for the next step), then the coupling outputs are read with
   fmi2GetReal (plus fmi2GetRealOutputDerivatives order 1 where a consumer uses them).
After all FMUs: the "late" inputs (sources later in the order, i.e. connections into
inputs the FMU's coupling outputs do not depend on, such as the body's force) are set;
where such an input does feed through (possible only when the component graph had to
be cut), the affected outputs are re-read and their consumers re-set, in the order of
the variable dependency graph.

Input derivatives set at a communication point (the extrapolation over the next step):
* connection inputs: extrapolation 0 -> none (zero-order hold); 1 -> the source's
  output derivative of order 1 (what these FMUs provide), if the destination can
  interpolate inputs; "max" -> in addition the second derivative as the difference of
  the source's last two output derivatives over the step (a quadratic extrapolation),
  and output derivatives that were read before a late input was set (the body's
  dv/dt = f/M before the new force) are re-read and the input derivatives computed from
  them re-set once per step (a few extra FMI calls).  Observed orders on the quarter
  car: 0 -> 1, 1 -> 2, "max" -> 3;
* external signals (`signal_order`, default "max"): the exact value at t_k plus the
  signal's derivatives up to min(signal_order, FMU's max input derivative order); an
  input the FMU declares as the derivative of a driven input (s_a -> v_a) gets the
  signal's next derivative, and its own derivatives likewise.

Time is start + k*h with integer k (the last point is stop_time exactly).  With
``variable_step=True`` each step is checked by step doubling: one step of h and two of
h/2 from the same saved state (fmi2GetFMUstate / fmi2SetFMUstate), the coupling outputs
compared in a mixed norm (relative `tolerance`, scale = running max |y|); accepted steps
continue from the two half steps, rejected ones are redone smaller; h adapts with a
safety factor, bounded growth and min/max h, and never steps past stop_time or a record
point.

Any failing FMI call raises `CosimError` naming the component, the call, the time and
the FMU's last log message.

FMUs that hold their inputs over a step (FMI 3 CS, or FMI 2 without input derivatives)
cannot be given the extrapolations above; they get step means instead
(mountfmi.cosim.units, where the inputs are shaped).  Fixed-step runs go to a compiled
loop that makes the same calls with the same arithmetic (mountfmi.cosim.program).

`advance(stop)` continues the run in progress (no reset, no re-initialization): an
experiment that needs a longer record extends it instead of re-running from t = 0.
"""
from __future__ import annotations

import ctypes
import math
import time as _time
from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np
from fmpy import fmi2

from ..fmu import FMUError, set_parameters
from .assembly import Assembly, AssemblyError, _split
from .errors import CosimError, CosimInputError
from .program import _CompiledLoop, _kernel_entries
from .units import (_Group, _Interp, _Pre, _Unit, _get_rod_only, _set_rid_only, _uint_array,
                    _view)

__all__ = ["Master", "Result", "Stats", "CosimError", "CosimInputError", "simulate"]


@dataclass
class Stats:
    steps: int = 0  # accepted communication steps
    rejected: int = 0  # rejected (redone) steps, variable step only
    do_steps: int = 0  # fmi2DoStep calls, all components
    fmi_calls: int = 0  # FMI calls in the stepping loop (set/get/doStep/derivatives/state)
    wall_time: float = 0.0  # seconds in the stepping loop
    min_step: float = math.inf
    max_step: float = 0.0


@dataclass
class Result:
    t: np.ndarray
    values: dict[str, np.ndarray]
    stats: Stats

    def __getitem__(self, name: str) -> np.ndarray:
        return self.values[name]



def _order_value(x, name: str):
    if x == "max":
        return 99
    if x in (0, 1):
        return int(x)
    raise ValueError(f"{name} must be 0, 1 or 'max', got {x!r}")


# --------------------------------------------------------------------------- master

class Master(_CompiledLoop):
    """Co-simulation master over an `Assembly` of FMI 2 CS FMUs.

    Parameters: algorithm "gauss-seidel" | "jacobi"; extrapolation 0 | 1 | "max" (see
    the module docstring); step: the communication step (the initial step when
    variable); tolerance: relative coupling-error tolerance of the variable step;
    fmu_tolerance: passed to fmi2SetupExperiment (None: not defined, the FMU's own
    default); signal_order: derivative order passed for external signals (0, 1, 2, 3,
    "max"); initial_inputs: "outputs" (connection inputs start from their sources'
    initial outputs, solved in dependency order during initialization) or "start"
    (connection inputs keep their modelDescription start values for the first step, as
    fmpy.ssp does); min_step, max_step, safety, max_growth: variable-step controller;
    consistent_outputs: True (default) sets an FMU's new inputs before reading its
    outputs at a communication point; False reads the outputs right after doStep, i.e.
    feedthrough outputs still computed from the previous inputs -- what fmpy.ssp and a
    naive set/doStep/get loop do (only useful to reproduce them: it adds an O(h) lag).
    kernel: "auto" (default) runs fixed-step runs in the compiled loop of
    mountfmi.cosim.kernel when it can be built, else in Python; "c" requires it;
    "python" never uses it.  Both give bitwise the same results.
    """

    def __init__(self, assembly: Assembly, algorithm: str = "gauss-seidel",
                 extrapolation=0, step: float = 1e-3, variable_step: bool = False,
                 tolerance: float = 1e-6, fmu_tolerance: float | None = 1e-10,
                 start_time: float = 0.0, *, signal_order="max",
                 initial_inputs: str = "outputs", min_step: float | None = None,
                 max_step: float | None = None, safety: float = 0.9,
                 max_growth: float = 2.0, consistent_outputs: bool = True,
                 kernel: str = "auto"):
        if algorithm not in ("gauss-seidel", "jacobi"):
            raise ValueError(f"algorithm must be 'gauss-seidel' or 'jacobi', got {algorithm!r}")
        if initial_inputs not in ("outputs", "start"):
            raise ValueError("initial_inputs must be 'outputs' or 'start'")
        if not (step > 0 and math.isfinite(step)):
            raise ValueError(f"step must be positive and finite, got {step!r}")
        if kernel not in ("auto", "c", "python"):
            raise ValueError(f"kernel must be 'auto', 'c' or 'python', got {kernel!r}")
        self.kernel = kernel
        self._klib = None
        if kernel != "python":
            from . import kernel as _kernel_mod
            self._klib = _kernel_mod.load()
            if self._klib is None and kernel == "c":
                raise RuntimeError("kernel='c': the compiled stepping loop is "
                                   + _kernel_mod.status())
        self._program = None
        self._seg = None  # (anchor time, k, step) of the run in progress, for advance()
        self.assembly = assembly
        self.algorithm = algorithm
        self.extrapolation = extrapolation
        self._xorder = _order_value(extrapolation, "extrapolation")
        self._sorder = (99 if signal_order == "max" else int(signal_order))
        if self._sorder < 0:
            raise ValueError("signal_order must be >= 0 or 'max'")
        self.step = float(step)
        self.variable_step = bool(variable_step)
        self.tolerance = float(tolerance)
        self.fmu_tolerance = fmu_tolerance
        self.start_time = float(start_time)
        self.initial_inputs = initial_inputs
        self.min_step, self.max_step = min_step, max_step
        self.safety, self.max_growth = float(safety), float(max_growth)
        self._gs = algorithm == "gauss-seidel"
        self.consistent_outputs = bool(consistent_outputs)
        for e in assembly.external_inputs:
            if e.signal is None:
                raise AssemblyError(f"external input {e.dst} has no signal")
        self.order = assembly.gauss_seidel_order()  # also checks algebraic loops
        self._overrides: dict[str, dict[str, float]] = {c.name: {} for c in assembly.components}
        self._units: list[_Unit] = []
        self._by_name: dict[str, _Unit] = {}
        self._state = "new"  # new -> ran (-> reset -> ran ...) -> closed
        try:
            for name in self.order:
                u = _Unit(self, name)
                self._units.append(u)
                self._by_name[name] = u
            self._build()
        except BaseException:
            self.close()
            raise
        if self._klib is not None:
            self._kentries = {u.name: _kernel_entries(u) for u in self._units}
            if not all(self._kentries.values()):
                if kernel == "c":
                    self.close()
                    raise RuntimeError("kernel='c': an FMU's entry points are not plain "
                                       "C functions the compiled loop can call")
                self._klib = None
        if self.variable_step:
            for u in self._units:
                if not (u.can_state and u.can_vary):
                    raise AssemblyError(
                        f"{u.name}: variable steps need canGetAndSetFMUstate and "
                        "canHandleVariableCommunicationStepSize")

    # ------------------------------------------------------------------ building
    def _build(self):
        a = self.assembly
        pos = {n: i for i, n in enumerate(self.order)}
        # coupling outputs -> global Y index
        sources: dict[str, list[str]] = {n: [] for n in self.order}
        for con in a.connections:
            comp, var = _split(con.src)
            if var not in sources[comp]:
                sources[comp].append(var)
        self._yindex: dict[str, int] = {}
        ny = 0
        for u in self._units:
            outs = sorted(sources[u.name], key=lambda v: u.loaded.vr[v])
            u.outputs = outs
            u.y0, u.n_out = ny, len(outs)
            for v in outs:
                self._yindex[f"{u.name}.{v}"] = ny
                ny += 1
        self._Y = (ctypes.c_double * max(1, ny))()
        self._Yd = (ctypes.c_double * max(1, ny))()
        self._ny = ny
        for u in self._units:
            u.out_vr = _uint_array([u.loaded.vr[v] for v in u.outputs])
            u.y, u.yd = _view(self._Y, u.y0, u.n_out), _view(self._Yd, u.y0, u.n_out)
            u.rod_order = (ctypes.c_int * max(1, u.n_out))(*([1] * u.n_out))

        # external signal columns: (external index, derivative n) -> column
        derived = a.derived_inputs()
        ext_need: dict[int, int] = {}
        ext_inputs = {}  # "comp.var" -> (ext index, n0, signal order used)
        for i, dst, n0 in derived:
            comp, _ = _split(dst)
            u = self._by_name[comp]
            so = min(self._sorder, u.max_in)
            ext_inputs[dst] = (i, n0, so)
            # an FMU that holds its inputs: the step mean needs the derivatives 1..3
            mean = 3 if (u.max_in == 0 and self._sorder > 0) else 0
            ext_need[i] = max(ext_need.get(i, 0), n0 + max(so, mean))
        self._ext_cols: list[tuple[int, int]] = []
        col = {}
        for i in sorted(ext_need):
            for n in range(ext_need[i] + 1):
                col[(i, n)] = len(self._ext_cols)
                self._ext_cols.append((i, n))
        self._ext_need = ext_need

        # inputs per unit
        self._use_ydd = False
        self._Ydp = (ctypes.c_double * max(1, ny))()  # Yd at the previous point
        self._inv_h = 1.0 / self.step
        conn_src = {con.dst: con.src for con in a.connections}
        xo = self._xorder
        per_unit = {u.name: {"early": [], "late": [], "interp": [], "pre": [], "pre_ext": []}
                    for u in self._units}
        self._vindex: dict[str, tuple] = {}
        for dst in sorted(set(conn_src) | set(ext_inputs), key=lambda d: (pos[_split(d)[0]], d)):
            comp, var = _split(dst)
            u = self._by_name[comp]
            vr = u.loaded.vr[var]
            if dst in ext_inputs:
                i, n0, so = ext_inputs[dst]
                entry = (vr, ("e", col[(i, n0)]), [(r, ("e", col[(i, n0 + r)]))
                                                    for r in range(1, so + 1)])
                per_unit[comp]["early"].append((dst, entry))
                if u.max_in == 0 and self._sorder > 0:
                    per_unit[comp]["pre_ext"].append(
                        (vr, [col[(i, n0 + r)] for r in range(4)]))
                continue
            src = conn_src[dst]
            scomp, _ = _split(src)
            su = self._by_name[scomp]
            g = self._yindex[src]
            order = min(xo, u.max_in, su.max_out, 1)
            if order >= 1:
                su.need_rod = True
            ders = [(1, ("yd", g))] if order >= 1 else []
            if order >= 1 and xo == 99 and u.max_in >= 2:
                # "max": the second derivative from the last two output derivatives
                ders.append((2, ("ydd", g)))
                self._use_ydd = True
            entry = (vr, ("y", g), ders)
            early = pos[scomp] < pos[comp]
            per_unit[comp]["early" if early else "late"].append((dst, entry))
            # an FMU that holds its inputs over a step (FMI 3, or no input derivatives)
            # while more than a zero-order hold was asked: give it the step mean
            held = u.max_in == 0 and xo != 0
            if held and not early:
                per_unit[comp]["pre"].append((vr, g))
            if early and self._gs:
                if held:
                    io = -1   # the mean of the source's linear interpolation
                elif xo == 0 or u.max_in == 0:
                    io = 0
                elif xo == 1 or order < 1:
                    io = 1
                else:  # "max": Hermite through the source's derivatives
                    io = min(u.max_in, 3)
                per_unit[comp]["interp"].append((vr, g, io))
        nv = sum(len(p["early"]) + len(p["late"]) for p in per_unit.values())
        nr = sum(len(e[2]) for p in per_unit.values() for _, e in p["early"] + p["late"])
        self._V = (ctypes.c_double * max(1, nv))()
        self._R = (ctypes.c_double * max(1, nr))()
        voff = roff = 0
        for u in self._units:
            p = per_unit[u.name]
            for kind in ("early", "late"):
                if p[kind]:
                    entries = [e for _, e in p[kind]]
                    grp = _Group(u, [d for d, _ in p[kind]], entries, self._V, voff,
                                 self._R, roff)
                    for k, (dst, _) in enumerate(p[kind]):
                        self._vindex[dst] = (voff + k,)
                    voff += grp.n
                    roff += grp.nr
                    setattr(u, kind, grp)
            if p["interp"]:
                u.interp = _Interp(u, p["interp"], u.early)
            if p["pre"] or p["pre_ext"]:
                u.pre = _Pre(u, p["pre"], p["pre_ext"])
        if self.variable_step:
            held = [b for u in self._units if u.pre is not None
                    for b in (u.pre.prev, u.pre.ders)]
            self._bak = [(buf, (ctypes.c_double * len(buf))()) for buf in
                         (self._Y, self._Yd, self._Ydp, self._V, self._R, *held)]
        self._build_fixup(conn_src, pos)
        self._build_derivative_fixup()
        calls = len(self._dfix)
        for u in self._units:
            calls += 1 + (1 + int(u.need_rod) if u.n_out else 0)
            calls += u.early.calls if u.early else 0
            calls += u.interp.calls if (u.interp and self._gs) else 0
            calls += u.pre.calls if u.pre else 0
        calls += self._fixup_calls
        self._calls_per_step = calls
        self._fast_tables()

    def _build_fixup(self, conn_src, pos):
        """Set late inputs after all steps; re-read outputs they feed through to and
        re-set the inputs fed by those outputs, in dependency order."""
        import networkx as nx   # lazily: 0.1-0.3 s of import that only stitching needs
        a = self.assembly
        late = {d for u in self._units if u.late for d, _ in self._late_entries(u)}
        affected_in = set(late)
        graph = a.dependency_graph()
        ops = []
        consumers: dict[str, list[str]] = {}
        for dst, src in conn_src.items():
            consumers.setdefault(src, []).append(dst)
        for node in nx.topological_sort(graph):
            comp = graph.nodes[node]["comp"]
            kind = graph.nodes[node].get("kind")
            if node in affected_in:
                ops.append(("set", comp, node))
            elif kind == "output" and node in self._yindex:
                if any(p in affected_in for p in graph.predecessors(node)
                       if graph.edges[p, node].get("kind") == "feedthrough"):
                    ops.append(("get", comp, node))
                    for d in consumers.get(node, []):
                        if d not in late:
                            affected_in.add(d)
        # merge into runnable steps: consecutive sets of one unit, one get per unit run
        plan, calls = [], 0
        i = 0
        while i < len(ops):
            kind, comp, _ = ops[i]
            j = i
            names = []
            while j < len(ops) and ops[j][0] == kind and ops[j][1] == comp:
                names.append(ops[j][2])
                j += 1
            u = self._by_name[comp]
            if kind == "get":
                plan.append(("get", u))
                calls += 1 + int(u.need_rod)
            elif set(names) == {d for d, _ in self._late_entries(u)} and u.late is not None:
                plan.append(("set", u.late))
                calls += u.late.calls
            else:
                grp = self._subgroup(u, names)
                plan.append(("set", grp))
                calls += grp.calls
            i = j
        self._fixup = plan
        self._fixup_calls = calls

    def _build_derivative_fixup(self):
        """With extrapolation "max": output derivatives read before a late input was set
        are stale (the body's dv/dt = a = f/M read before the new force is set), and so
        is every input derivative computed from them.  Re-read / re-set them once, in
        the stepping order (not needed for the convergence order of extrapolation 0 and
        1, which is why it is only done for "max": it costs a few FMI calls per step)."""
        self._dfix = []
        if self._xorder != 99:
            return
        yunit = {}
        for u in self._units:
            for i in range(u.y0, u.y0 + u.n_out):
                yunit[i] = u.name
        refreshed: set[str] = set()
        for u in self._units:
            stale = u.late is not None
            if u.early is not None and u.early.nr and any(
                    yunit[g] in refreshed for g in u.early.rid_y):
                self._dfix.append((_set_rid_only, u.early))
                stale = True
            if stale and u.need_rod and u.n_out:
                self._dfix.append((_get_rod_only, u))
                refreshed.add(u.name)
        for u in self._units:
            if u.late is not None and u.late.nr and any(yunit[g] in refreshed
                                                        for g in u.late.rid_y):
                self._dfix.append((_set_rid_only, u.late))

    @staticmethod
    def _late_entries(u):
        return [(d, None) for d in u.late.names] if u.late is not None else []

    def _subgroup(self, u: _Unit, names: list[str]) -> _Group:
        """A group re-setting some already-set inputs (values shared with their group)."""
        grp = None
        for g in (u.early, u.late):
            if g is not None and set(names) <= set(g.names):
                grp = g
        if grp is None:  # spans both groups: re-set both (rare)
            class _Both:
                unit = u
                calls = (u.early.calls if u.early else 0) + (u.late.calls if u.late else 0)

                @staticmethod
                def set(ev, t, copy_connections=True):
                    for g in (u.early, u.late):
                        if g is not None:
                            g.set(ev, t, copy_connections)
            return _Both()
        return grp

    # --------------------------------------------------------------- parameters
    def set_parameters(self, updates: Mapping[str, float]) -> None:
        """Parameter changes ("comp.param" -> value) for the next run (after reset)."""
        for key, value in updates.items():
            comp, var = key.split(".", 1) if "." in key else (key, "")
            names = {c.name for c in self.assembly.components}
            loaded = self.assembly.fmu(comp) if comp in names else None
            if loaded is None or var in loaded.vr or not loaded.has(var):
                comp, var = self.assembly.resolve(key)
                loaded = self.assembly.fmu(comp)
            caus = loaded.variable(var).causality
            if caus != "parameter":
                raise AssemblyError(f"{key} is a {caus} variable, not a parameter")
            if loaded.array_size(var):  # all values of an array (FMI 3 array, FMI 2 f[1]...)
                try:
                    loaded.refs(var, value)
                except FMUError as exc:
                    raise AssemblyError(f"{key}: {exc}") from None
                self._overrides[comp][var] = tuple(float(x) for x in value)
            else:
                self._overrides[comp][var] = float(value)

    def parameters(self, comp: str) -> dict[str, float]:
        p = dict(self.assembly.component(comp).parameters)
        p.update(self._overrides[comp])
        return p

    # ----------------------------------------------------------- life cycle
    def reset(self, parameters: Mapping[str, float] | None = None) -> None:
        """fmi2Reset every FMU (no re-instantiation); optionally change parameters."""
        if self._state == "closed":
            raise RuntimeError("the master is closed")
        if parameters:
            self.set_parameters(parameters)
        self._seg = None
        if self._state == "new":
            return
        for u in self._units:
            self._free_state(u)
            st = u.inst._functions["fmi2Reset"](u.c)
            if st > 1:
                u.fail("fmi2Reset", self.start_time, st)
        self._state = "new"

    def _free_state(self, u: _Unit):
        if u.state:
            u.inst._functions["fmi2FreeFMUstate"](u.c, ctypes.byref(u.state))
            u.state = fmi2.fmi2FMUstate()

    def close(self) -> None:
        """Free all FMU instances (idempotent)."""
        for u in getattr(self, "_units", []):
            try:
                self._free_state(u)
                if self._state != "new":
                    u.inst.terminate()
            except Exception:
                pass
            try:
                u.inst.freeInstance()
            except Exception:
                pass
        self._units = []
        self._state = "closed"

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    # ------------------------------------------------------------ initialization
    def _ev(self, t: float):
        """External-signal vector at time t (list of floats by column)."""
        if not self._ext_cols:
            return ()
        return self._ev_table(np.array([t]))[0]

    def _ev_table(self, times: np.ndarray) -> list:
        if not self._ext_cols:
            return [()] * len(times)
        return self._ev_array(times).tolist()

    def _ev_array(self, times: np.ndarray) -> np.ndarray:
        cols = np.empty((len(times), len(self._ext_cols)))
        c = 0
        for i in sorted(self._ext_need):
            m = self._ext_need[i]
            d = np.asarray(self.assembly.external_inputs[i].signal.derivatives(times, m),
                           dtype=float).reshape(m + 1, len(times))
            cols[:, c:c + m + 1] = d.T
            c += m + 1
        return cols

    def _call(self, u: _Unit, call: str, t: float, fn, *args, **kw):
        try:
            return fn(*args, **kw)
        except CosimError:
            raise
        except Exception as exc:
            if len(u.logger.messages) > u.seen:
                u.fail(call, t, getattr(exc, "status", None))
            raise CosimError(u.name, call, t, str(exc)) from None

    def _initialize(self):
        t0 = self.start_time
        self._state = "ran"  # dirty from the first call on: the next run resets first
        for u in self._units:
            if self.fmu_tolerance is None:
                self._call(u, "fmi2SetupExperiment", t0, u.inst.setupExperiment, startTime=t0)
            else:
                self._call(u, "fmi2SetupExperiment", t0, u.inst.setupExperiment,
                           tolerance=self.fmu_tolerance, startTime=t0)
            try:
                set_parameters(u.inst, u.loaded, self.parameters(u.name))
            except FMUError as exc:
                raise CosimInputError(u.name, "fmi2SetReal (parameters)", t0,
                                      str(exc)) from None
            self._call(u, "fmi2EnterInitializationMode", t0, u.inst.enterInitializationMode)
        ev0 = self._ev(t0)
        propagate = self.initial_inputs == "outputs"
        # values only during initialization mode (initial unknowns may depend on inputs)
        for _ in range(len(self._units) if propagate else 0):
            for u in self._units:
                for g in (u.early, u.late):
                    if g is not None:
                        self._set_values_only(g, ev0, t0)
                if u.n_out:
                    st = u.f_get(u.c, u.out_vr, u.n_out, u.y)
                    if st > 1:
                        u.fail("fmi2GetReal", t0, st)
        for u in self._units:
            self._call(u, "fmi2ExitInitializationMode", t0, u.inst.exitInitializationMode)
        if not propagate:  # keep the start values of connection inputs in V
            for u in self._units:
                for g in (u.early, u.late):
                    if g is not None and g.n:
                        st = u.f_get(u.c, g.vr, g.n, g.vals)
                        if st > 1:
                            u.fail("fmi2GetReal", t0, st)
        nbytes = ctypes.sizeof(self._Yd)
        for _ in range(len(self._units) if propagate else 1):
            for u in self._units:
                # no "previous" output derivative exists at the start: a second input
                # derivative (Yd - Ydp) / h must be 0 here, not computed from whatever
                # the buffers held (zeros, or the last point of an earlier run)
                ctypes.memmove(self._Ydp, self._Yd, nbytes)
                for g in (u.early, u.late):
                    if g is not None:
                        g.set(ev0, t0, copy_connections=propagate)
                u.get(t0)
        ctypes.memmove(self._Ydp, self._Yd, nbytes)
        for u in self._units:
            if u.pre is not None:
                u.pre.start(ev0)

    @staticmethod
    def _set_values_only(g: _Group, ev, t):
        u = g.unit
        Y = u.master._Y
        for k, i in g.copy_y:
            g.vals[k] = Y[i]
        for k, col in g.copy_e:
            g.vals[k] = ev[col]
        st = u.f_set(u.c, g.vr, g.n, g.vals)
        if st > 1:
            u.fail("fmi2SetReal", t, st)

    # -------------------------------------------------------------- stepping
    def _fast_tables(self):
        """Per-unit tuples for the Python stepping loop (the fallback of the compiled one,
        which runs the same calls: see mountfmi.cosim.program)."""
        fast = []
        for u in self._units:
            interp = u.interp.apply if (self._gs and u.interp is not None) else None
            pre = u.pre.apply if u.pre is not None else None
            fast.append((u, interp, pre, u.f_do, u.c, u.early))
        self._fast = fast
        self._capture = [u.pre for u in self._units if u.pre is not None and u.pre.ext]

    def _macro(self, t: float, h: float, ev1, noset: int):
        """One communication step t -> t + h (see the module docstring)."""
        t1 = t + h
        consistent = self.consistent_outputs
        if self._use_ydd:
            ctypes.memmove(self._Ydp, self._Yd, ctypes.sizeof(self._Yd))
            self._inv_h = 1.0 / h
        for u, interp, pre, f_do, c, early in self._fast:
            if interp is not None:
                interp(t, h)
            if pre is not None:
                pre(t, h)
            st = f_do(c, t, h, noset)
            if st > 1:
                u.fail("fmi2DoStep", t, st)
            if early is not None and consistent:
                early.set(ev1, t1)
            u.get(t1)
            if early is not None and not consistent:
                early.set(ev1, t1)
        for kind, obj in self._fixup:
            if kind == "get":   # re-read outputs (feedthrough of a late input)
                if consistent:
                    obj.get(t1)
            else:               # a _Group, or a re-set spanning both groups of a unit
                obj.set(ev1, t1)
        if self._dfix and consistent:
            for fn, obj in self._dfix:
                if fn is _set_rid_only:
                    fn(obj, ev1, t1)
                else:
                    fn(obj, t1)
        for pre in self._capture:
            pre.capture(ev1)

    # ---------------------------------------------------------------- recording
    def _record_plan(self, names: Sequence[str]):
        a = self.assembly
        plan = []
        extras: dict[str, list[str]] = {}
        for name in names:
            full = a.aliases.get(name, name)
            comp, var = a.resolve(full)
            if full in self._yindex:
                plan.append((self._Y, self._yindex[full]))
            elif full in self._vindex:
                plan.append((self._V, self._vindex[full][0]))
            else:
                extras.setdefault(comp, [])
                if var not in extras[comp]:
                    extras[comp].append(var)
                plan.append((comp, var))
        for u in self._units:
            ex = extras.get(u.name, [])
            u.extra_names = ex
            u.extra_vr = _uint_array([u.loaded.vr[v] for v in ex]) if ex else None
            u.extra_buf = (ctypes.c_double * max(1, len(ex)))()
        resolved = []
        for p in plan:
            if isinstance(p[0], str):
                u = self._by_name[p[0]]
                resolved.append((u.extra_buf, u.extra_names.index(p[1])))
            else:
                resolved.append(p)
        self._extra_units = [u for u in self._units if u.extra_vr is not None]
        return resolved

    def _record(self, plan, t, times, rows):
        if self._extra_units:
            for u in self._extra_units:
                u.read_extras(t)
        times.append(t)
        rows.append([buf[i] for buf, i in plan])

    def run(self, stop_time: float, record: Sequence[str] = (),
            record_interval: float | None = None) -> Result:
        """Simulate from start_time to stop_time; record the named variables."""
        if self._state == "closed":
            raise RuntimeError("the master is closed")
        stop = float(stop_time)
        if not stop > self.start_time:
            raise ValueError(f"stop_time {stop} must be after start_time {self.start_time}")
        if record_interval is not None and not record_interval > 0:
            raise ValueError("record_interval must be positive")
        record = list(record)
        if self._state != "new":
            self.reset()
        plan = self._record_plan(record)  # validates names before touching the FMUs
        self._initialize()
        self._seg = (self.start_time, 0, self.step)
        return self._segment(stop, plan, record, record_interval)

    def advance(self, stop_time: float, record: Sequence[str] = (),
                record_interval: float | None = None) -> Result:
        """Continue the run in progress to stop_time (a run from start_time if there is
        none): no reset, no re-initialization, the FMUs go on from where they are.

        The Result covers [t_now, stop_time] (its first row is the current point, as
        run()'s is the start).  The fixed grid continues: t = anchor + k*step with the
        anchor the run's start, or the current time when the step was changed or the
        last step was shortened to end on a stop time off the grid.  A run advanced in
        pieces equals one run to the same time (tests/cosim check it)."""
        if self._state == "closed":
            raise RuntimeError("the master is closed")
        if self.variable_step:
            raise ValueError("advance() needs a fixed step (variable_step=False)")
        if self._seg is None or self._state != "ran":
            return self.run(stop_time, record, record_interval)
        anchor, k, h = self._seg
        t_now = anchor + k * h
        stop = float(stop_time)
        if not stop > t_now:
            raise ValueError(f"stop_time {stop} must be after the current time {t_now}")
        if record_interval is not None and not record_interval > 0:
            raise ValueError("record_interval must be positive")
        if self.step != h:
            self._seg = (t_now, 0, self.step)
        record = list(record)
        plan = self._record_plan(record)
        return self._segment(stop, plan, record, record_interval)

    @property
    def time(self) -> float | None:
        """The current communication point of the run in progress (None: no run)."""
        if self._seg is None or self._state != "ran":
            return None
        anchor, k, h = self._seg
        return anchor + k * h

    def _segment(self, stop, plan, record, record_interval):
        stats = Stats()
        times: list[float] = []
        rows: list[list[float]] = []
        self._record(plan, self.time, times, rows)
        w0 = _time.perf_counter()
        block = None
        try:
            if self.variable_step:
                self._run_variable(stop, plan, record_interval, times, rows, stats)
                self._seg = None
            else:
                block = self._run_fixed(stop, plan, record_interval, times, rows, stats)
        except BaseException:
            self._seg = None   # where the FMUs stopped is unknown: advance() starts afresh
            raise
        stats.wall_time = _time.perf_counter() - w0
        arr = np.array(rows, dtype=float).reshape(len(rows), len(record))
        t_arr = np.array(times)
        if block is not None:
            t_arr = np.concatenate([t_arr, block[0]])
            arr = np.concatenate([arr, block[1][:, :len(record)]])
        values = {name: arr[:, i].copy() for i, name in enumerate(record)}
        return Result(t_arr, values, stats)

    def _run_fixed(self, stop, plan, record_interval, times, rows, stats):
        anchor, k0, h = self._seg
        span = stop - anchor
        n = int(round(span / h))
        on_grid = n > k0 and abs(n * h - span) <= 1e-9 * max(abs(stop), abs(anchor), h)
        if not on_grid:
            n = max(k0 + 1, math.ceil(span / h - 1e-9))  # last step shorter, ends on stop
        every = 1
        if record_interval is not None:
            every = int(round(record_interval / h))
            if every < 1 or abs(every * h - record_interval) > 1e-9 * record_interval:
                raise ValueError(f"record_interval {record_interval} must be a multiple of "
                                 f"the step {h} with a fixed step")
        grid = anchor + np.arange(k0, n + 1) * h  # anchor + k*h, never accumulated
        grid[-1] = stop
        chunk = 4096
        block = None
        if self._klib is not None and self._kernel_ready():
            block = self._run_kernel(grid, k0, n, h, stop, every, plan, chunk)
        else:
            gl = grid.tolist()
            ev_rows, base = [], 0
            macro, record = self._macro, self._record
            ext = bool(self._ext_cols)
            for k in range(k0, n):
                if ext:
                    if k + 1 >= base + len(ev_rows):
                        base = k + 1
                        ev_rows = self._ev_table(grid[base - k0:base - k0 + chunk])
                    ev1 = ev_rows[k + 1 - base]
                else:
                    ev1 = ()
                t, t1 = gl[k - k0], gl[k + 1 - k0]
                macro(t, t1 - t, ev1, 1)
                if (k + 1) % every == 0 or k + 1 == n:
                    record(plan, t1, times, rows)
        self._seg = (anchor, n, h) if on_grid else (stop, 0, h)
        steps = n - k0
        n_rec = len(rows) - 1 + (0 if block is None else len(block[0]))
        stats.steps = steps
        stats.do_steps = steps * len(self._units)
        stats.fmi_calls = steps * self._calls_per_step + n_rec * len(self._extra_units)
        stats.min_step = min(h, float(grid[-1] - grid[-2]))
        stats.max_step = h
        return block

    # ---------------------------------------------------------- variable step
    def _save(self):
        for u in self._units:
            st = u.f_gst(u.c, ctypes.byref(u.state))
            if st > 1:
                u.fail("fmi2GetFMUstate", self._t_now, st)
        for buf, bak in self._bak:
            ctypes.memmove(bak, buf, ctypes.sizeof(buf))

    def _restore(self):
        for u in self._units:
            st = u.f_sst(u.c, u.state)
            if st > 1:
                u.fail("fmi2SetFMUstate", self._t_now, st)
        for buf, bak in self._bak:
            ctypes.memmove(buf, bak, ctypes.sizeof(buf))

    def _coupling_vector(self, plan):
        if self._ny:
            return np.frombuffer(self._Y, count=self._ny).copy()
        for u in self._extra_units:
            u.read_extras(self._t_now)
        return np.array([buf[i] for buf, i in plan], dtype=float)

    def _run_variable(self, stop, plan, record_interval, times, rows, stats):
        t0 = self.start_time
        span = stop - t0
        h = min(self.step, span)
        hmin = self.min_step if self.min_step is not None else 1e-12 * max(1.0, abs(stop))
        hmax = self.max_step if self.max_step is not None else span
        rtol = self.tolerance
        p = {0: 1, 1: 2}.get(self._xorder, 3)  # observed global order of the coupling
        expo = 1.0 / (p + 1)
        eps = 1e-12 * max(1.0, abs(stop))
        rec_j = 1
        t = t0
        self._t_now = t
        scale = np.abs(self._coupling_vector(plan))
        no_growth = False
        calls_step = self._calls_per_step
        while t < stop - eps:
            target = stop
            if record_interval is not None:
                target = min(stop, t0 + rec_j * record_interval)
            h = max(min(h, hmax), hmin)
            planned = h
            if t + h >= target - eps or target - (t + h) < 1e-3 * h:
                t_new = target
            else:
                t_new = t + h
            hh = t_new - t
            t_mid = t + 0.5 * hh
            self._t_now = t
            self._save()
            self._macro(t, hh, self._ev(t_new), 0)
            y_big = self._coupling_vector(plan)
            self._restore()
            self._macro(t, t_mid - t, self._ev(t_mid), 0)
            self._macro(t_mid, t_new - t_mid, self._ev(t_new), 0)
            y_small = self._coupling_vector(plan)
            stats.do_steps += 3 * len(self._units)
            stats.fmi_calls += 3 * calls_step + 2 * len(self._units)
            np.maximum(scale, np.abs(y_small), out=scale)
            diff = np.abs(y_big - y_small)
            den = rtol * scale
            with np.errstate(divide="ignore", invalid="ignore"):
                q = np.where(diff == 0, 0.0, diff / np.where(den > 0, den, 1e-300))
            err = float(q.max()) if q.size else 0.0
            if err <= 1.0 or hh <= hmin * (1 + 1e-9):
                t = t_new
                stats.steps += 1
                stats.min_step = min(stats.min_step, hh)
                stats.max_step = max(stats.max_step, hh)
                if record_interval is None or t_new == target:
                    self._record(plan, t, times, rows)
                    if record_interval is not None and t_new == target:
                        rec_j += 1
                fac = self.max_growth if err == 0 else min(
                    self.max_growth, max(0.2, self.safety * err ** -expo))
                if no_growth:
                    fac = min(fac, 1.0)
                no_growth = False
                # a step shortened to land on a target says nothing against the
                # planned one: carry the larger of the planned and the proposed step
                h = max(planned, hh * fac) if hh < planned * (1 - 1e-9) else hh * fac
            else:
                self._t_now = t
                self._restore()
                stats.rejected += 1
                stats.fmi_calls += len(self._units)
                h = hh * max(0.2, self.safety * err ** -expo)
                no_growth = True
        if not times or times[-1] != stop:
            self._record(plan, stop, times, rows)


# -------------------------------------------------------------------- one run

def simulate(assembly: Assembly, stop_time: float, record: Sequence[str] = (),
             record_interval: float | None = None, **master_options) -> Result:
    """One run of a fresh master (closed afterwards)."""
    with Master(assembly, **master_options) as m:
        return m.run(stop_time, record, record_interval)
