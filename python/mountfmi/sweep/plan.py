"""Everything checked before a sweep starts (`prepare` -> a `_Plan`): the tasks, the
format, the FMUs (present and whole), the output folder (new, or the interrupted one
with resume=True, and not in use), the executor and its cluster.  Bad input is a
ValueError here, before anything is written.

Default jobs: all cores. For method="linearize" (about 10 ms of FMU work a curve) the
process pool's start-up (seconds where workers are spawned) costs more than it saves; pass
jobs=1 there.
"""
from __future__ import annotations

import contextlib
import hashlib
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

from .. import data
from .. import report
from .journal import _check_folder
from .tasks import (DEFAULT_ASSEMBLY, DEFAULT_METHOD, SweepSpec, Task, _choices,
                    default_fmu_dir, required_fmus, task_fmi)

__all__ = ["prepare", "code_sha256"]


def _default_jobs() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:
        return max(1, os.cpu_count() or 1)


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
    from .. import fmu as _fmu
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
