"""Running a prepared sweep (`execute`, `run_sweep`): tasks to the executor, each result
journaled as it arrives, then the table (in task order: deterministic, independent of
completion order, executor and resume, written atomically), the summary and the
figures (see `mountfmi.report`).

A folder that cannot be written (full disk, read-only, not a folder) stops the sweep
with one line and exit 2 (SweepOutputError); every file is written atomically, so none
is left half-written, and what was journaled before is kept for --resume.

Test hooks: with the environment variable MOUNTFMI_SWEEP_STOP_AFTER=k the parent exits
abruptly (os._exit(75), no cleanup, no table) right after journaling its k-th task of
this run: the tests use it to interrupt a sweep at a known point and then resume it.
With MOUNTFMI_SWEEP_HOLD=PHASE:PATH the parent, on reaching PHASE ("locked": holding the
folder's lock, before anything is written; "entryK": after journaling its K-th task of
this run; "table", "figures", "summary": before writing those), creates PATH.held and
waits (at most two minutes) until PATH exists: the tests start a second sweep on the folder
at that point, or fill the disk.
"""
from __future__ import annotations

import contextlib
import json
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Optional, Sequence

from .. import report
from . import cluster, worker
from .errors import (SweepBusyError, SweepClusterError, SweepError, SweepInputError,
                     SweepOutputError)
from .journal import (JOURNAL, MANIFEST, _MANIFEST_VERSION, _check_folder, _journal_path,
                      _journaled, _load_journal, _locked_folder, _write_journal)
from .plan import _Plan, prepare
from .tasks import Task, _experiment, task_fmi

__all__ = ["SweepResult", "execute", "run_sweep", "STOP_AFTER_ENV", "STOP_EXIT_CODE"]

#: Test hooks, see the module docstring.
#: Test hook, see the module docstring.
STOP_AFTER_ENV = "MOUNTFMI_SWEEP_STOP_AFTER"
STOP_EXIT_CODE = 75
HOLD_ENV = "MOUNTFMI_SWEEP_HOLD"


@dataclass
class SweepResult:
    """What `run_sweep` produced. `figures` maps names to `report.Figure` (with the line
    data as plotted); `summary` is the content of summary.json."""

    out_dir: Path
    tasks: list
    table_path: Path
    rows: list
    summary: dict
    figures: dict
    n_run: int
    n_resumed: int
    wall_time_s: float
    jobs: int
    executor: str

    @property
    def summary_line(self) -> str:
        t = self.tasks[0] if self.tasks else None
        return (f"sweep: {len(self.tasks)} curves ({self.n_run} run, {self.n_resumed} "
                f"resumed), {len(self.rows)} rows, method={t.method if t else '-'}, "
                f"assembly={t.assembly if t else '-'}, "
                f"{'jobs' if self.executor == 'local' else 'dask workers'}={self.jobs}, "
                f"{self.wall_time_s:.1f} s -> {self.out_dir}")


def _iter_results(plan: _Plan, todo: Sequence[Task], meanwhile=None):
    """Yield (task, entry or exception) as tasks complete.  `meanwhile()`, when given,
    runs once the tasks are with the workers (a pool or a cluster), before the first
    result: what this process can do while it would only wait."""
    if not todo:
        return
    if plan.executor == "dask":
        yield from cluster._iter_dask(plan, todo, meanwhile)
        return
    fdir = str(plan.fmu_dir.resolve())
    if plan.jobs == 1 or len(todo) == 1:
        for t in todo:
            try:
                yield t, worker.run_task(t, fdir)
            except Exception as exc:  # noqa: BLE001 - reported per task
                yield t, exc
        return
    from concurrent.futures import ProcessPoolExecutor, as_completed
    ctx = worker._mp_context()
    if ctx.get_start_method() == "fork":
        _experiment()   # imported once here, inherited by every worker
    with ProcessPoolExecutor(max_workers=min(plan.jobs, len(todo)), mp_context=ctx,
                             initializer=worker._pool_init, initargs=(os.getpid(),)) as pool:
        futs = {pool.submit(worker.run_task, t.to_dict(), fdir): t for t in todo}
        try:
            if meanwhile is not None:
                meanwhile()
            for fut in as_completed(futs):
                exc = fut.exception()
                yield futs[fut], (exc if exc is not None else fut.result())
        except BaseException:
            for fut in futs:
                fut.cancel()
            raise


def _rows_of(task: Task, entry: Mapping) -> list[dict]:
    p = task.param_dict
    base = {"mount": task.mount}
    for c in report.param_columns():   # every parameter of the catalogue: one table
        base[c] = p.get(c)
    for c, v in p.items():              # a mount of another catalogue (--fmu-dir)
        base.setdefault(c, v)
    out = []
    codes = entry.get("warning") or [""] * len(entry["rows"])
    for vals, code in zip(entry["rows"], codes):
        r = dict(base)
        r.update(zip(entry["fields"], (float(v) for v in vals)))
        for c in ("closed_form_magnitude", "closed_form_phase_deg", "validity"):
            if r.get(c) is not None and r[c] != r[c]:   # NaN: none, empty cell
                r[c] = None
        r["method"] = task.method
        r["assembly"] = task.assembly
        r["warning"] = str(code)
        out.append(r)
    return out


def _curve_messages(plan: _Plan, done: Mapping) -> list:
    """(task, warnings, notes) of every curve, from the journal entries' info."""
    out = []
    for t in plan.tasks:
        info = done[t.key].get("info") or {}
        out.append((t, [str(w) for w in info.get("warnings", [])],
                    [str(n) for n in info.get("notes", [])]))
    return out


def _stop_after() -> Optional[int]:
    v = os.environ.get(STOP_AFTER_ENV)
    if not v:
        return None
    try:
        return int(v)
    except ValueError:
        return None


class _Unwritable(Exception):
    """Internal: an OSError while writing `what` into the sweep folder."""

    def __init__(self, what: str, exc: OSError):
        super().__init__(what)
        self.what, self.exc = what, exc


@contextlib.contextmanager
def _writing(what: str):
    try:
        yield
    except OSError as exc:
        raise _Unwritable(what, exc) from None


def _hold(phase: str) -> None:
    """Test hook (see the module docstring): pause at `phase` until told to go on."""
    want, _, path = os.environ.get(HOLD_ENV, "").partition(":")
    if want != phase or not path:
        return
    Path(path + ".held").write_text(f"{os.getpid()}\n")
    t_end = time.monotonic() + 120
    while not os.path.exists(path) and time.monotonic() < t_end:
        time.sleep(0.005)


def execute(plan: _Plan) -> SweepResult:
    """Run a prepared sweep (see `prepare`): journal, table, summary, figures.

    The sweep folder is locked for the whole run, and prepare's checks of it are made again
    once the lock is held: SweepBusyError when another process runs a sweep there (or
    started one since `prepare`).  SweepOutputError (one line) when the folder cannot be
    written -- full disk, read-only, a path through a file --; the curves journaled until
    then are kept for --resume, and no file is left half-written."""
    t0 = time.perf_counter()
    try:
        with _locked_folder(plan):
            try:
                _, plan.fresh, _ = _check_folder(plan.out_dir, plan.resume, plan.tasks,
                                                 plan.fmu_sha256, plan.code_sha256,
                                                 probe=False)
            except (ValueError, OSError) as exc:
                raise SweepBusyError(f"{exc.strerror or exc}" if isinstance(exc, OSError)
                                     else f"{exc} (changed since the sweep was prepared)"
                                     ) from None
            for w in plan.warnings:
                print(w, file=sys.stderr)
            _hold("locked")
            try:
                return _execute_locked(plan, t0)
            except _Unwritable as exc:
                done = len(_journaled(plan))
                kept = (f"; {done} of {len(plan.tasks)} curves are journaled there, free "
                        "some space (or fix the folder) and rerun with --resume"
                        if done else "")
                raise SweepOutputError(f"cannot write {exc.what}: "
                                       f"{exc.exc.strerror or exc.exc}{kept}") from None
            except SweepClusterError as exc:
                done = len(_journaled(plan))
                raise SweepClusterError(f"{exc}; {done} of {len(plan.tasks)} curves are "
                                        f"journaled in {plan.out_dir}, rerun with --resume "
                                        "once the cluster is back") from None
    finally:
        if plan.own_client and plan.client is not None:
            plan.client.close()


def _execute_locked(plan: _Plan, t0: float) -> SweepResult:
    out = plan.out_dir
    # temporary files of a run killed mid-write (the lock says nobody else writes here)
    with _writing(f"the output folder {out}"):
        for p in out.glob(".*.tmp"):
            p.unlink(missing_ok=True)
    if plan.fresh:
        with _writing(out / JOURNAL):
            (out / JOURNAL).mkdir(parents=True, exist_ok=True)
        manifest = {"version": _MANIFEST_VERSION,
                    "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
                    "tasks": [t.to_dict() for t in plan.tasks],
                    "keys": [t.key for t in plan.tasks],
                    "fmu_sha256": plan.fmu_sha256, "code_sha256": plan.code_sha256}
        if any(task_fmi(t) != 2 for t in plan.tasks):
            manifest["fmi"] = task_fmi(plan.tasks[0])
        with _writing(out / MANIFEST):
            report.atomic_write_bytes(out / MANIFEST,
                                      (json.dumps(manifest, indent=1) + "\n").encode())
    else:
        with _writing(out / JOURNAL):
            (out / JOURNAL).mkdir(exist_ok=True)
    with _writing(out / JOURNAL):
        done = _load_journal(out, plan.tasks)
    n_resumed = len(done)
    todo = [t for t in plan.tasks if t.key not in done]
    stop = _stop_after()
    failures = []
    from tqdm import tqdm

    class _Bar(tqdm):
        monitor_interval = 0   # no monitor thread: the pool may fork (worker._mp_context)

    disable = None if plan.progress is None else (not plan.progress)
    bar = _Bar(total=len(plan.tasks), initial=n_resumed, unit="curve", file=sys.stderr,
               desc=f"sweep {plan.tasks[0].method}", disable=disable, leave=False)
    n_new = 0
    # the summary's and the figures' imports while the workers compute, not after them
    results = _iter_results(plan, todo, lambda: report.import_ahead(plan.plots))
    try:
        for t, res in results:
            if isinstance(res, BaseException):
                failures.append((t, res))
                bar.update(1)
                continue
            with _writing(_journal_path(out, t.key)):
                _write_journal(out, res)
            done[t.key] = res
            n_new += 1
            bar.update(1)
            _hold(f"entry{n_new}")
            if stop is not None and n_new >= stop:
                bar.close()
                sys.stderr.flush()
                os._exit(STOP_EXIT_CODE)
    finally:
        results.close()     # an error above: cancel the tasks still queued, now
        bar.close()
    if failures:
        t, exc = failures[0]
        from ..fmu import FMICallError, FMUError
        inputs = all(isinstance(e, (ValueError, FMUError)) and not isinstance(e, FMICallError)
                     for _, e in failures)
        raise (SweepInputError if inputs else SweepError)(
                         f"{len(failures)} of {len(plan.tasks)} tasks failed "
                         f"({len(done)} journaled in {out}; fix and rerun with --resume); "
                         f"first: {t.key}: {type(exc).__name__}: "
                         f"{str(exc).splitlines()[0] if str(exc) else ''}")

    rows = []
    for t in plan.tasks:
        rows.extend(_rows_of(t, done[t.key]))
    _hold("table")
    table = out / ("transmissibility.csv" if plan.fmt == "csv" else "transmissibility.parquet")
    with _writing(table):
        report.write_table(rows, table, plan.fmt)
    curves = report.curves_from_rows(rows)
    messages = _curve_messages(plan, done)
    summary = report.summarize(curves, plan.fmu_dir,
                               messages=[(t.mount, t.param_dict, t.method, t.assembly, w, n)
                                         for t, w, n in messages])
    for note in dict.fromkeys(n for _, _, ns in messages for n in ns):   # once each
        print(f"note: {note}", file=sys.stderr)
    for t, w, _ in messages:   # one line a curve with warnings, on the terminal
        if w:
            print(f"warning: {t.mount} {report.param_text(t.param_dict)}: " + "; ".join(w),
                  file=sys.stderr)
    if plan.plots:
        _hold("figures")
    with _writing(f"the figures in {out}"):
        shown = report.figure_plan(curves, out) if plan.plots else {}
        with worker._figure_pool(plan, len(shown)) as pool:
            figures = report.draw_figures(shown, pool)
    wall = time.perf_counter() - t0
    res = SweepResult(out, list(plan.tasks), table, rows, summary, figures, n_new, n_resumed,
                      wall, plan.jobs, plan.executor)
    compute = sum(float(done[t.key].get("seconds", 0.0)) for t in plan.tasks)
    extra = {"method": plan.tasks[0].method, "assembly": plan.tasks[0].assembly,
             "fmi": task_fmi(plan.tasks[0]),
             "curves": len(plan.tasks), "rows": len(rows), "table": table.name,
             "executor": plan.executor, "jobs": res.jobs, "run_now": n_new,
             "resumed": n_resumed, "wall_time_s": round(wall, 3),
             "task_compute_time_s": round(compute, 3),
             "figures": sorted(f"{n}.png" for n in figures)}
    _hold("summary")
    with _writing(f"the summary (summary.json, summary.md) in {out}"):
        report.write_summary(summary, out, extra)
    res.summary = dict(summary, run=extra)
    return res


def run_sweep(spec_or_tasks, out_dir=None, jobs: Optional[int] = None, executor="local",
              resume: bool = False, fmt: str = "csv", plots: bool = True, fmu_dir=None,
              scheduler: Optional[str] = None, progress: Optional[bool] = None) -> SweepResult:
    """Run a sweep into `out_dir` (default: a new results/sweep-YYYYmmdd-HHMMSS).

    spec_or_tasks: a SweepSpec or a list of Task (e.g. `article_study()`).
    jobs: worker processes for executor="local" (default: all cores; 1 = in-process).
    executor: "local", "dask" (with scheduler="tcp://HOST:PORT") or a distributed.Client.
    resume: continue the sweep journaled in out_dir (same task definition required).
    fmt: "csv" or "parquet". plots: write the PNG figures. fmu_dir: where the FMUs are.
    progress: tqdm bar on stderr (None: only on a terminal).
    Raises ValueError for bad input before anything is written, SweepError when tasks fail.
    """
    return execute(prepare(spec_or_tasks, out_dir, jobs, executor, resume, fmt, plots,
                           fmu_dir, scheduler, progress))
