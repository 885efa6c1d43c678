"""Executor "dask": the same tasks on a distributed scheduler's workers.

The FMUs are sent once to every worker (`Client.scatter`, broadcast) as bytes and
written there, once per machine, into $TMPDIR/mountfmi-dask-fmus-<sha256 prefix>/ (kept
for later sweeps with the same FMUs; a worker reuses that folder only if it is ours
alone and every FMU in it has the SHA-256 of the FMU sent -- see `cache.publish_tree`
--, else it replaces it, or, when the folder is somebody else's, uses a private copy
removed when the worker ends).  Workers import mountfmi by name; where they cannot, the
package (pure Python) is sent as a zip with `Client.upload_file`.  A cluster that goes
away mid-sweep is said in one line (SweepClusterError), not waited for forever.
"""
from __future__ import annotations

import contextlib
import hashlib
import os
import tempfile
import threading
import time
from pathlib import Path
from typing import Iterable, Mapping, Sequence

from .. import data
from .. import mounts as _catalogue
from .errors import SweepClusterError, SweepError
from .tasks import Task, task_fmi
from .worker import run_task

__all__ = ["NO_WORKER_TIMEOUT_ENV"]

#: Seconds a Dask sweep waits while its scheduler has no worker before it gives up
#: (SweepClusterError); default 60.
#: Seconds a Dask sweep waits while its scheduler has no worker before it gives up
#: (SweepClusterError); default 60.
NO_WORKER_TIMEOUT_ENV = "MOUNTFMI_DASK_NO_WORKER_TIMEOUT"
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
    from .. import cache
    from .. import fmu as fmu_mod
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


def _iter_dask(plan, todo: Sequence[Task], meanwhile=None):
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


def _catalogue_files(plan, todo: Sequence[Task]) -> list[str]:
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
