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


# ------------------------------------------------------------------ periodic records
# A record that repeats (one made from the ISO8608Road source repeats every
# 1/(dn speed) = 25 s) has a line spectrum. Welch H1 with segments longer than the period
# read T at the nearest line instead of at each FFT bin, while the coherence (1: the
# input is deterministic), the two halves (the same periods) and Richardson (the same
# staircase) all passed. On this 200 s record, before: |T| off by 0.89 % and 1.0 deg
# (series), 1.4 % and 1.7 deg (parallel), 3.8 % (type II), some of it with no warning
# (4.5 % |T / T_exact - 1| on a 500 s record); 24 % and 100 % when asked for 0.4-1.6 Hz
# only (aliasing). The method now finds the period and averages over whole periods.
# Measured (direct engine unless stitched, 0.3-30 Hz): |T| within 0.011 % (series),
# 0.029 % (parallel), 0.017 % (series, stitched), 0.093 % (type I), 0.030 % (type II),
# the phase within 0.067 deg, no warning; what is left is the run's step (spp 30 instead
# of the default 10: 1.5e-5 on the type I). The tolerance below, 3e-3 and 0.2 degrees,
# is about 3 times the largest of those.
PERIODIC_TOL, PERIODIC_DEG = 3e-3, 0.2


@pytest.fixture(scope="module")
def periodic_road(tmp_path_factory):
    """200 s at 250 Hz of the ISO8608Road source (class C, 20 m/s): 8 periods of 25 s."""
    sig = ex.ISO8608Road("C", 20.0, seed=1)
    t = np.arange(0.0, 200.0, 0.004)
    table = ex.Table(t, sig.s(t))
    path = tmp_path_factory.mktemp("periodic") / "iso_road.csv"
    path.write_text(table.csv_text())
    return path, table, sig.period


def _within(res, tol=PERIODIC_TOL, deg=PERIODIC_DEG):
    mag, ph = _errors(res)
    return mag.max() <= tol and ph.max() <= deg, (float(mag.max()), float(ph.max()))


@pytest.mark.parametrize("mount, assembly", [("series", "monolithic"),
                                             ("parallel", "monolithic"),
                                             ("series", "stitched")])
def test_a_periodic_record_gives_the_closed_form(periodic_road, mount, assembly):
    path, _, period = periodic_road
    res = E.transmissibility(mount, FREQ, method="record", assembly=assembly,
                             base_record=str(path))
    ok, errs = _within(res)
    assert ok, errs
    assert not any(res.warning) and not res.warnings
    rec = res.info["record"]
    assert rec["periodic"] and rec["period_s"] == pytest.approx(period, rel=1e-6)
    assert rec["periods_used"] == 7 and rec["df_hz"] == pytest.approx(1 / period)
    assert any("repeats every 25 s" in n for n in res.info["notes"])


def test_a_periodic_record_is_sampled_above_its_band(periodic_road):
    """Asked for 0.4-1.6 Hz only, the run's step would be 1/16 s and the road's lines up
    to 56.6 Hz would alias onto other lines (deterministic: coherence 1, halves equal):
    T was up to 32 % wrong, 8.7 % at 0.71 Hz with no warning (validity 0.3 %). The step
    now follows the record's band."""
    _, table, _ = periodic_road
    freqs = np.geomspace(0.4, 1.6, 13)
    for mount in ("series", "parallel"):
        res = E.transmissibility(mount, freqs, method="record", base_record=table)
        ok, errs = _within(res)
        assert ok and not any(res.warning), (mount, errs)
    assert res.info["record"]["band_top_hz"] == pytest.approx(20.0 * 2.83, rel=1e-3)
    assert res.info["record"]["step_s"] <= 1.0 / (2.5 * 56.6)


def test_a_noisy_periodic_record(periodic_road):
    """The road plus 30 % (rms) band-limited noise, which does not repeat: still periodic
    (normalised difference 0.28 <= PERIODIC_MAX_DIFFERENCE), and the two-period Hann
    segments keep the noise from leaking into the harmonics: |T| within 0.11 % (series)
    and 0.066 % (parallel); the Welch estimate of the parallel mount was 1.3 % wrong at
    frequencies it did not flag."""
    from scipy import signal
    _, table, period = periodic_road
    n = table.values.size
    rng = np.random.default_rng(3)
    sos = signal.butter(4, [0.2, 40.0], btype="band", fs=250.0, output="sos")
    noise = signal.sosfiltfilt(sos, rng.standard_normal(n + 2000))[1000:1000 + n]
    noisy = ex.Table(table.times, table.values + 0.3 * np.std(table.values) / np.std(noise)
                     * noise)
    for mount in ("series", "parallel"):
        res = E.transmissibility(mount, FREQ, method="record", base_record=noisy)
        ok, errs = _within(res)
        assert ok and not any(res.warning), (mount, errs)
        assert res.info["record"]["period_s"] == pytest.approx(period, rel=1e-4)


def test_a_sine_record_is_flagged_where_it_does_not_move():
    """A 2 Hz sine excites 2 Hz only: T there, and no-excitation (validity unbounded)
    elsewhere, where the Welch estimate was 69 % and 97 % wrong with a validity of 5 % and
    1 %."""
    t = np.arange(0.0, 60.0, 0.004)
    sine = ex.Table(t, 1e-3 * np.sin(2 * np.pi * 2.0 * t))
    res = E.transmissibility("series", np.array([1.0, 2.0, 3.0]), method="record",
                             base_record=sine)
    mag, ph = _errors(res)
    assert mag[1] <= 1e-4 and ph[1] <= 0.01 and res.warning[1] == ""
    assert res.warning[0] == res.warning[2] == "no-excitation"
    assert np.isinf(res.validity[[0, 2]]).all()
    assert any("no-excitation" in w and "unbounded" in w for w in res.warnings)
    assert res.info["record"]["period_s"] == pytest.approx(0.5, rel=1e-6)


def test_every_mount_on_a_periodic_record_is_right_or_says_so(periodic_road):
    """No silent error on the periodic road for the four linear mounts (the Welch
    estimate was 1.4 % off for the series, 1.2 % for the parallel and 1.4 % for the
    type I mount at frequencies it did not flag)."""
    _, table, _ = periodic_road
    for mount in ("parallel", "series", "typeI", "typeII"):
        res = E.transmissibility(mount, FREQ, method="record", base_record=table)
        err = np.abs(res.response / res.closed_form - 1.0)
        silent = [(f, e) for f, e, w in zip(FREQ, err, res.warning)
                  if e > methods.tolerance_of("record") and not w]
        assert not silent, (mount, silent)
        ok, errs = _within(res)
        assert ok, (mount, errs)


def test_record_period():
    """The period of a record that repeats, sub-sample (29.41 s is no whole number of
    4 ms rows), and none for records that do not: broad-band noise, a narrow-band random
    record (a Q = 100 resonance's response: it resembles itself after one period, 1 s,
    and less and less after more), a periodic record with fewer than two periods after
    the start-up time."""
    from scipy import signal
    t = np.arange(0.0, 200.0, 0.01)                    # 100 Hz rows: 29.41 s is 2941.18
    road = ex.ISO8608Road("C", 17.0, n_max=1.0, seed=2)
    period, diff = methods.record_period(ex.Table(t, road.s(t)), 10.0)
    assert period == pytest.approx(road.period, rel=1e-6) and diff < 1e-3
    rng = np.random.default_rng(5)
    white = rng.standard_normal(t.size + 5000)
    assert methods.record_period(ex.Table(t, white[5000:]), 10.0) is None
    b, a = signal.iirpeak(1.0, 100.0, fs=100.0)
    assert methods.record_period(ex.Table(t, signal.lfilter(b, a, white)[5000:]),
                                 10.0) is None
    blr = ex.BandLimitedRandom(1e-3, 0.2, 5.0, df=0.01, seed=3)      # period 100 s
    assert methods.record_period(ex.Table(t, blr.s(t)), 10.0) is None
    t250 = np.arange(0.0, 250.0, 0.01)
    period, _ = methods.record_period(ex.Table(t250, blr.s(t250)), 10.0)
    assert period == pytest.approx(100.0, rel=1e-6)


def test_a_record_that_does_not_repeat_keeps_welch(record):
    """The module's road-like record repeats only after 100 s, more than half of what is
    left after its start-up time: Welch H1 as before (the results are bit for bit those
    of the method before periodic records were told apart)."""
    _, table = record
    res = E.transmissibility("series", FREQ, method="record", base_record=table)
    assert res.info["record"]["periodic"] is False
    assert res.info["estimator"].startswith("Welch H1 (Hann, 50 % overlap)")
    assert "period_s" not in res.info["record"]


def test_cli_names_the_period(periodic_road, tmp_path):
    out = tmp_path / "t.csv"
    p = _run("--mount", "series", "--method", "record", "--record", str(periodic_road[0]),
             "--freq", "0.3:30:25:log", "--out", str(out))
    assert p.returncode == 0, p.stderr
    assert "repeats every 25 s" in p.stdout + p.stderr
    assert "warning" not in (p.stdout + p.stderr).lower()


# ------------------------------------------------------------------ line spectra on Welch
# A record whose spectrum is lines but that is not taken as periodic (the road with 40-50 %
# rms of white noise: normalised difference 0.37-0.45 > PERIODIC_MAX_DIFFERENCE; sines
# with no common period) stays on the Welch path, where a bin between the lines reads
# the leakage of the nearest line: its T, not the bin's, while the coherence is about 1
# and the halves and Richardson agree. Before (direct engine, 0.3-30 Hz): the noisy road
# 1.4 % |T / T_exact - 1| unflagged (series, 0.95 Hz); the three sines up to 46 %
# (series) and 121 % (parallel) unflagged, 3500 % flagged only as "random". The `off-bin`
# measure (the offset of the input power's centroid from the bin, spectral reassignment)
# now flags them; the stated tolerance is TOLERANCE["record"] = 1e-2 (complex ratio).
# After: on the noisy road 6-8 of 25 frequencies off-bin, the others within 0.79 %
# (|T| 0.54 %, 0.41 deg); on the sines all 25 off-bin (unbounded).


def _silent(res):
    err = np.abs(res.response / res.closed_form - 1.0)
    return [(float(f), float(e)) for f, e, w in zip(FREQ, err, res.warning)
            if e > methods.tolerance_of("record") and not w]


@pytest.mark.parametrize("level", [0.4, 0.5])
def test_a_noisy_periodic_record_on_welch_is_right_or_says_so(periodic_road, level):
    _, table, _ = periodic_road
    rng = np.random.default_rng(7)
    noisy = ex.Table(table.times, table.values + level * np.std(table.values)
                     * rng.standard_normal(table.values.size))
    for mount in ("series", "parallel"):
        res = E.transmissibility(mount, FREQ, method="record", base_record=noisy)
        assert res.info["record"]["periodic"] is False          # the Welch path
        assert not _silent(res), (mount, _silent(res))
        assert "off-bin" in res.warning, mount


def test_incommensurate_sines_are_flagged_off_bin():
    """1.3, 2.9 sqrt(2) and 7.1 pi / 3 Hz: no common period, a line spectrum; every
    requested frequency is more than a bin from the centroid of what excites it."""
    t = np.arange(0.0, 200.0, 0.004)
    x = 1e-3 * (np.sin(2 * np.pi * 1.3 * t) + np.sin(2 * np.pi * 2.9 * np.sqrt(2) * t + 1.0)
                + np.sin(2 * np.pi * 7.1 * np.pi / 3 * t + 2.0))
    for mount in ("series", "parallel"):
        res = E.transmissibility(mount, FREQ, method="record", base_record=ex.Table(t, x))
        assert res.info["record"]["periodic"] is False
        assert not _silent(res), (mount, _silent(res))
        assert all(w == "off-bin" for w in res.warning) and np.isinf(res.validity).all()
        assert any("off-bin" in w and "unbounded" in w for w in res.warnings)
        assert any("flagged off-bin" in n for n in res.info["notes"])


def test_a_broadband_record_is_not_off_bin(record):
    """The module's random road: its bins' input is their own (the centroid within 0.23
    bins), the off-bin measure stays below half the tolerance: nothing newly flagged."""
    _, table = record
    for mount in ("series", "parallel"):
        res = E.transmissibility(mount, FREQ, method="record", base_record=table)
        assert "off-bin" not in res.warning
        largest = res.info["validity"]["largest"]["off-bin"]
        assert largest < methods.tolerance_of("record") / methods.MARGIN
