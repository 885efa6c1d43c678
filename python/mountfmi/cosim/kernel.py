"""The compiled stepping loop of the master (kernel.c), built on first use.

The master compiles its fixed-step communication step into a list of operations
(FMI calls and float copies, see kernel.c) and hands whole runs to this loop; results
are bitwise those of the Python loop, which stays the fallback.  The shared library is
compiled once per source digest with the system C compiler (``$CC``, else cc or gcc)
into a per-user cache (``$MOUNTFMI_CACHE``, else ``$XDG_CACHE_HOME/mountfmi`` or
``~/.cache/mountfmi``), written atomically so parallel sweep workers can race safely.
``MOUNTFMI_KERNEL=python`` disables it; no compiler means the Python loop, said in
`status()`.
"""
from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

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

_SOURCE = Path(__file__).with_name("kernel.c")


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


def _private_tmp() -> Path:
    """$TMPDIR/mountfmi-<uid>, created 0700 and refused unless it is ours alone: a
    shared library loaded from a folder others can write to would run their code."""
    d = Path(tempfile.gettempdir()) / f"mountfmi-{os.getuid()}"
    d.mkdir(mode=0o700, exist_ok=True)
    st = d.stat()
    if st.st_uid != os.getuid() or st.st_mode & 0o022:
        raise OSError(f"{d} is not private to this user")
    return d


def _cache_dir() -> Path:
    env = os.environ.get("MOUNTFMI_CACHE")
    if env:
        return Path(env)
    xdg = os.environ.get("XDG_CACHE_HOME")
    if xdg:
        return Path(xdg) / "mountfmi"
    try:
        return Path.home() / ".cache" / "mountfmi"
    except (RuntimeError, KeyError):   # no HOME and no passwd entry
        return _private_tmp()


def _compiler():
    for cand in (os.environ.get("CC"), "cc", "gcc"):
        if cand and shutil.which(cand):
            return shutil.which(cand)
    return None


def _build(target: Path) -> None:
    cc = _compiler()
    if cc is None:
        raise OSError("no C compiler (cc/gcc, or $CC) on PATH")
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=target.stem + "-", suffix=".so", dir=target.parent)
    os.close(fd)
    try:
        proc = subprocess.run([cc, *CFLAGS, "-o", tmp, str(_SOURCE)], capture_output=True,
                              text=True, timeout=120)
        if proc.returncode != 0:
            raise OSError(f"{Path(cc).name} failed: {proc.stderr.strip()[:400]}")
        os.replace(tmp, target)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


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
        src = _SOURCE.read_bytes()
        digest = hashlib.sha256(src + " ".join(CFLAGS).encode()).hexdigest()[:16]
        target = _cache_dir() / f"kernel-{digest}.so"
        if not target.exists():
            _build(target)
        try:
            lib = ctypes.CDLL(str(target))
        except OSError:      # a damaged cache entry: rebuild it once
            _build(target)
            lib = ctypes.CDLL(str(target))
        _lib = _declare(lib)
        if _lib.mf_kernel_version() != VERSION:
            raise OSError("kernel version mismatch")
        _status = f"compiled ({target})"
    except Exception as exc:  # noqa: BLE001 - any failure means the Python loop
        _lib = None
        _status = f"unavailable, Python loop used: {exc}"
    return _lib


def status() -> str:
    """What the master's stepping loop is: the compiled kernel or why not."""
    load()
    return _status
