"""Folders and files private to this user: the caches and work folders MountFMI loads
native code from.

A shared library (the compiled kernel, an FMU's binary) loaded from a folder that
somebody else owns or can write to runs their code with our rights, so every such folder
goes through `owned_dir` and every such file through `open_private`:

* a folder is used only if it is a directory owned by this process's effective user and
  neither group- nor world-writable (``mode & 0o022 == 0``); one we create is 0700.  A
  symbolic link as the last component is followed only when the link itself is ours (in
  a sticky shared folder like /tmp anybody can plant one); its target is checked too.
* a file is opened with O_NOFOLLOW and checked on the open descriptor (regular file, our
  owner, not group/world-writable), so what is verified is what is read or loaded.

`UnsafePathError` (an OSError) says which folder or file and what is wrong with it.
`cache_home` is where the user's cache lives (``$MOUNTFMI_CACHE``, else
``$XDG_CACHE_HOME/mountfmi``, else ``~/.cache/mountfmi``); `cache_dir` is that folder
checked, or a private temporary folder with a one-line warning on stderr when it is
refused.  `write_private` writes a file atomically and durably (fsync of the file before
the rename, of the folder after); `locked` is an exclusive advisory lock;
`tree_manifest` / `verify_tree` hash a reused extraction folder and compare it with what
it should hold; `publish_tree` makes or reuses such a folder shared by several processes
(a Dask worker's FMUs), whole or not at all.
"""
from __future__ import annotations

import atexit
import contextlib
import hashlib
import os
import shutil
import stat
import sys
import tempfile
from pathlib import Path
from typing import Iterable, Mapping

__all__ = ["UnsafePathError", "owned_dir", "check_private", "open_private", "read_private",
           "read_fd", "write_private", "fsync_dir", "locked", "cache_home", "cache_dir",
           "private_tmp", "sha256_bytes", "sha256_file", "tree_manifest", "verify_tree",
           "publish_tree"]


class UnsafePathError(OSError):
    """A folder or file that is not private to this user, or a reused folder whose
    contents are not what they should be; the message names it and says why
    (`path` and `problem` hold the two parts)."""

    def __init__(self, message: str, path=None, problem: str | None = None):
        super().__init__(message)
        self.path, self.problem = path, problem

    def __str__(self):
        return self.args[0] if self.args else ""


#: owner and mode bits mean something here (POSIX); elsewhere (Windows: ACLs) the checks
#: of owner and mode pass and only the file-type checks remain
POSIX = hasattr(os, "geteuid")


def _uid() -> str:
    return str(os.geteuid()) if POSIX else os.environ.get("USERNAME", "user")


def _what(st: os.stat_result) -> str | None:
    """Why a stat result is not private to us, or None."""
    if not POSIX:
        return None
    euid = os.geteuid()
    if st.st_uid != euid:
        return f"is owned by uid {st.st_uid}, not by this user (uid {euid})"
    if st.st_mode & 0o022:
        who = " and ".join(w for w, bit in (("group", 0o020), ("others", 0o002))
                           if st.st_mode & bit)
        return f"is writable by {who} (mode {stat.S_IMODE(st.st_mode):04o})"
    return None


def check_private(path, st: os.stat_result | None = None, *, kind: str = "folder"
                  ) -> os.stat_result:
    """The stat of `path` (or `st`) if it is ours alone; else UnsafePathError."""
    st = os.stat(path) if st is None else st
    problem = _what(st)
    if problem:
        raise UnsafePathError(f"{kind} {path} {problem}; refusing to use it", path, problem)
    return st


def _mkdir_private(p: Path) -> bool:
    """mkdir p 0700 (missing parents 0700 too, as XDG asks); whether we made it."""
    try:
        os.mkdir(p, 0o700)
    except FileExistsError:
        return False
    except FileNotFoundError:
        if p.parent == p:
            raise
        _mkdir_private(p.parent)
        return _mkdir_private(p)
    os.chmod(p, 0o700)          # exactly 0700 whatever the umask
    return True


def owned_dir(path, create: bool = True) -> Path:
    """`path` as a folder private to this user.

    With `create`, a missing folder (and its missing parents) is made 0700.  An existing
    one must be a directory owned by this process's effective user and not group- or
    world-writable; a symbolic link is followed only if the link is ours.  Anything else
    raises UnsafePathError (an OSError) naming the folder and the problem;
    FileNotFoundError when it is missing and not `create`.  Returns the path as given
    (absolute when it was relative).
    """
    p = Path(os.path.abspath(os.fspath(path)))
    if create:
        _mkdir_private(p)
    lst = os.lstat(p)
    if stat.S_ISLNK(lst.st_mode):
        if POSIX and lst.st_uid != os.geteuid():
            why = f"is a symbolic link owned by uid {lst.st_uid}, not by this user"
            raise UnsafePathError(f"folder {p} {why}; refusing to use it", p, why)
        lst = os.stat(p)
    if not stat.S_ISDIR(lst.st_mode):
        raise UnsafePathError(f"{p} is not a folder; refusing to use it", p,
                              "is not a folder")
    check_private(p, lst)
    return p


def open_private(path, flags: int = os.O_RDONLY) -> tuple[int, os.stat_result]:
    """Open a file that must be ours alone: (descriptor, its fstat).  O_NOFOLLOW (a
    symbolic link is refused), and the checks are made on the open descriptor, so the
    file checked is the file read.  UnsafePathError if it is not a regular file owned
    by us and unwritable by others (the descriptor is closed then)."""
    fd = os.open(path, flags | os.O_NOFOLLOW | getattr(os, "O_CLOEXEC", 0)
                 | getattr(os, "O_NONBLOCK", 0))     # a planted FIFO must not block
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise UnsafePathError(f"{path} is not a regular file; refusing to use it")
        check_private(path, st, kind="file")
        if hasattr(os, "O_NONBLOCK"):
            os.set_blocking(fd, True)
        return fd, st
    except BaseException:
        os.close(fd)
        raise


def read_fd(fd: int) -> bytes:
    """Everything from an open descriptor to its end."""
    chunks = []
    while True:
        b = os.read(fd, 1 << 20)
        if not b:
            return b"".join(chunks)
        chunks.append(b)


def read_private(path, limit: int | None = None) -> bytes:
    """The bytes of a file that must be ours alone (see open_private); UnsafePathError
    if it is larger than `limit`."""
    fd, st = open_private(path)
    try:
        if limit is not None and st.st_size > limit:
            raise UnsafePathError(f"{path} is {st.st_size} bytes, more than {limit}")
        return read_fd(fd)
    finally:
        os.close(fd)


def fsync_dir(path) -> None:
    """fsync a folder, so a rename into it survives a crash (where the OS allows)."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def write_private(path, data: bytes, mode: int = 0o600) -> None:
    """Write `data` to `path` atomically and durably: a temporary file beside it
    (mode `mode`), fsync, rename over `path`, fsync of the folder.  Readers see the old
    file or the new one, never a part."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix="." + path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            if hasattr(os, "fchmod"):
                os.fchmod(f.fileno(), mode)
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    fsync_dir(path.parent)


#: descriptors of the locks `locked` holds, by the process that took them: a forked child
#: closes its copies at once (os.register_at_fork), so a lock never outlives its taker in
#: a worker process that the taker forked (a pool worker lingering after its parent was
#: killed would otherwise keep the parent's sweep folder locked)
_held_fds: dict = {}


def _drop_inherited_locks() -> None:
    for fd in list(_held_fds):
        with contextlib.suppress(OSError):
            os.close(fd)
    _held_fds.clear()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_drop_inherited_locks)


@contextlib.contextmanager
def locked(path, wait: bool = True):
    """An exclusive advisory lock (flock) on the file `path` (made 0600) for the
    duration of the block; yields True, or False where the file system has no locks (the
    block runs unlocked then: callers must stay correct without it).  With `wait` False,
    BlockingIOError at once when another process holds the lock.  The lock goes with the
    process (a killed holder releases it), and a child forked inside the block does not
    hold it (its copy of the descriptor is closed at the fork)."""
    try:
        import fcntl
    except ImportError:          # not POSIX
        yield False
        return
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW
                     | getattr(os, "O_CLOEXEC", 0), 0o600)
    except OSError:
        yield False
        return
    pid = os.getpid()
    try:
        try:
            check_private(path, os.fstat(fd), kind="lock file")
            fcntl.flock(fd, fcntl.LOCK_EX | (0 if wait else fcntl.LOCK_NB))
            held = True
        except BlockingIOError:
            raise
        except OSError:
            held = False
        if held:
            _held_fds[fd] = pid
        try:
            yield held
        finally:
            if held and os.getpid() == pid:
                _held_fds.pop(fd, None)
                with contextlib.suppress(OSError):
                    fcntl.flock(fd, fcntl.LOCK_UN)
    finally:
        if os.getpid() == pid:       # a forked child closed its copy at the fork
            os.close(fd)


# --------------------------------------------------------------------------- where

_warned: set = set()
_fallback: Path | None = None


def _warn(message: str) -> None:
    """One line on stderr, once per message and process."""
    if message not in _warned:
        _warned.add(message)
        print(f"mountfmi: warning: {message}", file=sys.stderr)


def cache_home() -> Path:
    """Where the user's MountFMI cache is (not checked): ``$MOUNTFMI_CACHE``, else
    ``$XDG_CACHE_HOME/mountfmi``, else ``~/.cache/mountfmi``; `private_tmp()` when there
    is no home folder at all."""
    env = os.environ.get("MOUNTFMI_CACHE")
    if env:
        return Path(env)
    xdg = os.environ.get("XDG_CACHE_HOME")
    if xdg and os.path.isabs(xdg):       # the XDG spec: a relative value is ignored
        return Path(xdg) / "mountfmi"
    try:
        return Path.home() / ".cache" / "mountfmi"
    except (RuntimeError, KeyError):       # no HOME and no passwd entry
        return private_tmp()


def _why(exc: OSError) -> str:
    if isinstance(exc, UnsafePathError) and exc.problem:
        return exc.problem
    return f"cannot be used ({exc.strerror or exc})"


def _private_tmp() -> tuple[Path, str | None]:
    global _fallback
    shared = Path(tempfile.gettempdir()) / f"mountfmi-{_uid()}"
    try:
        return owned_dir(shared), None
    except OSError as exc:
        if _fallback is None or not _fallback.is_dir():
            _fallback = Path(tempfile.mkdtemp(prefix=f"mountfmi-{_uid()}-"))
            atexit.register(shutil.rmtree, _fallback, True)
        return _fallback, f"{shared} {_why(exc)}"


def private_tmp() -> Path:
    """A temporary folder private to this user: ``$TMPDIR/mountfmi-<euid>`` (made 0700,
    kept across runs), or, when that is refused (planted by somebody else, say), a fresh
    0700 folder of this process, removed at exit, said in one line on stderr."""
    p, why = _private_tmp()
    if why:
        _warn(f"not using {why}; using {p} for this run")
    return p


def cache_dir(path=None) -> Path:
    """The cache folder (`path`, default `cache_home()`) made or checked by `owned_dir`;
    when it is refused or cannot be made, `private_tmp()`, said in one line on stderr
    ("mountfmi: warning: not using the cache folder X: it is owned by uid N, ...;
    using Y instead")."""
    p = cache_home() if path is None else Path(path)
    try:
        return owned_dir(p)
    except OSError as exc:
        alt, why = _private_tmp()
        also = f", and {why}" if why else ""
        _warn(f"not using the cache folder {p}: it {_why(exc)}{also}; using {alt} instead")
        return alt


# --------------------------------------------------------------------------- content

def sha256_bytes(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def sha256_file(path) -> str:
    """SHA-256 (hex) of a file that must be ours alone (see open_private)."""
    fd, _ = open_private(path)
    h = hashlib.sha256()
    try:
        while True:
            b = os.read(fd, 1 << 20)
            if not b:
                return h.hexdigest()
            h.update(b)
    finally:
        os.close(fd)


def tree_manifest(folder, ignore: Iterable[str] = ()) -> dict[str, str]:
    """{relative POSIX path: SHA-256} of every file under `folder`, which must be ours
    alone, as must every folder and file in it (no symbolic links, devices or FIFOs);
    UnsafePathError otherwise.  Names in `ignore` (relative paths) are left out."""
    root = owned_dir(folder, create=False)
    skip = set(ignore)
    out: dict[str, str] = {}
    for dirpath, dirnames, filenames in os.walk(root, followlinks=False):
        d = Path(dirpath)
        if d != root:
            lst = os.lstat(d)
            check_private(d, lst)
        for n in dirnames:
            if os.path.islink(d / n):
                raise UnsafePathError(f"{d / n} in {root} is a symbolic link; refusing "
                                      "to use the folder")
        for n in filenames:
            rel = (d / n).relative_to(root).as_posix()
            if rel in skip:
                continue
            try:
                out[rel] = sha256_file(d / n)
            except UnsafePathError as exc:
                raise UnsafePathError(f"{exc} (in {root})") from None
            except OSError as exc:           # a symbolic link: ELOOP under O_NOFOLLOW
                raise UnsafePathError(f"{d / n} in {root} cannot be used as a private "
                                      f"file ({exc.strerror or exc})") from None
    return dict(sorted(out.items()))


def verify_tree(folder, expected: Mapping[str, str], ignore: Iterable[str] = ()) -> None:
    """Check that a reused folder holds exactly `expected` ({relative path: SHA-256}),
    privately (see tree_manifest); UnsafePathError naming the first difference.  For a
    Dask worker's FMU folder: ``verify_tree(root, {n: sha256_bytes(b) for n, b in
    blobs.items()}, ignore=[".complete"])``."""
    have = tree_manifest(folder, ignore)
    want = dict(expected)
    for rel in sorted(set(want) | set(have)):
        if rel not in have:
            raise UnsafePathError(f"{folder}: {rel} is missing")
        if rel not in want:
            raise UnsafePathError(f"{folder}: {rel} should not be there")
        if have[rel] != want[rel].lower():
            raise UnsafePathError(f"{folder}: {rel} has SHA-256 {have[rel][:16]}..., "
                                  f"expected {want[rel][:16]}...")


def publish_tree(root, files: Mapping[str, bytes], marker: str = ".complete",
                 marker_text: str = "complete\n") -> Path:
    """A folder holding exactly `files` ({relative POSIX path: bytes}) at `root`, shared
    by the processes of this user that need the same files (a Dask worker's FMUs).

    An existing `root` is reused only if `verify_tree` passes (ours alone, every file's
    SHA-256 as expected, nothing else but `marker`); one of ours that fails is replaced.
    A missing one is written into a private temporary sibling (0700, files fsynced) and
    renamed into place whole, so racing processes see no half-written folder.  When
    `root` is somebody else's (planted), a private folder of this process is returned
    instead, said in one line on stderr.  Entry names must be relative and stay inside.
    The marker file (written last, holding `marker_text`, e.g. the bundle's digest) must
    be there, with that text, for a folder to be reused.
    """
    root = Path(os.path.abspath(os.fspath(root)))
    want = {n: sha256_bytes(b) for n, b in files.items()}
    for n in files:
        parts = Path(n).parts
        if not n or os.path.isabs(n) or ".." in parts or n == marker or "\\" in n:
            raise ValueError(f"publish_tree: bad entry name {n!r}")

    def fill(folder: Path) -> None:
        for n, b in files.items():
            f = folder / n
            _mkdirs_private(f.parent, folder)
            with open(f, "xb") as fh:
                fh.write(b)
                fh.flush()
                os.fsync(fh.fileno())
        (folder / marker).write_text(marker_text)
        fsync_dir(folder)

    for _ in range(3):
        if os.path.lexists(root):
            try:
                verify_tree(root, want, ignore=[marker])
                if read_private(root / marker, limit=1 << 16) == marker_text.encode():
                    return root
                problem = f"{root}: its {marker} marker is not {marker_text.strip()!r}"
            except OSError as exc:         # refused, missing marker, or vanishing
                problem = str(exc)
            try:
                owned_dir(root, create=False)
                mine = not os.path.islink(root)
            except OSError:
                mine = False
            if not mine:
                alt = Path(tempfile.mkdtemp(prefix=root.name + ".", dir=root.parent))
                atexit.register(shutil.rmtree, alt, True)
                fill(alt)
                _warn(f"not reusing {root}: {problem}; using {alt} for this process")
                return alt
            # ours but wrong (damaged, stale, half-cleaned): move it aside, then remove
            trash = Path(tempfile.mkdtemp(prefix=root.name + ".old.", dir=root.parent))
            try:
                os.rename(root, trash / "x")
            except FileNotFoundError:
                pass
            shutil.rmtree(trash, ignore_errors=True)
            continue
        tmp = Path(tempfile.mkdtemp(prefix=root.name + ".", dir=root.parent))
        try:
            fill(tmp)
            os.rename(tmp, root)
            fsync_dir(root.parent)
            return root
        except OSError:
            if not os.path.lexists(root):
                raise
        finally:
            shutil.rmtree(tmp, ignore_errors=True)   # gone after a successful rename
        # another process renamed its copy first: check that one on the next pass
    raise UnsafePathError(f"{root} keeps changing under this process; refusing to use it",
                          root, "keeps changing")


def _mkdirs_private(d: Path, top: Path) -> None:
    if d == top or d.is_dir():
        return
    _mkdirs_private(d.parent, top)
    os.mkdir(d, 0o700)
