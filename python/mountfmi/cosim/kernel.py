"""The compiled stepping loop of the master (kernel.c), built on first use.

The master compiles its fixed-step communication step into a list of operations
(FMI calls and float copies, see kernel.c) and hands whole runs to this loop; results
are bitwise those of the Python loop, which stays the fallback.  The shared library is
compiled once per source digest with the system C compiler (``$CC``, else cc or gcc)
into a per-user cache (``$MOUNTFMI_CACHE``, else ``$XDG_CACHE_HOME/mountfmi`` or
``~/.cache/mountfmi``).  ``MOUNTFMI_KERNEL=python`` disables it; no compiler means the
Python loop, said in `status()`.

The cache is native code, so it is trusted only as far as it is checked:

* the folder must be ours and not group/world-writable (mountfmi.cache.cache_dir; else
  a private temporary folder is used, with a one-line warning);
* ``kernel-<digest>.so`` comes with a sidecar ``kernel-<digest>.so.json`` written at
  build: ``{"format": 1, "file", "size", "sha256", "source_sha256", "cflags",
  "compiler", "version"}``.  Before every dlopen the library is opened (O_NOFOLLOW,
  ours, not writable by others), read, and its size and SHA-256 compared with the
  sidecar; it is then loaded through that descriptor (/proc/self/fd/N), so the bytes
  loaded are the bytes checked.  A truncated, bit-flipped, empty, foreign or
  sidecar-less entry is removed and rebuilt; if the rebuild fails, the Python loop.
* a build compiles to a temporary file, fsyncs it, renames it into place, then writes
  the sidecar the same way and fsyncs the folder; builders take an flock on
  ``.kernel-<digest>.lock`` and look again once they hold it, so concurrent processes
  (a sweep's pool) build once and never see a half-written file.  Without locks (some
  network file systems) they still only load what they verified or built themselves.
"""
from __future__ import annotations

import contextlib
import ctypes
import hashlib
import json
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from .. import cache, data

__all__ = ["load", "status", "OP", "WIDTH", "CFLAGS", "VERSION", "CALL_NAMES", "program",
           "address", "run"]

WIDTH = 8
VERSION = 5
OP = {"memmove": 0, "copy": 1, "ext": 2, "diff": 3, "lin": 4, "poly2": 5, "poly3": 6,
      "dostep": 7, "set": 8, "sid": 9, "get": 10, "god": 11, "invh": 12, "rec": 13,
      "dostep3": 14, "set3": 15, "get3": 16, "god3": 17, "mean2": 18, "extrap2": 19, "tmean": 20}
#: -ffp-contract=off: no fused multiply-add, so the loop's arithmetic is the Python one's
CFLAGS = ["-O2", "-shared", "-fPIC", "-ffp-contract=off", "-fno-fast-math"]

#: the FMI 2 call each calling operation reports when it fails
CALL_NAMES = {OP["dostep"]: "fmi2DoStep", OP["set"]: "fmi2SetReal",
              OP["sid"]: "fmi2SetRealInputDerivatives", OP["get"]: "fmi2GetReal",
              OP["god"]: "fmi2GetRealOutputDerivatives", OP["dostep3"]: "fmi3DoStep",
              OP["set3"]: "fmi3SetFloat64", OP["get3"]: "fmi3GetFloat64",
              OP["god3"]: "fmi3GetOutputDerivatives"}

_SOURCE = data.package_file("cosim/kernel.c")


def address(obj) -> int:
    """The C address of a ctypes array, function pointer or fmi2Component."""
    if isinstance(obj, int):
        return obj
    if isinstance(obj, ctypes._CFuncPtr):
        return ctypes.cast(obj, ctypes.c_void_p).value
    if isinstance(obj, ctypes.c_void_p):
        return int(obj.value)
    return ctypes.addressof(obj)


def program(ops) -> np.ndarray:
    """Operations [(name, tsel, p1, ...)] as the kernel's uint64 table (n, WIDTH)."""
    arr = np.zeros((max(1, len(ops)), WIDTH), dtype=np.uint64)
    for i, (name, tsel, *p) in enumerate(ops):
        arr[i, :2 + len(p)] = (OP[name], tsel, *[int(x) for x in p])
    return arr


def run(lib, ops, nops, rec_ops, nrec, t0, h, stop, k_begin, k_end, n, every, const_h,
        ev, ev_base, out, inv_h=0.0):
    """One call of mf_kernel_run; returns (status, records written, inv_h, failing
    step, failing operation index)."""
    n_rec = ctypes.c_long(0)
    ih = ctypes.c_double(inv_h)
    fk, fo = ctypes.c_long(-1), ctypes.c_long(-1)
    ev_ptr, cols = (None, 0) if ev is None else (ev.ctypes.data, ev.shape[1])
    st = lib.mf_kernel_run(ops.ctypes.data, nops, rec_ops.ctypes.data, nrec, float(t0),
                           float(h), float(stop), k_begin, k_end, n, every, int(const_h),
                           ev_ptr, ev_base, cols, out.ctypes.data, out.shape[1],
                           ctypes.byref(n_rec), ctypes.byref(ih), ctypes.byref(fk),
                           ctypes.byref(fo))
    return st, n_rec.value, ih.value, fk.value, fo.value


_lib = None
_status = "not loaded"
_fds: list[int] = []      # descriptors of loaded kernels, open for the process's life

#: the sidecar's format number (see _sidecar)
SIDECAR_FORMAT = 1


def _cache_dir() -> Path:
    """The cache folder, checked private by mountfmi.cache (owned by us, not writable
    by others), else a private temporary one, said in one line on stderr."""
    return cache.cache_dir()


def _compiler():
    for cand in (os.environ.get("CC"), "cc", "gcc"):
        if cand and shutil.which(cand):
            return shutil.which(cand)
    return None


def _key() -> str:
    """SHA-256 of the kernel source and the flags: what a cached library is built from."""
    return hashlib.sha256(_SOURCE.read_bytes() + " ".join(CFLAGS).encode()).hexdigest()


def _sidecar(target: Path) -> Path:
    return target.with_name(target.name + ".json")


def _verified(target: Path, key: str) -> tuple[int | None, str]:
    """(an open descriptor of `target`, "") when the cached library is private (ours,
    not writable by others, a regular file) and its bytes are those its sidecar
    recorded at build; else (None, why not)."""
    try:
        fd, st = cache.open_private(target)
    except FileNotFoundError:
        return None, "not built yet"
    except OSError as exc:
        return None, f"the cached library is refused ({exc})"
    try:
        data = cache.read_fd(fd)
        side = _sidecar(target)
        try:
            meta = json.loads(cache.read_private(side, limit=1 << 16))
        except FileNotFoundError:
            return _close(fd, f"{target.name} has no sidecar {side.name}")
        except (OSError, ValueError) as exc:
            return _close(fd, f"its sidecar is unreadable ({exc})")
        if not isinstance(meta, dict) or meta.get("format") != SIDECAR_FORMAT:
            return _close(fd, "its sidecar is not of format %d" % SIDECAR_FORMAT)
        if meta.get("file") != target.name or meta.get("source_sha256") != key:
            return _close(fd, "its sidecar describes another library")
        size, sha = meta.get("size"), meta.get("sha256")
        if type(size) is not int or not isinstance(sha, str):
            return _close(fd, "its sidecar has no size or hash")
        if len(data) != size or st.st_size != size:
            return _close(fd, f"the cached library is {len(data)} bytes, its sidecar "
                              f"says {size}")
        if hashlib.sha256(data).hexdigest() != sha:
            return _close(fd, "the cached library's SHA-256 is not its sidecar's")
        return fd, ""
    except BaseException:
        os.close(fd)
        raise


def _close(fd: int, why: str) -> tuple[None, str]:
    os.close(fd)
    return None, why


def _build(target: Path, key: str) -> int:
    """Compile the kernel into `target` and record its size and hash in the sidecar
    (both files renamed into place whole, the library fsynced first, the folder after);
    returns an open descriptor of the new library, which is what was hashed whatever
    another builder renames over `target` later."""
    cc = _compiler()
    if cc is None:
        raise OSError("no C compiler (cc/gcc, or $CC) on PATH")
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    os.close(fd)
    try:
        proc = subprocess.run([cc, *CFLAGS, "-o", tmp, str(_SOURCE)], capture_output=True,
                              text=True, timeout=120)
        if proc.returncode != 0:
            raise OSError(f"{Path(cc).name} failed: {proc.stderr.strip()[:400]}")
        os.chmod(tmp, 0o755)       # the linker makes a new file: mode from the umask
        fd, _ = cache.open_private(tmp)
        try:
            data = cache.read_fd(fd)
            os.fsync(fd)
            meta = {"format": SIDECAR_FORMAT, "file": target.name, "size": len(data),
                    "sha256": hashlib.sha256(data).hexdigest(), "source_sha256": key,
                    "cflags": CFLAGS, "compiler": cc, "version": VERSION}
            os.replace(tmp, target)
            cache.write_private(_sidecar(target),
                                (json.dumps(meta, indent=1) + "\n").encode(), 0o644)
        except BaseException:
            os.close(fd)
            raise
        return fd
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _remove(*paths: Path) -> None:
    for p in paths:
        with contextlib.suppress(OSError):
            os.unlink(p)


def _dlopen(fd: int, target: Path):
    """Load the verified library through its descriptor (/proc/self/fd/N on Linux: the
    bytes loaded are the bytes hashed, whatever is renamed over the path meanwhile); the
    descriptor stays open so that name stays this library's."""
    proc = f"/proc/self/fd/{fd}"
    try:
        lib = ctypes.CDLL(proc if os.path.exists(proc) else str(target))
    except BaseException:
        os.close(fd)
        raise
    _fds.append(fd)
    return lib


def _open(folder: Path) -> tuple[object, Path, str]:
    """(the CDLL, its path, a note) from the cache folder: a verified entry, else built
    (under a lock, so concurrent builders wait for one another) after removing a damaged
    one; a verified entry that dlopen still refuses is rebuilt once."""
    key = _key()
    target = folder / f"kernel-{key[:16]}.so"
    fd, why = _verified(target, key)
    if fd is not None:
        try:
            return _dlopen(fd, target), target, ""
        except OSError as exc:
            why = f"dlopen refused the cached library ({exc})"
            _remove(target, _sidecar(target))
    with cache.locked(folder / f".kernel-{key[:16]}.lock") as held:
        fd, why2 = _verified(target, key)        # a concurrent builder may have made it
        if fd is None:
            if held:     # builders hold the lock: temporary files now are dead ones'
                for p in folder.glob(f".{target.name}.*.tmp"):
                    _remove(p)
            if why2 != "not built yet":
                why = why2
                _remove(target, _sidecar(target))
            try:
                fd = _build(target, key)
            except OSError as exc:
                if why and why != "not built yet":
                    raise OSError(f"{exc} (the cached kernel was damaged: {why})") from None
                raise
        note = "" if why in ("", "not built yet") else f"; rebuilt: {why}"
        return _dlopen(fd, target), target, note


def _declare(lib):
    f = lib.mf_kernel_run
    vp, L, d = ctypes.c_void_p, ctypes.c_long, ctypes.c_double
    f.argtypes = [vp, L, vp, L, d, d, d, L, L, L, L, ctypes.c_int, vp, L, L, vp, L,
                  ctypes.POINTER(L), ctypes.POINTER(d), ctypes.POINTER(L), ctypes.POINTER(L)]
    f.restype = ctypes.c_int
    lib.mf_kernel_version.restype = ctypes.c_int
    return lib


def load():
    """The compiled loop (a ctypes CDLL), or None when disabled or not buildable."""
    global _lib, _status
    if _lib is not None:
        return _lib
    if _status.startswith("unavailable"):
        return None          # tried once in this process: do not retry per Master
    if os.environ.get("MOUNTFMI_KERNEL", "").lower() == "python":
        _status = "disabled (MOUNTFMI_KERNEL=python)"
        return None
    try:
        lib, target, note = _open(_cache_dir())
        lib = _declare(lib)
        if lib.mf_kernel_version() != VERSION:
            raise OSError("kernel version mismatch")
        _lib = lib
        _status = f"compiled ({target}{note})"
    except Exception as exc:  # noqa: BLE001 - any failure means the Python loop
        _lib = None
        _status = f"unavailable, Python loop used: {exc}"
    return _lib


def status() -> str:
    """What the master's stepping loop is: the compiled kernel or why not."""
    load()
    return _status
