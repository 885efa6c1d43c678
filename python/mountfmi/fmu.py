"""Loading FMUs safely, instantiating them through fmpy, and linearising them.

An FMU is a zip with native code that runs with the user's rights.  Before any of it is
loaded we check what can be checked from the outside: the file exists and is a zip, no
entry escapes the extraction folder, the modelDescription is XSD-valid and of a
supported FMI version, and the binary for this platform is there.  The master and the
experiments only ever get an FMU through `open_fmu`.

Loading is bounded: from the end record and central directory, before anything is
extracted or read, the entry count, the total uncompressed size and the size of
modelDescription.xml are checked against `Limits` (MAX_* below, or the
MOUNTFMI_FMU_MAX_* environment variables); entry names are normalised first ('./',
'//', '\\' -- so the entry checked is the entry extracted) and refused when absolute,
with a drive letter or ':', '..', NUL, too long, duplicated once normalised, links or
special files; only stored and deflate entries are accepted, none encrypted.  The
extraction inflates each entry itself and counts the bytes it writes against the size
the header declared and the FMU's budget, so a header that lies is caught where it lies.
Every refusal, damaged or truncated archives included, is an FMUError naming the FMU
(and the entry).  Each process extracts into its own $TMPDIR/mountfmi-fmus-*/ folder,
locked while it lives and removed when it ends; those of killed processes are reclaimed
by the next (see "extraction folders" below).

Linearisation uses the FMU's own directional derivatives (ME interface), so any FMU
with `providesDirectionalDerivative` gets an exact frequency response, closed form or not.

FMI 3.0 FMUs are instantiated through fmpy's FMU3Slave / FMU3Model behind `FMI3Instance`,
which offers the FMI 2-style methods (and, for code that calls the C functions directly,
fmi2-named entries in `_functions`) the harness uses, so callers need not know the version.
"""
from __future__ import annotations

import atexit
import ctypes
import dataclasses
import os
import posixpath
import re
import shutil
import socket
import stat
import struct
import tempfile
import threading
import time
import xml.etree.ElementTree as ET
import zipfile
import zlib
from pathlib import Path

import numpy as np

import fmpy
from fmpy import fmi2, fmi3, model_description
from fmpy.model_description import ModelDescription

__all__ = ["FMUError", "FMICallError", "LoadedFMU", "open_fmu", "check_archive", "read_entry", "Logger", "instantiate", "linearize",
           "Linearization", "PLATFORM", "PLATFORM3", "input_derivative_pairs", "FMI3Instance",
           "provides_directional_derivatives", "initialize", "set_parameters", "Limits",
           "remove_extractions", "reclaim_stale_extractions", "check_private_dir",
           "scratch_dir", "normalise_entry_name"]

PLATFORM = fmpy.platform  # e.g. "linux64" (FMI 2 binaries folder)
PLATFORM3 = fmpy.platform_tuple  # e.g. "x86_64-linux" (FMI 3 binaries folder)
_SHLIB = fmpy.sharedLibraryExtension


class FMUError(Exception):
    """An FMU that cannot be used, or an FMI call that failed; the message says which.
    The CLI exits 2 (the input) for an FMUError, 1 for its subclass FMICallError."""


class FMICallError(FMUError):
    """An FMI call of a loaded FMU that failed while computing (an error status during
    initialization or a step): the computation failed, not the FMU file (CLI: exit 1)."""


@dataclasses.dataclass
class LoadedFMU:
    """A checked and extracted FMU: everything the master needs, nothing loaded yet."""

    path: Path
    unzipdir: Path
    md: ModelDescription
    vr: dict[str, int]  # variable name -> value reference
    input_derivatives: dict[str, str]  # input -> input that is its derivative

    @property
    def identifier_cs(self) -> str | None:
        return self.md.coSimulation.modelIdentifier if self.md.coSimulation else None

    @property
    def identifier_me(self) -> str | None:
        return self.md.modelExchange.modelIdentifier if self.md.modelExchange else None

    @property
    def fmi_major(self) -> int:
        return int(self.md.fmiVersion.split(".")[0])

    def names(self, causality: str) -> list[str]:
        return [v.name for v in self.md.modelVariables if v.causality == causality]

    def _index(self) -> tuple[dict, dict]:
        """(name -> variable, array name -> elements), made once per FMU: the master
        asks for them at every parameter set (hundreds a curve)."""
        idx = self.__dict__.get("_idx")
        if idx is None:
            by_name = {v.name: v for v in self.md.modelVariables}
            sizes: dict[str, int] = {}
            for v in self.md.modelVariables:
                shape = getattr(v, "shape", None) or ()
                if shape:   # FMI 3: one array variable
                    sizes[v.name] = int(np.prod(shape))
            for name in by_name:   # FMI 2: the scalars name[1] ... name[n], counted from 1
                if name.endswith("[1]"):
                    base, n = name[:-3], 1
                    while f"{base}[{n + 1}]" in self.vr:
                        n += 1
                    if base not in by_name:
                        sizes[base] = n
            idx = self.__dict__["_idx"] = (by_name, sizes)
        return idx

    def variable(self, name: str):
        """The variable `name`; for an array in FMI 2 (scalars name[1] ... name[n]) its
        first element, which has the causality and attributes of them all."""
        by_name, _ = self._index()
        if name in by_name:
            return by_name[name]
        if self.array_size(name):
            return by_name[f"{name}[1]"]
        raise FMUError(f"{self.path.name} has no variable {name!r}")

    def has(self, name: str) -> bool:
        """Whether `name` is a variable, or an array of variables (FMI 2: name[1] ...)."""
        return name in self.vr or bool(self.array_size(name))

    def array_size(self, name: str) -> int | None:
        """Elements of the array variable `name` of a Modelica array: in FMI 3 one array
        variable (its Dimension), in FMI 2, which has no arrays, the scalars name[1] ...
        name[n]; None when `name` is no array."""
        return self._index()[1].get(name)

    def refs(self, name: str, value) -> tuple[list[int], list[float]]:
        """(value references, values) that set the variable `name` to `value`: a number,
        or for an array variable a sequence of all its elements (FMI 3: the array's value
        reference and its values in order; FMI 2: one scalar name[k] per element)."""
        size = self.array_size(name)
        if size is None:
            if name not in self.vr:
                raise FMUError(f"{self.path.name} has no variable {name!r}")
            if np.ndim(value) != 0:
                raise FMUError(f"{self.path.name}: {name} is a scalar, not an array "
                               f"(given {np.size(value)} values)")
            return [self.vr[name]], [float(value)]
        values = np.asarray(value, dtype=float)
        if values.ndim != 1 or values.size != size:
            raise FMUError(f"{self.path.name}: {name} is an array of {size} values; given "
                           f"{'a scalar' if values.ndim == 0 else f'{values.size} values'}")
        if name in self.vr:  # FMI 3: one array variable
            return [self.vr[name]], [float(x) for x in values]
        return ([self.vr[f"{name}[{k + 1}]"] for k in range(size)], [float(x) for x in values])


# ------------------------------------------------------------------ limits of a loadable FMU
#
# An FMU is refused, from its central directory and before anything is extracted or read,
# when it exceeds one of these; each can be raised (or lowered) with the environment
# variable next to it (a number of bytes or characters, optionally with a K, M or G suffix
# for KiB, MiB, GiB).  The defaults are far above any real FMU (the shipped ones have 25-27
# entries, stored, under 3 MB uncompressed and modelDescriptions under 400 KB, for 5
# platforms) and far below what fills a disk or the memory.
MAX_BYTES = 512 * 2**20              # MOUNTFMI_FMU_MAX_BYTES: total uncompressed size
MAX_ENTRIES = 10_000                 # MOUNTFMI_FMU_MAX_ENTRIES: entries in the zip
MAX_MODEL_DESCRIPTION_BYTES = 64 * 2**20  # MOUNTFMI_FMU_MAX_MD_BYTES: modelDescription.xml
MAX_NAME_CHARS = 1024                # MOUNTFMI_FMU_MAX_NAME: an entry's normalised name
NAME_COMPONENT_BYTES = 255           # one folder or file name (the file systems' NAME_MAX)
CD_BYTES_PER_ENTRY = 4096            # central directory bytes read per allowed entry
#: The zip compression methods an FMU may use: stored and deflate, the two that FMU
#: exporters write and that every importer reads (minizip in the FMI Library, fmpy,
#: tools' own unzippers).  bzip2 and lzma, which Python's zipfile would read, are refused
#: all the same, as are deflate64, zstd, ... and encrypted entries.
COMPRESSION_METHODS = {zipfile.ZIP_STORED: "stored", zipfile.ZIP_DEFLATED: "deflate"}
_METHOD_NAMES = {1: "shrink", 6: "implode", 9: "deflate64", 12: "bzip2", 14: "lzma",
                 93: "zstd", 95: "xz", 97: "wavpack", 98: "ppmd", 99: "AES encryption"}
_ENV = {"max_bytes": ("MOUNTFMI_FMU_MAX_BYTES", "MAX_BYTES"),
        "max_entries": ("MOUNTFMI_FMU_MAX_ENTRIES", "MAX_ENTRIES"),
        "max_md_bytes": ("MOUNTFMI_FMU_MAX_MD_BYTES", "MAX_MODEL_DESCRIPTION_BYTES"),
        "max_name": ("MOUNTFMI_FMU_MAX_NAME", "MAX_NAME_CHARS")}


@dataclasses.dataclass(frozen=True)
class Limits:
    max_bytes: int
    max_entries: int
    max_md_bytes: int
    max_name: int

    @classmethod
    def current(cls) -> "Limits":
        """The module constants, overridden by the environment variables (read each time)."""
        values = {}
        for field, (var, const) in _ENV.items():
            raw = os.environ.get(var, "").strip()
            if not raw:
                values[field] = int(globals()[const])
                continue
            m = re.fullmatch(r"(\d+)\s*([KMG]?)(?:i?B)?", raw, re.IGNORECASE)
            if not m or int(m.group(1)) <= 0:
                raise FMUError(f"{var}={raw!r} is not a positive whole number (of bytes or "
                               f"characters, optionally with K, M or G); the default is "
                               f"{globals()[const]}")
            values[field] = int(m.group(1)) * 1024 ** " KMG".index((m.group(2) or " ").upper())
        return cls(**values)


def _size(n: int) -> str:
    return f"{n} bytes" if n < 2**20 else f"{n / 2**20:.1f} MiB"


# ---------------------------------------------------------------- extraction folders
#
# Each process extracts into its own $TMPDIR/mountfmi-fmus-XXXXXXXX/ folder.  The folder
# holds a lock file, `.owner` (the process id and host), locked (flock) for as long as the
# process lives; the folder is removed when the process ends normally -- atexit, and
# multiprocessing's finalizers, which process-pool and Dask worker processes run although
# they skip atexit -- and `remove_extractions()` removes it on request (the sweep's pool
# workers call it before they leave because their parent died).  A process that was killed
# leaves its folder behind with the lock released: the next process that extracts an FMU
# removes every such folder of this user (`reclaim_stale_extractions`).

ROOT_PREFIX = "mountfmi-fmus-"
OWNER_FILE = ".owner"
#: A folder without a lock file (left by an older version, or one being created) is only
#: reclaimed when it has not changed for this long.
STALE_UNLOCKED_AGE = 3600.0
_DASK_PREFIX = "mountfmi-dask-fmus-"

try:
    import fcntl
except ImportError:  # Windows: no reclaiming of other processes' folders
    fcntl = None

_root_lock = threading.RLock()
_root: Path | None = None
_root_pid: int | None = None
_root_fd: int | None = None
_registered_pid: int | None = None
_closing_pid: int | None = None


def check_private_dir(path: str | os.PathLike) -> str | None:
    """None if `path` is a directory -- not a symbolic link, which is never followed
    here -- that is ours alone (`cache.check_private`: our owner, not group- or
    world-writable); else why not, in words."""
    path = Path(path)
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return "does not exist"
    except OSError as exc:
        return f"cannot be examined ({exc.strerror})"
    if stat.S_ISLNK(st.st_mode):
        return "is a symbolic link"
    if not stat.S_ISDIR(st.st_mode):
        return "is not a directory"
    if hasattr(os, "geteuid"):
        from . import cache
        try:
            cache.check_private(path, st)
        except cache.UnsafePathError as exc:
            return exc.problem or str(exc)
    return None


def _pid_alive(pid: int) -> bool:
    if pid <= 0:
        return False
    if os.name == "nt":
        return True   # cannot tell safely (os.kill would terminate it): assume alive
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True
    try:  # a killed process its parent has not reaped yet is a zombie: gone all the same
        with open(f"/proc/{pid}/stat", "rb") as fh:
            state = fh.read().rpartition(b")")[2].split()[0]
        return state not in (b"Z", b"X")
    except (OSError, IndexError):
        return True


def _stale(folder: Path, st: os.stat_result) -> bool:
    """Whether `folder` (a directory of this user) was left by a process that is gone."""
    try:
        fd = os.open(folder / OWNER_FILE, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0))
    except FileNotFoundError:
        return time.time() - st.st_mtime > STALE_UNLOCKED_AGE
    except OSError:
        return False
    try:
        if fcntl is None:
            return False
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            return False   # locked: its process is alive
        try:
            fields = os.read(fd, 256).decode(errors="replace").split()
        except OSError:
            fields = []
        if len(fields) < 2 or not fields[0].isdigit():
            # being created (the lock file is written right after the folder) or damaged
            return time.time() - st.st_mtime > STALE_UNLOCKED_AGE
        if fields[1] != socket.gethostname():
            return False   # another machine's folder on a shared $TMPDIR: its lock is not ours to judge
        return not _pid_alive(int(fields[0]))
    finally:
        os.close(fd)


def reclaim_stale_extractions(tmpdir: str | os.PathLike | None = None) -> list[Path]:
    """Remove this user's extraction folders in `tmpdir` (default $TMPDIR) whose owning
    process is gone (lock released and pid dead; or no lock file and older than
    STALE_UNLOCKED_AGE), and Dask workers' half-written FMU folders older than that.
    Returns the folders removed."""
    tmp = Path(tmpdir) if tmpdir is not None else Path(tempfile.gettempdir())
    removed = []
    try:
        entries = list(os.scandir(tmp))
    except OSError:
        return removed
    for entry in entries:
        name = entry.name
        ours = name.startswith(ROOT_PREFIX)
        partial = name.startswith(_DASK_PREFIX) and "." in name[len(_DASK_PREFIX):]
        if not (ours or partial):
            continue
        folder = Path(entry.path)
        if _root is not None and folder == _root:
            continue
        if check_private_dir(folder) is not None:
            continue   # not a directory of ours: never touched
        try:
            st = os.lstat(folder)
            stale = (_stale(folder, st) if ours
                     else time.time() - st.st_mtime > STALE_UNLOCKED_AGE)
        except OSError:
            continue
        if stale:
            shutil.rmtree(folder, ignore_errors=True)
            if not folder.exists():
                removed.append(folder)
    return removed


def _extraction_root() -> Path:
    """This process's extraction folder, created (and stale ones reclaimed) on first use;
    a forked child gets its own."""
    global _root, _root_pid, _root_fd
    with _root_lock:
        if _root is not None and _root_pid == os.getpid() and _root.is_dir():
            return _root
        if _closing_pid == os.getpid():
            raise FMUError("this process is ending: no more FMUs are extracted")
        if _root_pid != os.getpid():
            _root, _root_fd = None, None   # the parent's: left to the parent
        tmp = Path(tempfile.gettempdir())
        reclaim_stale_extractions(tmp)
        try:
            root = Path(tempfile.mkdtemp(prefix=ROOT_PREFIX, dir=tmp))
            fd = os.open(root / OWNER_FILE, os.O_RDWR | os.O_CREAT | os.O_EXCL
                         | getattr(os, "O_NOFOLLOW", 0), 0o600)
        except OSError as exc:
            raise FMUError(f"cannot create a folder to extract FMUs in {tmp}: "
                           f"{exc.strerror or exc}") from None
        if fcntl is not None:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX)
            except OSError:
                pass   # a file system without locks: the pid alone marks the owner
        os.write(fd, f"{os.getpid()} {socket.gethostname()}\n".encode())
        _root, _root_pid, _root_fd = root, os.getpid(), fd
        global _registered_pid
        if _registered_pid != os.getpid():
            _registered_pid = os.getpid()
            atexit.register(remove_extractions)
            import multiprocessing.util
            # run by multiprocessing's worker processes (process pools, Dask's nanny) when
            # they end: they leave by os._exit, which skips atexit
            multiprocessing.util.Finalize(None, remove_extractions, exitpriority=0)
        return root


def remove_extractions(final: bool = True) -> None:
    """Remove this process's extraction folder (if it made one), and forget the FMUs
    extracted there.  Safe to call more than once, from atexit, a finalizer or another
    thread: it waits (a few seconds at most) for an extraction in progress, and when
    `final` (the process is ending) later extractions in this process are refused, so
    no new folder appears between this call and the exit."""
    global _root, _root_fd, _closing_pid
    locks = [lk for lk in (_cache_lock, _root_lock) if lk.acquire(timeout=5)]
    try:
        if final:
            _closing_pid = os.getpid()
        root, fd = _root, _root_fd
        if root is None or _root_pid != os.getpid():
            return
        _root, _root_fd = None, None
        for key in [k for k, v in _cache.items() if Path(v.unzipdir).parent == root]:
            _cache.pop(key, None)
        shutil.rmtree(root, ignore_errors=True)
        if fd is not None:
            try:
                os.close(fd)
            except OSError:
                pass
    finally:
        for lk in reversed(locks):
            lk.release()


def scratch_dir(prefix: str) -> Path:
    """A new private folder inside this process's extraction folder (removed with it)."""
    return Path(tempfile.mkdtemp(prefix=prefix, dir=_extraction_root()))


_cache: dict[tuple, LoadedFMU] = {}
_cache_lock = threading.RLock()


# ----------------------------------------------------------------------- zip checking

class _Refused(Exception):
    """An entry name that cannot be extracted: the reason, in words."""


def normalise_entry_name(raw: str, max_name: int = MAX_NAME_CHARS) -> str | None:
    """The name an archive entry is extracted under: backslashes read as '/', empty and
    '.' components dropped (so './modelDescription.xml' and 'binaries/linux64/./X.so'
    are the names they would replace).  None for the archive's root folder ('./').
    Raises _Refused for absolute names, drive letters or ':', '..', NUL characters,
    over-long names or components."""
    if "\0" in raw:
        raise _Refused("contains a NUL character")
    s = raw.replace("\\", "/")
    if s.startswith("/"):
        raise _Refused("is an absolute path and would escape the extraction folder")
    if ":" in s:
        raise _Refused("has a drive letter or ':' and could escape the extraction folder")
    parts = [p for p in s.split("/") if p not in ("", ".")]
    if ".." in parts:
        raise _Refused("contains '..' and would escape the extraction folder")
    if not parts:
        if s.endswith("/") or s in ("", "."):
            return None
        raise _Refused("has an empty name")
    for p in parts:
        if len(p.encode("utf-8", "surrogateescape")) > NAME_COMPONENT_BYTES:
            raise _Refused(f"has a file or folder name longer than {NAME_COMPONENT_BYTES} "
                           "bytes")
    norm = posixpath.normpath("/".join(parts))
    if len(norm) > max_name:
        raise _Refused(f"is {len(norm)} characters long, more than the limit of {max_name} "
                       "(MOUNTFMI_FMU_MAX_NAME)")
    return norm


@dataclasses.dataclass
class _Entry:
    info: zipfile.ZipInfo
    name: str          # normalised
    is_dir: bool


def _precheck_central_directory(fp, fname: str, limits: Limits) -> None:
    """Entry count and central directory size from the end record, before zipfile parses
    (and builds an object for) every record."""
    try:
        endrec = zipfile._EndRecData(fp)
        i_total, i_size = zipfile._ECD_ENTRIES_TOTAL, zipfile._ECD_SIZE
        i_offset, i_loc, i_sig = zipfile._ECD_OFFSET, zipfile._ECD_LOCATION, zipfile._ECD_SIGNATURE
    except AttributeError:   # a zipfile without these internals: the checks after parsing remain
        return
    if not endrec:
        raise FMUError(f"{fname} is not an FMU (not a zip archive, or a truncated one: no end "
                       "of central directory record)")
    total, size_cd = endrec[i_total], endrec[i_size]
    if total > limits.max_entries:
        raise FMUError(f"{fname} has {total} entries, more than the limit of "
                       f"{limits.max_entries} (MOUNTFMI_FMU_MAX_ENTRIES); refusing to open it")
    if size_cd > limits.max_entries * CD_BYTES_PER_ENTRY:
        raise FMUError(f"{fname}: its central directory is {_size(size_cd)}, more than "
                       f"{limits.max_entries} entries need; refusing to open it")
    # count the records themselves (zipfile reads records until the directory's size, not
    # the count the end record states)
    concat = endrec[i_loc] - size_cd - endrec[i_offset]
    if endrec[i_sig] == zipfile.stringEndArchive64:
        concat -= zipfile.sizeEndCentDir64 + zipfile.sizeEndCentDir64Locator
    start = endrec[i_offset] + concat
    if start < 0:
        raise FMUError(f"{fname} is a damaged zip archive (bad central directory offset)")
    fp.seek(start)
    data = fp.read(size_cd)
    pos, n = 0, 0
    while pos + 46 <= len(data):
        if data[pos:pos + 4] != zipfile.stringCentralDir:
            break
        nlen, elen, clen = struct.unpack_from("<HHH", data, pos + 28)
        pos += 46 + nlen + elen + clen
        n += 1
        if n > limits.max_entries:
            raise FMUError(f"{fname} has more than {limits.max_entries} entries, the limit "
                           "(MOUNTFMI_FMU_MAX_ENTRIES); refusing to open it")


def _checked_entries(z: zipfile.ZipFile, fname: str, limits: Limits,
                     model_description: bool = True) -> dict[str, _Entry]:
    """Every entry, normalised and checked; refusals name the FMU and the entry.  The
    same rules serve SSP files (cosim.ssp, `model_description=False`: no
    modelDescription.xml required), which reword the FMUError as theirs."""
    infos = z.infolist()
    if len(infos) > limits.max_entries:
        raise FMUError(f"{fname} has {len(infos)} entries, more than the limit of "
                       f"{limits.max_entries} (MOUNTFMI_FMU_MAX_ENTRIES); refusing to open it")
    entries: dict[str, _Entry] = {}
    first: dict[str, str] = {}
    total = 0
    for info in infos:
        raw = info.orig_filename

        def refuse(reason, raw=raw):
            raise FMUError(f"{fname}: archive entry {raw!r} {reason}; refusing to extract "
                           "this FMU")
        try:
            norm = normalise_entry_name(raw, limits.max_name)
        except _Refused as why:
            refuse(str(why))
        kind = (info.external_attr >> 16) & 0o170000
        if kind == stat.S_IFLNK:
            refuse("is a symbolic link")
        if kind in (stat.S_IFIFO, stat.S_IFCHR, stat.S_IFBLK, stat.S_IFSOCK):
            refuse("is a device, pipe or socket, not a file")
        if info.flag_bits & 0x1 or info.flag_bits & 0x40 or info.compress_type == 99:
            refuse("is encrypted (FMUs cannot be)")
        if info.compress_type not in COMPRESSION_METHODS:
            m = info.compress_type
            refuse(f"uses compression method {m} ({_METHOD_NAMES.get(m, 'unknown')}); FMUs "
                   "may use only stored (0) or deflate (8)")
        is_dir = raw.replace("\\", "/").endswith("/")
        if norm is None:
            if info.file_size:
                refuse("is the archive's root folder but has content")
            continue
        if is_dir and info.file_size:
            refuse("is a folder but has content")
        if norm in first:
            raise FMUError(f"{fname}: archive entries {first[norm]!r} and {raw!r} are the same "
                           f"file {norm!r} once normalised; refusing to extract this FMU")
        first[norm] = raw
        if info.file_size > limits.max_bytes:
            refuse(f"is {_size(info.file_size)} uncompressed, more than the limit of "
                   f"{_size(limits.max_bytes)} (MOUNTFMI_FMU_MAX_BYTES)")
        total += info.file_size
        entries[norm] = _Entry(info, norm, is_dir)
    if total > limits.max_bytes:
        raise FMUError(f"{fname} is {_size(total)} uncompressed, more than the limit of "
                       f"{_size(limits.max_bytes)} (MOUNTFMI_FMU_MAX_BYTES); refusing to "
                       "extract it")
    files = {n for n, e in entries.items() if not e.is_dir}
    for n in files:
        parent = n.rpartition("/")[0]
        while parent:
            if parent in files:
                raise FMUError(f"{fname}: archive entry {first[parent]!r} is a file and also "
                               f"the folder of {first[n]!r}; refusing to extract this FMU")
            parent = parent.rpartition("/")[0]
    if not model_description:
        return entries
    md = entries.get("modelDescription.xml")
    if md is None or md.is_dir:
        raise FMUError(f"{fname} has no modelDescription.xml")
    if md.info.file_size > limits.max_md_bytes:
        raise FMUError(f"{fname}: modelDescription.xml is {_size(md.info.file_size)}, more "
                       f"than the limit of {_size(limits.max_md_bytes)} "
                       "(MOUNTFMI_FMU_MAX_MD_BYTES); refusing to read it")
    return entries


_CHUNK = 1 << 20


class _Budget:
    """Bytes still allowed to be written for this FMU (the total limit)."""

    def __init__(self, limit: int):
        self.limit, self.left = limit, limit


def _extract_entry(fp, entry: _Entry, dest: Path, fname: str, budget: _Budget) -> None:
    """Write one entry under dest, decompressing it ourselves: the bytes written are
    counted against the entry's declared size and the FMU's budget, the stream must end
    exactly there with the declared CRC, so a lying header gets no further than its lie."""
    target = dest.joinpath(*entry.name.split("/"))
    if entry.is_dir:
        target.mkdir(parents=True, exist_ok=True)
        return
    target.parent.mkdir(parents=True, exist_ok=True)
    with open(target, "xb") as out:
        _inflate_entry(fp, entry, fname, budget, out.write)


def _inflate_entry(fp, entry: _Entry, fname: str, budget: _Budget, sink) -> None:
    """Decompress one (file) entry into `sink(bytes)` with every check of _extract_entry:
    FMUError naming the FMU and the entry on any damage, encryption or lie."""
    info = entry.info

    def damaged(why):
        raise FMUError(f"{fname} is a damaged zip archive: entry {info.orig_filename!r} "
                       f"{why}")
    fp.seek(info.header_offset)
    head = fp.read(zipfile.sizeFileHeader)
    if len(head) != zipfile.sizeFileHeader or head[:4] != zipfile.stringFileHeader:
        damaged("has no local header where the central directory says")
    flags, = struct.unpack_from("<H", head, 6)
    nlen, elen = struct.unpack_from("<HH", head, 26)
    if flags & 0x1:
        raise FMUError(f"{fname}: archive entry {info.orig_filename!r} is encrypted (FMUs "
                       "cannot be); refusing to extract this FMU")
    local_name = fp.read(nlen)
    encoding = "utf-8" if info.flag_bits & 0x800 else "cp437"   # as zipfile reads it
    if local_name.decode(encoding, errors="replace") != info.orig_filename:
        damaged(f"has another name in its local header ({local_name[:80]!r})")
    fp.seek(elen, os.SEEK_CUR)
    left_in = info.compress_size
    written, crc = 0, 0
    inflate = zlib.decompressobj(-15) if info.compress_type == zipfile.ZIP_DEFLATED else None
    if inflate is None and info.compress_size != info.file_size:
        damaged("is stored with a compressed size different from its size")
    def emit(data):
        nonlocal written, crc
        if not data:
            return
        written += len(data)
        budget.left -= len(data)
        if written > info.file_size:
            raise FMUError(f"{fname}: archive entry {info.orig_filename!r} inflates to "
                           f"more than the {_size(info.file_size)} its header declares; "
                           "refusing to extract this FMU")
        if budget.left < 0:
            raise FMUError(f"{fname} inflates to more than the limit of "
                           f"{_size(budget.limit)} (MOUNTFMI_FMU_MAX_BYTES); refusing "
                           "to extract it")
        crc = zlib.crc32(data, crc)
        sink(data)
    while left_in > 0:
        chunk = fp.read(min(left_in, _CHUNK))
        if not chunk:
            damaged("is cut short (the file is truncated)")
        left_in -= len(chunk)
        if inflate is None:
            emit(chunk)
            continue
        while chunk:
            try:
                emit(inflate.decompress(chunk, _CHUNK))
            except zlib.error as exc:
                damaged(f"does not inflate ({exc})")
            chunk = inflate.unconsumed_tail
        while not inflate.eof:   # drain what the last input left in zlib
            data = inflate.decompress(b"", _CHUNK)
            if not data:
                break
            emit(data)
    if inflate is not None and not inflate.eof:
        damaged("ends before its deflate stream does")
    if written != info.file_size:
        damaged(f"holds {written} bytes, not the {info.file_size} its header declares")
    if crc != info.CRC:
        damaged("has a bad CRC-32")


def _extract(fp, entries, dest: Path, fname: str, budget: _Budget) -> None:
    for e in entries:
        try:
            _extract_entry(fp, e, dest, fname, budget)
        except FileExistsError:
            raise FMUError(f"{fname}: archive entry {e.info.orig_filename!r} collides with "
                           "another entry on this file system (names differing only in "
                           "case?); refusing to extract this FMU") from None
        except OSError as exc:
            raise FMUError(f"{fname}: cannot extract {e.info.orig_filename!r} to {dest}: "
                           f"{exc.strerror or exc}") from None


def input_derivative_pairs(md_xml: bytes, md: ModelDescription) -> dict[str, str]:
    """Which input is the time derivative of which: from the MountFMI vendor annotation
    (FMI 2 VendorAnnotations/Tool, FMI 3 Annotations/Annotation type="MountFMI"), else by
    the naming convention s_X / v_X (position / velocity)."""
    pairs = {}
    try:
        root = ET.fromstring(md_xml)
        for tool in root.iter("Tool"):
            if tool.get("name") == "MountFMI":
                for el in tool.iter("InputDerivative"):
                    pairs[el.get("input")] = el.get("derivative")
        for ann in root.iter("Annotation"):
            if ann.get("type") == "MountFMI":
                for el in ann.iter("InputDerivative"):
                    pairs[el.get("input")] = el.get("derivative")
    except ET.ParseError:
        pass
    if pairs:
        return pairs
    inputs = {v.name for v in md.modelVariables if v.causality == "input"}
    for n in inputs:
        if n.startswith("s_") and "v_" + n[2:] in inputs:
            pairs[n] = "v_" + n[2:]
        elif n == "s" and "v" in inputs:
            pairs[n] = "v"
    return pairs


def _open_checked(fp, path: Path, limits: Limits) -> dict:
    """The checked entries of the FMU open as `fp` (FMUError naming it on any refusal)."""
    return _checked_entries(open_zip(fp, path, limits), path.name, limits)


def open_zip(fp, path: Path, limits: Limits) -> zipfile.ZipFile:
    """The archive open as `fp` after the central-directory limits: FMUError naming it
    when it is no zip archive or a damaged one (cosim.ssp reuses it for SSP files)."""
    fname = path.name
    try:
        _precheck_central_directory(fp, fname, limits)
        fp.seek(0)
        return zipfile.ZipFile(fp)
    except FMUError:
        raise
    except zipfile.BadZipFile as exc:
        if not zipfile.is_zipfile(path):
            raise FMUError(f"{fname} is not an FMU (not a zip archive, or a "
                           "truncated one)") from None
        raise FMUError(f"{fname} is a damaged zip archive: {exc}") from None
    except Exception as exc:  # noqa: BLE001 - zipfile raises many kinds on damage
        raise FMUError(f"{fname} is a damaged zip archive: "
                       f"{type(exc).__name__}: {exc}") from None


def _open_file(path: Path):
    try:
        return open(path, "rb")
    except OSError as exc:
        raise FMUError(f"{path.name}: cannot read it: {exc.strerror or exc}") from None


def check_archive(path: str | os.PathLike) -> None:
    """Make every archive check of `open_fmu` (limits, names, compression, encryption,
    sizes, CRCs: each entry inflated and discarded) without extracting anything:
    FMUError naming the FMU.  For a verb that must refuse a damaged FMU before work."""
    path = Path(path)
    limits = Limits.current()
    with _open_file(path) as fp:
        entries = _open_checked(fp, path, limits)
        budget = _Budget(limits.max_bytes)
        for e in entries.values():
            if not e.is_dir:
                _inflate_entry(fp, e, path.name, budget, lambda data: None)


def read_entry(path: str | os.PathLike, name: str = "modelDescription.xml") -> bytes:
    """One entry of an FMU (default its modelDescription.xml) read through the checks of
    `open_fmu`, so a damaged, encrypted or oversized archive is an FMUError naming it
    rather than zipfile's RuntimeError or NotImplementedError."""
    path = Path(path)
    limits = Limits.current()
    with _open_file(path) as fp:
        entries = _open_checked(fp, path, limits)
        e = entries.get(name)
        if e is None or e.is_dir:
            raise FMUError(f"{path.name} has no {name}")
        parts = []
        _inflate_entry(fp, e, path.name, _Budget(limits.max_bytes), parts.append)
    return b"".join(parts)


def open_fmu(path: str | os.PathLike, need: str = "cs") -> LoadedFMU:
    """Check and extract an FMU (cached by path, size and mtime).

    `need` is "cs", "me" or "any": the interface the caller will instantiate.
    Every refusal is an FMUError naming the FMU (and the archive entry, where one is at
    fault): limits (see `Limits`), names, links, compression, encryption, damage, the
    modelDescription and the binary for this platform are all checked before any native
    code could be loaded.
    """
    path = Path(path)
    if not path.exists():
        raise FMUError(f"FMU not found: {path}")
    if not path.is_file():
        raise FMUError(f"{path} is not a file")
    limits = Limits.current()
    try:
        st = path.stat()
        key = (str(path.resolve()), st.st_size, st.st_mtime_ns, need, limits)
    except OSError as exc:
        raise FMUError(f"{path.name}: cannot read it: {exc.strerror or exc}") from None
    with _cache_lock:
        hit = _cache.get(key)
        if hit is not None and Path(hit.unzipdir, "modelDescription.xml").is_file():
            return hit
        loaded = _open_uncached(path, need, limits)
        _cache[key] = loaded
        return loaded


def _open_uncached(path: Path, need: str, limits: Limits) -> LoadedFMU:
    fname = path.name
    try:
        fp = open(path, "rb")
    except OSError as exc:
        raise FMUError(f"{fname}: cannot read it: {exc.strerror or exc}") from None
    dest = None
    try:
        with fp:
            entries = _open_checked(fp, path, limits)
            budget = _Budget(limits.max_bytes)
            dest = Path(tempfile.mkdtemp(prefix=_safe_stem(path) + "-", dir=_extraction_root()))
            # the modelDescription first: validated before anything else is written
            _extract(fp, [entries["modelDescription.xml"]], dest, fname, budget)
            md_xml = (dest / "modelDescription.xml").read_bytes()
            try:
                md = fmpy.read_model_description(str(dest), validate=True)
            except Exception as exc:  # noqa: BLE001 - fmpy/lxml raise many kinds
                first = (str(exc).splitlines() or [type(exc).__name__])[0]
                raise FMUError(f"{fname}: invalid modelDescription.xml: {first}") from None
            if md.fmiVersion not in ("2.0", "3.0"):
                raise FMUError(f"{fname}: FMI version {md.fmiVersion} is not supported "
                               "(2.0 and 3.0 are)")
            kinds = {"cs": [md.coSimulation], "me": [md.modelExchange],
                     "any": [md.coSimulation, md.modelExchange]}[need]
            kinds = [k for k in kinds if k is not None]
            if not kinds:
                raise FMUError(f"{fname} does not provide "
                               f"{'Co-Simulation' if need == 'cs' else 'Model Exchange'}")
            platform = PLATFORM if md.fmiVersion == "2.0" else PLATFORM3
            for k in kinds:
                binary = f"binaries/{platform}/{k.modelIdentifier}{_SHLIB}"
                e = entries.get(binary)
                if e is None or e.is_dir:
                    raise FMUError(f"{fname} has no binary for this platform ({binary})")
            _extract(fp, [e for n, e in entries.items() if n != "modelDescription.xml"],
                     dest, fname, budget)
            if md.fmiVersion == "3.0" and (dest / "sources" / "buildDescription.xml").is_file():
                try:
                    md.buildConfigurations = model_description.read_build_description(
                        str(dest), validate=True)
                except Exception as exc:  # noqa: BLE001
                    first = (str(exc).splitlines() or [type(exc).__name__])[0]
                    raise FMUError(f"{fname}: invalid sources/buildDescription.xml: "
                                   f"{first}") from None
    except BaseException:
        if dest is not None:
            shutil.rmtree(dest, ignore_errors=True)
        raise
    vr = {v.name: v.valueReference for v in md.modelVariables}
    return LoadedFMU(path, dest, md, vr, input_derivative_pairs(md_xml, md))


def _safe_stem(path: Path) -> str:
    stem = re.sub(r"[^A-Za-z0-9_.+-]", "_", path.stem)[:64]
    return stem or "fmu"


class Logger:
    """Collects one instance's log messages so errors are reported in the FMU's words.

    fmpy's native logger proxy (which formats printf arguments) forwards to one
    process-global callback, so with several instances every message would land in the
    Logger created last; this logger passes its own ctypes callback instead.  The
    MountFMI runtime formats its messages itself and escapes '%' as '%%', so un-escaping
    is all that is left; an FMU that passes real printf arguments shows its format string.
    """

    def __init__(self):
        self.messages: list[str] = []
        self._c = fmi2.fmi2CallbackLoggerTYPE(self._log)

    def _log(self, env, instance, status, category, message):
        text = message.decode(errors="replace") if message else ""
        self.messages.append(text.replace("%%", "%"))

    def callbacks(self) -> fmi2.fmi2CallbackFunctions:
        cb = fmi2.fmi2CallbackFunctions()
        cb.logger = self._c
        cb.allocateMemory = fmi2.fmi2CallbackAllocateMemoryTYPE(fmi2.calloc)
        cb.freeMemory = fmi2.fmi2CallbackFreeMemoryTYPE(fmi2.free)
        self._cb = cb  # keep alive as long as the instance
        return cb

    def fmi3_callback(self):
        """The FMI 3 logMessage callback (a Python function; fmpy wraps it): the same
        collection as the FMI 2 logger, without instance name."""
        def log_message(env, status, category, message):
            self._log(env, None, status, category, message)
        return log_message

    def last(self) -> str:
        return self.messages[-1] if self.messages else "(no message from the FMU)"


class FMI3Instance:
    """An fmpy FMU3Slave / FMU3Model behind the FMI 2-style interface of fmpy's
    FMU2Slave / FMU2Model that the harness uses.

    * `setupExperiment` only records tolerance, start and stop time; FMI 3 passes them to
      `enterInitializationMode`, which the adapter does.
    * `setReal` / `getReal` are fmi3SetFloat64 / fmi3GetFloat64 (every MountFMI variable is
      a Float64 with the same value reference as in the FMI 2 variant).
    * `doStep(t, h)` returns fmi2OK like FMU2Slave.doStep; the FMI 3 outputs are in
      `last_do_step` (eventHandlingNeeded, terminateSimulation, earlyReturn,
      lastSuccessfulTime).
    * FMI 3 Co-Simulation has no input derivatives: `setRealInputDerivatives` raises
      FMUError, and so would fmi2SetRealInputDerivatives in `_functions` fail (status
      fmi2Error with a logged message).  Inputs are held constant over each doStep.
    * `_functions` maps the fmi2 names that code calling the C functions directly uses
      (fmi2DoStep, fmi2SetReal, fmi2GetReal, fmi2GetRealOutputDerivatives, fmi2GetFMUstate,
      fmi2SetFMUstate, fmi2FreeFMUstate, fmi2Reset, ...) to shims with the fmi2 C
      argument lists over the fmi3 functions; they return the status like ctypes does.
    * Anything else is forwarded to the fmpy object (getFloat64, updateDiscreteStates...).
    """

    fmi_version = 3

    def __init__(self, fmu3, kind: str, logger: "Logger"):
        self._fmu = fmu3
        self.kind = kind
        self.component = fmu3.component
        self.mountfmi_logger = logger
        self._experiment = {"tolerance": None, "startTime": 0.0, "stopTime": None}
        self.last_do_step = None
        self._functions = self._fmi2_shims(fmu3._functions)

    def __getattr__(self, name):
        return getattr(self._fmu, name)

    # -- the fmi2-named C entry points --------------------------------------------------
    def _fmi2_shims(self, raw) -> dict:
        f = dict(raw)
        ev, term, early = fmi3.fmi3Boolean(), fmi3.fmi3Boolean(), fmi3.fmi3Boolean()
        last = fmi3.fmi3Float64()
        logger = self.mountfmi_logger

        def do_step(c, t, h, noset=1):
            return raw["fmi3DoStep"](c, t, h, bool(noset), ctypes.byref(ev), ctypes.byref(term),
                                     ctypes.byref(early), ctypes.byref(last))

        def set_real(c, vr, n, values):
            return raw["fmi3SetFloat64"](c, vr, n, values, n)

        def get_real(c, vr, n, values):
            return raw["fmi3GetFloat64"](c, vr, n, values, n)

        def set_input_derivatives(c, vr, n, order, values):
            logger.messages.append("fmi2SetRealInputDerivatives: not available in FMI 3 "
                                   "Co-Simulation (inputs are held over each doStep)")
            return fmi3.fmi3Error

        f.update({
            "fmi2DoStep": do_step, "fmi2SetReal": set_real, "fmi2GetReal": get_real,
            "fmi2SetRealInputDerivatives": set_input_derivatives,
            "fmi2GetFMUstate": raw["fmi3GetFMUState"], "fmi2SetFMUstate": raw["fmi3SetFMUState"],
            "fmi2FreeFMUstate": raw["fmi3FreeFMUState"], "fmi2Reset": raw["fmi3Reset"],
            "fmi2Terminate": raw["fmi3Terminate"], "fmi2FreeInstance": raw["fmi3FreeInstance"],
            "fmi2ExitInitializationMode": raw["fmi3ExitInitializationMode"],
        })
        if "fmi3GetOutputDerivatives" in raw:
            f["fmi2GetRealOutputDerivatives"] = (
                lambda c, vr, n, order, values:
                raw["fmi3GetOutputDerivatives"](c, vr, n, order, values, n))
        return f

    # -- FMI 2-style methods -----------------------------------------------------------
    def setupExperiment(self, tolerance=None, startTime=0.0, stopTime=None):
        self._experiment = {"tolerance": tolerance, "startTime": startTime, "stopTime": stopTime}
        return fmi3.fmi3OK

    def enterInitializationMode(self):
        return self._fmu.enterInitializationMode(**self._experiment)

    def exitInitializationMode(self):
        return self._fmu.exitInitializationMode()

    def setReal(self, vr, value):
        return self._fmu.setFloat64(list(vr), list(value))

    def getReal(self, vr):
        return self._fmu.getFloat64(list(vr))

    def doStep(self, currentCommunicationPoint, communicationStepSize,
               noSetFMUStatePriorToCurrentPoint=True):
        if self.kind != "cs":
            raise FMUError("doStep: this is a Model Exchange instance")
        self.last_do_step = self._fmu.doStep(currentCommunicationPoint, communicationStepSize,
                                             noSetFMUStatePriorToCurrentPoint)
        return fmi3.fmi3OK

    def setRealInputDerivatives(self, vr, order, value):
        raise FMUError("setRealInputDerivatives: not available in FMI 3 Co-Simulation (FMI 3 "
                       "has no input derivatives; the FMU holds its inputs over each doStep)")

    def getRealOutputDerivatives(self, vr, order):
        if self.kind != "cs":
            raise FMUError("getRealOutputDerivatives: only for Co-Simulation instances")
        return self._fmu.getOutputDerivatives(list(vr), list(order))

    def getFMUstate(self):
        return self._fmu.getFMUState()

    def setFMUstate(self, state):
        return self._fmu.setFMUState(state)

    def freeFMUstate(self, state):
        return self._fmu.freeFMUState(state)

    def serializeFMUstate(self, state):
        return self._fmu.serializeFMUState(state)

    def deSerializeFMUstate(self, serializedState, state=None):
        return self._fmu.deserializeFMUState(serializedState, state)

    def getDirectionalDerivative(self, vUnknown_ref, vKnown_ref, dvKnown):
        return self._fmu.getDirectionalDerivative(list(vUnknown_ref), list(vKnown_ref),
                                                  list(dvKnown))

    def reset(self):
        return self._fmu.reset()

    def terminate(self):
        return self._fmu.terminate()

    def freeInstance(self):
        return self._fmu.freeInstance()

    # -- Model Exchange, FMI 2 names -----------------------------------------------------
    def newDiscreteStates(self):
        return self._fmu.updateDiscreteStates()

    def getDerivatives(self, derivatives, nx):
        return self._fmu.getContinuousStateDerivatives(derivatives, nx)


def instantiate(fmu: LoadedFMU, kind: str = "cs", name: str = "instance",
                logger: Logger | None = None):
    """An instantiated fmpy FMU2Slave / FMU2Model (FMI 2.0) or an FMI3Instance over
    FMU3Slave / FMU3Model (FMI 3.0), with our logger attached."""
    if fmu.md.fmiVersion not in ("2.0", "3.0"):
        raise FMUError(f"{fmu.path.name}: FMI {fmu.md.fmiVersion} instantiation is not "
                       "available in this version of the harness")
    logger = logger or Logger()
    v3 = fmu.md.fmiVersion == "3.0"
    if kind == "cs":
        cls, ident = (fmi3.FMU3Slave if v3 else fmi2.FMU2Slave), fmu.identifier_cs
    else:
        cls, ident = (fmi3.FMU3Model if v3 else fmi2.FMU2Model), fmu.identifier_me
    if ident is None:
        raise FMUError(f"{fmu.path.name} has no {kind.upper()} interface")
    try:
        inst = cls(guid=fmu.md.guid, unzipDirectory=str(fmu.unzipdir), modelIdentifier=ident,
                   instanceName=name)
    except Exception as exc:
        raise FMUError(f"{fmu.path.name}: cannot load the binary: {exc}") from None
    try:
        if v3:
            inst.instantiate(loggingOn=False, logMessage=logger.fmi3_callback())
        else:
            inst.instantiate(callbacks=logger.callbacks(), loggingOn=False)
    except Exception as exc:
        raise FMUError(f"{fmu.path.name}: instantiation failed: {logger.last()}") from exc
    if v3:
        return FMI3Instance(inst, kind, logger)
    inst.mountfmi_logger = logger
    return inst


def provides_directional_derivatives(fmu: LoadedFMU, kind: str = "me") -> bool:
    """providesDirectionalDerivative (FMI 2) / providesDirectionalDerivatives (FMI 3) of
    the ME or CS interface (fmpy 0.3.32 does not read the FMI 3 spelling)."""
    element = "ModelExchange" if kind == "me" else "CoSimulation"
    if fmu.md.fmiVersion == "2.0":
        itf = fmu.md.modelExchange if kind == "me" else fmu.md.coSimulation
        return bool(itf and itf.providesDirectionalDerivative)
    try:
        root = ET.parse(Path(fmu.unzipdir) / "modelDescription.xml").getroot()
    except (OSError, ET.ParseError):
        return False
    el = root.find(element)
    return el is not None and el.get("providesDirectionalDerivatives") in ("true", "1")


def set_parameters(inst, fmu: LoadedFMU, params: dict[str, float]) -> None:
    """Set parameters by name; an array parameter (FMI 3 array, FMI 2 scalars f[1]...)
    takes the sequence of all its values (LoadedFMU.refs)."""
    for k, v in params.items():
        if not fmu.has(k):
            raise FMUError(f"{fmu.path.name} has no parameter {k!r}; parameters are "
                           + ", ".join(fmu.names("parameter")))
        vrs, values = fmu.refs(k, v)
        try:
            inst.setReal(vrs, values)
        except Exception:
            raise FMUError(f"{fmu.path.name}: setting {k} = {v} was refused: "
                           f"{inst.mountfmi_logger.last()}") from None


@dataclasses.dataclass
class Linearization:
    """x' = A x + B u, y = C x + D u around the initial point of the FMU."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: list[str]
    inputs: list[str]
    outputs: list[str]
    input_derivatives: dict[str, str]

    def frequency_response(self, freq_hz, input_name: str, output_name: str) -> np.ndarray:
        """Output per unit of `input_name`, with its declared derivative inputs driven
        consistently (the velocity input as j*omega times the position input)."""
        s = 2j * np.pi * np.asarray(freq_hz, dtype=float)
        weights = {input_name: np.ones_like(s)}
        cur, w = input_name, np.ones_like(s)
        while cur in self.input_derivatives:
            cur = self.input_derivatives[cur]
            w = w * s
            weights[cur] = w
        ib = np.zeros((len(self.inputs), s.size), dtype=complex)
        for n, wt in weights.items():
            if n in self.inputs:
                ib[self.inputs.index(n)] = wt
        j = self.outputs.index(output_name)
        n = self.A.shape[0]
        out = np.empty(s.size, dtype=complex)
        for k, sk in enumerate(s.ravel()):
            direct = self.D[j] @ ib[:, k]
            if n:
                xk = np.linalg.solve(sk * np.eye(n) - self.A, self.B @ ib[:, k])
                out[k] = self.C[j] @ xk + direct
            else:
                out[k] = direct
        return out.reshape(np.shape(freq_hz))


def initialize(inst, fmu: LoadedFMU, params: dict[str, float] | None = None,
               tolerance: float | None = None, start_time: float = 0.0) -> None:
    """setupExperiment, parameters in initialization mode, exit it; a refusal is an
    FMUError in the FMU's own words (e.g. its guard on M > 0)."""
    inst.setupExperiment(tolerance=tolerance, startTime=start_time)
    inst.enterInitializationMode()
    set_parameters(inst, fmu, params or {})
    try:
        inst.exitInitializationMode()
    except Exception:
        raise FMUError(f"{fmu.path.name}: initialization failed: "
                       f"{inst.mountfmi_logger.last()}") from None


def linearize(fmu_path, params: dict[str, float] | None = None) -> Linearization:
    """Linearise an FMU at its initial point with its directional derivatives."""
    fmu = open_fmu(fmu_path, need="me")
    if not provides_directional_derivatives(fmu, "me"):
        raise FMUError(f"{fmu.path.name} does not provide directional derivatives")
    inst = instantiate(fmu, "me", "linearize")
    try:
        initialize(inst, fmu, params)
        md = fmu.md
        states = [d.variable.derivative for d in md.derivatives]
        dx_vr = [d.variable.valueReference for d in md.derivatives]
        x_vr = [s.valueReference for s in states]
        u = [v for v in md.modelVariables if v.causality == "input"]
        y = [v for v in md.modelVariables if v.causality == "output"]
        u_vr = [v.valueReference for v in u]
        y_vr = [v.valueReference for v in y]
        nx, nu, ny = len(x_vr), len(u_vr), len(y_vr)
        A, B = np.zeros((nx, nx)), np.zeros((nx, nu))
        C, D = np.zeros((ny, nx)), np.zeros((ny, nu))
        for cols, known, target_a, target_c in ((range(nx), x_vr, A, C), (range(nu), u_vr, B, D)):
            for j in cols:
                if nx:
                    target_a[:, j] = inst.getDirectionalDerivative(dx_vr, [known[j]], [1.0])
                if ny:
                    target_c[:, j] = inst.getDirectionalDerivative(y_vr, [known[j]], [1.0])
        return Linearization(A, B, C, D, [s.name for s in states], [v.name for v in u],
                             [v.name for v in y], dict(fmu.input_derivatives))
    finally:
        try:
            inst.terminate()
        except Exception:
            pass
        inst.freeInstance()
