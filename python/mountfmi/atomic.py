"""Atomic file writes: a result file is either complete or absent, never half-written.

Write to a temporary file in the target's folder (same file system, so the final
os.replace is atomic) and remove the temporary file if anything fails.  An OSError is
re-raised naming the user's path, not the temporary file nobody asked for.
"""
from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

__all__ = ["atomic_path", "oserror_about"]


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
