"""No silently wrong transmissibility (issue #16, item 1): the repros of the issue.

Each case was a wrong number with exit 0 and no warning; now it is an error (one line,
exit 2), or a warning on the terminal, in the CSV (validity, warning) and in the
sweep's summary. The validity measures are checked against the true error (the
catalogue's exact T), not only for being there.
"""
from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from mountfmi import cli, mounts, parameters, report
from mountfmi import experiment as E
from mountfmi.experiment import methods

REPRO_FREQ = "0.5:5:9:log"
F9 = np.geomspace(0.5, 5.0, 9)


def run(argv, capsys):
    rc = cli.main(argv)
    out, err = capsys.readouterr()
    return rc, out, err


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def true_error(res):
    return np.abs(res.response / res.closed_form - 1.0)


# ------------------------------------------------------------------ chirp: refused

@pytest.mark.parametrize("mount,setting", [("parallel", "C=10"), ("parallel", "C=0.001"),
                                           ("series", "C=1e6")])
def test_chirp_shorter_than_the_decay_is_an_error(mount, setting, tmp_path, capsys):
    # was |T| 146 %, 675 %, 345 % off with exit 0
    out = tmp_path / "c.csv"
    rc, _, err = run(["run", "--mount", mount, "--method", "chirp", "--set", setting,
                      "--freq", REPRO_FREQ, "--out", str(out)], capsys)
    assert rc == 2 and len(err.strip().splitlines()) == 1, err
    assert "chirp cannot measure this mount" in err and "quiet tail" in err
    assert not out.exists()


def test_chirp_on_a_damped_mount_is_clean_and_its_validity_tracks_the_error():
    res = E.transmissibility("parallel", F9, {"C": 400.0}, method="chirp")
    err = true_error(res)
    assert err.max() <= methods.tolerance_of("chirp") and not res.warnings
    # the interpolation measure is the error here (noise-free data): within a factor 2
    big = err > 1e-5
    assert np.all((res.validity[big] > err[big] / 2) & (res.validity[big] < 2 * err[big]))


# ----------------------------------------------------- stepped sine: not settled

def test_stepped_sine_not_settled_is_flagged_where_it_is_wrong():
    res = E.transmissibility("parallel", F9, {"C": 1e-3}, method="stepped-sine")
    err = true_error(res)
    tol = methods.tolerance_of("stepped-sine")
    assert err.max() > 0.4                                  # the 43 %-class error
    wrong = err > tol
    assert all(res.warning[i] == "not-settled" for i in np.nonzero(wrong)[0])
    # the settling measure tracks the error within a factor 5 where it is wrong
    assert np.all((res.validity[wrong] > err[wrong] / 5) & (res.validity[wrong] < 5 * err[wrong]))
    assert any("not settled" in w for w in res.warnings)


def test_sweep_carries_the_warnings(tmp_path, capsys):
    out = tmp_path / "sw"
    rc, stdout, err = run(["sweep", "--mount", "parallel", "--set", "C=0.001", "--method",
                           "stepped-sine", "--freq", REPRO_FREQ, "--out", str(out),
                           "--no-plots", "--jobs", "1"], capsys)
    assert rc == 0, err
    warn_lines = [ln for ln in err.splitlines() if ln.startswith("warning: parallel")]
    assert len(warn_lines) == 1 and "not settled" in warn_lines[0]      # one line a curve
    rows = read_csv(out / "transmissibility.csv")
    assert {"validity", "warning"} <= set(rows[0])
    assert sum(r["warning"] == "not-settled" for r in rows) >= 3
    assert all(r["validity"] != "" for r in rows)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["curves_with_warnings"] == 1
    curve = summary["curves"][0]
    assert any("not settled" in w for w in curve["warnings"]) and curve["flagged_points"] >= 3
    assert curve["max_validity"] > 0.4
    md = (out / "summary.md").read_text()
    assert "Curves with warnings: 1 of 1" in md and "not settled" in md


# ---------------------------------------------------------- multisine, random

def test_multisine_not_periodic_is_flagged_and_tracks_the_error():
    res = E.transmissibility("parallel", F9, {"C": 1e-3}, method="multisine")
    err = true_error(res)
    wrong = err > methods.tolerance_of("multisine")
    assert wrong.any() and all(res.warning[i] for i in np.nonzero(wrong)[0])
    assert np.all((res.validity[wrong] > err[wrong]) & (res.validity[wrong] < 10 * err[wrong]))


def test_random_at_a_lightly_damped_resonance_is_flagged():
    # was 1-2.5 % off at the resonance with no word
    res = E.transmissibility("parallel", F9, {"C": 100.0}, method="random")
    err = true_error(res)
    i = int(np.argmax(err))
    assert err[i] > methods.tolerance_of("random")
    assert res.warning[i] and res.warnings
    assert err[i] / 2 < res.validity[i] < 2 * err[i]


def test_impulse_validity_tracks_the_truncation():
    res = E.transmissibility("parallel", F9, {"C": 100.0}, method="impulse")
    err = true_error(res)
    assert np.all((res.validity > err / 2) & (res.validity < 3 * err))


def test_the_article_curves_carry_no_warning():
    f = np.geomspace(0.1, 100.0, 60)
    for mount, p in (("parallel", {"C": 400.0}), ("series", {"C": 2000.0}),
                     ("typeII", {"Kd": 1600.0})):
        for method in ("linearize", "stepped-sine", "multisine"):
            res = E.transmissibility(mount, f, p, method=method)
            assert not res.warnings and not any(res.warning), (mount, method, res.warnings)
            assert true_error(res).max() <= methods.tolerance_of(method)


# ------------------------------------------------------------------ bad input

def test_subnormal_parameter_is_refused(tmp_path, capsys):
    # was an all-zero CSV and "largest error ... nan %"
    out = tmp_path / "k.csv"
    rc, _, err = run(["run", "--mount", "parallel", "--set", "K=5e-324", "--freq",
                      REPRO_FREQ, "--out", str(out)], capsys)
    assert rc == 2 and len(err.strip().splitlines()) == 1 and "'K'" in err, err
    assert not out.exists()
    with pytest.raises(ValueError, match="normal float"):
        parameters.check("series", {"C": 1e-320})
    assert parameters.check("parallel", {"K": 2.3e-308})["K"] == 2.3e-308


@pytest.mark.parametrize("tol", ["10", "1e300", "0.5"])
def test_fmu_tolerance_above_one_tenth_is_refused(tol, tmp_path, capsys):
    # was 17 % error (10) and the body at 2.4e9 m (1e300), both "OK"
    out = tmp_path / "t.csv"
    rc, _, err = run(["run", "--mount", "parallel", "--tolerance", tol, "--freq",
                      REPRO_FREQ, "--out", str(out)], capsys)
    assert rc == 2 and len(err.strip().splitlines()) == 1 and "tolerance" in err, err
    assert not out.exists()
    with pytest.raises(ValueError, match="tolerance must be > 0 and <= 0.1"):
        E.transmissibility("parallel", F9, method="multisine", tolerance=float(tol))


# ------------------------------------------------- moved frequencies, summary peaks

def test_multisine_says_that_and_how_far_it_moved_the_frequencies(tmp_path, capsys):
    out = tmp_path / "m.csv"
    rc, _, err = run(["run", "--mount", "parallel", "--freq", "0.1:100:200:log", "--out",
                      str(out)], capsys)
    assert rc == 0
    f = np.array([float(r["frequency_hz"]) for r in read_csv(out)])
    offset = float(np.max(np.abs(f / np.geomspace(0.1, 100, 200) - 1)))
    assert offset > 0
    note = [ln for ln in err.splitlines() if ln.startswith("note: multisine")]
    assert len(note) == 1 and f"{100 * offset:.3g} %" in note[0], err
    res = E.transmissibility("parallel", [1.0, 2.0], method="multisine", at="requested")
    assert "notes" not in res.info and list(res.frequency_hz) == [1.0, 2.0]


def test_summary_peak_is_located_on_the_curve():
    # the grid maximum of type II at Kd = 16000 read 6.0237 against the true 6.0300
    f = np.geomspace(0.1, 100.0, 200)
    res = E.transmissibility("typeII", f, {"Kd": 16000.0}, method="multisine")
    curve = report.Curve("typeII", dict(res.params), "multisine", "monolithic",
                         res.frequency_hz, res.magnitude, res.phase_deg,
                         res.closed_form_magnitude, res.closed_form_phase_deg,
                         res.validity, res.warning)
    s = report.curve_summary(curve)
    exact = s["closed_form"]
    assert "exact T(s)" in s["feature_location"]
    # within the measurement's own error (2.4e-5), not the grid's (1e-3)
    assert s["peak_magnitude"] == pytest.approx(exact["peak_magnitude"], rel=5e-5)
    assert s["peak_hz"] == pytest.approx(exact["peak_hz"], rel=1e-5)
    assert s["crossing_hz"] == pytest.approx(exact["crossing_hz"], rel=1e-5)
    # exact data: the exact features to solver precision
    m = mounts.get("typeII")
    T = m.transmissibility(f, **res.params)
    exact_curve = report.Curve("typeII", dict(res.params), "linearize", "monolithic", f,
                               np.abs(T), np.degrees(np.unwrap(np.angle(T))), np.abs(T),
                               np.degrees(np.unwrap(np.angle(T))))
    s = report.curve_summary(exact_curve)
    assert s["peak_magnitude"] == pytest.approx(s["closed_form"]["peak_magnitude"], rel=1e-10)
    assert s["crossing_hz"] == pytest.approx(s["closed_form"]["crossing_hz"], rel=1e-10)


# ------------------------------------------------------------------ design

def test_design_warns_when_its_two_sources_disagree(tmp_path, monkeypatch, capsys):
    from mountfmi.vehicle import comfort, design
    exact = comfort.closed_form_frf

    def off_by_one_percent(mount, **params):   # a wrong FRF source
        frf = exact(mount, **params)
        return lambda f, output: 1.01 * frf(f, output)

    monkeypatch.setattr(comfort, "closed_form_frf", off_by_one_percent)
    out = tmp_path / "d"
    rc, _, err = run(["design", "--C", "1000", "--Kd", "8000", "--out", str(out),
                      "--no-plots"], capsys)
    assert rc == 0
    assert [ln for ln in err.splitlines() if ln.startswith("warning:")] and "differ" in err
    assert "**warning**" in (out / "summary.md").read_text()
    assert "warning" in json.loads((out / "design.json").read_text())["cross_check"]
