"""One task in one process, and the local process pool that runs many.

Executor "local" runs serially when jobs == 1, else on a ProcessPoolExecutor whose
workers are forked where that is safe (Linux, no other thread in the parent) and
spawned elsewhere (see `_mp_context`; the worker function `run_task` is a module-level
function, so both work).  Every worker extracts the FMUs into its own
$TMPDIR/mountfmi-fmus-*/, removed when the worker ends (see mountfmi.fmu), and ends
when the parent dies (`_watch_parent`).  The figures are drawn after the table, side
by side on processes forked from the parent where the local pool runs more than one job
and forking is safe, else one after the other (`_figure_pool`: the same PNGs either
way).  Results are identical to a serial run: every task is computed independently.
"""
from __future__ import annotations

import contextlib
import os
import socket
import sys
import threading
import time
from typing import Mapping, Optional, Union

import numpy as np

from .tasks import Task, _experiment

__all__ = ["run_task"]


_ROW_FIELDS = ("frequency_hz", "magnitude", "phase_deg", "closed_form_magnitude",
               "closed_form_phase_deg", "validity")


def _jsonable(o):
    if isinstance(o, dict):
        return {str(k): _jsonable(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_jsonable(v) for v in o]
    if isinstance(o, np.ndarray):
        return o.tolist() if o.size <= 64 else f"<array {o.shape}>"
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, complex):
        return [o.real, o.imag]
    if o is None or isinstance(o, (bool, int, float, str)):
        return o
    return repr(o)


def run_task(task: Union[Task, Mapping], fmu_dir: Optional[str] = None) -> dict:
    """Run one task in this process: the journal entry (without the key checks)."""
    t = task if isinstance(task, Task) else Task.from_dict(task, fmu_dir)
    exp = _experiment()
    t0 = time.perf_counter()
    res = exp.transmissibility(t.mount, np.array(t.frequency_hz), params=t.param_dict,
                               method=t.method, assembly=t.assembly, fmu_dir=fmu_dir,
                               **dict(t.options))
    seconds = time.perf_counter() - t0
    f = np.asarray(res.frequency_hz, float)
    mag = np.asarray(res.magnitude, float)
    ph = np.asarray(res.phase_deg, float)
    cfm = getattr(res, "closed_form_magnitude", None)
    cfp = getattr(res, "closed_form_phase_deg", None)
    if cfm is None or cfp is None:   # not linear: no closed form (NaN here, empty cells)
        cfm = cfp = np.full(f.shape, np.nan)
    val = getattr(res, "validity", None)
    val = np.full(f.shape, np.nan) if val is None else np.asarray(val, float)
    rows = np.column_stack([f, mag, ph, np.asarray(cfm, float),
                            np.asarray(cfp, float), val]).tolist()
    codes = list(getattr(res, "warning", None) or [""] * f.size)
    return {"key": t.key, "task": t.to_dict(), "fields": list(_ROW_FIELDS),
            "rows": rows, "warning": codes, "seconds": seconds,
            "worker": f"{socket.gethostname()}:{os.getpid()}",
            "info": _jsonable(getattr(res, "info", None) or {})}


def _watch_parent(parent_pid: int, period: float = 0.5) -> None:
    while True:
        time.sleep(period)
        if os.getppid() != parent_pid:  # parent gone (killed, os._exit): do not linger
            fmu_mod = sys.modules.get(__name__.partition(".")[0] + ".fmu")
            if fmu_mod is not None:  # os._exit skips the cleanup of the extraction folder
                fmu_mod.remove_extractions()
            os._exit(1)


def _mp_context():
    """The process pool's start method: "fork" where it is safe -- Linux, and no other
    thread in this process (no lock can be held across the fork) -- so workers start in
    milliseconds with the parent's imports; else "spawn" (a fresh interpreter importing
    numpy, fmpy and mountfmi: about a second a worker, which on a 12-curve study is a
    third of the gain of a second worker).  MOUNTFMI_MP_START=spawn|fork overrides."""
    import multiprocessing
    method = os.environ.get("MOUNTFMI_MP_START")
    if method not in ("spawn", "fork"):
        method = ("fork" if sys.platform.startswith("linux") and threading.active_count() == 1
                  else "spawn")
    return multiprocessing.get_context(method)


@contextlib.contextmanager
def _figure_pool(plan, figures: int):
    """Processes to draw `figures` figures on side by side: forked from this one, which
    holds the curves and has matplotlib imported (report.import_ahead), so each starts in
    milliseconds; None (draw here) with one job or figure, or where there is no fork."""
    n = min(plan.jobs, figures) if plan.executor == "local" else 1
    ctx = _mp_context() if n > 1 else None
    if ctx is None or ctx.get_start_method() != "fork":
        yield None
        return
    from concurrent.futures import ProcessPoolExecutor
    with ProcessPoolExecutor(max_workers=n, mp_context=ctx, initializer=_pool_init,
                             initargs=(os.getpid(),)) as pool:
        yield pool


def _pool_init(parent_pid: int) -> None:
    """Process-pool worker start: a watchdog that ends the worker when the parent dies
    (a killed parent leaves the pool's queues open, so workers would wait forever), then
    warm the imports while the first tasks are queued."""
    threading.Thread(target=_watch_parent, args=(parent_pid,), daemon=True,
                     name="mountfmi-parent-watch").start()
    try:
        _experiment()
    except Exception:
        pass
