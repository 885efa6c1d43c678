"""Method `record`: T under a user's base-motion record (a CSV of time, displacement),
Welch H1 over the record after its fade-in, on every assembly (the stitched one plays
the record through the BaseTable source FMU); bad records and misuse are one clear line."""
from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from mountfmi import excitation as ex
from mountfmi import experiment as E
from mountfmi.experiment import methods

FREQ = np.geomspace(0.3, 30.0, 25)


@pytest.fixture(scope="module")
def record(tmp_path_factory):
    """A road-like record: band-limited random displacement, 200 s at 250 Hz, starting
    at t = 3 s (the method moves it to 0), written in the BaseTable format."""
    sig = ex.BandLimitedRandom(1e-3, 0.2, 40.0, df=0.01, seed=3)
    t = np.arange(0.0, 200.0, 0.004)
    table = ex.Table(t + 3.0, sig.s(t))
    path = tmp_path_factory.mktemp("record") / "road.csv"
    path.write_text("# a synthetic road\n" + table.csv_text())
    return path, table


def _errors(res):
    ratio = res.response / res.closed_form
    return np.abs(np.abs(ratio) - 1.0), np.abs(np.angle(ratio, deg=True))


@pytest.mark.parametrize("assembly", ["monolithic", "stitched"])
def test_record_gives_the_closed_form_within_the_tolerance(record, assembly):
    path, _ = record
    res = E.transmissibility("series", FREQ, method="record", assembly=assembly,
                             base_record=str(path))
    mag, ph = _errors(res)
    tol = methods.tolerance_of("record", "direct" if assembly == "monolithic" else "master")
    assert mag.max() <= tol and ph.max() <= 0.5, (mag.max(), ph.max())
    assert np.all(np.isfinite(res.validity)) and res.coherence is not None
    info = res.info["record"]
    assert info["start_s"] == 3.0 and info["duration_s"] == pytest.approx(200.0 - 0.004)
    assert info["used_s"] > 150.0


def test_stitched_agrees_with_stitched_external(record):
    _, table = record
    a = E.transmissibility("series", FREQ, method="record", assembly="stitched",
                           base_record=table)
    b = E.transmissibility("series", FREQ, method="record", assembly="stitched-external",
                           base_record=table)
    ratio = a.response / b.response
    assert np.max(np.abs(np.abs(ratio) - 1.0)) <= 5e-3
    assert np.max(np.abs(np.angle(ratio, deg=True))) <= 0.5


def test_a_file_and_its_table_give_the_same_bits(record):
    path, table = record
    a = E.transmissibility("parallel", FREQ, method="record", base_record=path)
    b = E.transmissibility("parallel", FREQ, method="record", base_record=table)
    assert np.array_equal(a.response.view(np.float64), b.response.view(np.float64))


def test_a_short_record_says_where_its_resolution_ends(record):
    _, table = record
    short = ex.Table(table.times[:5000], table.values[:5000])     # 20 s
    res = E.transmissibility("series", np.geomspace(0.16, 10.0, 20), method="record",
                             base_record=short)
    assert any("twice the resolution" in n for n in res.info.get("notes", []))
    assert res.warning[0] != ""                          # 0.16 Hz, about one bin: flagged


@pytest.mark.parametrize("text, why", [
    (None, "needs option base_record"),
    ("missing.csv", "no such file"),
    ("time,s\n0,0\n1,x\n", "line 3 is not two numbers"),
    ("0,0\n1,0\n2,0\n", "at least 4"),
    ("".join(f"{k * 0.01},0\n" for k in range(300)), "constant"),
    ("".join(f"{k * 0.01},{np.sin(k * 0.01)}\n" for k in range(100)), "too short"),
])
def test_bad_records_are_one_line(tmp_path, text, why):
    rec = None
    if text == "missing.csv":
        rec = tmp_path / text
    elif text is not None:
        rec = tmp_path / "r.csv"
        rec.write_text(text)
    with pytest.raises(ValueError) as exc:
        E.transmissibility("series", FREQ, method="record", base_record=rec)
    assert why in str(exc.value) and "\n" not in str(exc.value)


def test_base_record_belongs_to_method_record(record):
    with pytest.raises(ValueError, match="base motion of method record"):
        E.transmissibility("series", FREQ, method="multisine", base_record=record[0])


def _run(*args):
    return subprocess.run([sys.executable, "-m", "mountfmi", "run", *args],
                          capture_output=True, text=True)


def test_cli_record(record, tmp_path):
    out = tmp_path / "t.csv"
    p = _run("--mount", "series", "--method", "record", "--record", str(record[0]),
             "--freq", "0.3:30:25:log", "--out", str(out))
    assert p.returncode == 0, p.stderr
    assert out.read_text().splitlines()[0].startswith("frequency_hz")
    for args, why in [(["--method", "multisine", "--record", str(record[0])], "--record FILE"),
                      (["--method", "record"], "--record FILE"),
                      (["--method", "record", "--record", str(tmp_path / "no.csv")],
                       "no such file")]:
        p = _run("--mount", "series", *args, "--out", str(tmp_path / "x.csv"))
        assert p.returncode == 2 and why in p.stderr, p.stderr
        assert len(p.stderr.strip().splitlines()) == 1
        assert not (tmp_path / "x.csv").exists()


def test_a_sweep_refuses_method_record(tmp_path):
    """A sweep's tasks carry no record: refused up front, one line, exit 2, nothing written."""
    p = subprocess.run([sys.executable, "-m", "mountfmi", "sweep", "--method", "record",
                        "--out", str(tmp_path / "sw")], capture_output=True, text=True)
    assert p.returncode == 2 and "needs a base record" in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1 and not (tmp_path / "sw").exists()
