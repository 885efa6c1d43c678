"""Atomic file writes: a result file is either complete or absent, never half-written.

Write to a temporary file in the target's folder (same file system, so the final
os.replace is atomic) and remove the temporary file if anything fails.  An OSError is
re-raised naming the user's path, not the temporary file nobody asked for.
"""
from __future__ import annotations

import contextlib
import os
import tempfile
import zipfile
from pathlib import Path

__all__ = ["atomic_path", "oserror_about", "write_zip", "ZIP_DATE"]

#: The date of every entry of the zips the project writes: their bytes follow their content.
ZIP_DATE = (1980, 1, 1, 0, 0, 0)


@contextlib.contextmanager
def atomic_path(path, mkdir: bool = False):
    """Yield a temporary path beside `path`; on success it replaces `path`."""
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if mkdir:
        folder.mkdir(parents=True, exist_ok=True)
    try:
        fd, tmp = tempfile.mkstemp(prefix="." + path.name + ".", suffix=".tmp", dir=str(folder))
    except OSError as exc:
        raise oserror_about(exc, path) from None
    os.close(fd)
    try:
        yield tmp
        os.replace(tmp, path)
    except OSError as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise oserror_about(exc, path) from None
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def oserror_about(exc: OSError, path: Path) -> OSError:
    """`exc` as the same kind of OSError, about `path`."""
    new = type(exc)(exc.errno, exc.strerror or str(exc), str(path)) if exc.errno else \
        OSError(None, str(exc) or type(exc).__name__, str(path))
    return new


def write_zip(path, entries: dict, *, method: int = zipfile.ZIP_DEFLATED,
              date_time: tuple = ZIP_DATE, compresslevel: int | None = None) -> Path:
    """A deterministic zip, written atomically: `entries` (name -> bytes) in sorted order,
    one date, mode 0644, one compression method.  The FMUs, SSP files, containers and
    release archives are all written by this one function."""
    path = Path(path)
    with atomic_path(path) as tmp, zipfile.ZipFile(tmp, "w") as z:
        for name in sorted(entries):
            info = zipfile.ZipInfo(name, date_time=date_time)
            info.external_attr = 0o644 << 16
            info.compress_type = method
            z.writestr(info, entries[name], compresslevel=compresslevel)
    return path
