"""Parameter studies through the FMUs: grids, executors (process pool, Dask), resume.

A sweep is a list of `Task`s (one mount at one full parameter set, one frequency grid,
one method and assembly). Each task has a stable `key` (readable prefix + hash of its
definition), runs `mountfmi.experiment.transmissibility` once and yields one curve.

    tasks = article_study()                        # Tables 1 and 2 of the article
    tasks = SweepSpec(mounts=["typeII"], varied={"Kd": [1e3, 1e4]}).tasks()
    res = run_sweep(tasks, out_dir="results/x", jobs=2)      # -> SweepResult

Output folder (a new one, or the interrupted one with resume=True):

    sweep.json               the task list and the SHA-256 of the FMUs and of the package
                             sources; --resume refuses other tasks or other FMUs (a
                             journal must not mix two FMU versions) and warns on other code
    journal/<key>.json       one file per completed task (rows + timing) with the SHA-256
                             of its content, written with a temporary file, fsync and
                             os.replace, then the folder fsynced: a task is either fully
                             journaled or not at all; --resume recomputes an entry whose
                             checksum does not match (edited or damaged), said in one line
    .sweep.lock              locked (flock) by the process running the sweep, for as long as
                             it runs: a second run or --resume on the same folder stops with
                             one line and exit 2, whatever the timing; the lock dies with its
                             process, so a killed sweep's folder can be resumed at once
    transmissibility.csv     assembled from the journal in task order (deterministic,
                             independent of completion order, executor and resume), written
                             atomically; .parquet with fmt="parquet"
    summary.json, summary.md, *.png                       see `mountfmi.report`

Journal choice: one file per task rather than an append-only log, because a file that
appears by os.replace is complete by construction (no torn last line to detect), and a
task's entry can be checked against its own definition on resume. Only the parent
process writes the journal, so the workers (local processes or Dask workers on other
machines) need no access to the output folder.  A folder that cannot be written (full
disk, read-only, not a folder) stops the sweep with one line and exit 2 (SweepOutputError);
every file is written atomically, so none is left half-written, and what was journaled
before is kept for --resume.

Test hook: with the environment variable MOUNTFMI_SWEEP_STOP_AFTER=k the parent exits
abruptly (os._exit(75), no cleanup, no table) right after journaling its k-th task of
this run: the tests use it to interrupt a sweep at a known point and then resume it.
With MOUNTFMI_SWEEP_HOLD=PHASE:PATH the parent, on reaching PHASE ("locked": holding the
folder's lock, before anything is written; "entryK": after journaling its K-th task of
this run; "table", "figures", "summary": before writing those), creates PATH.held and
waits (at most two minutes) until PATH exists: the tests start a second sweep on the folder
at that point, or fill the disk.

Executors: "local" runs serially when jobs == 1, else on a ProcessPoolExecutor whose
workers are forked where that is safe (Linux, no other thread in the parent) and
spawned elsewhere (see _mp_context; the worker function is a module-level function of
this module, so both work). "dask" submits the same tasks to a
distributed scheduler; the FMUs are sent once to every worker (`Client.scatter`,
broadcast) as bytes and written there, once per machine, into
$TMPDIR/mountfmi-dask-fmus-<sha256 prefix>/ (kept for later sweeps with the same FMUs; a
worker reuses that folder only if it is ours alone and every FMU in it has the SHA-256
of the FMU sent -- see `cache.publish_tree` --, else it replaces it, or, when the folder
is somebody else's, uses a private copy removed when the worker ends).
The figures are drawn after the table, side by side on processes forked from the parent
where the local pool runs more than one job and forking is safe, else one after the other
(`_figure_pool`: the same PNGs either way).
Every worker -- pool or Dask -- extracts the FMUs into its own
$TMPDIR/mountfmi-fmus-*/, removed when the worker ends (see mountfmi.fmu).
Workers import mountfmi by name; where they cannot, the package (pure Python) is sent
as a zip with `Client.upload_file`. Results are identical to a serial run: every task
is computed independently and the table is assembled in task order.

Default jobs: all cores. For method="linearize" (about 10 ms of FMU work a curve) the
process pool's start-up (seconds where workers are spawned) costs more than it saves; pass
jobs=1 there.
"""
from __future__ import annotations

import argparse
import contextlib
import hashlib
import itertools
import json
import os
import socket
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Mapping, Optional, Sequence, Union

import numpy as np

from . import closedform as cf
from . import data
from . import mounts as _catalogue
from . import parameters
from . import report

__all__ = ["DEFAULT_METHOD", "DEFAULT_ASSEMBLY", "DEFAULT_FREQ", "Task", "SweepSpec",
           "SweepResult", "SweepError", "SweepBusyError", "SweepOutputError", "SweepClusterError", "SweepInputError", "article_study", "run_sweep", "prepare", "execute",
           "run_task", "required_fmus", "default_fmu_dir", "code_sha256",
           "parse_values", "parse_assignment", "register_cli", "STOP_AFTER_ENV"]

#: Method and assembly of `python -m mountfmi sweep` and of `article_study()`.
#: Measured on the 2-core machine (shared, load average 5-9) for the default study, 12
#: curves x 200 points: multisine 42 s (jobs=1) / 47 s (jobs=2) wall, 17 s / 20 s CPU;
#: linearize 4 s / 25 s wall (the pool start-up dominates), 5 s / 9 s CPU. Multisine
#: is a time-domain run of the FMUs (max |T| error ~2.5e-5); linearize uses their
#: directional derivatives (exact to ~1e-14), fastest for large grids.
DEFAULT_METHOD = "multisine"
DEFAULT_ASSEMBLY = "monolithic"
#: 200 log-spaced points from 0.1 to 100 Hz, the range of the article's figures.
DEFAULT_FREQ = "0.1:100:200:log"
#: Test hook, see the module docstring.
STOP_AFTER_ENV = "MOUNTFMI_SWEEP_STOP_AFTER"
STOP_EXIT_CODE = 75
HOLD_ENV = "MOUNTFMI_SWEEP_HOLD"
#: Seconds a Dask sweep waits while its scheduler has no worker before it gives up
#: (SweepClusterError); default 60.
NO_WORKER_TIMEOUT_ENV = "MOUNTFMI_DASK_NO_WORKER_TIMEOUT"

MANIFEST = "sweep.json"
JOURNAL = "journal"
#: The lock file of a sweep folder (see the module docstring).
LOCK_FILE = ".sweep.lock"
#: The key of a journal entry's checksum: SHA-256 of the rest of the entry (`_entry_sha256`).
CHECKSUM = "sha256"
_MANIFEST_VERSION = 1
_ROW_FIELDS = ("frequency_hz", "magnitude", "phase_deg", "closed_form_magnitude",
               "closed_form_phase_deg", "validity")


class SweepError(Exception):
    """A sweep that ran but could not finish (failed tasks, a broken worker pool)."""


class SweepBusyError(SweepError):
    """The sweep folder is in use: another process holds its lock (CLI: exit 2)."""


class SweepOutputError(SweepError):
    """The output folder cannot be written: full disk, read-only, not a folder (CLI: one
    line, exit 2).  Nothing is left half-written; journaled curves are kept."""


class SweepInputError(SweepError):
    """Every failed task failed on its input: a parameter, an FMU, a method that cannot
    work for that mount (experiment.Unsuitable) -- CLI: one line, exit 2, like the same
    experiment under `run`.  Journaled curves are kept."""


class SweepClusterError(SweepError):
    """The Dask cluster went away mid-sweep: the scheduler connection was lost, or no
    worker was left for NO_WORKER_TIMEOUT_ENV seconds (CLI: one line, exit 2: the
    environment, not the computation).  Journaled curves are kept for --resume."""


# ------------------------------------------------------------------------- experiment

def _experiment():
    from . import experiment
    return experiment


def default_fmu_dir() -> Path:
    """Where the experiments look for FMUs by default (experiment.default_fmu_dir)."""
    fn = getattr(_experiment(), "default_fmu_dir", None)
    if callable(fn):
        return Path(fn())
    return data.default_fmu_dir()


def task_fmi(task) -> int:
    """FMI version of a task's FMUs: its option "fmi" (absent: 2)."""
    return int(dict(task.options).get("fmi", 2))


def _check_fmi(fmi) -> int:
    if isinstance(fmi, str) and fmi.strip() in ("2", "3"):
        return int(fmi.strip())
    if isinstance(fmi, int) and not isinstance(fmi, bool) and fmi in (2, 3):
        return fmi
    raise ValueError(f"--fmi {fmi!r}: expected 2 or 3 (the FMI version of the FMUs)")


def required_fmus(mount: str, assembly: str, fmi: int = 2, fmu_dir=None) -> list[str]:
    """File names of the FMUs one experiment of `mount` in `assembly` opens, from the
    catalogue of `fmu_dir` (mountfmi.mounts): the quarter car for "monolithic"; force
    element + body (+ the base-motion sources of the catalogue for "stitched": the
    method picks one by its signal) otherwise.
    fmi=3: the same names under fmi3/ (relative to the FMU folder)."""
    if _check_fmi(fmi) == 3:
        return ["fmi3/" + n for n in required_fmus(mount, assembly, 2, fmu_dir)]
    m = _catalogue.get(mount, fmu_dir)
    if assembly == "monolithic":
        return [m.fmu("quarterCar") + ".fmu"]
    names = [m.fmu("forceElement") + ".fmu", m.fmu("body") + ".fmu"]
    if assembly == "stitched":   # the base-motion source of every method's signal
        for ident in dict.fromkeys([m.fmu("baseExcitation"), *m.catalogue.sources.values()]):
            names.append(ident + ".fmu")
    return names


def _choices(name: str, fallback: Sequence[str]) -> tuple:
    exp = _experiment()
    v = getattr(exp, name, None)
    if v is None:
        return tuple(fallback)
    if name == "METHODS":   # those that need the user's record: a task carries none
        return tuple(x for x in v if x not in _choices("RECORD_METHODS", ()))
    return tuple(v)


# ------------------------------------------------------------------------------ tasks

def _canon(x: float) -> float:
    return float(x)


@dataclass(frozen=True)
class Task:
    """One curve to compute. `params` holds every parameter of the mount (defaults
    filled in) in the catalogue's order (mountfmi.mounts: the body's, then the mount's);
    `options` extra keyword arguments of `experiment.transmissibility` (sorted (name,
    value) pairs of JSON scalars)."""

    mount: str
    params: tuple
    frequency_hz: tuple
    method: str = DEFAULT_METHOD
    assembly: str = DEFAULT_ASSEMBLY
    options: tuple = ()

    @classmethod
    def make(cls, mount, params: Mapping, frequency_hz, method=DEFAULT_METHOD,
             assembly=DEFAULT_ASSEMBLY, options: Optional[Mapping] = None,
             fmu_dir=None) -> "Task":
        p = parameters.check(mount, dict(params), arrays=True, fmu_dir=fmu_dir)
        if any(np.ndim(v) for v in p.values()):
            raise ValueError("task parameters must be scalars")
        freq = tuple(_canon(f) for f in np.asarray(frequency_hz, float).ravel())
        if len(freq) < 3:
            raise ValueError("a sweep needs at least 3 frequencies per curve")
        if not all(np.isfinite(freq)) or min(freq) <= 0 or any(
                b <= a for a, b in zip(freq, freq[1:])):
            raise ValueError("frequencies must be positive, finite and strictly increasing")
        opts = tuple(sorted((str(k), v) for k, v in (options or {}).items()))
        return cls(mount, tuple((n, _canon(v)) for n, v in p.items()), freq,
                   str(method), str(assembly), opts)

    @property
    def param_dict(self) -> dict:
        return dict(self.params)

    def to_dict(self) -> dict:
        return {"mount": self.mount, "params": dict(self.params),
                "frequency_hz": list(self.frequency_hz), "method": self.method,
                "assembly": self.assembly, "options": dict(self.options)}

    @classmethod
    def from_dict(cls, d: Mapping, fmu_dir=None) -> "Task":
        return cls.make(d["mount"], d["params"], d["frequency_hz"], d["method"],
                        d["assembly"], d.get("options") or {}, fmu_dir)

    @property
    def key(self) -> str:
        """Stable id: readable prefix + first 12 hex digits of the definition's SHA-256."""
        canon = json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"))
        digest = hashlib.sha256(canon.encode()).hexdigest()[:12]
        readable = "_".join(f"{n}{v:g}".replace("+", "") for n, v in self.params)
        return f"{self.mount}_{readable}_{digest}"


def parse_values(text: str) -> list[float]:
    """Values of one --vary: "v1,v2,..." or "lin:START:STOP:N" or "log:START:STOP:N"."""
    t = text.strip()
    if t.startswith(("lin:", "log:")):
        parts = t.split(":")
        if len(parts) != 4:
            raise ValueError(f"malformed range {text!r}: expected lin:START:STOP:N or "
                             "log:START:STOP:N")
        kind = parts[0]
        try:
            a, b = float(parts[1]), float(parts[2])
            n = int(parts[3])
        except ValueError:
            raise ValueError(f"malformed range {text!r}: START and STOP must be numbers, "
                             "N an integer") from None
        if n < 1:
            raise ValueError(f"malformed range {text!r}: N must be >= 1")
        if not (np.isfinite(a) and np.isfinite(b)):
            raise ValueError(f"malformed range {text!r}: START and STOP must be finite")
        if kind == "log":
            if a <= 0 or b <= 0:
                raise ValueError(f"malformed range {text!r}: a log range needs START, STOP > 0")
            vals = np.geomspace(a, b, n) if n > 1 else np.array([a])
        else:
            vals = np.linspace(a, b, n) if n > 1 else np.array([a])
        return [float(v) for v in vals]
    if not t:
        raise ValueError("empty value list")
    out = []
    for item in t.split(","):
        try:
            out.append(float(item))
        except ValueError:
            raise ValueError(f"malformed value {item!r} in {text!r}: expected numbers "
                             "separated by commas, or lin:/log:START:STOP:N") from None
    return out


def parse_assignment(text: str) -> tuple:
    """ "NAME=VALUE" -> (NAME, VALUE) with VALUE a string."""
    if "=" not in text:
        raise ValueError(f"expected NAME=VALUE, got {text!r}")
    name, value = text.split("=", 1)
    name = name.strip()
    if not name:
        raise ValueError(f"expected NAME=VALUE, got {text!r}")
    return name, value.strip()


def _parse_freq(freq) -> np.ndarray:
    if isinstance(freq, str):
        return np.asarray(_experiment().parse_freq(freq), float)
    return np.asarray(freq, float)


@dataclass
class SweepSpec:
    """A parameter study: `mounts` x (cartesian product of `varied`), at `fixed`.

    `mounts` are names of the catalogue (mountfmi.mounts; default: the four of the
    article's study). `varied` is an ordered mapping name -> values; the first name
    varies slowest. Every fixed or varied name must be a parameter of every mount. With
    neither `fixed` nor `varied` given, each mount of the article gets the article's own
    sweep (Tables 1 and 2), any other mount one curve at its FMUs' defaults.
    `freq` is a frequency spec ("0.1:100:200:log", see experiment.parse_freq) or an
    array of frequencies in Hz. `fmu_dir`: whose catalogue checks the names (default
    fmus/).
    """

    mounts: Sequence[str] = tuple(cf.ARTICLE_SWEEPS)
    fixed: Mapping[str, float] = field(default_factory=dict)
    varied: Mapping[str, Sequence[float]] = field(default_factory=dict)
    freq: Any = DEFAULT_FREQ
    method: str = DEFAULT_METHOD
    assembly: str = DEFAULT_ASSEMBLY
    options: Mapping[str, Any] = field(default_factory=dict)
    fmu_dir: Any = None

    def tasks(self) -> list[Task]:
        mounts = list(self.mounts)
        if not mounts:
            raise ValueError("no mount chosen")
        for m in mounts:
            _catalogue.get(m, self.fmu_dir)   # ValueError listing the known mounts
        if len(set(mounts)) != len(mounts):
            raise ValueError("a mount is listed twice")
        both = set(self.fixed) & set(self.varied)
        if both:
            raise ValueError(f"parameter {sorted(both)[0]!r} is both fixed and varied")
        given = {**self.fixed, **{n: list(v) for n, v in self.varied.items()}}
        for m in mounts:
            parameters.check(m, given, defaults=False, arrays=True, fmu_dir=self.fmu_dir)
        for name, vals in self.varied.items():
            if len(list(vals)) == 0:
                raise ValueError(f"no values for {name!r}")
        freq = _parse_freq(self.freq)
        out = []
        for m in mounts:
            if not self.fixed and not self.varied:
                article = cf.ARTICLE_SWEEPS.get(m, {})   # not the article's: its defaults
                grids = [dict(zip(article, combo)) for combo in
                         itertools.product(*article.values())]
            else:
                names = list(self.varied)
                grids = [dict(zip(names, combo)) for combo in
                         itertools.product(*[list(self.varied[n]) for n in names])]
            for g in grids:
                params = {**{k: float(v) for k, v in self.fixed.items()},
                          **{k: float(v) for k, v in g.items()}}
                out.append(Task.make(m, params, freq, self.method, self.assembly,
                                     self.options, self.fmu_dir))
        return out


def article_study(freq=DEFAULT_FREQ, method: str = DEFAULT_METHOD,
                  assembly: str = DEFAULT_ASSEMBLY, **options) -> list[Task]:
    """The article's 12 curves: parallel and series at C = 400, 1000, 2000 (Table 1),
    type I at Cd = 200, 1000, 2000 and type II at Kd = 1600, 8000, 16000 (Table 2;
    M = 250, K = 16000, C = 1000)."""
    return SweepSpec(tuple(cf.ARTICLE_SWEEPS), freq=freq, method=method, assembly=assembly,
                     options=options).tasks()


# ----------------------------------------------------------------------------- worker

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
            fmu_mod = sys.modules.get(__package__ + ".fmu")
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
def _figure_pool(plan: _Plan, figures: int):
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


# ------------------------------------------------------------------------ dask shipping

_fmu_dirs: dict = {}
_fmu_lock = threading.Lock()


def _bundle_digest(blobs: Mapping[str, bytes]) -> str:
    h = hashlib.sha256()
    for n in sorted(blobs):
        h.update(n.encode() + b"\0" + hashlib.sha256(blobs[n]).digest())
    return h.hexdigest()


def _fmu_bundle(fmu_dir: Path, names: Iterable[str]) -> tuple:
    blobs = {n: (fmu_dir / n).read_bytes() for n in sorted(set(names))}
    return _bundle_digest(blobs), blobs


def _materialize_fmus(digest: str, blobs: Mapping[str, bytes]) -> str:
    """On a worker: the FMUs as files in $TMPDIR/mountfmi-dask-fmus-<digest prefix>/,
    shared by this user's workers on the machine (`cache.publish_tree`: reused only if it
    is ours alone and every file has the SHA-256 of the FMU sent and nothing else is
    there; ours but wrong, it is replaced; written whole into a private folder and renamed
    into place).  When it is somebody else's, a private copy, moved into this worker's
    extraction folder so that it goes when the worker does (`fmu.scratch_dir`)."""
    from . import cache
    from . import fmu as fmu_mod
    with _fmu_lock:
        known = _fmu_dirs.get(digest)
        if known is not None and Path(known).is_dir():
            return known
        if _bundle_digest(blobs) != digest:
            raise SweepError("the FMU bundle sent does not match its digest")
        root = Path(tempfile.gettempdir()) / f"mountfmi-dask-fmus-{digest[:16]}"
        try:
            got = cache.publish_tree(root, blobs, marker=".complete")
        except ValueError as exc:
            raise SweepError(f"refusing the FMU bundle: {exc}") from None
        except OSError as exc:
            raise SweepError(f"cannot write the FMUs to {root}: {exc}") from None
        if Path(got) != root:   # a private copy (the shared one is not ours): ours to remove
            private = fmu_mod.scratch_dir("dask-fmus-") / "fmus"
            try:
                os.rename(got, private)
                got = private
            except OSError:
                pass
        _fmu_dirs[digest] = str(got)
        return str(got)


def _dask_task(task_dict: Mapping, digest: str, blobs: Mapping[str, bytes]) -> dict:
    return run_task(task_dict, _materialize_fmus(digest, blobs))


def _package_zip() -> Path:
    import zipfile
    pkg = data.package_dir()
    fd, tmp = tempfile.mkstemp(prefix="mountfmi-", suffix=".zip")
    os.close(fd)
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for p in sorted(pkg.rglob("*")):
            if p.is_file() and "__pycache__" not in p.parts and p.suffix in (".py", ".c", ".h"):
                z.write(p, "mountfmi/" + p.relative_to(pkg).as_posix())
    return Path(tmp)


_PROBE = "__import__('importlib.util').util.find_spec('mountfmi') is not None"


def _ensure_package_on_workers(client) -> None:
    """Workers import mountfmi by name (the task function is pickled by reference); ship
    the package as a zip (Client.upload_file) to workers that do not have it."""
    have = client.run(eval, _PROBE)
    if all(have.values()):
        return
    z = _package_zip()
    try:
        client.upload_file(str(z))
    finally:
        z.unlink()
    have = client.run(eval, _PROBE)
    if not all(have.values()):
        missing = [w for w, ok in have.items() if not ok]
        raise SweepError(f"mountfmi is not importable on Dask workers {missing}")


# ------------------------------------------------------------------------------- plan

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


def _new_out_dir() -> Path:
    base = Path("results") / f"sweep-{time.strftime('%Y%m%d-%H%M%S')}"
    cand, i = base, 1
    while cand.exists():
        cand = Path(f"{base}-{i}")
        i += 1
    return cand


def _default_jobs() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:
        return max(1, os.cpu_count() or 1)


def _unstarted(out: Path) -> bool:
    """True for a folder a sweep was killed in before writing its definition: missing,
    or holding nothing but an empty journal/ and temporary files.  Such a folder has no
    results to lose, so both a new run and --resume may (re)start there."""
    if not out.exists():
        return True
    if not out.is_dir() or (out / MANIFEST).exists():
        return False
    for p in out.iterdir():
        if p.name == JOURNAL and p.is_dir() and not any(p.iterdir()):
            continue
        if p.name == LOCK_FILE:
            continue
        if p.is_file() and p.name.startswith(".") and p.name.endswith(".tmp"):
            continue
        return False
    return True


def _read_manifest(out_dir: Path) -> dict:
    p = out_dir / MANIFEST
    try:
        return json.loads(p.read_text())
    except FileNotFoundError:
        raise ValueError(f"--resume: {out_dir} has no {MANIFEST}; it is not a sweep folder") from None
    except json.JSONDecodeError as exc:
        raise ValueError(f"--resume: {p} is damaged ({exc})") from None


@dataclass
class _Plan:
    tasks: list
    out_dir: Path
    fresh: bool
    jobs: int
    executor: str
    client: Any
    own_client: bool
    fmu_dir: Path
    fmu_names: list
    fmt: str
    plots: bool
    progress: Optional[bool]
    fmu_sha256: dict = field(default_factory=dict)
    code_sha256: str = ""
    warnings: list = field(default_factory=list)
    resume: bool = False


def _sha256_file(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def code_sha256() -> str:
    """SHA-256 over the package's Python sources: which code computed a journal."""
    pkg = data.package_dir()
    h = hashlib.sha256()
    for p in sorted(pkg.rglob("*.py")):
        if "__pycache__" in p.parts:
            continue
        h.update(p.relative_to(pkg).as_posix().encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()


def prepare(spec_or_tasks, out_dir=None, jobs: Optional[int] = None, executor="local",
            resume: bool = False, fmt: str = "csv", plots: bool = True, fmu_dir=None,
            scheduler: Optional[str] = None, progress: Optional[bool] = None) -> _Plan:
    """Check everything that can be checked before work starts (ValueError on bad input);
    creates nothing on disk."""
    tasks = spec_or_tasks.tasks() if isinstance(spec_or_tasks, SweepSpec) else list(spec_or_tasks)
    if not tasks:
        raise ValueError("the sweep has no tasks")
    if not all(isinstance(t, Task) for t in tasks):
        raise ValueError("run_sweep takes a SweepSpec or a list of Task")
    keys = [t.key for t in tasks]
    if len(set(keys)) != len(keys):
        raise ValueError("the sweep lists the same task twice")
    methods = _choices("METHODS", [DEFAULT_METHOD])
    assemblies = _choices("ASSEMBLIES", [DEFAULT_ASSEMBLY])
    for t in tasks:
        if t.method in _choices("RECORD_METHODS", ()):
            raise ValueError(f"method {t.method} needs a base record (python -m mountfmi run "
                             f"--method record --record FILE); a sweep does not take one")
        if t.method not in methods:
            raise ValueError(f"unknown method {t.method!r}; expected one of {', '.join(methods)}")
        if t.assembly not in assemblies:
            raise ValueError(f"unknown assembly {t.assembly!r}; expected one of "
                             f"{', '.join(assemblies)}")
    if fmt not in ("csv", "parquet"):
        raise ValueError(f"unknown format {fmt!r}; expected csv or parquet")
    if fmt == "parquet" and report.parquet_engine() is None:
        raise ValueError("--format parquet needs pyarrow or fastparquet: "
                         "pip install pyarrow (or use --format csv)")
    fdir = Path(fmu_dir) if fmu_dir is not None else default_fmu_dir()
    if not fdir.is_dir():
        raise ValueError(f"FMU folder {fdir} does not exist")
    names = []
    for t in tasks:
        for n in required_fmus(t.mount, t.assembly, task_fmi(t), fdir):
            if n not in names:
                names.append(n)
    from . import fmu as _fmu
    for n in names:
        if not (fdir / n).is_file():
            raise ValueError(f"FMU {fdir / n} is missing (needed by the sweep)")
        try:    # a damaged FMU is the input's fault: refused here, not in every task
            _fmu.check_archive(fdir / n)
        except _fmu.FMUError as exc:
            raise ValueError(f"{fdir / n}: {exc}") from None
    fmu_sha = {n: _sha256_file(fdir / n) for n in names}
    code_sha = code_sha256()
    warnings = []
    if jobs is None:
        jobs = _default_jobs()
    if int(jobs) != jobs or jobs < 1:
        raise ValueError(f"--jobs must be a positive integer, got {jobs}")
    jobs = int(jobs)

    if resume and out_dir is None:
        raise ValueError("--resume needs --out DIR, the folder of the interrupted sweep")
    try:
        out, fresh, more = _check_folder(out_dir, resume, tasks, fmu_sha, code_sha)
    except OSError as exc:      # an unreadable folder, a path through a file, ...
        raise ValueError(f"cannot use the output folder {out_dir}: "
                         f"{exc.strerror or exc}") from None
    warnings += more

    client, own, ex_name = None, False, executor
    if executor == "local":
        pass
    elif executor == "dask" or (not isinstance(executor, str)):
        try:
            import distributed
        except ImportError:
            raise ValueError("--executor dask needs dask.distributed: "
                             "pip install 'dask[distributed]'") from None
        if isinstance(executor, str):
            if not scheduler:
                raise ValueError("--executor dask needs --scheduler tcp://HOST:PORT")
            try:
                client = distributed.Client(scheduler, timeout="10s")
            except (OSError, TimeoutError) as exc:
                raise ValueError(f"cannot connect to the Dask scheduler {scheduler}: "
                                 f"{str(exc).splitlines()[0] if str(exc) else type(exc).__name__}") from None
            own = True
        else:
            client = executor  # a distributed.Client
        ex_name = "dask"
        try:
            client.wait_for_workers(1, timeout=5)
        except Exception:  # noqa: BLE001 - TimeoutError, or a scheduler already gone
            if own:
                with contextlib.suppress(Exception):
                    client.close()
            raise ValueError(f"the Dask scheduler {scheduler or 'of the client'} has no "
                             "worker; start some (dask worker ADDRESS)") from None
        try:
            jobs = max(1, len(client.scheduler_info().get("workers", {})))
        except Exception:  # noqa: BLE001 - only for the report
            pass
    else:
        raise ValueError(f"unknown executor {executor!r}; expected local or dask")
    return _Plan(tasks, out, fresh, jobs, ex_name, client, own, fdir, names, fmt, plots,
                 progress, fmu_sha, code_sha, warnings, bool(resume))


def _folder_in_use(out: Path) -> bool:
    """Whether another process holds the lock of the sweep folder `out` (looked at without
    creating anything; a probe of a few microseconds, which `_locked_folder` tolerates)."""
    try:
        import fcntl
    except ImportError:
        return False
    try:
        fd = os.open(out / LOCK_FILE, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0)
                     | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_NONBLOCK", 0))
    except OSError:
        return False
    try:
        fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
        fcntl.flock(fd, fcntl.LOCK_UN)
        return False
    except BlockingIOError:
        return True
    except OSError:
        return False
    finally:
        os.close(fd)


def _busy_message(out: Path) -> str:
    return (f"the sweep folder {out} is in use by another running sweep (its lock "
            f"{LOCK_FILE} is held); wait for it to finish (then --resume if needed), "
            "or use another --out")


def _check_folder(out_dir, resume: bool, tasks: Sequence[Task], fmu_sha: Mapping,
                  code_sha: str, probe: bool = True) -> tuple:
    """(out, fresh, warnings) for a run into `out_dir`, or ValueError saying why not:
    prepare's checks of the folder, made again by execute once it holds the lock (then
    without `probe`, the look at the lock)."""
    warnings = []
    if probe and out_dir is not None and _folder_in_use(Path(out_dir)):
        raise ValueError(_busy_message(Path(out_dir)))
    if resume and Path(out_dir).is_dir() and _unstarted(Path(out_dir)):
        # killed before its definition was written: nothing was done, start it afresh
        resume = False
    if resume:
        out = Path(out_dir)
        if not out.is_dir():
            raise ValueError(f"--resume: {out} does not exist")
        man = _read_manifest(out)
        if int(man.get("fmi", 2)) != task_fmi(tasks[0]):
            raise ValueError(f"--resume: the sweep in {out} was run with --fmi "
                             f"{man.get('fmi', 2)}, not --fmi {task_fmi(tasks[0])}")
        if man.get("tasks") != [t.to_dict() for t in tasks]:
            raise ValueError(f"--resume: the sweep in {out} was defined with other tasks "
                             "(mounts, parameters, frequencies, method, assembly or --fmi differ)")
        old = man.get("fmu_sha256") or {}
        changed = sorted(n for n in fmu_sha if n in old and old[n] != fmu_sha[n])
        if changed:
            raise ValueError(f"--resume: {', '.join(changed)} changed since the sweep in {out} "
                             "started; its journal would mix results of two FMU versions "
                             "(start a new sweep, or use the original --fmu-dir)")
        if man.get("code_sha256") and man["code_sha256"] != code_sha:
            warnings.append(f"warning: the mountfmi sources changed since the sweep in {out} "
                            "started; journaled curves were computed by the older code")
        fresh = False
    else:
        out = Path(out_dir) if out_dir is not None else _new_out_dir()
        if out.exists() and (not out.is_dir() or any(out.iterdir())) and not _unstarted(out):
            raise ValueError(f"output folder {out} already exists and is not empty; "
                             "use --resume to continue a sweep there, or another --out")
        fresh = True
    return out, fresh, warnings


def _journal_path(out_dir: Path, key: str) -> Path:
    return out_dir / JOURNAL / f"{key}.json"


def _entry_sha256(entry: Mapping) -> str:
    """SHA-256 of a journal entry without its checksum, over its canonical JSON (sorted
    keys, no spaces; floats by repr, so a parsed entry gives the same text again)."""
    body = {k: v for k, v in entry.items() if k != CHECKSUM}
    return hashlib.sha256(json.dumps(body, sort_keys=True, separators=(",", ":"))
                          .encode()).hexdigest()


def _journal_problem(raw: bytes, task: Task):
    """(entry, None) for a journal entry that can be trusted for `task`, else (None, why)."""
    try:
        entry = json.loads(raw)
    except (ValueError, UnicodeDecodeError):
        return None, "is damaged (not JSON)"
    if not isinstance(entry, dict):
        return None, "is damaged (not a JSON object)"
    if CHECKSUM not in entry:
        return None, "has no checksum (edited, or written by an older mountfmi)"
    if entry[CHECKSUM] != _entry_sha256(entry):
        return None, "does not match its checksum (edited or damaged)"
    if entry.get("key") != task.key or entry.get("task") != task.to_dict():
        return None, "describes another task"
    rows, n = entry.get("rows"), len(_ROW_FIELDS)
    if (entry.get("fields") != list(_ROW_FIELDS) or not isinstance(rows, list) or not rows
            or not all(isinstance(r, list) and len(r) == n and all(
                isinstance(v, (int, float)) and not isinstance(v, bool) for v in r)
                for r in rows)):
        return None, "does not hold rows of numbers"
    codes = entry.get("warning")
    if codes is not None and (not isinstance(codes, list) or len(codes) != len(rows)
                              or not all(isinstance(c, str) for c in codes)):
        return None, "does not hold a warning code a row"
    return entry, None


def _load_journal(out_dir: Path, tasks: Sequence[Task]) -> dict:
    """Completed entries {key: entry}: files that parse, carry the right checksum and
    describe their own task.  Any other entry is left to be recomputed, said in one line
    on stderr (a missing one silently: it was never written)."""
    jdir = out_dir / JOURNAL
    done = {}
    if not jdir.is_dir():
        return done
    for stale in jdir.glob(".*.tmp"):  # left by an interruption before os.replace
        try:
            stale.unlink()
        except OSError:
            pass
    for t in tasks:
        p = _journal_path(out_dir, t.key)
        try:
            raw = p.read_bytes()
        except FileNotFoundError:
            continue
        except OSError as exc:
            entry, why = None, f"cannot be read ({exc.strerror or exc})"
        else:
            entry, why = _journal_problem(raw, t)
        if entry is None:
            print(f"note: journal entry {p} {why}; recomputing that curve", file=sys.stderr)
            continue
        done[t.key] = entry
    return done


def _write_journal(out_dir: Path, entry: dict) -> None:
    """Journal one entry with its checksum, atomically (OSError on a full disk etc.; the
    temporary file is removed then)."""
    body = json.loads(json.dumps({k: v for k, v in entry.items() if k != CHECKSUM}))
    body[CHECKSUM] = _entry_sha256(body)     # over the entry as it will be read back
    data = json.dumps(body, separators=(",", ":")).encode()
    report.atomic_write_bytes(_journal_path(out_dir, entry["key"]), data)


def _iter_results(plan: _Plan, todo: Sequence[Task], meanwhile=None):
    """Yield (task, entry or exception) as tasks complete.  `meanwhile()`, when given,
    runs once the tasks are with the workers (a pool or a cluster), before the first
    result: what this process can do while it would only wait."""
    if not todo:
        return
    if plan.executor == "dask":
        yield from _iter_dask(plan, todo, meanwhile)
        return
    fdir = str(plan.fmu_dir.resolve())
    if plan.jobs == 1 or len(todo) == 1:
        for t in todo:
            try:
                yield t, run_task(t, fdir)
            except Exception as exc:  # noqa: BLE001 - reported per task
                yield t, exc
        return
    from concurrent.futures import ProcessPoolExecutor, as_completed
    ctx = _mp_context()
    if ctx.get_start_method() == "fork":
        _experiment()   # imported once here, inherited by every worker
    with ProcessPoolExecutor(max_workers=min(plan.jobs, len(todo)), mp_context=ctx,
                             initializer=_pool_init, initargs=(os.getpid(),)) as pool:
        futs = {pool.submit(run_task, t.to_dict(), fdir): t for t in todo}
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


def _iter_dask(plan: _Plan, todo: Sequence[Task], meanwhile=None):
    """Yield (task, entry or exception) as the Dask tasks complete; SweepClusterError
    when the cluster goes away (the scheduler connection lost, or no worker left for
    NO_WORKER_TIMEOUT_ENV seconds), rather than waiting forever or distributed's
    FutureCancelledError."""
    import distributed
    client = plan.client
    _ensure_package_on_workers(client)
    digest, blobs = _fmu_bundle(plan.fmu_dir, plan.fmu_names + _catalogue_files(plan, todo))
    [bundle] = client.scatter([blobs], broadcast=True, hash=False)
    token = os.urandom(4).hex()
    futs = {}
    for t in todo:
        f = client.submit(_dask_task, t.to_dict(), digest, bundle, pure=False,
                          key=f"mountfmi-sweep-{t.key}-{token}")
        futs[f] = t
    pending, watch = set(futs), _ClusterWatch(client)
    try:
        if meanwhile is not None:
            meanwhile()
        while pending:
            try:
                done, pending = distributed.wait(list(pending), timeout=1.0,
                                                 return_when="FIRST_COMPLETED")
            except TimeoutError:
                watch.check()
                continue
            except Exception as exc:  # noqa: BLE001 - FuturesCancelledError and kin
                raise watch.lost(exc) from None
            for fut in done:
                if fut.status == "cancelled":
                    raise watch.lost(None)
                yield futs[fut], watch.outcome(fut)
    finally:
        with contextlib.suppress(Exception):
            client.cancel(list(futs))


class _ClusterWatch:
    """Whether the Dask cluster of a running sweep is still there."""

    def __init__(self, client):
        self.client, self.no_worker_since = client, None
        try:
            self.timeout = float(os.environ.get(NO_WORKER_TIMEOUT_ENV) or 60.0)
        except ValueError:
            self.timeout = 60.0

    def where(self) -> str:
        try:
            return str(self.client.scheduler.address)
        except Exception:  # noqa: BLE001
            return "the Dask scheduler"

    def lost(self, exc) -> SweepClusterError:
        reasons = sorted({str(getattr(e, "reason", "")) for g in getattr(exc, "error_groups", ())
                          for e in g.errors} | {str(getattr(exc, "reason", ""))} - {""})
        why = (f" (tasks cancelled: {', '.join(reasons)})" if reasons else
               "" if exc is None else f" ({type(exc).__name__})")
        return SweepClusterError(f"the Dask cluster of the scheduler {self.where()} went "
                                 f"away mid-sweep{why}")

    def outcome(self, fut):
        """The task's result or exception; its data may be on a worker that is gone
        (then it is recomputed, and fetching waits for a worker)."""
        while True:
            try:
                return (fut.exception(timeout=1.0) if fut.status == "error"
                        else fut.result(timeout=1.0))
            except TimeoutError:
                self.check()
            except Exception as exc:  # noqa: BLE001 - cancelled, connection closed
                if fut.status == "error":
                    return exc
                raise self.lost(exc) from None

    def check(self) -> None:
        if self.client.status not in ("running", "newly-created"):
            raise self.lost(None)
        try:
            n = len(self.client.nthreads())
        except Exception as exc:  # noqa: BLE001 - the scheduler is unreachable
            raise self.lost(exc) from None
        if n:
            self.no_worker_since = None
            return
        now = time.monotonic()
        if self.no_worker_since is None:
            self.no_worker_since = now
        elif now - self.no_worker_since > self.timeout:
            raise SweepClusterError(f"the Dask scheduler {self.where()} has had no worker "
                                    f"for {self.timeout:g} s (all workers lost); start "
                                    f"workers ({NO_WORKER_TIMEOUT_ENV} sets the wait)")


def _catalogue_files(plan: _Plan, todo: Sequence[Task]) -> list[str]:
    """What a Dask worker needs besides the FMUs it runs to read the catalogue: the
    manifest (names, FMUs, transfer functions) and the body FMU (the body's parameters;
    the mount's are read from the FMUs it runs), where the FMU folder has them."""
    if not (plan.fmu_dir / _catalogue.MANIFEST).is_file():
        return []
    extra = [_catalogue.MANIFEST]
    body = _catalogue.catalogue(plan.fmu_dir).roles.get("body")
    for t in todo:
        name = f"{'fmi3/' if task_fmi(t) == 3 else ''}{body}.fmu"
        if (body and name not in plan.fmu_names and name not in extra
                and (plan.fmu_dir / name).is_file()):
            extra.append(name)
    return extra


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


@contextlib.contextmanager
def _locked_folder(plan: _Plan):
    """Create the sweep folder and hold its lock for the block: SweepBusyError when
    another process holds it (tried for a moment, so that `_folder_in_use`'s probe of
    another process is no obstacle), SweepOutputError when the folder cannot be made."""
    from . import cache
    out = plan.out_dir
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SweepOutputError(f"cannot create the output folder {out}: "
                               f"{exc.strerror or exc}") from None
    deadline = time.monotonic() + 0.5
    with contextlib.ExitStack() as stack:
        while True:
            try:
                stack.enter_context(cache.locked(out / LOCK_FILE, wait=False))
                break
            except BlockingIOError:
                if time.monotonic() > deadline:
                    raise SweepBusyError(_busy_message(out)) from None
                time.sleep(0.02)
        yield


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


def _journaled(plan: _Plan) -> list:
    try:
        return [t for t in plan.tasks if _journal_path(plan.out_dir, t.key).is_file()]
    except OSError:
        return []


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
        monitor_interval = 0   # no monitor thread: the pool may fork (_mp_context)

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
        from .fmu import FMICallError, FMUError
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
        with _figure_pool(plan, len(shown)) as pool:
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


# -------------------------------------------------------------------------------- CLI

_EPILOG = """\
examples:
  python -m mountfmi sweep
      the article's study (Figures 2a, 2b, 3, 5a, 5b) into results/sweep-YYYYmmdd-HHMMSS/
  python -m mountfmi sweep --mount typeII --vary Kd=log:1e3:1e5:9
  python -m mountfmi sweep --mount parallel series --vary C=lin:400:2000:5 --set M=300
  python -m mountfmi sweep --mount typeI --vary C=500,1000 --vary Cd=200,2000   (2x2 grid)
  python -m mountfmi sweep --out results/big --jobs 2        ... interrupted? then:
  python -m mountfmi sweep --out results/big --jobs 2 --resume
  python -m mountfmi sweep --executor dask --scheduler tcp://127.0.0.1:8786

Without --set and --vary every chosen mount of the article gets the article's own
sweep (Tables 1, 2), any other mount one curve at its defaults.
{mounts}
Output: transmissibility.csv (one row per mount, parameter set and frequency),
summary.json, summary.md, PNG figures, and sweep.json + journal/ for --resume.
A mount that is not linear has no closed form: its closed_form_* cells are empty and
the summary says so.
Bad input exits with code 2 and one line on stderr before anything is written.
"""


def register_cli(subparsers) -> None:
    from .cli import VERBS
    p = subparsers.add_parser(
        "sweep", help=VERBS["sweep"].help,
        description="Transmissibility of the mounts over parameter grids, computed through\n"
                    "the FMUs and checked against the closed form: a tidy table, the\n"
                    "article's figures, a summary; parallel, distributed and resumable.",
        epilog=_EPILOG.replace("{mounts}", _catalogue.help_list(detail="paragraph")),
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--mount", nargs="+", action="extend", metavar="MOUNT",
                   help=f"mounts to sweep, one or several of the catalogue's: "
                        f"{_catalogue.help_list()} (default: the article's study, "
                        f"{' '.join(cf.ARTICLE_SWEEPS)}). Example: --mount parallel series")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="fix a parameter for every curve; repeatable. Example: --set M=300")
    p.add_argument("--vary", action="append", default=[], metavar="NAME=VALUES",
                   help="vary a parameter: a list v1,v2,... or lin:START:STOP:N or "
                        "log:START:STOP:N; several --vary make the full grid. "
                        "Example: --vary Kd=log:1e3:1e5:9")
    p.add_argument("--freq", default=DEFAULT_FREQ, metavar="SPEC",
                   help=f"frequency grid in Hz, FMIN:FMAX:N:log|lin (default {DEFAULT_FREQ}). "
                        "Example: --freq 1:50:100:lin")
    try:
        methods = ", ".join(_choices("METHODS", [DEFAULT_METHOD]))
        assemblies = ", ".join(_choices("ASSEMBLIES", [DEFAULT_ASSEMBLY]))
    except ImportError:
        methods, assemblies = DEFAULT_METHOD, DEFAULT_ASSEMBLY
    p.add_argument("--method", default=DEFAULT_METHOD,
                   help=f"how the FMU result is obtained: {methods} (default "
                        f"{DEFAULT_METHOD}; see mountfmi.experiment). Example: --method linearize")
    p.add_argument("--assembly", default=DEFAULT_ASSEMBLY,
                   help=f"which FMUs make the quarter car: {assemblies} (default "
                        f"{DEFAULT_ASSEMBLY}). Example: --assembly stitched-external")
    p.add_argument("--fmi", default="2", metavar="2|3",
                   help="FMI version of the FMUs: 2 (default, the FMU folder) or 3 (its "
                        "fmi3/ subfolder); recorded in sweep.json, --resume keeps it. "
                        "Example: --fmi 3")
    p.add_argument("--jobs", type=int, default=None, metavar="N",
                   help="worker processes of the local executor (default: all cores; 1 runs "
                        "in this process; a Dask cluster uses its own workers). "
                        "Example: --jobs 2")
    p.add_argument("--executor", default="local", metavar="local|dask",
                   help="local process pool (default) or a Dask distributed cluster. "
                        "Example: --executor dask --scheduler tcp://127.0.0.1:8786")
    p.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                   help="address of the Dask scheduler for --executor dask")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="output folder, must be new or empty unless --resume "
                        "(default results/sweep-YYYYmmdd-HHMMSS). Example: --out results/kd")
    p.add_argument("--resume", action="store_true",
                   help="continue the interrupted sweep in --out DIR (same mounts, parameters, "
                        "frequencies, method and assembly); completed curves are kept, not rerun")
    p.add_argument("--format", dest="fmt", default="csv", metavar="csv|parquet",
                   help="table format (parquet needs pyarrow or fastparquet). "
                        "Example: --format parquet")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG figures")
    p.add_argument("--fmu-dir", default=None, metavar="DIR",
                   help="folder with the FMUs (default: the checked-in fmus/). "
                        "Example: --fmu-dir /tmp/fmus")
    p.add_argument("--progress", dest="progress", action="store_const", const=True,
                   default=None, help="force the progress bar even when stderr is not a terminal")
    p.set_defaults(func=_cmd_sweep)


def spec_from_args(args) -> SweepSpec:
    """The SweepSpec of parsed command-line arguments (ValueError on bad input)."""
    mounts = list(args.mount) if args.mount else list(cf.ARTICLE_SWEEPS)
    fixed = {}
    for item in args.set:
        name, value = parse_assignment(item)
        if name in fixed:
            raise ValueError(f"--set {name} given twice")
        try:
            fixed[name] = float(value)
        except ValueError:
            raise ValueError(f"--set {item}: {value!r} is not a number") from None
    varied = {}
    for item in args.vary:
        name, value = parse_assignment(item)
        if name in varied:
            raise ValueError(f"--vary {name} given twice")
        try:
            varied[name] = parse_values(value)
        except ValueError as exc:
            raise ValueError(f"--vary {name}: {exc}") from None
    known = parameters.any_mount(args.fmu_dir)
    for name in list(fixed) + list(varied):
        if name not in known:
            raise ValueError(f"unknown parameter {name!r}; the mounts take "
                             f"{', '.join(known)}")
    try:
        _parse_freq(args.freq)
    except ValueError as exc:
        raise ValueError(f"--freq {args.freq}: {exc}") from None
    fmi = _check_fmi(getattr(args, "fmi", "2"))
    return SweepSpec(mounts, fixed, varied, args.freq, args.method, args.assembly,
                     {"fmi": 3} if fmi == 3 else {}, args.fmu_dir)


def _quiet_distributed() -> None:
    """distributed logs a lost scheduler as a multi-line traceback of its own; the sweep
    says it in one line (SweepClusterError).  MOUNTFMI_DEBUG=1 keeps the logs."""
    import logging
    if os.environ.get("MOUNTFMI_DEBUG") != "1":
        for name in ("distributed", "distributed.client", "distributed.batched",
                     "distributed.comm", "distributed.core", "tornado"):
            logging.getLogger(name).setLevel(logging.CRITICAL)


def _cmd_sweep(args) -> int:
    from .cli import UsageError
    if args.executor not in ("local", "dask"):
        raise UsageError(f"sweep: unknown executor {args.executor!r}; expected local or dask")
    if args.scheduler and args.executor != "dask":
        raise UsageError("sweep: --scheduler needs --executor dask")
    if args.out:
        from .cli import check_out_dir
        check_out_dir(args.out, "sweep")
    try:
        spec = spec_from_args(args)
        plan = prepare(spec, args.out, args.jobs, args.executor, args.resume, args.fmt,
                       not args.no_plots, args.fmu_dir, args.scheduler, args.progress)
    except ValueError as exc:
        raise UsageError(f"sweep: {exc}") from None
    if args.executor == "dask":
        _quiet_distributed()
    # SweepBusyError, SweepOutputError, SweepClusterError: exit 2 (the folder or the
    # cluster); another SweepError: exit 1 -- mapped by mountfmi.cli
    res = execute(plan)
    print(res.summary_line)
    for text in (res.summary or {}).get("no_closed_form", []):
        print(f"{text}: its closed_form_* cells are empty")
    return 0
