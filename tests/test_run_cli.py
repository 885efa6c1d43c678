"""`python -m mountfmi run`: one experiment to CSV; bad arguments exit 2 with one line."""
import csv
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mountfmi import cli
from mountfmi import closedform as cf
from mountfmi.experiment import CSV_COLUMNS

ROOT = Path(__file__).resolve().parents[1]


def run(argv, capsys):
    rc = cli.main(["run"] + argv)
    out, err = capsys.readouterr()
    return rc, out, err


def read_csv(path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], rows[1:]


def test_run_writes_csv_with_exact_columns(tmp_path, capsys):
    out = tmp_path / "series.csv"
    rc, stdout, err = run(["--mount", "series", "--method", "linearize", "--set", "C=400",
                           "--freq", "0.1:100:25:log", "--out", str(out)], capsys)
    assert rc == 0, err
    header, rows = read_csv(out)
    assert header == list(CSV_COLUMNS) == ["frequency_hz", "magnitude", "phase_deg",
                                           "coherence", "closed_form_magnitude",
                                           "closed_form_phase_deg", "validity", "warning"]
    assert len(rows) == 25
    f = np.array([float(r[0]) for r in rows])
    np.testing.assert_allclose(f, np.geomspace(0.1, 100, 25))
    mag = np.array([float(r[1]) for r in rows])
    np.testing.assert_allclose(mag, np.abs(cf.transmissibility("series", f, C=400.0)),
                               rtol=1e-9)
    assert all(r[3] == "" for r in rows)                     # no coherence: empty cell
    assert "largest error" in stdout and "%" in stdout and "deg" in stdout
    assert sorted(p.name for p in tmp_path.iterdir()) == ["series.csv"]   # no temp file


def test_run_multisine_with_plot(tmp_path, capsys):
    out, png = tmp_path / "p.csv", tmp_path / "p.png"
    rc, stdout, err = run(["--mount", "parallel", "--freq", "0.5:20:15:log", "--out",
                           str(out), "--plot", str(png)], capsys)
    assert rc == 0, err
    header, rows = read_csv(out)
    assert header == list(CSV_COLUMNS) and len(rows) == 15
    assert png.stat().st_size > 10_000
    # the printed errors are against the closed form and small
    pct = float(stdout.split("|T|")[1].split("%")[0])
    assert pct < 0.1


@pytest.mark.parametrize("method", ["multisine", "chirp"])
def test_run_stitched_takes_every_method(tmp_path, capsys, method):
    out = tmp_path / "s.csv"
    rc, stdout, err = run(["--mount", "series", "--assembly", "stitched", "--method", method,
                           "--freq", "0.5:20:6:log", "--out", str(out)], capsys)
    assert rc == 0, err
    _, rows = read_csv(out)
    assert len(rows) == 6
    assert max(abs(float(r[1]) / float(r[4]) - 1) for r in rows) < 5e-3


def test_run_random_has_coherence(tmp_path, capsys):
    out = tmp_path / "r.csv"
    rc, _, err = run(["--mount", "typeI", "--method", "random", "--freq", "2:20:6:log",
                      "--set", "Cd=200", "--out", str(out)], capsys)
    assert rc == 0, err
    _, rows = read_csv(out)
    assert all(0.9 < float(r[3]) <= 1.0 + 1e-12 for r in rows)


@pytest.mark.parametrize("argv, words", [
    (["--mount", "hydraulic"], ["--mount", "hydraulic"]),
    (["--mount", "series", "--freq", "100:0.1:200:log"], ["--freq", "STOP"]),
    (["--mount", "series", "--freq", "0.1:100:lots:log"], ["--freq", "N"]),
    (["--mount", "series", "--freq", "0.1:100:20:cubic"], ["spacing"]),
    (["--mount", "series", "--set", "Kd=1600"], ["Kd", "series"]),
    (["--mount", "parallel", "--set", "M=-250"], ["M", "> 0"]),
    (["--mount", "parallel", "--set", "M"], ["NAME=VALUE"]),
    (["--mount", "parallel", "--method", "hammer"], ["--method"]),
    # a random base of 3803 lines on a dense grid: more than the random source FMU takes
    (["--mount", "parallel", "--assembly", "stitched", "--method", "random", "--freq",
      "1:1.5:400:log"], ["at most 128", "stitched-external"]),
    (["--mount", "parallel", "--fmu-dir", "/nonexistent/fmus"], ["--fmu-dir"]),
])
def test_run_errors_exit_2_with_one_line_and_no_csv(tmp_path, capsys, argv, words):
    out = tmp_path / "bad.csv"
    rc, stdout, err = run(argv + ["--out", str(out)], capsys)
    assert rc == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    for w in words:
        assert w in lines[0]
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_python_m_mountfmi_run_end_to_end(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(ROOT / "python"))
    out = tmp_path / "t2.csv"
    p = subprocess.run([sys.executable, "-m", "mountfmi", "run", "--mount", "typeII",
                        "--method", "linearize", "--set", "Kd=1600", "--freq", "0.1:10:5",
                        "--out", str(out)], capture_output=True, text=True, env=env,
                       cwd=tmp_path, timeout=120)
    assert p.returncode == 0, p.stderr
    assert out.read_text().splitlines()[0] == ",".join(CSV_COLUMNS)
    bad = subprocess.run([sys.executable, "-m", "mountfmi", "run", "--mount", "typeII",
                          "--set", "Kd=-1", "--out", str(tmp_path / "x.csv")],
                         capture_output=True, text=True, env=env, cwd=tmp_path, timeout=120)
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x.csv").exists()
