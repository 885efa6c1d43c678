"""The compiled kernel's cache (issue #16, item 2 and the kernel half of item 3).

Each repro damages the cache, then runs a short master run in a fresh process (the
victim): it must exit 0 (a damaged library used to kill it with SIGBUS/SIGILL, exit
135/132) and give bitwise the Python loop's results, through a rebuilt kernel, or the
Python loop where rebuilding is impossible.  Folders or files that are somebody else's
or writable by others are never loaded from."""
import hashlib
import json
import os
import struct
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from mountfmi import cache
from mountfmi.cosim import Master, quarter_car
from mountfmi.cosim import kernel as K
from mountfmi.excitation import Sine

ROOT = Path(__file__).resolve().parents[2]
FMUS = ROOT / "fmus"
PYPATH = str(Path(K.__file__).parents[2])
RECORD = ["body.s", "body.v", "mount.f_a"]
STOP = 0.3

needs_kernel = pytest.mark.skipif(K.load() is None, reason=f"kernel: {K.status()}")
needs_root = pytest.mark.skipif(os.geteuid() != 0, reason="os.chown to another uid needs root")
pytestmark = needs_kernel

#: the victim: a short master run in the default kernel mode, saved for the parent
VICTIM = r"""
import sys, numpy as np
from pathlib import Path
from mountfmi.cosim import Master, quarter_car, kernel as K
from mountfmi.excitation import Sine
a = quarter_car("series", "stitched", fmu_dir=Path(sys.argv[1]), base=Sine(1e-3, 2.0))
with Master(a, step=1e-3) as m:
    compiled = m._klib is not None
    r = m.run(float(sys.argv[3]), record=sys.argv[4].split(","), record_interval=2e-3)
np.savez(sys.argv[2], t=r.t, **{n: r[n] for n in sys.argv[4].split(",")})
print(K.status())
print("compiled" if compiled else "python")
"""


@pytest.fixture(scope="module")
def reference():
    """The Python loop's result, computed in this process."""
    a = quarter_car("series", "stitched", fmu_dir=FMUS, base=Sine(1e-3, 2.0))
    with Master(a, step=1e-3, kernel="python") as m:
        r = m.run(STOP, record=RECORD, record_interval=2e-3)
    return {"t": r.t, **{n: r[n] for n in RECORD}}


@pytest.fixture
def env(tmp_path):
    """Environment of the victims: their own cache and temporary folder."""
    tmp = tmp_path / "tmp"
    tmp.mkdir(mode=0o700)
    e = {k: v for k, v in os.environ.items() if k != "MOUNTFMI_KERNEL"}
    e.update(PYTHONPATH=PYPATH, MOUNTFMI_CACHE=str(tmp_path / "cache"), TMPDIR=str(tmp))
    return e


def _victim(env, tmp_path, name="run", **extra):
    out = tmp_path / f"{name}.npz"
    p = subprocess.run([sys.executable, "-c", VICTIM, str(FMUS), str(out), str(STOP),
                        ",".join(RECORD)], capture_output=True, text=True,
                       env={**env, **extra}, timeout=300)
    return p, out


def _check(p, out, reference, loop="compiled"):
    """Exit 0 (no signal death), the expected loop, and bitwise the Python loop."""
    assert p.returncode == 0, f"victim died: {p.returncode}\n{p.stderr[-2000:]}"
    status, used = p.stdout.strip().splitlines()[-2:]
    assert used == loop, status
    got = np.load(out)
    for n in ["t", *RECORD]:
        assert np.array_equal(got[n], reference[n]), n
    return status


def _entry(env):
    cache_dir = Path(env["MOUNTFMI_CACHE"])
    [so] = cache_dir.glob("kernel-*.so")
    return so, so.with_name(so.name + ".json")


def _built(env, tmp_path, reference):
    """A fresh cache entry, as load() builds it (here, in this process)."""
    key = K._key()
    folder = cache.owned_dir(env["MOUNTFMI_CACHE"])
    os.close(K._build(folder / f"kernel-{key[:16]}.so", key))
    return _entry(env)


def _intact(env):
    so, side = _entry(env)
    meta = json.loads(side.read_text())
    data = so.read_bytes()
    return (data[:4] == b"\x7fELF" and meta["size"] == len(data)
            and meta["sha256"] == hashlib.sha256(data).hexdigest())


def _symbol_offset(data: bytes, name: bytes) -> int:
    """File offset of a dynamic symbol's code in a little-endian ELF64 library."""
    if data[:4] != b"\x7fELF" or data[4] != 2 or data[5] != 1:
        pytest.skip("not a little-endian ELF64 library")
    shoff = struct.unpack_from("<Q", data, 0x28)[0]
    shentsize, shnum = struct.unpack_from("<HH", data, 0x3A)
    secs = [struct.unpack_from("<IIQQQQIIQQ", data, shoff + i * shentsize)
            for i in range(shnum)]
    for s in secs:
        if s[1] == 11:                                   # SHT_DYNSYM
            strtab = secs[s[6]][4]
            for off in range(s[4], s[4] + s[5], 24):
                st_name, _, _, shndx, value, _ = struct.unpack_from("<IBBHQQ", data, off)
                end = data.index(b"\0", strtab + st_name)
                if data[strtab + st_name:end] == name:
                    sec = secs[shndx]
                    return value - sec[3] + sec[4]
    raise LookupError(name)


# --------------------------------------------------------------------- damaged entries

def test_a_build_records_size_and_hash_in_its_sidecar(env, tmp_path, reference):
    p, out = _victim(env, tmp_path, "first")
    assert "rebuilt" not in _check(p, out, reference)
    so, side = _entry(env)
    meta = json.loads(side.read_text())
    data = so.read_bytes()
    assert meta["format"] == K.SIDECAR_FORMAT and meta["file"] == so.name
    assert meta["size"] == len(data) and meta["sha256"] == hashlib.sha256(data).hexdigest()
    assert meta["source_sha256"] == K._key() and meta["cflags"] == K.CFLAGS
    assert so.stat().st_mode & 0o022 == 0 and side.stat().st_mode & 0o022 == 0
    assert [p.name for p in so.parent.iterdir() if p.name.endswith(".tmp")] == []


def test_truncated_kernel_is_rebuilt(env, tmp_path, reference):
    so, _ = _built(env, tmp_path, reference)
    os.truncate(so, so.stat().st_size // 2)          # in place: was SIGBUS, exit 135
    p, out = _victim(env, tmp_path)
    status = _check(p, out, reference)
    assert "rebuilt" in status and "bytes" in status
    assert _intact(env)


def test_bit_flipped_kernel_is_rebuilt(env, tmp_path, reference):
    so, _ = _built(env, tmp_path, reference)
    data = bytearray(so.read_bytes())
    at = _symbol_offset(bytes(data), b"mf_kernel_run") + 4
    data[at] ^= 0xFF                                   # the loop's code: was SIGILL/SIGSEGV
    with open(so, "r+b") as f:
        f.write(data)
    assert so.stat().st_size == len(data)              # same size: only the hash tells
    p, out = _victim(env, tmp_path)
    status = _check(p, out, reference)
    assert "SHA-256" in status
    assert _intact(env)


def test_zero_length_kernel_is_rebuilt(env, tmp_path, reference):
    so, _ = _built(env, tmp_path, reference)
    so.write_bytes(b"")
    p, out = _victim(env, tmp_path)
    assert "rebuilt" in _check(p, out, reference)
    assert _intact(env)


def test_missing_sidecar_means_rebuilt(env, tmp_path, reference):
    so, side = _built(env, tmp_path, reference)
    side.unlink()
    p, out = _victim(env, tmp_path)
    assert "no sidecar" in _check(p, out, reference)
    assert _intact(env)


@pytest.mark.parametrize("edit", ["size", "sha256", "source_sha256", "file", "format",
                                  "not json", "list", "empty"])
def test_edited_sidecar_means_rebuilt(env, tmp_path, reference, edit):
    so, side = _built(env, tmp_path, reference)
    meta = json.loads(side.read_text())
    if edit == "size":
        meta["size"] += 1
    elif edit == "sha256":
        meta["sha256"] = hashlib.sha256(b"other").hexdigest()
    elif edit == "source_sha256":
        meta["source_sha256"] = "0" * 64
    elif edit == "file":
        meta["file"] = "kernel-0000.so"
    elif edit == "format":
        meta["format"] = 99
    text = {"not json": '{"format": 1, "size": ', "list": "[1, 2]", "empty": ""}.get(
        edit, json.dumps(meta))
    side.write_text(text)
    p, out = _victim(env, tmp_path)
    assert "rebuilt" in _check(p, out, reference)
    assert _intact(env)


def test_damaged_kernel_and_no_compiler_means_the_python_loop(env, tmp_path, reference):
    so, _ = _built(env, tmp_path, reference)
    os.truncate(so, 100)
    p, out = _victim(env, tmp_path, PATH=str(tmp_path / "nothing"), CC="")
    status = _check(p, out, reference, loop="python")
    assert "no C compiler" in status and "damaged" in status
    assert not so.exists()         # removed: no older mountfmi can trip over it either


def test_a_mapped_kernel_is_never_rewritten_in_place(env, tmp_path, reference):
    """A rebuild renames a new file over the entry: a process that has the old one
    mapped keeps its inode (rewriting it in place would crash that process)."""
    so, _ = _built(env, tmp_path, reference)
    original = so.read_bytes()
    with open(so, "rb") as held:                 # as a process that has it loaded
        so.with_name(so.name + ".json").unlink()
        p, out = _victim(env, tmp_path)
        _check(p, out, reference)
        assert os.fstat(held.fileno()).st_ino != so.stat().st_ino
        assert held.read() == original           # the old file is untouched


# ------------------------------------------------------------ foreign folders and files

@needs_root
def test_foreign_owned_cache_folder_is_not_used(env, tmp_path, reference):
    foreign = Path(env["MOUNTFMI_CACHE"])
    foreign.mkdir(mode=0o755)
    os.chown(foreign, 65534, 65534)
    p, out = _victim(env, tmp_path)
    status = _check(p, out, reference)
    assert str(Path(env["TMPDIR"]) / f"mountfmi-{os.geteuid()}") in status
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "owned by uid 65534" in lines[0], p.stderr
    assert list(foreign.iterdir()) == []            # nothing built in, nothing loaded from


@pytest.mark.parametrize("mode", [0o777, 0o775, 0o1777])
def test_group_or_world_writable_cache_folder_is_not_used(env, tmp_path, reference, mode):
    shared = Path(env["MOUNTFMI_CACHE"])
    shared.mkdir()
    os.chmod(shared, mode)
    p, out = _victim(env, tmp_path)
    status = _check(p, out, reference)
    assert str(shared) not in status.split("(")[1]
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "writable by" in lines[0], p.stderr
    assert list(shared.iterdir()) == []


@needs_root
def test_planted_library_with_a_matching_sidecar_is_not_loaded(env, tmp_path, reference):
    """A library owned by someone else (root could have been tricked to copy it) with a
    sidecar that matches it: refused on owner, rebuilt."""
    so, side = _built(env, tmp_path, reference)
    os.chown(so, 65534, 65534)
    p, out = _victim(env, tmp_path)
    status = _check(p, out, reference)
    assert "owned by uid 65534" in status
    assert so.stat().st_uid == os.geteuid() and _intact(env)


def test_group_writable_library_is_not_loaded(env, tmp_path, reference):
    so, _ = _built(env, tmp_path, reference)
    os.chmod(so, 0o775)
    p, out = _victim(env, tmp_path)
    assert "writable by group" in _check(p, out, reference)
    assert so.stat().st_mode & 0o022 == 0 and _intact(env)


def test_symlinked_library_is_not_followed(env, tmp_path, reference):
    so, _ = _built(env, tmp_path, reference)
    elsewhere = tmp_path / "elsewhere.so"
    os.replace(so, elsewhere)
    so.symlink_to(elsewhere)
    p, out = _victim(env, tmp_path)
    assert "refused" in _check(p, out, reference)
    assert not so.is_symlink() and _intact(env)


@needs_root
def test_planted_temporary_fallback_is_not_used_either(env, tmp_path, reference):
    shared = Path(env["MOUNTFMI_CACHE"])
    shared.mkdir()
    os.chmod(shared, 0o777)
    planted = Path(env["TMPDIR"]) / f"mountfmi-{os.geteuid()}"
    planted.mkdir()
    os.chown(planted, 65534, 65534)
    p, out = _victim(env, tmp_path)
    status = _check(p, out, reference)
    where = Path(status.split("(", 1)[1].split(";")[0].rstrip(")")).parent
    assert where.parent == Path(env["TMPDIR"]) and where.name.startswith(planted.name + "-")
    assert not where.exists()                  # a fresh private folder, removed at exit
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "65534" in lines[0] and "0777" in lines[0], p.stderr
    assert list(planted.iterdir()) == [] and list(shared.iterdir()) == []


def test_unusable_cache_path_falls_back(env, tmp_path, reference):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    p, out = _victim(env, tmp_path, MOUNTFMI_CACHE=str(blocker / "cache"))
    _check(p, out, reference)
    assert len(p.stderr.strip().splitlines()) == 1 and "cannot be used" in p.stderr


# --------------------------------------------------------------------- concurrent builds

GO = r"""
import os, sys, time
go = sys.argv.pop()
while not os.path.exists(go):
    time.sleep(0.001)
"""


def test_two_processes_building_at_once(env, tmp_path, reference):
    go = tmp_path / "go"
    procs = [subprocess.Popen([sys.executable, "-c", GO + VICTIM, str(FMUS),
                               str(tmp_path / f"p{i}.npz"), str(STOP), ",".join(RECORD),
                               str(go)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True, env=env) for i in range(2)]
    time.sleep(1.0)            # both imported and waiting
    go.touch()
    for i, pr in enumerate(procs):
        so, se = pr.communicate(timeout=300)
        _check(subprocess.CompletedProcess(pr.args, pr.returncode, so, se),
               tmp_path / f"p{i}.npz", reference)
    assert _intact(env)
    left = sorted(p.name for p in Path(env["MOUNTFMI_CACHE"]).iterdir())
    assert [n for n in left if n.endswith(".tmp")] == []


POOL = r"""
import multiprocessing as mp, os, sys, numpy as np
from pathlib import Path

def work(args):
    i, barrier_name = args
    import contextlib
    from mountfmi import cache
    from mountfmi.cosim import Master, quarter_car, kernel as K
    from mountfmi.excitation import Sine
    if os.environ.get("NO_LOCK"):           # locks unavailable: verification alone
        cache.locked = lambda path: contextlib.nullcontext(False)
    BARRIER.wait()
    a = quarter_car("series", "stitched", fmu_dir=Path(sys.argv[1]), base=Sine(1e-3, 2.0))
    with Master(a, step=1e-3) as m:
        compiled = m._klib is not None
        r = m.run(float(sys.argv[3]), record=sys.argv[4].split(","), record_interval=2e-3)
    np.savez(f"{sys.argv[2]}-{i}.npz", t=r.t, **{n: r[n] for n in sys.argv[4].split(",")})
    return K.status(), compiled

def init(b):
    global BARRIER
    BARRIER = b

if __name__ == "__main__":
    from concurrent.futures import ProcessPoolExecutor   # a dead worker: BrokenProcessPool
    ctx = mp.get_context("fork")
    n = 4
    b = ctx.Barrier(n)
    with ProcessPoolExecutor(n, mp_context=ctx, initializer=init, initargs=(b,)) as pool:
        for status, compiled in pool.map(work, [(i, None) for i in range(n)]):
            print(("compiled" if compiled else "python") + " " + status)
"""


@pytest.mark.parametrize("lock", ["locked", "no lock"])
@pytest.mark.parametrize("start", ["empty", "damaged"])
def test_a_process_pool_building_at_once(env, tmp_path, reference, lock, start):
    if start == "damaged":
        so, _ = _built(env, tmp_path, reference)
        os.truncate(so, 4096)
    script = tmp_path / "pool.py"
    script.write_text(POOL)
    extra = {"NO_LOCK": "1"} if lock == "no lock" else {}
    p = subprocess.run([sys.executable, str(script), str(FMUS), str(tmp_path / "w"),
                        str(STOP), ",".join(RECORD)], capture_output=True, text=True,
                       env={**env, **extra}, timeout=120)
    assert p.returncode == 0, p.stderr[-3000:]
    lines = p.stdout.strip().splitlines()
    assert len(lines) == 4 and all(ln.startswith("compiled compiled (") for ln in lines), lines
    for i in range(4):
        got = np.load(tmp_path / f"w-{i}.npz")
        for n in ["t", *RECORD]:
            assert np.array_equal(got[n], reference[n]), (i, n)
    assert _intact(env)


# ------------------------------------------------------------------------------ sweep

SWEEP = ["-m", "mountfmi", "sweep", "--mount", "series", "--vary", "C=400",
         "--freq", "0.5:5:5:log", "--no-plots", "--jobs", "2"]


@pytest.mark.slow
@pytest.mark.parametrize("damage", ["truncated", "bit-flipped"])
def test_sweep_jobs_2_with_a_damaged_cache_completes(env, tmp_path, reference, damage):
    so, _ = _built(env, tmp_path, reference)
    data = bytearray(so.read_bytes())
    if damage == "truncated":
        os.truncate(so, len(data) // 2)
    else:
        data[_symbol_offset(bytes(data), b"mf_kernel_run") + 4] ^= 0xFF
        with open(so, "r+b") as f:
            f.write(data)
    p = subprocess.run([sys.executable, *SWEEP, "--out", str(tmp_path / "sweep")],
                       capture_output=True, text=True, env=env, timeout=600, cwd=ROOT)
    assert p.returncode == 0, f"exit {p.returncode}: {p.stderr[-2000:]}"
    assert "BrokenProcessPool" not in p.stderr
    assert _intact(env)
    # the same table as the Python loop gives
    q = subprocess.run([sys.executable, *SWEEP, "--out", str(tmp_path / "python")],
                       capture_output=True, text=True, env={**env, "MOUNTFMI_KERNEL": "python"},
                       timeout=600, cwd=ROOT)
    assert q.returncode == 0, q.stderr[-2000:]
    assert ((tmp_path / "sweep" / "transmissibility.csv").read_bytes()
            == (tmp_path / "python" / "transmissibility.csv").read_bytes())


# ------------------------------------------------------------------ in-process checks

@pytest.mark.skipif(not os.path.isdir("/proc/self/fd"), reason="names fds through /proc")
def test_the_build_fsyncs_the_library_before_renaming_it(monkeypatch, tmp_path):
    """Order of the durable steps: fsync(library), rename(library), then the sidecar
    through cache.write_private (fsync, rename, fsync of the folder)."""
    log = []
    real_fsync, real_replace = os.fsync, os.replace

    def fsync(fd):
        log.append(("fsync", os.readlink(f"/proc/self/fd/{fd}") if
                    os.path.exists(f"/proc/self/fd/{fd}") else fd))
        return real_fsync(fd)

    def replace(a, b):
        log.append(("replace", str(b)))
        return real_replace(a, b)

    monkeypatch.setattr(os, "fsync", fsync)
    monkeypatch.setattr(os, "replace", replace)
    key = K._key()
    target = tmp_path / f"kernel-{key[:16]}.so"
    fd = K._build(target, key)
    os.close(fd)
    kinds = [k for k, _ in log]
    assert kinds[:2] == ["fsync", "replace"] and log[1][1] == str(target)
    assert log[0][1].startswith(str(tmp_path / f".{target.name}."))   # the temporary file
    assert kinds[2:] == ["fsync", "replace", "fsync"]
    assert log[3][1] == str(target) + ".json" and log[4][1] == str(tmp_path)
    fd, why = K._verified(target, key)
    assert why == "" and fd is not None
    os.close(fd)


def test_the_loaded_library_is_the_verified_descriptor(monkeypatch, tmp_path):
    monkeypatch.setattr(K, "_lib", None)
    monkeypatch.setattr(K, "_status", "not loaded")
    monkeypatch.delenv("MOUNTFMI_KERNEL", raising=False)
    monkeypatch.setenv("MOUNTFMI_CACHE", str(tmp_path / "c"))
    lib = K.load()
    assert lib is not None and K.status().startswith("compiled (")
    if os.path.isdir("/proc/self/fd"):
        assert lib._name.startswith("/proc/self/fd/")
        fd = int(lib._name.rsplit("/", 1)[1])
        so, _ = _entry({"MOUNTFMI_CACHE": str(tmp_path / "c")})
        assert os.fstat(fd).st_ino == so.stat().st_ino
    assert (tmp_path / "c").stat().st_mode & 0o777 == 0o700     # made private


@pytest.mark.parametrize("damage, why", [
    ("truncate", "bytes, its sidecar says"), ("flip", "SHA-256"), ("zero", "0 bytes"),
    ("nosidecar", "no sidecar"), ("badjson", "unreadable"), ("other", "another library"),
    ("absent", "not built yet"), ("world", "writable by"), ("fifo", "not a regular file")])
def test_verification_reasons(tmp_path, damage, why):
    key = K._key()
    target = tmp_path / f"kernel-{key[:16]}.so"
    os.close(K._build(target, key))
    side = K._sidecar(target)
    data = target.read_bytes()
    if damage == "truncate":
        os.truncate(target, 1000)
    elif damage == "flip":
        target.write_bytes(data[:-1] + bytes([data[-1] ^ 1]))
    elif damage == "zero":
        target.write_bytes(b"")
    elif damage == "nosidecar":
        side.unlink()
    elif damage == "badjson":
        side.write_text("{")
    elif damage == "other":
        side.write_text(side.read_text().replace(key, "f" * 64))
    elif damage == "absent":
        target.unlink()
    elif damage == "world":
        os.chmod(target, 0o777)
    elif damage == "fifo":
        target.unlink()
        os.mkfifo(target)                    # must not block the loader
    fd, got = K._verified(target, key)
    assert fd is None and why in got, got
