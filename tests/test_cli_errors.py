"""One line on stderr and exit codes that mean the same in every verb (issue 16, item 5).

2: the input is wrong (a bad output path, a damaged FMU, a lost Dask cluster); 1: the
computation failed.  Before: tracebacks for `--out` under /proc or inside a file (rig,
fit, design, build, references, export-crosscheck), for a corrupt FMU in `build --check`,
`fit --mount fmu` and `rig`, for an encrypted FMU in `run`; the same bit-flipped FMU
exited 1 from the monolithic assembly and 2 from the stitched one; `run --plot` named its
temporary file; a lost Dask cluster was a FutureCancelledError traceback; `fit` refused
`run --method linearize`'s CSV.  Every case runs `python -m mountfmi` in a subprocess.
"""
from __future__ import annotations

import io
import os
import resource
import shutil
import struct
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
FMUS = REPO / "fmus"
FREQ = ["--freq", "1:2:3:lin"]


def env(**extra):
    e = dict(os.environ, PYTHONPATH=str(REPO / "python"))
    for k in ("MOUNTFMI_DEBUG", "MOUNTFMI_SWEEP_HOLD", "MOUNTFMI_SWEEP_STOP_AFTER"):
        e.pop(k, None)
    e.update(extra)
    return e


def cli(*args, cwd=None, timeout=240, preexec_fn=None, **extra):
    return subprocess.run([sys.executable, "-m", "mountfmi", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd, env=env(**extra),
                          timeout=timeout, preexec_fn=preexec_fn)


def one_line(r, code, *needles):
    """Exit `code`, exactly one line on stderr, holding every needle, no traceback."""
    lines = r.stderr.strip().splitlines()
    assert r.returncode == code, r.stderr[-3000:]
    assert len(lines) == 1, r.stderr[-3000:]
    assert "Traceback" not in r.stderr
    for n in needles:
        assert str(n) in lines[0], (n, lines[0])
    return lines[0]


# ------------------------------------------------------------------ bad output paths

@pytest.fixture(scope="module")
def rig_csv(tmp_path_factory):
    """A measured CSV for `fit` (the project's own `run --method linearize` output)."""
    p = tmp_path_factory.mktemp("fitin") / "lin.csv"
    r = cli("run", "--mount", "series", "--method", "linearize", "--freq", "1:100:40:log",
            "--out", p)
    assert r.returncode == 0, r.stderr
    return p


def _out_dir_verbs(out, csv):
    """verb -> argv writing into the output folder `out` (the path checks come first)."""
    return {
        "sweep": ["sweep", "--mount", "series", "--method", "linearize", *FREQ, "--jobs", "1",
                  "--no-plots", "--out", out],
        "rig": ["rig", "--config", "series", "--hits", "1", "--duration", "0.5", "--no-plot",
                "--out", out],
        "fit": ["fit", "--measured", csv, "--mount", "series", "--band", "1", "100",
                "--no-plot", "--out", out],
        "design": ["design", "--no-plots", "--out", out],
        "build": ["build", "SeriesMount", "--fmi", "2", "--platforms", "host", "--out", out],
        "references": ["references", "--out", out],
        "export-crosscheck": ["export-crosscheck", out, "SeriesMount"],
    }


DIR_VERBS = ["sweep", "rig", "fit", "design", "build", "references", "export-crosscheck"]
BAD_DIRS = ["under-proc", "proc-child", "inside-a-file", "is-a-file"]


def _bad(kind, tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("not a folder\n")
    return {"under-proc": Path("/proc/mountfmi-nope/out"),
            "proc-child": Path("/proc/mountfmi-nope"),
            "inside-a-file": afile / "out",
            "is-a-file": afile}[kind]


@pytest.mark.parametrize("kind", BAD_DIRS)
@pytest.mark.parametrize("verb", DIR_VERBS)
def test_bad_output_folder_is_one_line_exit_2_before_any_work(verb, kind, tmp_path, rig_csv):
    out = _bad(kind, tmp_path)
    before = sorted(tmp_path.iterdir())
    t0 = time.monotonic()
    r = cli(*_out_dir_verbs(out, rig_csv)[verb], cwd=tmp_path)
    one_line(r, 2, out)
    assert sorted(tmp_path.iterdir()) == before          # nothing written beside it
    assert time.monotonic() - t0 < 60                      # refused before the work


@pytest.mark.parametrize("option", ["--out", "--plot"])
@pytest.mark.parametrize("kind", ["under-proc", "proc-child", "inside-a-file", "a-folder"])
def test_run_bad_output_file_is_one_line_exit_2(option, kind, tmp_path):
    path = (tmp_path if kind == "a-folder" else _bad(kind, tmp_path))
    name = {"--out": ".csv", "--plot": ".png"}[option]
    path = path if kind == "a-folder" else Path(str(path) + name)
    if kind == "a-folder" and option == "--plot":
        path = tmp_path / "fig.png"
        path.mkdir()
    args = {"--out": path, "--plot": tmp_path / "ok.csv"}
    r = cli("run", "--mount", "series", "--method", "linearize", *FREQ, "--out", args["--out"],
            *(["--plot", path] if option == "--plot" else []), cwd=tmp_path)
    one_line(r, 2, path)
    assert not (tmp_path / "ok.csv").exists()   # checked before the experiment ran


def _limit_file_size(nbytes):
    def apply():
        resource.setrlimit(resource.RLIMIT_FSIZE, (nbytes, nbytes))
    return apply


def test_run_that_cannot_write_names_the_users_path_not_a_temporary_file(tmp_path):
    """A write failing half-way (file size limit: EFBIG, as a full disk gives ENOSPC) is
    one line naming --out, exit 2, and no file (not even the temporary one) is left."""
    out = tmp_path / "big.csv"
    r = cli("run", "--mount", "series", "--method", "linearize", "--freq", "1:100:6000:log",
            "--out", out, cwd=tmp_path, preexec_fn=_limit_file_size(300_000))
    line = one_line(r, 2, out)
    assert ".tmp" not in line
    assert list(tmp_path.iterdir()) == []


@pytest.fixture
def full_disk(tmp_path):
    """A 1 MiB tmpfs at tmp_path/disk, filled up, unmounted afterwards (needs root)."""
    d = tmp_path / "disk"
    d.mkdir()
    if not hasattr(os, "geteuid") or os.geteuid() != 0:
        pytest.skip("mounting a small tmpfs needs root; this test runs as an ordinary user")
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(d)],
                       capture_output=True, text=True, timeout=30)
    if r.returncode != 0:
        pytest.skip(f"this machine does not allow mounting a tmpfs: {r.stderr.strip()}")
    try:
        with open(d / "fill", "wb") as fh, pytest.raises(OSError):
            while True:
                fh.write(b"\0" * 65536)
                fh.flush()
        yield d
    finally:
        subprocess.run(["umount", "-l", str(d)], capture_output=True, timeout=30)


@pytest.mark.parametrize("verb", ["run", "run --plot", "rig", "fit", "design"])
def test_full_disk_is_one_line_exit_2_naming_the_file(verb, full_disk, rig_csv, tmp_path):
    d = full_disk
    argv = {"run": ["run", "--mount", "series", "--method", "linearize", *FREQ,
                    "--out", d / "r.csv"],
            "run --plot": ["run", "--mount", "series", "--method", "linearize", *FREQ,
                           "--out", tmp_path / "r.csv", "--plot", d / "r.png"],
            "rig": _out_dir_verbs(d / "o", rig_csv)["rig"],
            "fit": _out_dir_verbs(d / "o", rig_csv)["fit"],
            "design": _out_dir_verbs(d / "o", rig_csv)["design"]}[verb]
    line = one_line(cli(*argv, cwd=tmp_path), 2, d, "No space left on device")
    assert ".tmp" not in line
    assert [p.name for p in d.rglob("*") if p.is_file()] == ["fill"]   # nothing half-written


# ------------------------------------------------------------------ damaged FMUs

def _patch_headers(raw: bytes, fn) -> bytes:
    b = bytearray(raw)
    for sig, central in ((b"PK\x01\x02", True), (b"PK\x03\x04", False)):
        i = b.find(sig)
        while i >= 0:
            fn(b, i, central)
            i = b.find(sig, i + 4)
    return bytes(b)


def _method_bzip2(b, i, central):
    off = 10 if central else 8
    b[i + off:i + off + 2] = struct.pack("<H", 12)


def _encrypted(b, i, central):
    off = 8 if central else 6
    b[i + off:i + off + 2] = struct.pack("<H", struct.unpack_from("<H", b, i + off)[0] | 1)


def _long_name(raw: bytes) -> bytes:
    buf = io.BytesIO()
    with zipfile.ZipFile(io.BytesIO(raw)) as zin, \
            zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zout:
        for info in zin.infolist():
            zout.writestr(info, zin.read(info))
        zout.writestr("documentation/" + "x" * 300 + ".txt", "a 300-character name")
    return buf.getvalue()


def _bit_flip(raw: bytes) -> bytes:
    b = bytearray(raw)
    for i in range(len(b) // 3, len(b) // 3 + 64):
        b[i] ^= 0xFF
    return bytes(b)


DAMAGE = {
    "truncated": lambda raw: raw[: len(raw) // 2],
    "bit-flipped": _bit_flip,
    "bzip2": lambda raw: _patch_headers(raw, _method_bzip2),
    "encrypted": lambda raw: _patch_headers(raw, _encrypted),
    "300-char-name": _long_name,
}
DAMAGED = ("SeriesMount.fmu", "QuarterCarSeries.fmu", "RigSeries.fmu")


@pytest.fixture(scope="module")
def damaged_dirs(tmp_path_factory):
    """kind -> an FMU folder (copy of fmus/) whose series FMUs have that damage."""
    out = {}
    for kind, damage in DAMAGE.items():
        d = tmp_path_factory.mktemp(kind)
        for p in FMUS.iterdir():
            if p.is_file():
                shutil.copy2(p, d / p.name)
        for n in DAMAGED:
            (d / n).write_bytes(damage((FMUS / n).read_bytes()))
        out[kind] = d
    return out


@pytest.mark.parametrize("kind", list(DAMAGE))
@pytest.mark.parametrize("assembly", ["monolithic", "stitched", "stitched-external"])
def test_run_damaged_fmu_exits_2_in_every_assembly(kind, assembly, damaged_dirs, tmp_path):
    r = cli("run", "--mount", "series", "--assembly", assembly, "--method", "linearize",
            *FREQ, "--fmu-dir", damaged_dirs[kind], "--out", tmp_path / "t.csv")
    line = one_line(r, 2)
    assert "SeriesMount.fmu" in line or "QuarterCarSeries.fmu" in line, line
    assert not (tmp_path / "t.csv").exists()


@pytest.mark.parametrize("kind", list(DAMAGE))
def test_build_check_damaged_fmu_exits_2_naming_it(kind, damaged_dirs):
    r = cli("build", "--check", "SeriesMount", "--fmi", "2", "--out", damaged_dirs[kind])
    one_line(r, 2, "SeriesMount.fmu", "python -m mountfmi build SeriesMount")


@pytest.mark.parametrize("kind", list(DAMAGE))
def test_fit_mount_fmu_damaged_exits_2_naming_it(kind, damaged_dirs, rig_csv, tmp_path):
    r = cli("fit", "--measured", rig_csv, "--mount", "fmu", "--fmu",
            damaged_dirs[kind] / "RigSeries.fmu", "--no-plot", "--out", tmp_path / "fit")
    one_line(r, 2, "RigSeries.fmu")
    assert not (tmp_path / "fit").exists()


@pytest.mark.parametrize("kind", ["bit-flipped", "encrypted"])
def test_sweep_damaged_fmu_exits_2_before_any_task(kind, damaged_dirs, tmp_path):
    r = cli("sweep", "--mount", "series", "--method", "linearize", *FREQ, "--jobs", "1",
            "--no-plots", "--fmu-dir", damaged_dirs[kind], "--out", tmp_path / "sw")
    one_line(r, 2, "QuarterCarSeries.fmu" if kind == "bit-flipped" else "SeriesMount.fmu")
    assert not (tmp_path / "sw").exists()


# ------------------------------------------------------------------ fit reads run's CSV

def test_fit_accepts_run_linearize_csv(rig_csv, tmp_path):
    """run --method linearize writes an empty coherence column: no coherence, not an error."""
    assert ",coherence," in rig_csv.read_text().splitlines()[0]
    r = cli("fit", "--measured", rig_csv, "--mount", "series", "--fit", "C", "--band", "1",
            "100", "--no-plot", "--out", tmp_path / "fit")
    assert r.returncode == 0, r.stderr
    import json
    fitted = json.loads((tmp_path / "fit" / "fit.json").read_text())["fitted"]["C"]
    assert fitted == pytest.approx(1000.0, rel=1e-6)   # the series mount's default C


# ------------------------------------------------------------------ lost Dask cluster

_CLUSTER = """
import os, sys, time
from distributed import LocalCluster
if __name__ == "__main__":
    c = LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None)
    print(c.scheduler_address, flush=True)
    while not os.path.exists(sys.argv[1]):
        time.sleep(0.05)
    if sys.argv[2] == "scheduler":
        c.close()
    else:
        c.scale(0)
        time.sleep(120)
"""


@pytest.mark.parametrize("lose", ["scheduler", "workers"])
def test_sweep_losing_the_dask_cluster_is_one_line_exit_2(lose, tmp_path):
    pytest.importorskip("distributed", reason="the Dask executor needs dask.distributed")
    script = tmp_path / "cluster.py"
    script.write_text(_CLUSTER)
    stop, hold = tmp_path / "stop", tmp_path / "hold"
    cluster = subprocess.Popen([sys.executable, str(script), str(stop), lose],
                               stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        address = cluster.stdout.readline().strip()
        assert address.startswith("tcp://"), address
        out = tmp_path / "sw"
        sweep = subprocess.Popen(
            [sys.executable, "-m", "mountfmi", "sweep", "--mount", "series", "--vary",
             "C=400,1000,2000,3000", "--method", "stepped-sine", *FREQ, "--executor", "dask",
             "--scheduler", address, "--no-plots", "--out", str(out)],
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
            env=env(MOUNTFMI_SWEEP_HOLD=f"entry1:{hold}", MOUNTFMI_DASK_NO_WORKER_TIMEOUT="3"))
        t_end = time.monotonic() + 120
        while not Path(str(hold) + ".held").exists() and sweep.poll() is None:
            assert time.monotonic() < t_end, "the sweep never journaled its first curve"
            time.sleep(0.05)
        stop.touch()                    # the cluster goes away with curves still to come
        time.sleep(2)
        hold.touch()
        _, err = sweep.communicate(timeout=120)
        r = subprocess.CompletedProcess(sweep.args, sweep.returncode, "", err)
        one_line(r, 2, "Dask", address, "--resume")
        assert len(list((out / "journal").glob("*.json"))) >= 1   # kept for --resume
    finally:
        cluster.kill()
        cluster.wait(timeout=30)


# ------------------------------------------------------------------ the one mapping

def test_exit_code_maps_each_kind_of_error_in_one_place():
    from mountfmi import cli as c, fmu, sweep
    from mountfmi.cosim.master import CosimError, CosimInputError
    cases = [
        (c.UsageError("run: --freq: bad"), 2),
        (fmu.FMUError("X.fmu is a damaged zip archive"), 2),
        (OSError(28, "No space left on device", "/data/out.csv"), 2),
        (ValueError("bad input"), 2),
        (sweep.SweepOutputError("cannot write"), 2),
        (sweep.SweepBusyError("in use"), 2),
        (sweep.SweepClusterError("gone"), 2),
        (sweep.SweepError("3 of 3 tasks failed"), 1),
        (sweep.SweepInputError("3 of 3 tasks failed: Unsuitable"), 2),
        (CosimInputError("SeriesMount", "fmi2Instantiate", 0.0, "cannot load"), 2),
        (fmu.FMICallError("X.fmu: fmi2DoStep failed at t=1"), 1),
        (CosimError("body", "fmi2DoStep", 1.0, "error"), 1),
        (c.ComputationError("solver diverged"), 1),
        (KeyError("oops"), 1),
    ]
    for exc, code in cases:
        got, line = c.exit_code(exc, "verb")
        assert got == code, (exc, got, line)
        assert "\n" not in line
        assert line.startswith("verb") or isinstance(exc, c.UsageError)  # it says its verb
    assert "/data/out.csv" in c.exit_code(cases[2][0], "run")[1]
    assert c.exit_code(KeyError("oops"), "run")[1].endswith("(a bug: please report)")
    assert "(a bug" not in c.exit_code(sweep.SweepError("x"), "sweep")[1]


def test_cosim_errors_cross_process_boundaries():
    """A sweep's pool and Dask workers send a task's exception back pickled."""
    import pickle
    from mountfmi.cosim.master import CosimError, CosimInputError
    for exc in (CosimError("body", "fmi2DoStep", 1.5, "diverged", 3),
                CosimInputError("SeriesMount", "fmi2Instantiate", 0.0, "cannot load")):
        back = pickle.loads(pickle.dumps(exc))
        assert type(back) is type(exc) and str(back) == str(exc)
        assert (back.component, back.call, back.time, back.status) == \
            (exc.component, exc.call, exc.time, exc.status)


def _broken_binary(raw: bytes) -> bytes:
    """The zip intact, the Linux binary replaced by bytes that are no shared library."""
    buf = io.BytesIO()
    with zipfile.ZipFile(io.BytesIO(raw)) as zin, \
            zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zout:
        for info in zin.infolist():
            data = zin.read(info)
            if info.filename.startswith("binaries/linux64/"):
                data = b"\x7fELF not really" + bytes(4096)
            zout.writestr(info, data)
    return buf.getvalue()


@pytest.mark.parametrize("assembly", ["monolithic", "stitched", "stitched-external"])
def test_an_fmu_whose_binary_does_not_load_exits_2_in_every_assembly(assembly, tmp_path):
    d = tmp_path / "fmus"
    shutil.copytree(FMUS, d, ignore=shutil.ignore_patterns("fmi3"))
    for n in ("SeriesMount.fmu", "QuarterCarSeries.fmu"):
        (d / n).write_bytes(_broken_binary((FMUS / n).read_bytes()))
    r = cli("run", "--mount", "series", "--assembly", assembly, "--method", "stepped-sine",
            *FREQ, "--fmu-dir", d, "--out", tmp_path / "t.csv")
    line = one_line(r, 2)
    assert "SeriesMount" in line or "QuarterCarSeries" in line, line
    assert not (tmp_path / "t.csv").exists()


def test_a_sweep_whose_every_task_is_refused_for_its_input_exits_2(tmp_path):
    """The chirp refuses a mount whose response outlasts its quiet tail (as under `run`)."""
    r = cli("sweep", "--mount", "parallel", "--set", "C=10", "--method", "chirp",
            "--freq", "0.5:5:5:log", "--jobs", "1", "--no-plots", "--out", tmp_path / "sw")
    one_line(r, 2, "tasks failed", "Unsuitable")
