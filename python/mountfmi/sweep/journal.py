"""The sweep folder: its definition, its journal and its lock.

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

Journal choice: one file per task rather than an append-only log, because a file that
appears by os.replace is complete by construction (no torn last line to detect), and a
task's entry can be checked against its own definition on resume. Only the parent
process writes the journal, so the workers (local processes or Dask workers on other
machines) need no access to the output folder.
"""
from __future__ import annotations

import contextlib
import hashlib
import json
import os
import sys
import time
from pathlib import Path
from typing import Mapping, Sequence

from .. import report
from .errors import SweepBusyError, SweepOutputError
from .tasks import Task, task_fmi
from .worker import _ROW_FIELDS

__all__ = ["MANIFEST", "JOURNAL", "LOCK_FILE", "CHECKSUM"]


MANIFEST = "sweep.json"
JOURNAL = "journal"
#: The lock file of a sweep folder (see the module docstring).
LOCK_FILE = ".sweep.lock"
#: The key of a journal entry's checksum: SHA-256 of the rest of the entry (`_entry_sha256`).
CHECKSUM = "sha256"
_MANIFEST_VERSION = 1


def _new_out_dir() -> Path:
    base = Path("results") / f"sweep-{time.strftime('%Y%m%d-%H%M%S')}"
    cand, i = base, 1
    while cand.exists():
        cand = Path(f"{base}-{i}")
        i += 1
    return cand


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


@contextlib.contextmanager
def _locked_folder(plan):
    """Create the sweep folder and hold its lock for the block: SweepBusyError when
    another process holds it (tried for a moment, so that `_folder_in_use`'s probe of
    another process is no obstacle), SweepOutputError when the folder cannot be made."""
    from .. import cache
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


def _journaled(plan) -> list:
    try:
        return [t for t in plan.tasks if _journal_path(plan.out_dir, t.key).is_file()]
    except OSError:
        return []
