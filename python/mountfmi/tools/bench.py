"""`python -m mountfmi bench`: the project's performance in one run, side by side.

Six sections, each repeated `repeat` times (medians reported, every run kept in the
JSON), each with its goals and pass/miss:

1. ``curve``    -- one 0.1-100 Hz transmissibility curve (200 log-spaced points) of the
   stitched series quarter car (BaseExcitation -> SeriesMount -> Body, three FMUs through
   mountfmi.cosim.Master) with the project's fastest time-domain method on that assembly
   at its default accuracy, ``experiment.transmissibility(..., method="stepped-sine",
   assembly="stitched")``, and the same curve by the stitched multisine (the base from
   the catalogue's BaseMultisine source FMU; goal >= 200x at 0.5 %, 0.5 deg) with the
   stitched-external multisine beside it, against the naive way a user would do it with
   ``fmpy.simulate_fmu``: one simulation per frequency on the monolithic QuarterCarSeries
   FMU with an input table, 20 s settling plus 10 periods at 50 samples per period, a
   least-squares sine fit over the last 10 periods (TOOLCHAIN.md). The naive way is timed
   on a log-spaced subset of the same range and extrapolated per point (the output says
   so). Both report their largest error against the closed form. Goals: >= 50x faster
   at equal or better accuracy (complex relative error |T/T_ref - 1|, which bounds both
   the magnitude and the phase error); the fast method within its stated tolerance
   (0.5 % in |T|, 0.5 deg: tests/test_experiment.py, stitched). Context rows (no goal):
   the monolithic multisine (the project's default method) and, in full runs, the same
   stitched curve with the master's Python loop instead of its compiled one (the ratio
   of the two) and with the previous default options.
   A diagnostic pass (first repeat) counts the master pieces (a run per frequency,
   continued until settled), communication steps and FMU internal steps.
2. ``master``   -- `cosim.overhead.benchmark_overhead` on the stitched series quarter car:
   the master's cost per communication step against a bare loop of the same fmpy
   set/get/doStep calls, for the configuration the experiments use (Gauss-Seidel,
   extrapolation 1) and for the function's default (Jacobi, extrapolation 0, which also
   times the raw-ctypes floor). Goal: ratio <= 1.5.
3. ``fmu``      -- the monolithic QuarterCarSeries FMU's CS doStep cost (rtol 1e-10, the
   experiments' default) per communication step and per internal integrator step
   (internal steps from the FMU's ``mf_stats``), the same loop without doStep (the
   Python/ctypes floor of a driver), and the exact floors: closed form per curve,
   linearisation per curve (monolithic and stitched). No goals (reference numbers).
4. ``sweep``    -- `sweep.run_sweep` throughput (curves/s) with 1 and 2 local worker
   processes and on a local Dask cluster (LocalCluster on 127.0.0.1, processes, 2
   workers); figures off (a fixed serial cost, not throughput). Goal: >= 1.8x with 2.
   Each repeat also measures what two processes can gain on the machine at that moment
   (the same work twice in one process vs. once in each of two, interpreter-bound and
   vectorised floating point: ``machine_ceiling_python`` / ``_numpy``) and what this
   workload allows, ``workload_ceiling_2_workers`` = 2 x (task compute alone) / (task
   compute with two workers), with ``pool_efficiency_2_workers`` = speedup / that; every
   section records the hypervisor's CPU steal fraction (/proc/stat).
5. ``exporter`` -- `export.package.build_all`: every FMU from the .mo sources into a
   temporary folder, with this machine's binary (``build_s``, goal < 30 s) and with every
   platform's (``build_all_platforms_s``, what `build` does); ``--quick`` builds two
   models, no goal then.

6. ``startup`` -- the command line as a user meets it: `python -m mountfmi --help`, every
   `<verb> --help`, a one-point `run --method linearize`, the curve section's 200-point
   stitched multisine as a `run`, and the default `sweep` (12 curves with figures), each
   a fresh subprocess (start-up included), beside `python -c pass`; one untimed round
   first, then medians over max(repeat, 3) rounds.  The subprocesses keep Python's
   bytecode cache on (PYTHONDONTWRITEBYTECODE removed), as a default interpreter and an
   installed wheel have: compiling the sources again in every process is not start-up
   the project can mend.  Goals: --help and every <verb> --help <= 0.3 s, the run <=
   0.8 s, the curve <= 1.0 s, the sweep <= 5 s.  ``--quick`` does not time the sweep.

``--quick`` shrinks every section (fewer points, steps, tasks; default repeat 1) so the
command finishes in well under a minute; its numbers are not comparable with a full run.
Timing numbers depend on the machine's load: the JSON records the load average before
and after every section.
"""
from __future__ import annotations

import contextlib
import ctypes
import json
import math
import os
import platform
import socket
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Callable, Optional

import numpy as np

from .. import data

__all__ = ["SECTIONS", "GOALS", "run_bench", "naive_point", "naive_curve", "register_cli",
           "format_table", "main"]

SECTIONS = ("curve", "master", "fmu", "sweep", "exporter", "startup")

#: (section, metric, operator, target, what it means)
GOALS = (
    ("curve", "speedup", ">=", 50.0, "fast curve vs. naive fmpy (extrapolated), x"),
    ("curve", "accuracy_ratio", "<=", 1.0,
     "fast / naive max complex error (equal or better accuracy)"),
    ("curve", "fast_max_magnitude_error", "<=", 5e-3, "fast |T| error within its tolerance"),
    ("curve", "fast_max_phase_error_deg", "<=", 0.5, "fast phase error within its tolerance"),
    ("curve", "stitched_multisine_speedup", ">=", 200.0,
     "stitched 3-FMU multisine (source FMU) vs. naive fmpy, x"),
    ("curve", "stitched_multisine_max_magnitude_error", "<=", 5e-3,
     "stitched multisine |T| error within its tolerance"),
    ("curve", "stitched_multisine_max_phase_error_deg", "<=", 0.5,
     "stitched multisine phase error within its tolerance"),
    ("master", "gs1_ratio", "<=", 1.5, "master / bare loop, Gauss-Seidel extrap. 1"),
    ("master", "jacobi0_ratio", "<=", 1.5, "master / bare loop, Jacobi extrap. 0"),
    ("master", "gs1_python_ratio", "<=", 1.5, "the same with the master's Python loop"),
    ("sweep", "speedup_2_workers", ">=", 1.8, "2 local workers vs. 1"),
    ("sweep", "dask_speedup", ">=", 1.8, "Dask 2 workers vs. 1 local (same goal)"),
    ("exporter", "build_s", "<", 30.0, "all FMUs from .mo (this machine's binaries), s"),
    ("startup", "help_s", "<=", 0.3, "python -m mountfmi --help, s"),
    ("startup", "verb_help_max_s", "<=", 0.3, "the slowest python -m mountfmi <verb> --help, s"),
    ("startup", "run_linearize_1_point_s", "<=", 0.8, "run --method linearize, one point, s"),
    ("startup", "run_stitched_multisine_s", "<=", 1.0,
     "run: the curve section's 200-point stitched multisine, s"),
    ("startup", "sweep_s", "<=", 5.0, "sweep: the default study (12 curves, figures), s"),
)

#: Goals a --quick run does not judge (n/a), and why: its subset does not measure what
#: they are about.  Every other goal is judged on the quick numbers too.
QUICK_NOT_JUDGED = {
    ("curve", "speedup"): "quick: a {quick}-point curve, the goal is the {points}-point one's",
    ("curve", "stitched_multisine_speedup"): "quick: a {quick}-point curve, the goal is the "
                                             "{points}-point one's",
    ("sweep", "speedup_2_workers"): "quick: 4 short curves, the pool's start-up is most of "
                                    "it; the goal is the article's study",
    ("sweep", "dask_speedup"): "quick: 4 short curves, the cluster's overhead is most of "
                               "it; the goal is the article's study",
    ("exporter", "build_s"): "quick: model subset",
    ("startup", "sweep_s"): "quick: the sweep is not timed",
}

#: Stated tolerance of the stitched co-simulation (tests/test_experiment.py).
STITCHED_TOL = {"magnitude": 5e-3, "phase_deg": 0.5}

MOUNT = "series"
F_MIN, F_MAX = 0.1, 100.0
POINTS, QUICK_POINTS = 200, 10     # the curve's points (--quick: QUICK_POINTS)


def _sizes(quick: bool) -> dict:
    if quick:
        from .. import mounts
        m = mounts.get(MOUNT)   # the benchmarked mount's force element and quarter car
        return {"points": QUICK_POINTS, "naive_points": 5, "master_steps": 1000,
                "master_repeats": 1, "fmu_steps": 2000, "sweep": "quick", "startup_sweep": False,
                "exporter_models": [m.force_element, m.quarter_car],
                "context": False, "tuned": False}
    return {"points": POINTS, "naive_points": 20, "master_steps": 5000, "master_repeats": 2,
            "fmu_steps": 5000, "sweep": "article", "startup_sweep": True,
            "exporter_models": None,
            "context": True, "tuned": True}


def _cpu_times():
    """(steal, total) jiffies of all CPUs from /proc/stat (Linux), else None."""
    try:
        with open("/proc/stat") as fh:
            f = [int(x) for x in fh.readline().split()[1:]]
    except (OSError, ValueError):
        return None
    return (f[7] if len(f) > 7 else 0), sum(f[:8])


def _steal(c0, c1):
    """Share of CPU time the hypervisor gave to other guests between two readings."""
    if c0 is None or c1 is None or c1[1] <= c0[1]:
        return None
    return (c1[0] - c0[0]) / (c1[1] - c0[1])


def _loadavg():
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:
        return None


# ------------------------------------------------------------------ 1. the curve

def naive_point(fmu_path, f: float, amplitude: float = 1e-3, settle_s: float = 20.0,
                periods: int = 10, spp: int = 50) -> tuple[complex, int]:
    """The naive stepped-sine reading at one frequency with fmpy.simulate_fmu.

    One simulation of the monolithic quarter car (fmpy's defaults: CS, the FMU's default
    tolerance) driven by an input table of the base sine and its velocity, sampled at
    `spp` samples per period for `settle_s` + `periods` periods; T from a least-squares
    fit of sin, cos and an offset to the body position over the last `periods` periods.
    Returns (T, number of output samples = fmpy CS steps).
    """
    import fmpy
    w = 2 * math.pi * f
    dt = 1.0 / (spp * f)
    n = int(round((settle_s + periods / f) / dt))
    t = np.arange(n + 1) * dt
    table = np.zeros(n + 1, dtype=[("time", np.float64), ("s_base", np.float64),
                                   ("v_base", np.float64)])
    table["time"] = t
    table["s_base"] = amplitude * np.sin(w * t)
    table["v_base"] = amplitude * w * np.cos(w * t)
    res = fmpy.simulate_fmu(str(fmu_path), stop_time=float(t[-1]), output_interval=dt,
                            input=table, output=["s_body"], fmi_type="CoSimulation")
    tt, y = np.asarray(res["time"]), np.asarray(res["s_body"])
    m = tt >= tt[-1] - periods / f - 1e-9 * dt
    X = np.column_stack([np.sin(w * tt[m]), np.cos(w * tt[m]), np.ones(int(m.sum()))])
    c, *_ = np.linalg.lstsq(X, y[m], rcond=None)
    return complex(c[0], c[1]) / amplitude, int(tt.size)


def naive_curve(fmu_path, freqs) -> tuple[np.ndarray, int]:
    out, samples = [], 0
    for f in freqs:
        H, n = naive_point(fmu_path, float(f))
        out.append(H)
        samples += n
    return np.array(out), samples


def _errors(H, ref) -> dict:
    H, ref = np.asarray(H, complex), np.asarray(ref, complex)
    return {"max_magnitude_error": float(np.max(np.abs(np.abs(H) / np.abs(ref) - 1.0))),
            "max_phase_error_deg": float(np.max(np.abs(np.degrees(np.angle(H / ref))))),
            "max_complex_error": float(np.max(np.abs(H / ref - 1.0)))}


@contextlib.contextmanager
def _instrument_master():
    """Record every piece the master steps (Master.run or Master.advance): end time,
    step, communication steps, the stepping loop's wall time, the base frequency, and
    each FMU's internal steps so far in the run (mf_stats; zeroed by fmi2Reset)."""
    from ..cosim import master as master_mod
    runs = []
    orig = master_mod.Master._segment

    def segment(self, stop, plan, record, record_interval):
        fresh = self.time == self.start_time
        res = orig(self, stop, plan, record, record_interval)
        try:
            base_f = self.parameters("base").get("frequency")
        except Exception:  # noqa: BLE001 - not the stitched assembly
            base_f = None
        internal = {}
        for u in getattr(self, "_units", []):
            st = _mf_stats(u.inst, u.c)
            if st is not None:
                internal[u.name] = st
        runs.append({"stop": float(stop), "step": float(self.step), "fresh": fresh,
                     "steps": int(res.stats.steps), "loop_s": float(res.stats.wall_time),
                     "base_hz": base_f, "internal": internal,
                     "kernel": getattr(self, "_klib", None) is not None})
        return res

    master_mod.Master._segment = segment
    try:
        yield runs
    finally:
        master_mod.Master._segment = orig


def _mf_stats(inst, component):
    """(accepted, rejected, evaluations) of a MountFMI FMU instance, None if absent."""
    try:
        fn = inst.dll.mf_stats
    except AttributeError:
        return None
    fn.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_double)]
    fn.restype = ctypes.c_int
    buf = (ctypes.c_double * 3)()
    if fn(component, buf) != 0:
        return None
    return [int(buf[0]), int(buf[1]), int(buf[2])]


def _diagnose_runs(runs, wall_s) -> dict:
    """Summaries of the instrumented master pieces of one stitched curve: a run per
    frequency (a fresh start), continued by advance() until settled."""
    if not runs:
        return {}
    groups: list[list[dict]] = []
    for r in runs:
        if groups and not r["fresh"]:
            groups[-1].append(r)
        else:
            groups.append([r])
    total = sum(r["steps"] for r in runs)
    loop = sum(r["loop_s"] for r in runs)
    internal: dict[str, list[int]] = {}
    for g in groups:   # mf_stats count from the run's start: the last piece has them all
        for name, st in g[-1]["internal"].items():
            acc = internal.setdefault(name, [0, 0, 0])
            for i in range(3):
                acc[i] += st[i]
    per_f = [[g[-1]["base_hz"], g[-1]["step"], g[-1]["stop"], sum(r["steps"] for r in g),
              len(g)] for g in groups]
    longest = max(groups, key=lambda g: sum(r["steps"] for r in g))
    return {
        "frequencies": len(groups), "master_pieces": len(runs),
        "comm_steps": total,
        "simulated_s": sum(g[-1]["stop"] for g in groups),
        "compiled_loop": all(r["kernel"] for r in runs),
        "master_loop_s": loop, "master_loop_fraction": loop / wall_s if wall_s else None,
        "master_us_per_comm_step": loop / total * 1e6 if total else None,
        "internal_steps_per_comm_step": {n: (v[0] + v[1]) / total for n, v in internal.items()},
        "evals_per_comm_step": {n: v[2] / total for n, v in internal.items()},
        "step_s_range": [min(p[1] for p in per_f), max(p[1] for p in per_f)],
        "run_s_range": [min(p[2] for p in per_f), max(p[2] for p in per_f)],
        "per_frequency": {"columns": ["base_hz", "step_s", "run_s", "comm_steps",
                                      "pieces"], "rows": per_f},
        "costliest_frequency_hz": longest[-1]["base_hz"],
        "costliest_frequency_steps": sum(r["steps"] for r in longest),
    }


def bench_curve(fmu_dir: Path, sizes: dict, repeat: int, log: Callable) -> dict:
    from .. import experiment as E
    from .. import mounts
    freqs = np.geomspace(F_MIN, F_MAX, sizes["points"])
    nf = np.geomspace(F_MIN, F_MAX, sizes["naive_points"])
    m = mounts.get(MOUNT, fmu_dir)
    naive_fmu = fmu_dir / f"{m.fmu('quarterCar')}.fmu"
    ref_n = m.transmissibility(nf, **m.defaults)
    runs, diag = [], {}
    for k in range(repeat):
        log(f"curve {k + 1}/{repeat}: stitched stepped sine, {freqs.size} points")
        with (_instrument_master() if k == 0 else contextlib.nullcontext()) as mruns:
            t0 = time.perf_counter()
            res = E.transmissibility(MOUNT, freqs, method="stepped-sine", assembly="stitched",
                                     fmu_dir=fmu_dir)
            fast_s = time.perf_counter() - t0
        fast_err = _errors(res.response, res.closed_form)
        if k == 0:
            diag = _diagnose_runs(mruns, fast_s)
            diag["warnings"] = list(res.info.get("warnings", []))
        log(f"curve {k + 1}/{repeat}: naive fmpy.simulate_fmu on {nf.size} of the points")
        t0 = time.perf_counter()
        Hn, samples = naive_curve(naive_fmu, nf)
        naive_s = time.perf_counter() - t0
        naive_err = _errors(Hn, ref_n)
        per_pt = naive_s / nf.size
        row = {"fast_s": fast_s, "fast_s_per_point": fast_s / freqs.size,
               "fast_comm_steps": int(res.info.get("communication_steps", 0)),
               **{f"fast_{key}": v for key, v in fast_err.items()},
               "naive_subset_s": naive_s, "naive_s_per_point": per_pt,
               "naive_extrapolated_s": per_pt * freqs.size,
               "naive_us_per_fmpy_step": naive_s / samples * 1e6,
               **{f"naive_{key}": v for key, v in naive_err.items()}}
        row["speedup"] = row["naive_extrapolated_s"] / fast_s
        row["accuracy_ratio"] = (fast_err["max_complex_error"]
                                 / max(naive_err["max_complex_error"], 1e-300))
        row["magnitude_accuracy_ratio"] = (fast_err["max_magnitude_error"]
                                           / max(naive_err["max_magnitude_error"], 1e-300))
        # the stitched 3-FMU multisine (the base from the catalogue's multisine source
        # FMU), in the same run, with the stitched-external and monolithic ones beside it
        for key, asm in (("stitched_multisine", "stitched"),
                         ("stitched_external_multisine", "stitched-external")):
            log(f"curve {k + 1}/{repeat}: {asm} multisine")
            t0 = time.perf_counter()
            sm = E.transmissibility(MOUNT, freqs, method="multisine", assembly=asm,
                                    fmu_dir=fmu_dir)
            row[f"{key}_s"] = time.perf_counter() - t0
            row.update({f"{key}_{e}": v for e, v in _errors(sm.response,
                                                            sm.closed_form).items()})
            row[f"{key}_speedup"] = row["naive_extrapolated_s"] / row[f"{key}_s"]
        if sizes["context"]:
            t0 = time.perf_counter()
            ms = E.transmissibility(MOUNT, freqs, fmu_dir=fmu_dir)  # the default method
            row["context_monolithic_multisine_s"] = time.perf_counter() - t0
            row["context_monolithic_multisine_max_complex_error"] = _errors(
                ms.response, ms.closed_form)["max_complex_error"]
            row["context_monolithic_multisine_speedup"] = (
                row["naive_extrapolated_s"] / row["context_monolithic_multisine_s"])
        runs.append(row)
    out = {"points": int(freqs.size), "naive_points": int(nf.size),
           "range_hz": [F_MIN, F_MAX], "mount": MOUNT,
           "fast": "experiment.transmissibility(method='stepped-sine', assembly='stitched'), "
                   "defaults",
           "naive": ("fmpy.simulate_fmu per frequency on QuarterCarSeries.fmu (input table, "
                     "20 s + 10 periods, 50 samples/period, LSQ fit of the last 10 periods)"),
           "naive_extrapolated": (f"timed on {nf.size} log-spaced frequencies of the same "
                                  f"range, extrapolated per point to {freqs.size}"),
           "tolerance": dict(STITCHED_TOL), "runs": runs, "diagnostics": diag}
    if sizes["tuned"]:
        # context rows (no goal), each one change away from the measured way
        ctx = {
            "python_loop": ("stitched", "stepped-sine", {"master": {"kernel": "python"}},
                            "the same curve with the master's Python stepping loop"),
            "previous_defaults": ("stitched", "stepped-sine", {
                "spp": 64, "h_max": 0.004, "tolerance": 1e-10,
                "master": {"extrapolation": 1}},
                "the same curve with the options that were the defaults before "
                "(extrapolation 1, 64 samples/period, h_max 4 ms, FMU rtol 1e-10)"),
        }
        naive_med = statistics.median(r["naive_extrapolated_s"] for r in runs)
        out["context"] = {}
        for key, (asm, meth, opts, what) in ctx.items():
            log(f"curve: context {key}")
            try:
                t0 = time.perf_counter()
                res = E.transmissibility(MOUNT, freqs, method=meth, assembly=asm,
                                         fmu_dir=fmu_dir, **opts)
                sec = time.perf_counter() - t0
                out["context"][key] = {"what": what, "assembly": asm, "method": meth,
                                       "options": opts, "s": sec,
                                       "comm_steps": int(res.info.get("communication_steps",
                                                                      0)),
                                       **_errors(res.response, res.closed_form),
                                       "speedup_vs_naive": naive_med / sec}
            except Exception as exc:  # noqa: BLE001 - context only
                out["context"][key] = {"what": what, "error": f"{type(exc).__name__}: {exc}"}
        fast_med = statistics.median(r["fast_s"] for r in runs)
        py = out["context"].get("python_loop", {})
        if "s" in py:
            out["context"]["python_loop"]["compiled_loop_speedup"] = py["s"] / fast_med
    return out


# ----------------------------------------------------------------- 2. the master

def bench_master(fmu_dir: Path, sizes: dict, repeat: int, log: Callable) -> dict:
    from ..cosim.overhead import benchmark_overhead
    runs = []
    keep = ("ratio", "per_step_master_us", "per_step_bare_us", "fmi_calls_per_step_master",
            "fmi_calls_per_step_bare", "ratio_to_raw_ctypes")
    for k in range(repeat):
        log(f"master {k + 1}/{repeat}")
        row = {}
        for tag, alg, xo, kern in (("gs1", "gauss-seidel", 1, "auto"),
                                   ("jacobi0", "jacobi", 0, "auto"),
                                   ("gsmax", "gauss-seidel", "max", "auto"),
                                   ("gs1_python", "gauss-seidel", 1, "python"),
                                   ("jacobi0_python", "jacobi", 0, "python")):
            r = benchmark_overhead(mount=MOUNT, steps=sizes["master_steps"],
                                   repeats=sizes["master_repeats"], algorithm=alg,
                                   extrapolation=xo, fmu_dir=str(fmu_dir), kernel=kern)
            for key in keep:
                if r.get(key) is not None:
                    row[f"{tag}_{key}"] = r[key]
            if r.get("raw_ctypes_s") is not None:
                row[f"{tag}_per_step_raw_ctypes_us"] = r["raw_ctypes_s"] / sizes["master_steps"] * 1e6
        runs.append(row)
    return {"mount": MOUNT, "steps": sizes["master_steps"], "step_s": 1e-3,
            "best_of": sizes["master_repeats"],
            "configs": {"gs1": "gauss-seidel, extrapolation 1, compiled loop",
                        "jacobi0": "jacobi, extrapolation 0 (benchmark_overhead's default), "
                                   "compiled loop",
                        "gsmax": "gauss-seidel, extrapolation max (what the experiments "
                                 "use), compiled loop",
                        "*_python": "the same with the master's Python loop"},
            "runs": runs}


# ------------------------------------------------------------------- 3. the FMU

def _fmu_loop(inst, lf, n: int, h: float, f: float, do_step: bool, amplitude=1e-3):
    """The direct driver's calls (input derivatives 1..3, doStep, setReal, getReal) on
    the monolithic FMU for n steps of h with a sine base; returns seconds."""
    from fmpy import fmi2
    vr = lf.vr
    uvr = (fmi2.fmi2ValueReference * 2)(vr["s_base"], vr["v_base"])
    dvr = (fmi2.fmi2ValueReference * 6)(*([vr["s_base"], vr["v_base"]] * 3))
    dord = (fmi2.fmi2Integer * 6)(1, 1, 2, 2, 3, 3)
    yvr = (fmi2.fmi2ValueReference * 1)(vr["s_body"])
    val2, val6, ybuf = (fmi2.fmi2Real * 2)(), (fmi2.fmi2Real * 6)(), (fmi2.fmi2Real * 1)()
    dll = inst.dll
    doStep = dll.fmi2DoStep
    doStep.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
    doStep.restype = ctypes.c_int
    setReal, getReal, setDer = dll.fmi2SetReal, dll.fmi2GetReal, dll.fmi2SetRealInputDerivatives
    comp = inst.component
    w = 2 * math.pi * f
    t = np.arange(n + 1) * h
    s, v = amplitude * np.sin(w * t), amplitude * w * np.cos(w * t)
    w2 = w * w
    D = np.column_stack([v, -w2 * s, -w2 * s, -w2 * v, -w2 * v, w2 * w2 * s]).tolist()
    S, V = s.tolist(), v.tolist()
    tl = t.tolist()
    t0 = time.perf_counter()
    for i in range(n):
        d = D[i]
        val6[0] = d[0]; val6[1] = d[1]; val6[2] = d[2]
        val6[3] = d[3]; val6[4] = d[4]; val6[5] = d[5]
        if setDer(comp, dvr, 6, dord, val6) > 1:
            raise RuntimeError("fmi2SetRealInputDerivatives failed")
        if do_step and doStep(comp, tl[i], h, 1) > 1:
            raise RuntimeError(f"fmi2DoStep failed at t={tl[i]}")
        val2[0] = S[i + 1]; val2[1] = V[i + 1]
        setReal(comp, uvr, 2, val2)
        getReal(comp, yvr, 1, ybuf)
    return time.perf_counter() - t0


def _fresh_instance(lf, tolerance):
    from .. import fmu as fmu_mod
    inst = fmu_mod.instantiate(lf, "cs", "bench")
    inst.setupExperiment(tolerance=tolerance, startTime=0.0)
    inst.enterInitializationMode()
    inst.exitInitializationMode()
    return inst


def _restart(inst, tolerance):
    inst.reset()
    inst.setupExperiment(tolerance=tolerance, startTime=0.0)
    inst.enterInitializationMode()
    inst.exitInitializationMode()


def _per_call(fn, min_s=0.2):
    n, t = 1, 0.0
    while True:
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        t = time.perf_counter() - t0
        if t >= min_s or n >= 1 << 20:
            return t / n
        n *= 2


def bench_fmu(fmu_dir: Path, sizes: dict, repeat: int, log: Callable) -> dict:
    from .. import experiment as E
    from .. import fmu as fmu_mod
    from .. import mounts
    m = mounts.get(MOUNT, fmu_dir)
    path = fmu_dir / f"{m.fmu('quarterCar')}.fmu"
    lf = fmu_mod.open_fmu(path, "cs")
    tol, f_sine = 1e-10, 2.0
    n = sizes["fmu_steps"]
    freqs = np.geomspace(F_MIN, F_MAX, 200)
    E.transmissibility(MOUNT, freqs[:3], method="linearize", fmu_dir=fmu_dir)  # extract once
    runs = []
    for k in range(repeat):
        log(f"fmu {k + 1}/{repeat}")
        row = {}
        for h in (1e-3, 1e-2):
            tag = f"h{h:g}"
            inst = _fresh_instance(lf, tol)
            full = bare = math.inf
            st = None
            try:
                for trial in range(3):   # interleaved, best of 3 (load noise)
                    if trial:
                        _restart(inst, tol)
                    full = min(full, _fmu_loop(inst, lf, n, h, f_sine, True))
                    st = _mf_stats(inst, inst.component)
                    _restart(inst, tol)
                    bare = min(bare, _fmu_loop(inst, lf, n, h, f_sine, False))
            finally:
                with contextlib.suppress(Exception):
                    inst.terminate()
                inst.freeInstance()
            row[f"{tag}_us_per_comm_step"] = full / n * 1e6
            row[f"{tag}_us_per_comm_step_without_doStep"] = bare / n * 1e6
            do = max(full - bare, 0.0)
            row[f"{tag}_doStep_us_per_comm_step"] = do / n * 1e6
            if st is not None:
                internal = st[0] + st[1]
                row[f"{tag}_internal_steps_per_comm_step"] = internal / n
                row[f"{tag}_evals_per_internal_step"] = st[2] / max(internal, 1)
                row[f"{tag}_doStep_us_per_internal_step"] = do / max(internal, 1) * 1e6
                row[f"{tag}_rejected"] = st[1]
        row["closed_form_us_per_curve"] = _per_call(
            lambda: m.transmissibility(freqs, **m.defaults)) * 1e6
        for asm in ("monolithic", "stitched"):
            row[f"linearize_{asm}_ms_per_curve"] = _per_call(
                lambda: E.transmissibility(MOUNT, freqs, method="linearize", assembly=asm,
                                           fmu_dir=fmu_dir), 0.3) * 1e3
        row["fmu_linearize_only_ms"] = _per_call(
            lambda: fmu_mod.linearize(path), 0.3) * 1e3
        runs.append(row)
    return {"fmu": path.name, "tolerance": tol, "sine_hz": f_sine, "comm_steps": n,
            "curve_points": 200, "runs": runs}


# ------------------------------------------------------------------- 4. the sweep

def _sweep_tasks(kind: str):
    from .. import sweep as sw
    if kind == "quick":
        return sw.SweepSpec(mounts=["parallel", "series"], varied={"C": [400.0, 2000.0]},
                            freq="0.1:100:20:log").tasks(), "2 mounts x C=400,2000, 20 points"
    return sw.article_study(), "the article's study (12 curves x 200 points)"


def _spin(n: int) -> int:
    """Interpreter-bound work (what a Python stepping loop is)."""
    s = 0
    for i in range(n):
        s += i * i
    return s


def _vector_fp(n: int) -> float:
    """Vectorised floating-point work (what numpy FFTs and compiled FMU loops are)."""
    x = np.linspace(0.0, 1.0, 20000)
    for _ in range(n):
        x = np.sin(x) * 1.0001 + 0.1
    return float(x[0])


def _parallel_ceiling(scale: float = 1.0, repeat: int = 2) -> dict:
    """What two processes can gain on this machine at best: the same work twice in one
    process vs. once in each of two at a time (best of `repeat`), for interpreter-bound
    and for vectorised floating-point work.  On this 2-vCPU VM the two differ (about 1.9x
    and 1.4-1.6x): the vCPUs share floating-point resources on the host."""
    import multiprocessing
    ctx = multiprocessing.get_context("fork" if sys.platform.startswith("linux") else "spawn")
    out = {}
    for key, fn, n in (("python", _spin, int(2_000_000 * scale)),
                       ("numpy", _vector_fp, int(200 * scale))):
        serial = parallel = math.inf
        for _ in range(repeat):
            t0 = time.perf_counter()
            fn(n)
            fn(n)
            serial = min(serial, time.perf_counter() - t0)
            procs = [ctx.Process(target=fn, args=(n,)) for _ in range(2)]
            t0 = time.perf_counter()
            for p in procs:
                p.start()
            for p in procs:
                p.join()
            parallel = min(parallel, time.perf_counter() - t0)
        out[key] = serial / parallel
    return out


def bench_sweep(fmu_dir: Path, sizes: dict, repeat: int, log: Callable) -> dict:
    from .. import experiment as E  # noqa: F401 - imported before timing, like the CLI
    from .. import sweep as sw
    tasks, what = _sweep_tasks(sizes["sweep"])
    # the summary's imports (scipy.optimize) are paid once per process; warm them so the
    # first timed sweep (1 worker) does not carry them and flatter the ratio
    import scipy.optimize  # noqa: F401
    runs = []
    out = {"tasks": len(tasks), "study": what, "method": tasks[0].method,
           "assembly": tasks[0].assembly, "plots": False}
    client = cluster = None
    dask_note = None
    try:
        import logging

        import distributed
        t0 = time.perf_counter()
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                           host="127.0.0.1", scheduler_port=0,
                                           dashboard_address=None,
                                           silence_logs=logging.ERROR)
        client = distributed.Client(cluster)
        out["dask_cluster_start_s"] = time.perf_counter() - t0
        out["dask_scheduler"] = cluster.scheduler_address
    except ImportError:
        dask_note = "dask.distributed not installed: pip install 'dask[distributed]'"
    except Exception as exc:  # noqa: BLE001 - reported, the local part still runs
        dask_note = f"LocalCluster failed: {type(exc).__name__}: {exc}"
    try:
        with tempfile.TemporaryDirectory(prefix="mountfmi-bench-sweep-") as tmp:
            for k in range(repeat):
                row = {}
                for label, kw in (("1", {"jobs": 1}), ("2", {"jobs": 2}),
                                  ("dask", {"executor": client})):
                    if label == "dask" and client is None:
                        continue
                    log(f"sweep {k + 1}/{repeat}: {label} worker(s)")
                    d = Path(tmp) / f"r{k}-{label}"
                    t0 = time.perf_counter()
                    res = sw.run_sweep(tasks, out_dir=d, plots=False, progress=False,
                                       fmu_dir=fmu_dir, **kw)
                    wall = time.perf_counter() - t0
                    compute = (res.summary.get("run") or {}).get("task_compute_time_s")
                    row[f"wall_s_{label}"] = wall
                    row[f"curves_per_s_{label}"] = len(tasks) / wall
                    if compute is not None:
                        row[f"task_compute_s_{label}"] = float(compute)
                row["speedup_2_workers"] = row["wall_s_1"] / row["wall_s_2"]
                if "wall_s_dask" in row:
                    row["dask_speedup"] = row["wall_s_1"] / row["wall_s_dask"]
                # what two processes could gain at this moment (other guests, steal),
                # and what this workload allows: each task's compute with two workers
                # running against its compute alone
                ceil = _parallel_ceiling(scale=0.75)
                row["machine_ceiling_python"] = ceil["python"]
                row["machine_ceiling_numpy"] = ceil["numpy"]
                if row.get("task_compute_s_2"):
                    wl = 2.0 * row["task_compute_s_1"] / row["task_compute_s_2"]
                    row["workload_ceiling_2_workers"] = wl
                    row["pool_efficiency_2_workers"] = row["speedup_2_workers"] / wl
                runs.append(row)
    finally:
        if client is not None:
            with contextlib.suppress(Exception):
                client.close()
        if cluster is not None:
            with contextlib.suppress(Exception):
                cluster.close()
    out["runs"] = runs
    out["cpus"] = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    if dask_note:
        out["dask"] = dask_note
    return out


# ---------------------------------------------------------------- 5. the exporter

def bench_exporter(fmu_dir: Path, sizes: dict, repeat: int, log: Callable) -> dict:
    from ..export import package
    names = sizes["exporter_models"]
    runs = []
    for k in range(repeat):
        log(f"exporter {k + 1}/{repeat}: build_all ({'all' if names is None else len(names)} models)")
        with tempfile.TemporaryDirectory(prefix="mountfmi-bench-build-") as tmp:
            t0 = time.perf_counter()   # this machine's binaries only: the exporter itself
            results = package.build_all(package.DEFAULT_LIBRARY, Path(tmp) / "host", names,
                                        platforms="host")
            wall = time.perf_counter() - t0
            t0 = time.perf_counter()   # what `build` does: every platform's binary
            package.build_all(package.DEFAULT_LIBRARY, Path(tmp) / "all", names)
            wall_all = time.perf_counter() - t0
        runs.append({"build_s": wall, "build_all_platforms_s": wall_all, "fmus": len(results),
                     "sum_of_per_fmu_s": sum(r.seconds for r in results),
                     "slowest_fmu_s": max(r.seconds for r in results)})
    return {"models": "all" if names is None else names, "runs": runs,
            "jobs": os.cpu_count(), "note": None if names is None else
            "quick: a subset of the models, the < 30 s goal is not evaluated"}


# ----------------------------------------------------------------- 6. the start-up

def _startup_commands(fmu_dir: Path, tmp: Path, sweep: bool) -> dict:
    """name -> (argv of a fresh interpreter, the output folder a run needs empty or None).
    The curve is the curve section's stitched multisine, flag for flag."""
    from .. import cli
    exe = [sys.executable, "-m", "mountfmi"]
    cmds = {"python_pass": ([sys.executable, "-c", "pass"], None),
            "help": ([*exe, "--help"], None)}
    for verb in cli.VERBS:
        cmds[f"{verb}_help"] = ([*exe, verb, "--help"], None)
    run = [*exe, "run", "--mount", MOUNT, "--fmu-dir", str(fmu_dir)]
    one = math.sqrt(F_MIN * F_MAX)
    cmds["run_linearize_1_point"] = ([*run, "--method", "linearize", "--freq", f"{one:g}",
                                      "--out", str(tmp / "linearize.csv")], None)
    cmds["run_stitched_multisine"] = ([*run, "--assembly", "stitched", "--method",
                                       "multisine", "--freq",
                                       f"{F_MIN:g}:{F_MAX:g}:{POINTS}:log",
                                       "--out", str(tmp / "multisine.csv")], None)
    if sweep:
        cmds["sweep"] = ([*exe, "sweep", "--fmu-dir", str(fmu_dir), "--out"], tmp / "sweep")
    return cmds


def _startup_env() -> dict:
    """The subprocesses' environment: this mountfmi first on the path, bytecode cache on."""
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    root = str(data.package_dir().parent)
    env["PYTHONPATH"] = os.pathsep.join([root, *filter(None, [env.get("PYTHONPATH")])])
    return env


def bench_startup(fmu_dir: Path, sizes: dict, repeat: int, log: Callable) -> dict:
    import shutil
    import subprocess
    rounds = max(repeat, 3)
    env = _startup_env()
    runs = []
    with tempfile.TemporaryDirectory(prefix="mountfmi-bench-startup-") as tmp:
        cmds = _startup_commands(fmu_dir, Path(tmp), sizes["startup_sweep"])
        for k in range(rounds + 1):      # round 0 untimed: bytecode and file caches
            log(f"startup {k}/{rounds}{' (untimed)' if k == 0 else ''}: "
                f"{len(cmds)} commands")
            row = {}
            for name, (argv, fresh) in cmds.items():
                if fresh is not None:
                    shutil.rmtree(fresh, ignore_errors=True)
                    argv = [*argv, str(fresh)]
                t0 = time.perf_counter()
                r = subprocess.run(argv, cwd=tmp, env=env, capture_output=True, text=True,
                                   timeout=600)
                row[f"{name}_s"] = time.perf_counter() - t0
                if r.returncode != 0:
                    last = (r.stderr.strip().splitlines() or ["(no stderr)"])[-1]
                    raise RuntimeError(f"{name} exited {r.returncode}: {last}")
            row["verb_help_max_s"], row["verb_help_slowest"] = max(
                (v, key[:-len("_help_s")]) for key, v in row.items()
                if key.endswith("_help_s"))
            if k:
                runs.append(row)
    return {"commands": {n: " ".join(a[1:] if a[0] == sys.executable else a)
                         + (" DIR" if fresh is not None else "")
                         for n, (a, fresh) in cmds.items()},
            "rounds": rounds, "bytecode_cache": "on (PYTHONDONTWRITEBYTECODE removed)",
            "runs": runs}


# -------------------------------------------------------------------- the whole run

_RUNNERS = {"curve": bench_curve, "master": bench_master, "fmu": bench_fmu,
            "sweep": bench_sweep, "exporter": bench_exporter, "startup": bench_startup}


def _medians(runs: list) -> dict:
    keys = []
    for r in runs:
        for key in r:
            if key not in keys:
                keys.append(key)
    med = {}
    for key in keys:
        vals = [r[key] for r in runs if isinstance(r.get(key), (int, float))
                and not isinstance(r.get(key), bool)]
        if vals:
            med[key] = float(statistics.median(vals))
            if len(vals) > 1:
                med[key + ":range"] = [float(min(vals)), float(max(vals))]
    return med


def _evaluate(sections: dict, quick: bool) -> list:
    goals = []
    for sec, metric, op, target, what in GOALS:
        s = sections.get(sec) or {}
        value = (s.get("median") or {}).get(metric)
        status = "n/a"
        note = None
        if quick and (sec, metric) in QUICK_NOT_JUDGED:
            note = QUICK_NOT_JUDGED[sec, metric].format(quick=QUICK_POINTS, points=POINTS)
        elif value is not None:
            ok = {">=": value >= target, "<=": value <= target, "<": value < target}[op]
            status = "pass" if ok else "miss"
        elif "error" in s:
            note = "section failed"
        goals.append({"section": sec, "metric": metric, "goal": f"{op} {target:g}",
                      "value": value, "status": status, "what": what, "note": note})
    return goals


def run_bench(quick: bool = False, repeat: Optional[int] = None, out=None,
              sections: Optional[list] = None, fmu_dir=None,
              log: Optional[Callable] = None) -> dict:
    """Run the benchmark; returns the report (also written as JSON to `out` if given)."""
    from ..experiment import default_fmu_dir
    if repeat is None:
        repeat = 1 if quick else 3
    if int(repeat) != repeat or repeat < 1:
        raise ValueError(f"repeat must be a positive integer, got {repeat!r}")
    repeat = int(repeat)
    sections = list(sections or SECTIONS)
    for s in sections:
        if s not in SECTIONS:
            raise ValueError(f"unknown section {s!r}; expected one of {', '.join(SECTIONS)}")
    fdir = Path(fmu_dir) if fmu_dir is not None else default_fmu_dir()
    if not fdir.is_dir():
        raise ValueError(f"FMU folder {fdir} does not exist")
    fdir = fdir.resolve()
    log = log or (lambda msg: print(msg, file=sys.stderr, flush=True))
    sizes = _sizes(quick)
    import fmpy
    report = {"meta": {"created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
                       "host": socket.gethostname(), "python": sys.version.split()[0],
                       "platform": platform.platform(), "fmpy": fmpy.__version__,
                       "numpy": np.__version__,
                       "cpus": (len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
                                else os.cpu_count()),
                       "loadavg_start": _loadavg(), "quick": bool(quick), "repeat": repeat,
                       "fmu_dir": str(fdir), "statistic": "median over repeats",
                       "caveat": "wall-clock times on a shared machine: other jobs may "
                                 "be running (see the load averages and the CPU "
                                 "steal fraction of each section)"},
              "sections": {}}
    for name in sections:
        t0 = time.perf_counter()
        load0, cpu0 = _loadavg(), _cpu_times()
        try:
            sec = _RUNNERS[name](fdir, sizes, repeat, log)
            sec["median"] = _medians(sec.get("runs", []))
        except Exception as exc:  # noqa: BLE001 - one broken section must not hide the rest
            import traceback
            sec = {"error": f"{type(exc).__name__}: {exc}",
                   "traceback": traceback.format_exc(limit=8)}
            log(f"{name}: FAILED: {sec['error']}")
        sec["section_s"] = time.perf_counter() - t0
        sec["loadavg"] = [load0, _loadavg()]
        sec["cpu_steal_fraction"] = _steal(cpu0, _cpu_times())
        report["sections"][name] = sec
    report["goals"] = _evaluate(report["sections"], quick)
    report["meta"]["loadavg_end"] = _loadavg()
    if out is not None:
        _write_json(Path(out), report)
        report["meta"]["out"] = str(out)
    return report


def _write_json(path: Path, data: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix="." + path.name + ".", suffix=".tmp", dir=str(path.parent))
    try:
        with os.fdopen(fd, "w") as fh:
            json.dump(data, fh, indent=1, default=_json_default)
            fh.write("\n")
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def _json_default(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, Path):
        return str(o)
    return repr(o)


# ------------------------------------------------------------------------ the table

def _fmt(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {_fmt(x)}" for k, x in v.items()) + "}"
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return str(v)
    a = abs(v)
    if a == 0:
        return "0"
    if a >= 1e5 or a < 1e-3:
        return f"{v:.3e}"
    if a >= 100:
        return f"{v:.1f}"
    return f"{v:.4g}"


_UNITS = (("_us", "us"), ("_ms", "ms"), ("_s", "s"), ("_deg", "deg"))


def format_table(report: dict) -> str:
    """The human-readable table: every section's medians (with min-max over the runs),
    its context, then the goals with pass/miss."""
    m = report["meta"]
    lines = [f"mountfmi bench  {m['created']}  host {m['host']}  cpus {m['cpus']}  "
             f"repeat {m['repeat']}{'  QUICK' if m['quick'] else ''}  "
             f"load {m.get('loadavg_start')} -> {m.get('loadavg_end')}",
             f"medians over {m['repeat']} run(s) [min, max]; {m['caveat']}", ""]
    for name, sec in report["sections"].items():
        lines.append(f"== {name}  ({sec.get('section_s', 0):.1f} s)")
        if "error" in sec:
            lines.append(f"   FAILED: {sec['error']}")
            lines.append("")
            continue
        for key in ("fast", "naive", "naive_extrapolated", "configs", "study", "models",
                    "note", "dask", "bytecode_cache"):
            if sec.get(key):
                lines.append(f"   {key}: {_fmt(sec[key])}")
        med = sec.get("median", {})
        for key, v in med.items():
            if key.endswith(":range"):
                continue
            rng = med.get(key + ":range")
            extra = f"   [{_fmt(rng[0])}, {_fmt(rng[1])}]" if rng else ""
            lines.append(f"   {key:52s} {_fmt(v):>12s}{extra}")
        diag = sec.get("diagnostics")
        if diag:
            lines.append("   diagnostics (first run):")
            for key, v in diag.items():
                if key != "per_frequency":
                    lines.append(f"     {key:50s} {_fmt(v)}")
        for key, row in (sec.get("context") or {}).items():
            lines.append(f"   context {key}: {row.get('what', '')}")
            for k2 in ("s", "speedup_vs_naive", "compiled_loop_speedup", "comm_steps",
                       "max_magnitude_error", "max_phase_error_deg", "max_complex_error",
                       "error"):
                if k2 in row:
                    lines.append(f"     {k2:50s} {_fmt(row[k2])}")
        for key in ("dask_cluster_start_s",):
            if key in sec:
                lines.append(f"   {key:52s} {_fmt(sec[key]):>12s}")
        if sec.get("cpu_steal_fraction") is not None:
            lines.append(f"   {'cpu_steal_fraction (hypervisor, whole section)':52s} "
                         f"{_fmt(sec['cpu_steal_fraction']):>12s}")
        lines.append("")
    lines.append("== goals")
    for g in report["goals"]:
        note = f"  ({g['note']})" if g.get("note") else ""
        lines.append(f"   {g['status'].upper():5s} {g['section']:9s} {g['metric']:28s} "
                     f"{_fmt(g['value']):>12s}  goal {g['goal']:8s} {g['what']}{note}")
    if report["meta"].get("out"):
        lines.append("")
        lines.append(f"JSON: {report['meta']['out']}")
    return "\n".join(lines)


# ------------------------------------------------------------------------ command line

def _default_out() -> Path:
    base = Path("results") / f"bench-{time.strftime('%Y%m%d-%H%M%S')}.json"
    cand, i = base, 1
    while cand.exists():
        cand = base.with_name(f"{base.stem}-{i}.json")
        i += 1
    return cand


def register_cli(subparsers) -> None:
    from ..cli import VERBS
    p = subparsers.add_parser(
        "bench", help=VERBS["bench"].help,
        description="Measure, in one run: a 200-point stitched transmissibility curve "
                    "against the naive fmpy stepped sine, the co-simulation master's "
                    "overhead, the FMU's doStep cost and the exact floors, sweep "
                    "throughput (1, 2 workers, local Dask), the exporter and the "
                    "command line's start-up (each verb's --help, a run, a sweep). Prints "
                    "medians with the goals and writes JSON. Example: python -m mountfmi "
                    "bench --quick --out bench.json")
    p.add_argument("--repeat", type=int, default=None, metavar="N",
                   help="runs per measurement, medians reported (default 3, 1 with --quick)")
    p.add_argument("--quick", action="store_true",
                   help="smaller, faster variant (fewer points, steps and tasks)")
    p.add_argument("--out", default=None, metavar="FILE.json",
                   help="JSON output (default results/bench-YYYYmmdd-HHMMSS.json)")
    p.add_argument("--sections", default=None, metavar="LIST",
                   help=f"comma-separated subset of {','.join(SECTIONS)} (default: all)")
    p.add_argument("--fmu-dir", default=None, metavar="DIR",
                   help="folder with the FMUs (default fmus/)")
    p.set_defaults(func=_cmd_bench)


def _cmd_bench(args) -> int:
    from ..cli import UsageError
    if args.repeat is not None and args.repeat < 1:
        raise UsageError(f"bench: --repeat must be >= 1, got {args.repeat}")
    sections = None
    if args.sections is not None:
        sections = [s.strip() for s in args.sections.split(",") if s.strip()]
        bad = [s for s in sections if s not in SECTIONS]
        if bad or not sections:
            raise UsageError(f"bench: --sections: unknown section {bad[0] if bad else '(none)'!r}; "
                             f"expected a comma-separated subset of {','.join(SECTIONS)}")
    if args.fmu_dir is not None and not Path(args.fmu_dir).is_dir():
        raise UsageError(f"bench: --fmu-dir {args.fmu_dir} is not a folder")
    if args.out is not None:
        out = Path(args.out)
        if out.suffix.lower() != ".json":
            raise UsageError(f"bench: --out {out}: use a .json file name")
        if str(out.parent) and not out.parent.is_dir():
            raise UsageError(f"bench: --out {out}: folder {out.parent} does not exist")
        if out.is_dir():
            raise UsageError(f"bench: --out {out} is a folder")
    else:
        out = _default_out()
    try:
        report = run_bench(quick=args.quick, repeat=args.repeat, out=out, sections=sections,
                           fmu_dir=args.fmu_dir)
    except ValueError as exc:
        raise UsageError(f"bench: {exc}") from None
    print(format_table(report))
    return 1 if any("error" in s for s in report["sections"].values()) else 0


def main(argv=None) -> int:
    """`python benchmarks/run_bench.py ...` = `python -m mountfmi bench ...`."""
    from .. import cli
    return cli.main(["bench", *(sys.argv[1:] if argv is None else list(argv))])
