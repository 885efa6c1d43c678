"""mountfmi.report: tables, curves, summaries and figures, on closed-form data only
(no FMU is run here; the sweep tests feed the same functions FMU results)."""
import csv
import json

import numpy as np
import pytest

from mountfmi import closedform as cf
from mountfmi import report

F = np.geomspace(0.1, 100.0, 200)
ARTICLE = ([("parallel", {"C": c}) for c in (400.0, 1000.0, 2000.0)]
           + [("series", {"C": c}) for c in (400.0, 1000.0, 2000.0)]
           + [("typeI", {"Cd": c}) for c in (200.0, 1000.0, 2000.0)]
           + [("typeII", {"Kd": k}) for k in (1600.0, 8000.0, 16000.0)])


def closed_form_rows(mount, params, f=F, perturb=0.0):
    p = cf.validate_parameters(mount, **params)
    mag, ph = cf.magnitude_phase(cf.transmissibility(mount, f, **p))
    rows = []
    for i, fi in enumerate(f):
        r = {"mount": mount, **{c: p.get(c) for c in report.param_columns()},
             "frequency_hz": float(fi), "magnitude": float(mag[i]) * (1 + perturb),
             "phase_deg": float(ph[i]) + perturb, "closed_form_magnitude": float(mag[i]),
             "closed_form_phase_deg": float(ph[i]), "method": "closed", "assembly": "none"}
        rows.append(r)
    return rows


@pytest.fixture(scope="module")
def article_rows():
    rows = []
    for m, p in ARTICLE:
        rows += closed_form_rows(m, p)
    return rows


def test_csv_round_trip_is_exact_and_atomic(tmp_path, article_rows):
    path = report.write_table(article_rows, tmp_path / "t.csv")
    assert [p.name for p in tmp_path.iterdir()] == ["t.csv"]  # no temp file left behind
    back = report.read_table(path)
    assert back == [{c: r.get(c) if c != "warning" else (r.get(c) or "")   # "": none
                     for c in report.columns()} for r in article_rows]
    with open(path, newline="") as fh:
        header = next(csv.reader(fh))
    assert tuple(header) == report.columns()
    # parameters a mount lacks are empty cells, floats are exact reprs
    text = path.read_text().splitlines()
    assert text[1].startswith("parallel,250.0,16000.0,400.0,,,0.1,")
    assert report.table_bytes(article_rows) == path.read_bytes()


def test_format_value():
    assert report.format_value(None) == ""
    assert report.format_value(0.1) == "0.1"
    assert report.format_value(np.float64(1 / 3)) == repr(1 / 3)
    assert report.format_value(250) == "250.0"
    assert report.format_value("typeI") == "typeI"


def test_parquet(tmp_path, article_rows):
    if report.parquet_engine() is None:
        with pytest.raises(RuntimeError, match="pip install pyarrow"):
            report.write_table(article_rows, tmp_path / "t.parquet", "parquet")
        assert not list(tmp_path.iterdir())
        return
    path = report.write_table(article_rows, tmp_path / "t.parquet", "parquet")
    back = report.read_table(path)
    assert back == [{c: r.get(c) if c != "warning" else (r.get(c) or "")   # "": none
                     for c in report.columns()} for r in article_rows]


def test_curves_from_rows_groups_in_order(article_rows):
    curves = report.curves_from_rows(article_rows)
    assert [(c.mount, c.params.get("C"), c.params.get("Cd"), c.params.get("Kd"))
            for c in curves] == [
        (m, p.get("C", 1000.0), p.get("Cd"), p.get("Kd")) for m, p in ARTICLE]
    assert all(c.frequency_hz.size == F.size for c in curves)
    assert "Kd" not in curves[0].params and curves[-1].params["Kd"] == 16000.0


def test_summary_of_exact_curves_and_article_checks(article_rows):
    summary = report.summarize(report.curves_from_rows(article_rows))
    curves = summary["curves"]
    assert len(curves) == 12
    for s in curves:
        assert s["max_magnitude_rel_error"] == 0.0 and s["max_phase_error_deg"] == 0.0
        ex = s["closed_form"]
        assert s["peak_magnitude"] == pytest.approx(ex["peak_magnitude"], rel=2e-3)
        if not s["peak_at_edge"]:
            assert s["peak_hz"] == pytest.approx(ex["peak_hz"], rel=5e-3)
        if ex["crossing_hz"] is None:
            assert s["crossing_hz"] is None
        else:
            assert s["crossing_hz"] == pytest.approx(ex["crossing_hz"], rel=1e-3)
    # static stiffness k(0): K, 0, 0, K Kd / (K + Kd)
    ks = {(s["mount"], s["params"].get("Kd")): s["static_stiffness_N_per_m"] for s in curves}
    assert ks[("parallel", None)] == 16000.0 and ks[("series", None)] == 0.0
    assert ks[("typeII", 1600.0)] == pytest.approx(16000 * 1600 / 17600)
    checks = {c["id"]: c for c in summary["checks"]}
    assert set(checks) == {"natural_frequency", "parallel_peak_grows_as_C_falls",
                           "parallel_crossover", "parallel_larger_C_transmits_more",
                           "series_peak", "high_frequency_slopes", "typeI_Cd_changes_little",
                           "typeII_secondary_peak"}
    assert all(c["holds"] for c in checks.values()), [c for c in checks.values() if not c["holds"]]
    assert "1.2732 Hz" in checks["natural_frequency"]["detail"]
    assert "1414.2" in checks["series_peak"]["detail"]
    md = report.summary_markdown(summary)
    assert md.count("**holds**") == 8 and "DOES NOT HOLD" not in md


def test_a_false_statement_is_reported_as_such(article_rows):
    # swap the parallel C = 400 and C = 2000 magnitudes: the peak no longer grows as C falls
    rows = [dict(r) for r in article_rows]
    a = [r for r in rows if r["mount"] == "parallel" and r["C"] == 400.0]
    b = [r for r in rows if r["mount"] == "parallel" and r["C"] == 2000.0]
    for ra, rb in zip(a, b):
        ra["magnitude"], rb["magnitude"] = rb["magnitude"], ra["magnitude"]
    summary = report.summarize(report.curves_from_rows(rows))
    checks = {c["id"]: c for c in summary["checks"]}
    assert not checks["parallel_peak_grows_as_C_falls"]["holds"]
    assert "DOES NOT HOLD" in report.summary_markdown(summary)


def test_checks_need_their_curves():
    rows = closed_form_rows("typeII", {"Kd": 5000.0})
    summary = report.summarize(report.curves_from_rows(rows))
    assert summary["checks"] == []


def test_write_summary(tmp_path, article_rows):
    summary = report.summarize(report.curves_from_rows(article_rows))
    pj, pm = report.write_summary(summary, tmp_path, {"method": "closed"})
    data = json.loads(pj.read_text())
    assert data["run"] == {"method": "closed"} and len(data["curves"]) == 12
    assert "- method: closed" in pm.read_text()
    s = data["curves"][3]  # series C = 400: no crossing of 1 at all
    assert s["mount"] == "series" and s["crossing_hz"] is None and s["peak_at_edge"]


def _png_is_a_plot(path):
    import matplotlib.image as mpimg
    img = mpimg.imread(path)
    assert img.shape[0] > 300 and img.shape[1] > 500
    rgb = img[..., :3]
    ink = rgb.min(axis=2) < 0.5
    assert 0.01 < ink.mean() < 0.5  # lines and text on a white canvas
    assert (rgb.std(axis=2) > 0.1).mean() > 0.003  # coloured curves, not only black and grey


def test_plot_returns_the_plotted_data(tmp_path, article_rows):
    curves = report.curves_from_rows(article_rows)
    fig = report.plot_curves(curves[:3], tmp_path / "p.png", "a title")
    _png_is_a_plot(tmp_path / "p.png")
    fmu = fig.data("fmu")
    closed = fig.data("closed_form")
    assert len(fmu) == 3 and len(closed) == 3 and len(fig.data("reference")) == 1
    for ln, c in zip(fmu, curves[:3]):
        np.testing.assert_array_equal(ln.x, c.frequency_hz)
        np.testing.assert_array_equal(ln.y, c.magnitude)
        assert ln.mount == "parallel" and ln.params == c.params
        assert f"C = {c.params['C']:g}" in ln.label  # label names the varied parameter
    for ln, c in zip(closed, curves[:3]):
        np.testing.assert_array_equal(ln.y, c.closed_form_magnitude)


def test_article_figures_and_per_mount_figures(tmp_path, article_rows):
    curves = report.curves_from_rows(article_rows)
    figs = report.write_figures(curves, None)  # which figures, with their data; no PNG
    assert set(figs) == set(report.ARTICLE_FIGURES)
    for name, fig in figs.items():
        assert fig.title.startswith("Figure ") and fig.path is None
    assert [ln.mount for ln in figs["fig3_parallel_vs_series"].data("fmu")] == ["parallel", "series"]
    assert [ln.label for ln in figs["fig2a_parallel"].data("fmu")] == [
        "C = 400 N·s/m", "C = 1000 N·s/m", "C = 2000 N·s/m"]
    # a custom sweep: one figure per mount
    rows = closed_form_rows("typeII", {"Kd": 3000.0}) + closed_form_rows("typeII", {"Kd": 5000.0})
    rows += closed_form_rows("parallel", {"C": 700.0})
    figs = report.write_figures(report.curves_from_rows(rows), tmp_path)
    assert set(figs) == {"transmissibility_typeII", "transmissibility_parallel"}
    assert len(figs["transmissibility_typeII"].data("fmu")) == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "transmissibility_parallel.png", "transmissibility_typeII.png"]
    _png_is_a_plot(tmp_path / "transmissibility_typeII.png")
    # a sweep that contains an article figure's curves and more: both kinds
    rows = article_rows[:600] + closed_form_rows("parallel", {"C": 700.0})
    assert set(report.write_figures(report.curves_from_rows(rows), None)) == {
        "fig2a_parallel", "transmissibility_parallel"}


def test_magnitude_at_inside_and_just_outside():
    f = np.geomspace(0.1, 99.6, 50)  # e.g. multisine lines ending 0.4 % below 100 Hz
    m = np.abs(cf.transmissibility("series", f))
    exact = float(np.abs(cf.transmissibility("series", 100.0)))
    assert report.magnitude_at(f, m, 100.0) == pytest.approx(exact, rel=1e-4)
    assert report.magnitude_at(f, m, 10.0) == pytest.approx(
        float(np.abs(cf.transmissibility("series", 10.0))), rel=1e-3)
    assert report.magnitude_at(f, m, 120.0) is None
    assert report.magnitude_at(f, m, 0.05) is None


def test_a_curve_without_features_does_not_stop_the_summary():
    rows = closed_form_rows("series", {"C": 900.0})
    rows[5]["magnitude"] = float("nan")  # e.g. an estimator that failed at one line
    summary = report.summarize(report.curves_from_rows(rows))
    assert "magnitude must be finite" in summary["curves"][0]["error"]
    assert "no features" in report.summary_markdown(summary)
