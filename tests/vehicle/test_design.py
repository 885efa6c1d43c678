"""Design study (`python -m mountfmi design`): grid, metrics, Pareto fronts, outputs.

Independent checks: the Pareto flags against a brute-force dominance test; the static
sag column against M g (1/K + 1/Kd) and M g / K written out here; the closed-form study
against the same study computed from the linearised FMUs; the summary's numbers against
the CSV it was written with (so they are computed, not hard-coded: a second road class
changes them); bad arguments give one line and exit code 2.
"""
import csv
import math

import numpy as np
import pytest

from mountfmi import cli
from mountfmi.vehicle import design
from test_twomass import two_mass_fmus

SMALL = dict(C_values=(400.0, 1000.0, 2000.0), Kd_values=(1600.0, 8000.0, 16000.0))
G = 9.81


@pytest.fixture(scope="module")
def fmu_dir(tmp_path_factory):
    paths = two_mass_fmus(tmp_path_factory, ["TwoMassQuarterCarParallel",
                                             "TwoMassQuarterCarSeries",
                                             "TwoMassQuarterCarTypeII"])
    dirs = {p.parent for p in paths.values()}
    if len(dirs) != 1:  # some built, some checked in: put them side by side
        out = tmp_path_factory.mktemp("fmus-design")
        for n, p in paths.items():
            (out / p.name).write_bytes(p.read_bytes())
        return out
    return dirs.pop()


@pytest.fixture(scope="module")
def study(fmu_dir):
    return design.run_study("C", 20.0, fmu_dir=fmu_dir, **SMALL)


def test_pareto_front_brute_force():
    rng = np.random.default_rng(4)
    x, y = rng.random(200), rng.random(200)
    x[7], y[9] = math.inf, math.nan
    mask = design.pareto_front(x, y)
    for i in range(200):
        ok = np.isfinite(x[i]) and np.isfinite(y[i])
        dominated = any((x[j] <= x[i] and y[j] <= y[i] and (x[j] < x[i] or y[j] < y[i]))
                        for j in range(200) if np.isfinite(x[j]) and np.isfinite(y[j]))
        assert mask[i] == (ok and not dominated), i


def test_grid_and_static_columns(study):
    assert len(study.select("parallel")) == 3 and len(study.select("series")) == 3
    assert len(study.select("typeII")) == 9
    for p in study.select("typeII"):
        assert p.sag == pytest.approx(250 * G * (1 / 16000 + 1 / p.Kd), rel=1e-12)
    for p in study.select("parallel"):
        assert p.sag == pytest.approx(250 * G / 16000, rel=1e-12)
    for p in study.select("series"):
        assert p.sag is None and p.static.creep_velocity == pytest.approx(250 * G / p.C)
    marked = {(p.mount, p.C, p.Kd) for p in study.points if p.article_point}
    assert marked == set(design.ARTICLE_POINTS)


def test_pareto_flags(study):
    pts = study.points
    for key, x in (("pareto_sag", lambda p: p.sag), ("pareto_travel", lambda p: p.travel)):
        for p in pts:
            if x(p) is None:
                assert not getattr(p, key)
                continue
            dominated = any(x(q) is not None and x(q) <= x(p) and q.a_w <= p.a_w
                            and (x(q) < x(p) or q.a_w < p.a_w) for q in pts)
            assert getattr(p, key) == (not dominated), (key, p.label())


def test_closed_form_equals_fmu_source(study, fmu_dir):
    other = design.run_study("C", 20.0, source="fmu", fmu_dir=fmu_dir, **SMALL)
    assert other.cross_check["done"] and other.cross_check["max_relative_difference"] < 1e-9
    assert study.cross_check["done"]
    for a, b in zip(study.points, other.points):
        assert (a.mount, a.C, a.Kd) == (b.mount, b.C, b.Kd)
        for name in ("weighted_rms_acceleration", "rms_travel", "rms_tyre_load",
                     "tyre_load_ratio"):
            assert getattr(a.metrics, name) == pytest.approx(getattr(b.metrics, name),
                                                             rel=1e-9)


def _read(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def _row(rows, mount, C, Kd=None):
    for r in rows:
        if r["mount"] == mount and float(r["C"]) == C and (
                (Kd is None and r["Kd"] == "") or (Kd is not None and r["Kd"] and float(r["Kd"]) == Kd)):
            return r
    raise KeyError((mount, C, Kd))


@pytest.mark.parametrize("road_class", ["C", "E"])
def test_cli_writes_csv_figure_and_computed_summary(tmp_path, fmu_dir, capsys, monkeypatch,
                                                    road_class):
    monkeypatch.setenv("MOUNTFMI_FMU_DIR", str(fmu_dir))
    out = tmp_path / "study"
    rc = cli.main(["design", "--road-class", road_class, "--C", "400,1000,2000",
                   "--Kd", "1600,8000,16000", "--out", str(out)])
    assert rc == 0
    assert "design points" in capsys.readouterr().out
    rows = _read(out / "design.csv")
    assert list(rows[0]) == list(design.COLUMNS) and len(rows) == 15
    assert (out / "design.png").stat().st_size > 20000
    md = (out / "summary.md").read_text()
    assert f"class {road_class} road" in md and "linearised FMUs" in md
    par, ser = _row(rows, "parallel", 1000.0), _row(rows, "series", 1000.0)
    t2 = _row(rows, "typeII", 1000.0, 8000.0)
    para = md.split("## The series concept")[1].split("##")[0]
    for r in (par, ser, t2):
        assert f"{float(r['weighted_rms_acc']):.3f} m/s²" in para
    assert f"{float(ser['creep_velocity']):.2f} m/s" in para
    assert f"{float(t2['static_sag']) * 1000:.0f} mm" in para
    assert ser["static_sag"] == "" and float(par["static_sag"]) == pytest.approx(250 * G / 16000)


@pytest.mark.parametrize("argv,needle", [
    (["--road-class", "Z"], "--road-class must be one of"),
    (["--speed", "-3"], "--speed must be > 0"),
    (["--C", "abc"], "--C"),
    (["--Kd", "0,100"], "--Kd values must be > 0"),
    (["--source", "magic"], "--source"),
    (["--m-u", "x"], "--m-u"),
])
def test_cli_bad_arguments(tmp_path, capsys, argv, needle):
    rc = cli.main(["design", *argv, "--out", str(tmp_path / "x")])
    err = capsys.readouterr().err
    assert rc == 2 and needle in err and len(err.strip().splitlines()) == 1


def test_cli_refuses_a_used_folder(tmp_path, capsys):
    (tmp_path / "keep.txt").write_text("x")
    assert cli.main(["design", "--out", str(tmp_path)]) == 2
    assert "not an empty folder" in capsys.readouterr().err


def test_cli_fmu_source_needs_the_fmus(tmp_path, capsys):
    assert cli.main(["design", "--source", "fmu", "--fmu-dir", str(tmp_path),
                     "--out", str(tmp_path / "o")]) == 2
    assert "TwoMassQuarterCarParallel.fmu" in capsys.readouterr().err
