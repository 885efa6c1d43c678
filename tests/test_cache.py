"""mountfmi.cache: folders and files private to this user (issue #16, item 3).

owned_dir makes 0700 folders or accepts only ours and unwritable by others;
open_private checks the file it opened; write_private is atomic and durable;
tree_manifest / verify_tree / publish_tree check reused extraction folders by hash."""
import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from mountfmi import cache
from mountfmi.cache import UnsafePathError

needs_root = pytest.mark.skipif(os.geteuid() != 0, reason="os.chown to another uid needs root")
OTHER = 65534
PYPATH = str(Path(cache.__file__).parents[1])


@pytest.fixture(autouse=True)
def _fresh_warnings(monkeypatch):
    monkeypatch.setattr(cache, "_warned", set())
    monkeypatch.setattr(cache, "_fallback", None)


# ------------------------------------------------------------------------ owned_dir

def test_owned_dir_makes_0700_folders_and_parents_whatever_the_umask(tmp_path):
    old = os.umask(0)
    try:
        d = cache.owned_dir(tmp_path / "a" / "b" / "c")
    finally:
        os.umask(old)
    for p in (d, d.parent, d.parent.parent):
        assert p.is_dir() and p.stat().st_mode & 0o777 == 0o700
    assert cache.owned_dir(d) == d                      # an existing one: checked, kept


def test_owned_dir_without_create(tmp_path):
    with pytest.raises(FileNotFoundError):
        cache.owned_dir(tmp_path / "missing", create=False)
    assert not (tmp_path / "missing").exists()


@pytest.mark.parametrize("mode, who", [(0o777, "group and others"), (0o757, "others"),
                                       (0o775, "group"), (0o1777, "group and others")])
def test_owned_dir_refuses_writable_by_others(tmp_path, mode, who):
    d = tmp_path / "d"
    d.mkdir()
    os.chmod(d, mode)
    with pytest.raises(UnsafePathError, match=f"writable by {who} \\(mode {mode:04o}\\)") as ei:
        cache.owned_dir(d)
    assert isinstance(ei.value, OSError) and ei.value.path == d


@needs_root
def test_owned_dir_refuses_a_foreign_owner(tmp_path):
    d = tmp_path / "d"
    d.mkdir(mode=0o700)
    os.chown(d, OTHER, OTHER)
    with pytest.raises(UnsafePathError, match=f"owned by uid {OTHER}"):
        cache.owned_dir(d)
    with pytest.raises(UnsafePathError):
        cache.owned_dir(d, create=False)


def test_owned_dir_refuses_a_file(tmp_path):
    f = tmp_path / "f"
    f.write_text("x")
    with pytest.raises(UnsafePathError, match="not a folder"):
        cache.owned_dir(f)


def test_owned_dir_symlinks(tmp_path):
    mine = tmp_path / "mine"
    mine.mkdir(mode=0o700)
    link = tmp_path / "link"
    link.symlink_to(mine)
    assert cache.owned_dir(link) == link                 # our link to our folder
    shared = tmp_path / "shared"
    shared.mkdir()
    os.chmod(shared, 0o777)
    bad = tmp_path / "bad"
    bad.symlink_to(shared)
    with pytest.raises(UnsafePathError, match="writable"):   # the target is checked
        cache.owned_dir(bad)


@needs_root
def test_owned_dir_refuses_a_symlink_planted_by_another_user(tmp_path):
    mine = tmp_path / "mine"
    mine.mkdir(mode=0o700)
    link = tmp_path / "link"
    link.symlink_to(mine)
    os.lchown(link, OTHER, OTHER)          # as in a sticky /tmp: theirs, pointing at ours
    with pytest.raises(UnsafePathError, match="symbolic link owned by uid"):
        cache.owned_dir(link)


# ------------------------------------------------------------------------ files

def test_open_private_checks_the_opened_file(tmp_path):
    f = tmp_path / "f"
    f.write_bytes(b"abc")
    os.chmod(f, 0o644)
    assert cache.read_private(f) == b"abc"
    os.chmod(f, 0o664)
    with pytest.raises(UnsafePathError, match="file .* writable by group"):
        cache.read_private(f)
    os.chmod(f, 0o600)
    link = tmp_path / "link"
    link.symlink_to(f)
    with pytest.raises(OSError):                         # O_NOFOLLOW: ELOOP
        cache.read_private(link)
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    t = time.monotonic()
    with pytest.raises(UnsafePathError, match="not a regular file"):
        cache.read_private(fifo)                           # and does not block
    assert time.monotonic() - t < 5
    with pytest.raises(UnsafePathError, match="more than 2"):
        cache.read_private(f, limit=2)


@needs_root
def test_open_private_refuses_a_foreign_file(tmp_path):
    f = tmp_path / "f"
    f.write_bytes(b"abc")
    os.chown(f, OTHER, OTHER)
    with pytest.raises(UnsafePathError, match=f"owned by uid {OTHER}"):
        cache.read_private(f)


def test_write_private_is_atomic_and_durable(tmp_path, monkeypatch):
    target = tmp_path / "x.json"
    target.write_text("old")
    log = []
    real_fsync, real_replace = os.fsync, os.replace
    monkeypatch.setattr(os, "fsync", lambda fd: (log.append(("fsync", os.readlink(
        f"/proc/self/fd/{fd}") if os.path.exists(f"/proc/self/fd/{fd}") else fd)),
        real_fsync(fd))[1])
    monkeypatch.setattr(os, "replace", lambda a, b: (log.append(("replace", str(b))),
                                                     real_replace(a, b))[1])
    cache.write_private(target, b"new", 0o640)
    assert target.read_bytes() == b"new" and target.stat().st_mode & 0o777 == 0o640
    assert [k for k, _ in log] == ["fsync", "replace", "fsync"]
    assert log[1][1] == str(target)
    if isinstance(log[2][1], str):
        assert log[2][1] == str(tmp_path)                      # the folder after the rename
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.json"]


def test_write_private_leaves_the_old_file_when_it_fails(tmp_path, monkeypatch):
    target = tmp_path / "x"
    target.write_text("old")

    def boom(fd):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(os, "fsync", boom)
    with pytest.raises(OSError, match="No space"):
        cache.write_private(target, b"new")
    assert target.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["x"]


def test_locked_excludes_another_process(tmp_path):
    lock = tmp_path / "l.lock"
    holder = textwrap.dedent(f"""
        import sys, time
        from mountfmi import cache
        with cache.locked({str(lock)!r}) as held:
            print(held, flush=True)
            time.sleep(1.0)
    """)
    p = subprocess.Popen([sys.executable, "-c", holder], stdout=subprocess.PIPE, text=True,
                         env={**os.environ, "PYTHONPATH": PYPATH})
    assert p.stdout.readline().strip() == "True"
    t = time.monotonic()
    with cache.locked(lock) as held:
        waited = time.monotonic() - t
    p.wait(timeout=30)
    assert held and waited > 0.5
    assert lock.stat().st_mode & 0o777 == 0o600


def test_locked_without_a_writable_folder_runs_unlocked(tmp_path):
    with cache.locked(tmp_path / "missing" / "l.lock") as held:
        assert held is False


# ------------------------------------------------------------------------ where

def test_cache_home(monkeypatch, tmp_path):
    monkeypatch.setenv("MOUNTFMI_CACHE", str(tmp_path / "m"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "x"))
    assert cache.cache_home() == tmp_path / "m"
    monkeypatch.delenv("MOUNTFMI_CACHE")
    assert cache.cache_home() == tmp_path / "x" / "mountfmi"
    monkeypatch.setenv("XDG_CACHE_HOME", "relative/ignored")
    monkeypatch.setenv("HOME", str(tmp_path / "h"))
    assert cache.cache_home() == tmp_path / "h" / ".cache" / "mountfmi"


def test_cache_dir_falls_back_with_one_line(monkeypatch, tmp_path, capsys):
    tmp = tmp_path / "tmp"
    tmp.mkdir(mode=0o700)
    monkeypatch.setattr(cache.tempfile, "tempdir", str(tmp))
    shared = tmp_path / "shared"
    shared.mkdir()
    os.chmod(shared, 0o777)
    monkeypatch.setenv("MOUNTFMI_CACHE", str(shared))
    got = cache.cache_dir()
    assert got == tmp / f"mountfmi-{os.geteuid()}" and got.stat().st_mode & 0o777 == 0o700
    assert cache.cache_dir() == got
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("mountfmi: warning: not using the cache "
                                               f"folder {shared}: it is writable by")
    monkeypatch.setenv("MOUNTFMI_CACHE", str(tmp_path / "fine"))
    assert cache.cache_dir() == tmp_path / "fine"
    assert capsys.readouterr().err == ""


@needs_root
def test_private_tmp_planted_means_a_fresh_private_folder(monkeypatch, tmp_path, capsys):
    tmp = tmp_path / "tmp"
    tmp.mkdir(mode=0o700)
    monkeypatch.setattr(cache.tempfile, "tempdir", str(tmp))
    planted = tmp / f"mountfmi-{os.geteuid()}"
    planted.mkdir(mode=0o755)
    os.chown(planted, OTHER, OTHER)
    got = cache.private_tmp()
    assert got != planted and got.parent == tmp and got.name.startswith(planted.name + "-")
    assert got.stat().st_mode & 0o777 == 0o700 and got.stat().st_uid == os.geteuid()
    assert cache.private_tmp() == got                     # one per process
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and f"owned by uid {OTHER}" in err[0]


# ------------------------------------------------------------------------ content

def _tree(root: Path, files):
    for n, b in files.items():
        (root / n).parent.mkdir(parents=True, exist_ok=True)
        (root / n).write_bytes(b)


FILES = {"series.fmu": b"PK\x03\x04 series", "sub/parallel.fmu": b"PK\x03\x04 parallel"}
HASHES = {n: cache.sha256_bytes(b) for n, b in FILES.items()}


def test_tree_manifest_and_verify_tree(tmp_path):
    root = cache.owned_dir(tmp_path / "r")
    _tree(root, FILES)
    (root / ".complete").write_text("x")
    assert cache.tree_manifest(root, ignore=[".complete"]) == HASHES
    cache.verify_tree(root, HASHES, ignore=[".complete"])
    with pytest.raises(UnsafePathError, match=r"\.complete should not be there"):
        cache.verify_tree(root, HASHES)
    (root / "sub" / "parallel.fmu").write_bytes(b"PK\x03\x04 planted")
    with pytest.raises(UnsafePathError, match="sub/parallel.fmu has SHA-256"):
        cache.verify_tree(root, HASHES, ignore=[".complete"])
    (root / "sub" / "parallel.fmu").unlink()
    with pytest.raises(UnsafePathError, match="sub/parallel.fmu is missing"):
        cache.verify_tree(root, HASHES, ignore=[".complete"])


@pytest.mark.parametrize("plant", ["symlinked file", "symlinked folder", "writable folder",
                                   "writable file", "writable root"])
def test_verify_tree_refuses_what_others_could_change(tmp_path, plant):
    root = cache.owned_dir(tmp_path / "r")
    _tree(root, FILES)
    if plant == "symlinked file":
        os.replace(root / "series.fmu", tmp_path / "elsewhere")
        (root / "series.fmu").symlink_to(tmp_path / "elsewhere")
    elif plant == "symlinked folder":
        os.replace(root / "sub", tmp_path / "subelsewhere")
        (root / "sub").symlink_to(tmp_path / "subelsewhere")
    elif plant == "writable folder":
        os.chmod(root / "sub", 0o777)
    elif plant == "writable file":
        os.chmod(root / "series.fmu", 0o666)
    else:
        os.chmod(root, 0o777)
    with pytest.raises(UnsafePathError):
        cache.verify_tree(root, HASHES)


@needs_root
def test_verify_tree_refuses_a_foreign_file_or_folder(tmp_path):
    root = cache.owned_dir(tmp_path / "r")
    _tree(root, FILES)
    os.chown(root / "series.fmu", OTHER, OTHER)
    with pytest.raises(UnsafePathError, match=f"owned by uid {OTHER}"):
        cache.verify_tree(root, HASHES)
    os.chown(root / "series.fmu", 0, 0)
    os.chown(root, OTHER, OTHER)
    with pytest.raises(UnsafePathError, match=f"owned by uid {OTHER}"):
        cache.verify_tree(root, HASHES)


def test_publish_tree_makes_reuses_and_repairs(tmp_path):
    root = tmp_path / "mountfmi-dask-fmus-0123"
    assert cache.publish_tree(root, FILES) == root
    assert root.stat().st_mode & 0o777 == 0o700 and (root / ".complete").is_file()
    cache.verify_tree(root, HASHES, ignore=[".complete"])
    ino = root.stat().st_ino
    assert cache.publish_tree(root, FILES) == root and root.stat().st_ino == ino  # reused
    (root / "series.fmu").write_bytes(b"damaged")                   # ours but wrong
    assert cache.publish_tree(root, FILES) == root
    cache.verify_tree(root, HASHES, ignore=[".complete"])
    (root / ".complete").unlink()                                    # a half-made one
    assert cache.publish_tree(root, FILES) == root and (root / ".complete").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == [root.name]  # nothing left over
    assert cache.publish_tree(root, FILES, marker_text="digest-b") == root   # another bundle
    assert (root / ".complete").read_text() == "digest-b"
    with pytest.raises(ValueError, match="bad entry"):
        cache.publish_tree(root, {"../escape": b""})


@needs_root
def test_publish_tree_does_not_use_a_planted_folder(tmp_path, capsys):
    root = tmp_path / "mountfmi-dask-fmus-0123"
    root.mkdir(mode=0o755)
    _tree(root, FILES)                       # the right files, even, but not ours
    (root / ".complete").write_text("x")
    for p in [root, *root.rglob("*")]:
        os.chown(p, OTHER, OTHER)
    got = cache.publish_tree(root, FILES)
    assert got != root and got.stat().st_uid == os.geteuid()
    cache.verify_tree(got, HASHES, ignore=[".complete"])
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and f"not reusing {root}" in err[0]
    assert root.stat().st_uid == OTHER                           # left alone


def test_publish_tree_concurrently(tmp_path):
    root = tmp_path / "bundle"
    script = textwrap.dedent(f"""
        import os, sys, time
        from pathlib import Path
        from mountfmi import cache
        while not os.path.exists({str(tmp_path / 'go')!r}):
            time.sleep(0.001)
        files = {{f"f{{i}}.bin": bytes([i]) * 100000 for i in range(20)}}
        got = cache.publish_tree({str(root)!r}, files)
        cache.verify_tree(got, {{n: cache.sha256_bytes(b) for n, b in files.items()}},
                          ignore=[".complete"])
        print(got)
    """)
    env = {**os.environ, "PYTHONPATH": PYPATH}
    procs = [subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True, env=env) for _ in range(4)]
    time.sleep(0.8)
    (tmp_path / "go").touch()
    outs = [p.communicate(timeout=60) for p in procs]
    assert all(p.returncode == 0 for p in procs), [e for _, e in outs]
    assert {o.strip() for o, _ in outs} == {str(root)}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bundle", "go"]
