"""A full disk during a sweep: one line on stderr and exit 2, no half-written file, and the
sweep resumes once there is room again (issue 16, item 5).

Before, a full disk gave a 20-line traceback from the journal or figure writer (exit 1).
The output folder is on a 2 MiB tmpfs (mounted for the test, which needs root -- or
skipped with the reason); the sweep is held at a phase by the MOUNTFMI_SWEEP_HOLD hook
and the tmpfs filled there, so that each writer meets the full disk: sweep.json (full
before the start), a journal entry, the table, the figures, the summary; and a sweep too
large for the disk fills it by itself.
"""

import errno
import json
import os
import subprocess
import sys
import time

import pytest

import fmu_info
from test_sweep_sigkill import png_problem

REPO = fmu_info.REPO
ARGS = ["--mount", "series", "--vary", "C=400,1000,2000", "--method", "linearize",
        "--freq", "0.1:100:200:log", "--jobs", "1"]
BIG = ["--method", "linearize", "--freq", "0.1:100:2000:log", "--jobs", "1", "--no-plots"]


def env(**extra):
    e = dict(os.environ, PYTHONPATH=str(REPO / "python"))
    for k in ("MOUNTFMI_SWEEP_STOP_AFTER", "MOUNTFMI_SWEEP_HOLD"):
        e.pop(k, None)
    e.update(extra)
    return e


def command(out, args=ARGS, *extra):
    return [sys.executable, "-m", "mountfmi", "sweep", *args, "--out", str(out), *extra]


@pytest.fixture
def small_disk(tmp_path):
    """A 2 MiB tmpfs at tmp_path/disk, unmounted afterwards."""
    d = tmp_path / "disk"
    d.mkdir()
    if not hasattr(os, "geteuid") or os.geteuid() != 0:
        pytest.skip("mounting a small tmpfs needs root (mount -t tmpfs -o size=2m); "
                    "this test runs as an ordinary user")
    try:
        r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=2m,mode=0755", "tmpfs",
                            str(d)], capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired) as exc:
        pytest.skip(f"cannot run mount here: {exc}")
    if r.returncode != 0:
        pytest.skip(f"this machine does not allow mounting a tmpfs: {r.stderr.strip()}")
    try:
        yield d
    finally:
        subprocess.run(["umount", "-l", str(d)], capture_output=True, timeout=30)


def fill(disk):
    """Fill the file system of `disk` to the last byte; the filler's path."""
    p = disk / "filler"
    fd = os.open(p, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o600)
    try:
        for chunk in (1 << 16, 4096, 512, 1):
            try:
                while True:
                    os.write(fd, b"\0" * chunk)
            except OSError as exc:
                assert exc.errno == errno.ENOSPC, exc
    finally:
        os.close(fd)
    return p


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("ref") / "sweep"
    r = subprocess.run(command(out), cwd=REPO, env=env(), capture_output=True, text=True,
                       timeout=180)
    assert r.returncode == 0, r.stderr
    return {"csv": (out / "transmissibility.csv").read_bytes(),
            "figures": sorted(p.name for p in out.glob("*.png"))}


def half_written(out, reference):
    """What in `out` is not complete: temporary files, a table that is not the whole
    table, a summary that does not parse, a PNG that is cut, a journal entry whose
    checksum does not match."""
    from mountfmi import sweep
    from mountfmi.sweep import journal
    bad = []
    for root, _, names in os.walk(out):
        bad += [os.path.join(root, n) for n in names if n.endswith(".tmp")]
    csv = out / "transmissibility.csv"
    if csv.exists() and csv.read_bytes() != reference["csv"]:
        bad.append("transmissibility.csv is not the whole table")
    for n in ("summary.json", "sweep.json"):
        if (out / n).exists():
            try:
                json.loads((out / n).read_text())
            except ValueError:
                bad.append(f"{n} does not parse")
    for p in out.glob("*.png"):
        if png_problem(p):
            bad.append(f"{p.name}: {png_problem(p)}")
    for p in (out / "journal").glob("*.json") if (out / "journal").is_dir() else ():
        entry = json.loads(p.read_text())
        if entry.get(sweep.CHECKSUM) != journal._entry_sha256(entry):
            bad.append(f"journal entry {p.name} is not complete")
    return bad


PHASES = ["start", "entry1", "table", "figures", "summary"]
WHAT = {"start": "sweep.json", "entry1": "journal", "table": "transmissibility.csv",
        "figures": "the figures", "summary": "the summary"}


def in_process(argv, capsys, monkeypatch, hold=None, on_hold=None):
    """`python -m mountfmi sweep ARGV` in this process (no interpreter start-up), in a
    thread when it is to be held at a phase; (exit code, stdout, stderr)."""
    import threading
    from mountfmi import cli
    capsys.readouterr()
    for k in ("MOUNTFMI_SWEEP_STOP_AFTER", "MOUNTFMI_SWEEP_HOLD"):
        monkeypatch.delenv(k, raising=False)
    if hold is None:
        rc = cli.main(["sweep", *argv])
    else:
        phase, gate = hold
        monkeypatch.setenv("MOUNTFMI_SWEEP_HOLD", f"{phase}:{gate}")
        box = {}

        def run():
            try:
                box["rc"] = cli.main(["sweep", *argv])
            except BaseException as exc:  # noqa: BLE001 - a traceback is what we test for
                box["exc"] = exc
        th = threading.Thread(target=run)
        th.start()
        try:
            t_end = time.monotonic() + 120
            while not os.path.exists(f"{gate}.held"):
                assert th.is_alive(), box
                assert time.monotonic() < t_end
                time.sleep(0.005)
            on_hold()
        finally:
            gate.touch()
            th.join(180)
        monkeypatch.delenv("MOUNTFMI_SWEEP_HOLD")
        assert "exc" not in box, f"raised {box.get('exc')!r}"
        rc = box["rc"]
    o, e = capsys.readouterr()
    return rc, o, e


@pytest.mark.parametrize("phase", PHASES)
def test_full_disk_is_one_line_and_exit_2_then_resume(small_disk, tmp_path, reference,
                                                      phase, capsys, monkeypatch):
    out, gate = small_disk / "sweep", tmp_path / "go"
    filled = []
    if phase == "start":   # the real command line, on a disk full from the start
        filled.append(fill(small_disk))
        r = subprocess.run(command(out), cwd=REPO, env=env(), capture_output=True,
                           text=True, timeout=180)
        rc, err = r.returncode, r.stderr
    else:
        rc, _, err = in_process([*ARGS, "--out", str(out)], capsys, monkeypatch,
                                hold=(phase, gate),
                                on_hold=lambda: filled.append(fill(small_disk)))
    assert rc == 2, err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert err.startswith("sweep: cannot write") and "No space left on device" in err, err
    assert WHAT[phase] in err, err
    assert not half_written(out, reference)

    filled[0].unlink()                     # room again: --resume completes the sweep
    rc, _, err = in_process([*ARGS, "--out", str(out), "--resume"], capsys, monkeypatch)
    assert rc == 0, err
    assert (out / "transmissibility.csv").read_bytes() == reference["csv"]
    assert sorted(p.name for p in out.glob("*.png")) == reference["figures"]
    assert not half_written(out, reference)


def test_sweep_larger_than_the_disk(small_disk, reference):
    """No filler: twelve curves of 2000 points do not fit in 2 MiB."""
    out = small_disk / "big"
    r = subprocess.run(command(out, BIG), cwd=REPO, env=env(), capture_output=True,
                       text=True, timeout=180)
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("\n") == 1 and "No space left on device" in r.stderr, r.stderr
    assert "rerun with --resume" in r.stderr       # some curves were journaled
    assert not [n for _, _, ns in os.walk(out) for n in ns if n.endswith(".tmp")]
    assert not (out / "transmissibility.csv").exists()
