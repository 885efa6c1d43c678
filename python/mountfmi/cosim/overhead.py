"""What the master's coupling costs: its stepping loop timed against a bare loop of
the same fmpy calls on the stitched quarter car (`benchmark_overhead`, the ``master``
benchmark of mountfmi's bench), and against the floor of those calls straight into
ctypes."""
from __future__ import annotations

import math
import time as _time

from ..fmu import instantiate, set_parameters
from .assembly import Assembly, _split
from .master import Master

__all__ = ["benchmark_overhead"]


def _bare_loop(assembly: Assembly, order: list[str], steps: int, h: float, record: str,
               derivatives: bool):
    """The same calls as the master, in a plain loop over fmpy's high-level API:
    per FMU and step doStep, setReal (and setRealInputDerivatives), getReal (and
    getRealOutputDerivatives)."""
    insts = {}
    for name in order:
        c = assembly.component(name)
        loaded = assembly.fmu(name)
        inst = instantiate(loaded, "cs", name)
        inst.setupExperiment(tolerance=1e-10, startTime=0.0)
        set_parameters(inst, loaded, dict(c.parameters))
        inst.enterInitializationMode()
        inst.exitInitializationMode()
        insts[name] = (inst, loaded)
    values: dict[str, float] = {}
    slopes: dict[str, float] = {}
    plan = []
    for name in order:
        inst, loaded = insts[name]
        ins = [con for con in assembly.connections if _split(con.dst)[0] == name]
        outs = sorted({_split(con.src)[1] for con in assembly.connections
                       if _split(con.src)[0] == name}, key=lambda v: loaded.vr[v])
        plan.append((inst, [loaded.vr[_split(c.dst)[1]] for c in ins], [c.src for c in ins],
                     [loaded.vr[v] for v in outs], [f"{name}.{v}" for v in outs]))
        for n in [f"{name}.{v}" for v in outs]:
            values[n] = slopes[n] = 0.0
    rec = []
    w0 = _time.perf_counter()
    for k in range(steps):
        t = k * h
        for inst, in_vr, in_src, out_vr, out_names in plan:
            inst.doStep(t, h)
            if in_vr:
                inst.setReal(in_vr, [values[s] for s in in_src])
                if derivatives:
                    inst.setRealInputDerivatives(in_vr, [1] * len(in_vr),
                                                 [slopes[s] for s in in_src])
            if out_vr:
                for n, v in zip(out_names, inst.getReal(out_vr)):
                    values[n] = v
                if derivatives:
                    for n, v in zip(out_names, inst.getRealOutputDerivatives(
                            out_vr, [1] * len(out_vr))):
                        slopes[n] = v
        rec.append(values[record])
    wall = _time.perf_counter() - w0
    for inst, *_ in plan:
        inst.terminate()
        inst.freeInstance()
    return wall


def _raw_loop(master: Master, steps: int, h: float) -> float:
    """The floor: the master's own FMI calls for extrapolation 0 (GS hold set, doStep,
    setReal of the early inputs, getReal, setReal of the late inputs) straight into
    ctypes with its preallocated buffers, without any coupling logic (no copies)."""
    master.reset()
    master._initialize()
    gs = master._gs
    units = []
    for u in master._units:
        it = u.interp if gs else None
        units.append((u.f_do, u.f_set, u.f_get, u.c, u.early, u.out_vr, u.n_out, u.y,
                      (it.hold_vr, it.n_hold, it.hold_vals) if it is not None and it.n_hold
                      else None))
    late = [(g.unit.f_set, g.unit.c, g.vr, g.n, g.vals) for kind, g in master._fixup
            if kind == "set"]
    w0 = _time.perf_counter()
    for k in range(steps):
        t = k * h
        for f_do, f_set, f_get, c, early, out_vr, n_out, y, hold in units:
            if hold is not None:
                f_set(c, hold[0], hold[1], hold[2])
            f_do(c, t, h, 1)
            if early is not None:
                f_set(c, early.vr, early.n, early.vals)
            if n_out:
                f_get(c, out_vr, n_out, y)
        for f_set, c, vr, n, vals in late:
            f_set(c, vr, n, vals)
    return _time.perf_counter() - w0


def benchmark_overhead(mount: str = "parallel", steps: int = 5000, repeats: int = 5,
                       algorithm: str = "jacobi", extrapolation=0,
                       fmu_dir="fmus", kernel: str = "auto") -> dict:
    """Cost of the master's stepping loop against a bare Python loop of the same fmpy
    calls on the stitched 3-FMU quarter car, measured in one run (best of `repeats`,
    interleaved).

    The bare loop uses fmpy's high-level FMU2Slave API, per FMU and step one doStep,
    setReal and getReal (plus setRealInputDerivatives / getRealOutputDerivatives when
    extrapolation >= 1), and records body.s like the master does.  Returns a dict with
    "ratio" = master / bare, the times in seconds and per step in microseconds, and the
    FMI calls per step of both.  With extrapolation 0 it also times the floor, a loop of
    the same calls straight into ctypes with preallocated buffers ("ratio_to_raw_ctypes").
    kernel: the master's stepping loop ("auto": compiled when available, "python").
    """
    from ..excitation import Sine
    from .assembly import quarter_car
    asm = quarter_car(mount, "stitched", fmu_dir=fmu_dir, base=Sine(0.01, 2.0))
    h = 1e-3
    stop = steps * h
    derivs = extrapolation != 0
    best_m = best_b = best_f = math.inf
    with Master(asm, algorithm=algorithm, extrapolation=extrapolation, step=h,
                kernel=kernel) as m:
        compiled = m._klib is not None
        for _ in range(repeats):
            r = m.run(stop, record=["body.s"])
            best_m = min(best_m, r.stats.wall_time)
            best_b = min(best_b, _bare_loop(asm, m.order, steps, h, "body.s", derivs))
            if extrapolation == 0:
                best_f = min(best_f, _raw_loop(m, steps, h))
        calls = m._calls_per_step
    bare_calls = sum(1 + (1 + derivs if any(_split(c.dst)[0] == n for c in asm.connections)
                          else 0) + (1 + derivs) for n in m.order)
    return {"ratio": best_m / best_b, "master_s": best_m, "bare_s": best_b,
            "per_step_master_us": best_m / steps * 1e6,
            "per_step_bare_us": best_b / steps * 1e6,
            "fmi_calls_per_step_master": calls, "fmi_calls_per_step_bare": bare_calls,
            "compiled_loop": compiled,
            "raw_ctypes_s": best_f if extrapolation == 0 else None,
            "ratio_to_raw_ctypes": best_m / best_f if extrapolation == 0 else None}
