"""mountfmi.sweep: the article's study through the FMUs, grids, resume, executors, CLI.

Speed: the FMU results here come from method="linearize" (the FMUs' directional
derivatives: exact and fast); the time-domain methods are exercised by the experiment
tests. The reference values are computed in this file from the article's equations
written out again (numpy only), not taken from mountfmi.closedform.
"""
import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mountfmi import cli, sweep
from mountfmi.sweep import journal as sweep_journal, worker

REPO = Path(__file__).resolve().parents[1]
PYDIR = REPO / "python"
FAST = "0.1:100:20:log"

# ------------------------------------------------------------ independent closed forms


def T_ref(mount, f, M=250.0, K=16000.0, C=1000.0, Cd=None, Kd=None):
    """Transmissibility from Eqs. 6, 7, 14 (uncancelled) and 15 of the article."""
    s = 2j * np.pi * np.asarray(f, float)
    if mount == "parallel":
        return (C * s + K) / (M * s**2 + C * s + K)
    if mount == "series":
        return C * K / (M * C * s**2 + M * K * s + C * K)
    if mount == "typeI":
        return C * s * (Cd * s + K) / (((Cd + C) * s + K) * (M * s**2 + Cd * s + K)
                                       - (Cd * s + K) ** 2)
    return K * (C * s + Kd) / ((C * s + K + Kd) * (M * s**2 + K) - K**2)


def dense_features(mount, params, fmin=0.1, fmax=100.0, n=400_001):
    f = np.geomspace(fmin, fmax, n)
    m = np.abs(T_ref(mount, f, **params))
    i = int(np.argmax(m))
    crossing = None
    if m[i] >= 1.0:
        below = np.nonzero(m[i:] < 1.0)[0]
        if below.size:
            crossing = float(f[i + below[0]])
    return {"peak_hz": float(f[i]), "peak_magnitude": float(m[i]),
            "edge": i in (0, n - 1), "crossing_hz": crossing,
            "m10": float(np.abs(T_ref(mount, 10.0, **params))),
            "m100": float(np.abs(T_ref(mount, 100.0, **params)))}


ARTICLE = ([("parallel", {"C": c}) for c in (400.0, 1000.0, 2000.0)]
           + [("series", {"C": c}) for c in (400.0, 1000.0, 2000.0)]
           + [("typeI", {"Cd": c}) for c in (200.0, 1000.0, 2000.0)]
           + [("typeII", {"Kd": k}) for k in (1600.0, 8000.0, 16000.0)])


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def curve_rows(rows, mount, params):
    out = []
    for r in rows:
        if r["mount"] == mount and all(float(r[k]) == v for k, v in params.items()):
            out.append(r)
    return out


# ------------------------------------------------------------------ the default study

@pytest.fixture(scope="module")
def article_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("article") / "run"
    return sweep.run_sweep(sweep.article_study(method="linearize"), out, jobs=1,
                           progress=False)


def test_article_study_tasks():
    tasks = sweep.article_study()
    assert [(t.mount, t.param_dict) for t in tasks] == [
        (m, {"M": 250.0, "K": 16000.0, "C": 1000.0, **p}) for m, p in ARTICLE]
    assert all(len(t.frequency_hz) == 200 for t in tasks)
    assert tasks[0].frequency_hz[0] == 0.1 and tasks[0].frequency_hz[-1] == pytest.approx(100.0)
    assert {t.method for t in tasks} == {sweep.DEFAULT_METHOD}
    assert {t.assembly for t in tasks} == {sweep.DEFAULT_ASSEMBLY}


def test_stitched_sweeps_ship_every_base_motion_source():
    """A stitched multisine (or chirp, random...) sweep needs the source FMU of its
    signal on the workers, not only the sine: every source of the catalogue."""
    names = sweep.required_fmus("series", "stitched")
    assert names[:2] == ["SeriesMount.fmu", "Body.fmu"]
    assert set(names[2:]) == {"BaseExcitation.fmu", "BaseMultisine.fmu", "BaseRandom.fmu",
                              "BaseLogChirp.fmu", "BaseLinearChirp.fmu", "BasePulse.fmu",
                              "BaseTable.fmu", "BaseRoad.fmu"}
    assert sweep.required_fmus("series", "stitched-external") == names[:2]
    assert sweep.required_fmus("series", "stitched", fmi=3) == ["fmi3/" + n for n in names]


def test_task_key_is_stable():
    t = sweep.Task.make("typeII", {"Kd": 1600}, [1.0, 2.0, 3.0], "linearize", "monolithic")
    # pinned: changing the key scheme would orphan the journals of interrupted sweeps
    assert t.key == "typeII_M250_K16000_C1000_Kd1600_" + t.key.rsplit("_", 1)[1]
    assert t.key == sweep.Task.from_dict(json.loads(json.dumps(t.to_dict()))).key
    assert t.key != sweep.Task.make("typeII", {"Kd": 1600}, [1.0, 2.0, 4.0],
                                    "linearize", "monolithic").key
    assert t.key != sweep.Task.make("typeII", {"Kd": 1600}, [1.0, 2.0, 3.0],
                                    "multisine", "monolithic").key


def test_table_layout(article_run):
    rows = read_csv(article_run.table_path)
    assert article_run.table_path.name == "transmissibility.csv"
    assert list(rows[0]) == ["mount", "M", "K", "C", "Cd", "Kd", "frequency_hz",
                             "magnitude", "phase_deg", "closed_form_magnitude",
                             "closed_form_phase_deg", "validity", "method", "assembly",
                             "warning"]
    assert len(rows) == 12 * 200
    f = np.geomspace(0.1, 100.0, 200)
    for k, (mount, p) in enumerate(ARTICLE):
        block = rows[200 * k:200 * (k + 1)]
        assert {r["mount"] for r in block} == {mount}
        np.testing.assert_allclose([float(r["frequency_hz"]) for r in block], f, rtol=1e-14)
        assert {r["method"] for r in block} == {"linearize"}
        assert {r["assembly"] for r in block} == {sweep.DEFAULT_ASSEMBLY}
        r = block[0]
        assert r["Cd"] == ("" if mount != "typeI" else repr(p["Cd"]))
        assert r["Kd"] == ("" if mount != "typeII" else repr(p["Kd"]))
        # the FMU result agrees with the article's equations at every point
        mag = np.array([float(r["magnitude"]) for r in block])
        ref = np.abs(T_ref(mount, f, **p))
        np.testing.assert_allclose(mag, ref, rtol=1e-9)
        np.testing.assert_allclose([float(r["closed_form_magnitude"]) for r in block], ref,
                                   rtol=1e-12)
        ph = np.array([float(r["phase_deg"]) for r in block])
        ref_ph = np.degrees(np.unwrap(np.angle(T_ref(mount, f, **p))))
        np.testing.assert_allclose(ph, ref_ph, atol=1e-7)


def test_summary_numbers_match_the_closed_forms(article_run):
    data = json.loads((article_run.out_dir / "summary.json").read_text())
    curves = data["curves"]
    assert [(c["mount"], c["params"]) for c in curves] == [
        (m, {"M": 250.0, "K": 16000.0, "C": 1000.0, **p}) for m, p in ARTICLE]
    for c, (mount, p) in zip(curves, ARTICLE):
        ref = dense_features(mount, p)
        what = f"{mount} {p}"
        # 200 log points + parabolic refinement: peak |T| within 0.2 %, its f within 0.3 %
        assert c["peak_magnitude"] == pytest.approx(ref["peak_magnitude"], rel=2e-3), what
        assert c["peak_at_edge"] == ref["edge"], what
        if not ref["edge"]:
            assert c["peak_hz"] == pytest.approx(ref["peak_hz"], rel=3e-3), what
        if ref["crossing_hz"] is None:
            assert c["crossing_hz"] is None, what
        else:  # log-log interpolation between grid points: 0.1 %
            assert c["crossing_hz"] == pytest.approx(ref["crossing_hz"], rel=1e-3), what
        assert c["magnitude_10hz"] == pytest.approx(ref["m10"], rel=1e-3), what
        assert c["magnitude_100hz"] == pytest.approx(ref["m100"], rel=1e-9), what
        K = 16000.0
        k0 = {"parallel": K, "series": 0.0, "typeI": 0.0}.get(
            mount, K * p.get("Kd", 1.0) / (K + p.get("Kd", 1.0)))
        assert c["static_stiffness_N_per_m"] == pytest.approx(k0, rel=1e-12, abs=1e-12), what
        assert c["max_magnitude_rel_error"] < 1e-9 and c["max_phase_error_deg"] < 1e-7
        assert c["method"] == "linearize"
    # the article's landmarks, independently
    fn = np.sqrt(16000.0 / 250.0) / (2 * np.pi)
    par = curves[:3]
    for c in par:
        assert c["crossing_hz"] == pytest.approx(np.sqrt(2) * fn, rel=1e-3)
    assert par[0]["peak_magnitude"] > par[1]["peak_magnitude"] > par[2]["peak_magnitude"]
    ser = curves[3:6]
    assert ser[0]["peak_magnitude"] < 1 and ser[1]["peak_magnitude"] < 1 < ser[2]["peak_magnitude"]
    assert 1000.0 < np.sqrt(250.0 * 16000.0 / 2) < 2000.0
    t2 = curves[9:]
    assert 0.25 < t2[0]["peak_hz"] < 0.45
    checks = {c["id"]: c for c in data["checks"]}
    assert len(checks) == 8 and all(c["holds"] for c in checks.values())
    assert f"{fn:.4f}" in checks["natural_frequency"]["detail"]
    md = (article_run.out_dir / "summary.md").read_text()
    assert md.count("**holds**") == 8
    assert "0.351 Hz" in md and "40 dB/decade" in md
    assert data["run"]["method"] == "linearize" and data["run"]["curves"] == 12


def test_figures_are_drawn_from_the_table(article_run):
    rows = read_csv(article_run.table_path)
    figs = article_run.figures
    assert set(figs) == {"fig2a_parallel", "fig2b_series", "fig3_parallel_vs_series",
                         "fig5a_typeI", "fig5b_typeII"}
    import matplotlib.image as mpimg
    for name, fig in figs.items():
        png = article_run.out_dir / f"{name}.png"
        assert png.is_file() and png.stat().st_size > 20_000
        img = mpimg.imread(png)[..., :3]
        assert img.shape[0] > 300 and img.shape[1] > 500
        ink = img.min(axis=2) < 0.5
        assert 0.01 < ink.mean() < 0.5  # lines and text on a white canvas
        assert (img.std(axis=2) > 0.1).mean() > 0.003  # coloured curves, not only black and grey
        fmu, closed = fig.data("fmu"), fig.data("closed_form")
        assert len(fmu) == len(closed) == (2 if name.startswith("fig3") else 3)
        for ln_f, ln_c in zip(fmu, closed):
            block = curve_rows(rows, ln_f.mount, ln_f.params)
            assert len(block) == 200
            np.testing.assert_array_equal(ln_f.x, [float(r["frequency_hz"]) for r in block])
            np.testing.assert_array_equal(ln_f.y, [float(r["magnitude"]) for r in block])
            np.testing.assert_array_equal(ln_c.x, ln_f.x)
            np.testing.assert_array_equal(ln_c.y, [float(r["closed_form_magnitude"])
                                                   for r in block])
    assert [ln.params["C"] for ln in figs["fig2a_parallel"].data("fmu")] == [400, 1000, 2000]
    assert [ln.params["Kd"] for ln in figs["fig5b_typeII"].data("fmu")] == [1600, 8000, 16000]


def test_figures_drawn_side_by_side_are_those_drawn_one_by_one(tmp_path, monkeypatch):
    """With two jobs the figures are drawn in processes forked from the sweep's (where
    that is safe): the same PNG bytes and line data as one after the other here."""
    import contextlib
    tasks = sweep.SweepSpec(mounts=["parallel", "series"], varied={"C": [400.0, 1000.0, 2000.0]},
                            freq=FAST, method="linearize").tasks()
    pools, real = [], worker._figure_pool

    @contextlib.contextmanager
    def spy(plan, figures):
        with real(plan, figures) as pool:
            pools.append(pool)
            yield pool

    monkeypatch.setattr(worker, "_figure_pool", spy)
    forks = worker._mp_context().get_start_method() == "fork"
    one = sweep.run_sweep(tasks, tmp_path / "one", jobs=1, progress=False)
    two = sweep.run_sweep(tasks, tmp_path / "two", jobs=2, progress=False)
    assert pools[0] is None and (pools[1] is not None) == forks
    assert set(one.figures) == set(two.figures) == {"fig2a_parallel", "fig2b_series",
                                                    "fig3_parallel_vs_series"}
    for name, fig in one.figures.items():
        assert (tmp_path / "one" / f"{name}.png").read_bytes() == \
            (tmp_path / "two" / f"{name}.png").read_bytes()
        other = two.figures[name]
        assert [ln.label for ln in fig.lines] == [ln.label for ln in other.lines]
        for a, b in zip(fig.lines, other.lines):
            np.testing.assert_array_equal(a.y, b.y)


# ------------------------------------------------------------------ grids and the CLI

def test_parse_values():
    assert sweep.parse_values("400,1000,2e3") == [400.0, 1000.0, 2000.0]
    assert sweep.parse_values("log:1e3:1e5:3") == pytest.approx([1e3, 1e4, 1e5])
    assert len(sweep.parse_values("log:1e3:1e5:9")) == 9
    assert sweep.parse_values("lin:400:2000:5") == [400.0, 800.0, 1200.0, 1600.0, 2000.0]
    for bad in ("log:1e3:1e5", "lin:a:2:3", "log:0:1:3", "lin:1:2:0", "1,,2", "", "lin:1:2:2.5"):
        with pytest.raises(ValueError):
            sweep.parse_values(bad)


def test_spec_grid_is_the_cartesian_product():
    spec = sweep.SweepSpec(["typeI", "typeII"], fixed={"M": 300.0},
                           varied={"C": [500.0, 1000.0], "K": [1e4, 2e4, 3e4]}, freq=FAST)
    tasks = spec.tasks()
    assert len(tasks) == 2 * 2 * 3
    assert [(t.mount, t.param_dict["C"], t.param_dict["K"]) for t in tasks[:6]] == [
        ("typeI", c, k) for c in (500.0, 1000.0) for k in (1e4, 2e4, 3e4)]
    assert all(t.param_dict["M"] == 300.0 for t in tasks)
    with pytest.raises(ValueError, match="not used by the typeI mount"):
        sweep.SweepSpec(["typeI", "typeII"], varied={"Kd": [1.0]}).tasks()


def test_cli_custom_grid(tmp_path, capsys):
    out = tmp_path / "grid"
    rc = cli.main(["sweep", "--mount", "typeI", "--vary", "C=500,1000", "--vary",
                   "Cd=lin:200:2000:2", "--set", "M=300", "--freq", "0.5:50:10:log",
                   "--method", "linearize", "--jobs", "1", "--out", str(out)])
    assert rc == 0
    printed = capsys.readouterr().out.strip().splitlines()
    assert printed[-1].startswith("sweep: 4 curves (4 run, 0 resumed), 40 rows")
    rows = read_csv(out / "transmissibility.csv")
    assert [(r["C"], r["Cd"]) for r in rows[::10]] == [
        ("500.0", "200.0"), ("500.0", "2000.0"), ("1000.0", "200.0"), ("1000.0", "2000.0")]
    assert {r["M"] for r in rows} == {"300.0"} and {r["Kd"] for r in rows} == {""}
    for r in rows:
        p = {k: float(r[k]) for k in ("M", "K", "C", "Cd")}
        assert float(r["magnitude"]) == pytest.approx(
            abs(T_ref("typeI", float(r["frequency_hz"]), **p)), rel=1e-9)
    assert sorted(p.name for p in out.glob("*.png")) == ["transmissibility_typeI.png"]
    summary = json.loads((out / "summary.json").read_text())
    assert len(summary["curves"]) == 4 and summary["checks"] == []


def test_cli_log_range_several_mounts_no_plots(tmp_path, capsys):
    out = tmp_path / "kd"
    rc = cli.main(["sweep", "--mount", "typeII", "--vary", "Kd=log:1e3:1e5:9", "--freq",
                   "0.1:10:8:log", "--method", "linearize", "--jobs", "1", "--no-plots",
                   "--out", str(out)])
    assert rc == 0
    rows = read_csv(out / "transmissibility.csv")
    kd = sorted({float(r["Kd"]) for r in rows})
    assert kd == pytest.approx(np.geomspace(1e3, 1e5, 9).tolist())
    assert not list(out.glob("*.png"))
    # several mounts without --set/--vary: the article's sweep of each
    out2 = tmp_path / "two"
    assert cli.main(["sweep", "--mount", "parallel", "series", "--freq", FAST,
                     "--method", "linearize", "--jobs", "1", "--out", str(out2)]) == 0
    pngs = sorted(p.name for p in out2.glob("*.png"))
    assert pngs == ["fig2a_parallel.png", "fig2b_series.png", "fig3_parallel_vs_series.png"]


def test_help_explains_every_option(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["sweep", "--help"])
    assert exc.value.code == 0
    text = capsys.readouterr().out
    for opt in ("--mount", "--set", "--vary", "--freq", "--method", "--assembly", "--jobs",
                "--out", "--resume", "--format", "--no-plots", "--fmu-dir", "--executor",
                "--scheduler", "log:1e3:1e5:9", "examples:"):
        assert opt in text, opt


def _partial_fmu_dir(tmp_path):
    d = tmp_path / "fmus-partial"
    d.mkdir()
    for name in ("QuarterCarParallel.fmu", "QuarterCarSeries.fmu", "QuarterCarTypeI.fmu"):
        (d / name).write_bytes((REPO / "fmus" / name).read_bytes())
    return d


BAD = [
    (["--mount", "wheel"], "unknown mount 'wheel'"),
    (["--mount", "parallel", "--set", "Kd=1000"], "not used by the parallel mount"),
    (["--mount", "parallel", "--vary", "Cd=1,2"], "not used by the parallel mount"),
    (["--set", "M=-250"], "'M' must be > 0"),
    (["--set", "M=heavy"], "not a number"),
    (["--set", "Q=1"], "unknown parameter 'Q'"),
    (["--mount", "typeII", "--vary", "Kd=log:1e3:1e5"], "malformed range"),
    (["--vary", "C=lin:400:x:3"], "malformed range"),
    (["--vary", "C=400,,2000"], "malformed value"),
    (["--vary", "C"], "expected NAME=VALUE"),
    (["--set", "C=1", "--vary", "C=1,2"], "both fixed and varied"),
    (["--freq", "100:0.1:20:log"], "--freq"),
    (["--method", "magic"], "unknown method 'magic'"),
    (["--assembly", "glued"], "unknown assembly 'glued'"),
    (["--jobs", "0"], "--jobs must be a positive integer"),
    (["--jobs", "two"], "invalid int value"),
    (["--format", "xlsx"], "unknown format 'xlsx'"),
    (["--resume"], "--resume needs --out"),
    (["--resume", "--out", "{tmp}/nope"], "does not exist"),
    (["--executor", "dask"], "--executor dask needs --scheduler"),
    (["--executor", "ray"], "unknown executor"),
    (["--scheduler", "tcp://127.0.0.1:8786"], "--scheduler needs --executor dask"),
    (["--fmu-dir", "{tmp}/no-fmus"], "FMU folder"),
    (["--fmu-dir", "{partial}"], "QuarterCarTypeII.fmu is missing"),
    (["--out", "{tmp}/full"], "already exists and is not empty"),
    (["--bogus"], "unrecognized arguments"),
]


@pytest.mark.parametrize("argv,message", BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_input_exits_2_with_one_line_and_writes_nothing(argv, message, tmp_path,
                                                             monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "x.txt").write_text("x")
    partial = _partial_fmu_dir(tmp_path)
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    argv = [a.format(tmp=tmp_path, partial=partial) for a in argv]
    rc = cli.main(["sweep", "--freq", FAST, *argv] if "--freq" not in argv
                  else ["sweep", *argv])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.endswith("\n") and err.count("\n") == 1, err
    assert message in err, err
    assert sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*")) == before


@pytest.mark.parametrize("where", ["inside-a-file", "proc"])
def test_unwritable_output_folder_exits_2_with_one_line(where, tmp_path, capsys):
    """--out that cannot be made (through a file, under /proc): one line, exit 2, not a
    traceback from the journal writer."""
    if where == "proc":
        if not os.path.isdir("/proc/self"):
            pytest.skip("no /proc here")
        out = "/proc/mountfmi-sweep-test"
    else:
        (tmp_path / "file").write_text("x")
        out = str(tmp_path / "file" / "sweep")
    rc = cli.main(["sweep", "--mount", "series", "--set", "C=900", "--freq", FAST,
                   "--method", "linearize", "--jobs", "1", "--no-plots", "--out", out])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.count("\n") == 1 and err.startswith(f"sweep: --out {out}: ")   # checked first
    assert "Traceback" not in err


def test_parquet_without_engine_is_a_usage_error(tmp_path, monkeypatch, capsys):
    from mountfmi import report
    monkeypatch.setattr(report, "parquet_engine", lambda: None)
    rc = cli.main(["sweep", "--format", "parquet", "--out", str(tmp_path / "pq")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "pip install pyarrow" in err
    assert not (tmp_path / "pq").exists()


def test_parquet_table(tmp_path):
    from mountfmi import report
    if report.parquet_engine() is None:
        pytest.skip("neither pyarrow nor fastparquet is installed")
    tasks = sweep.SweepSpec(["series"], freq=FAST, method="linearize").tasks()
    res = sweep.run_sweep(tasks, tmp_path / "pq", jobs=1, fmt="parquet", plots=False,
                          progress=False)
    assert res.table_path.name == "transmissibility.parquet"
    assert report.read_table(res.table_path) == res.rows


def test_default_output_folder_is_new_and_timestamped(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    tasks = sweep.SweepSpec(["parallel"], fixed={"C": 700.0}, freq=FAST,
                            method="linearize").tasks()
    a = sweep.run_sweep(tasks, jobs=1, plots=False, progress=False)
    b = sweep.run_sweep(tasks, jobs=1, plots=False, progress=False)
    assert a.out_dir != b.out_dir
    for r in (a, b):
        assert r.out_dir.parent == Path("results")
        assert r.out_dir.name.startswith("sweep-") and r.out_dir.name[6:14].isdigit()
    assert a.table_path.read_bytes() == b.table_path.read_bytes()


# -------------------------------------------------------------- resume and executors

def _env(**extra):
    env = dict(os.environ)
    env.pop(sweep.STOP_AFTER_ENV, None)
    env["PYTHONPATH"] = os.pathsep.join([str(PYDIR), env.get("PYTHONPATH", "")])
    env.update(extra)
    return env


@pytest.fixture(scope="module")
def fast_reference(tmp_path_factory):
    """The uninterrupted serial run of the article's study on 20 frequencies."""
    out = tmp_path_factory.mktemp("reference") / "run"
    return sweep.run_sweep(sweep.article_study(freq=FAST, method="linearize"), out,
                           jobs=1, plots=False, progress=False)


def test_interrupted_then_resumed_equals_uninterrupted(tmp_path, fast_reference, capsys):
    out = tmp_path / "run"
    base = [sys.executable, "-m", "mountfmi", "sweep", "--method", "linearize", "--no-plots",
            "--out", str(out)]
    cmd = base + ["--freq", FAST]
    r = subprocess.run(cmd + ["--jobs", "1"], env=_env(**{sweep.STOP_AFTER_ENV: "5"}),
                       capture_output=True, text=True, timeout=180)
    assert r.returncode == sweep.STOP_EXIT_CODE, r.stderr
    journal = sorted((out / "journal").glob("*.json"))
    assert len(journal) == 5
    assert not (out / "transmissibility.csv").exists()  # never a partial table
    done_before = {p.name: p.read_bytes() for p in journal}

    # a different task definition cannot resume this folder: exit 2, one line on stderr
    r = subprocess.run(base + ["--freq", "0.1:100:21:log", "--resume"], env=_env(),
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.count("\n") == 1 and "defined with other tasks" in r.stderr, r.stderr

    # resume (here in-process: the CLI is the same code path as in the subprocess)
    rc = cli.main(cmd[3:] + ["--jobs", "1", "--resume"])
    assert rc == 0
    assert "12 curves (7 run, 5 resumed)" in capsys.readouterr().out
    assert (out / "transmissibility.csv").read_bytes() == fast_reference.table_path.read_bytes()
    # the journaled tasks were not run again
    for name, data in done_before.items():
        assert (out / "journal" / name).read_bytes() == data
    assert len(list((out / "journal").glob("*.json"))) == 12


def test_resume_reruns_only_missing_tasks(tmp_path, fast_reference):
    import shutil
    out = tmp_path / "copy"
    shutil.copytree(fast_reference.out_dir, out)
    (out / "transmissibility.csv").unlink()
    journal = sorted((out / "journal").glob("*.json"))
    journal[3].unlink()
    journal[7].write_text("{ torn")  # cannot happen with os.replace, but is not trusted
    (out / "journal" / f".{journal[0].name}.abc.tmp").write_text("half")  # interrupted write
    tasks = sweep.article_study(freq=FAST, method="linearize")
    res = sweep.run_sweep(tasks, out, jobs=1, resume=True, plots=False, progress=False)
    assert (res.n_run, res.n_resumed) == (2, 10)
    assert res.table_path.read_bytes() == fast_reference.table_path.read_bytes()
    assert not list((out / "journal").glob(".*.tmp"))
    with pytest.raises(ValueError, match="defined with other tasks"):
        sweep.run_sweep(tasks[:-1], out, jobs=1, resume=True, progress=False)


def test_edited_journal_entry_is_recomputed_with_a_note(tmp_path, fast_reference, capsys):
    """Journal entries carry a SHA-256 of their content: one edited into other valid JSON
    (a magnitude changed, the checksum dropped, another task's rows pasted in) is not
    taken on --resume but recomputed, with one line on stderr naming it."""
    import shutil
    out = tmp_path / "copy"
    shutil.copytree(fast_reference.out_dir, out)
    (out / "transmissibility.csv").unlink()
    journal = sorted((out / "journal").glob("*.json"))
    for p in journal:
        entry = json.loads(p.read_text())
        assert entry[sweep.CHECKSUM] == sweep_journal._entry_sha256(entry)
    edited = json.loads(journal[2].read_text())
    edited["rows"][5][1] *= 1.5                       # |T| at one frequency, 50 % off
    journal[2].write_text(json.dumps(edited))
    unsigned = json.loads(journal[4].read_text())
    del unsigned[sweep.CHECKSUM]
    journal[4].write_text(json.dumps(unsigned))
    swapped = json.loads(journal[6].read_text())
    swapped["task"]["params"]["C"] += 1.0          # another task's entry under this name,
    swapped[sweep.CHECKSUM] = sweep_journal._entry_sha256(swapped)   # even with a right checksum
    journal[6].write_text(json.dumps(swapped))
    capsys.readouterr()
    tasks = sweep.article_study(freq=FAST, method="linearize")
    res = sweep.run_sweep(tasks, out, jobs=1, resume=True, plots=False, progress=False)
    err = capsys.readouterr().err.splitlines()
    assert (res.n_run, res.n_resumed) == (3, 9)
    assert res.table_path.read_bytes() == fast_reference.table_path.read_bytes()
    notes = [line for line in err if line.startswith("note: journal entry")]
    assert len(notes) == 3, err
    for p, why in ((journal[2], "does not match its checksum"),
                   (journal[4], "has no checksum"), (journal[6], "describes another task")):
        assert [n for n in notes if p.name in n and why in n], (p.name, why, notes)
    for p in (journal[2], journal[4], journal[6]):   # rewritten, with a valid checksum
        entry = json.loads(p.read_text())
        assert entry[sweep.CHECKSUM] == sweep_journal._entry_sha256(entry)
    # the CLI says the same, one line per entry, and exits 0
    edited = json.loads(journal[0].read_text())
    edited["rows"][0][2] = -edited["rows"][0][2]
    journal[0].write_text(json.dumps(edited))
    (out / "transmissibility.csv").unlink()
    r = subprocess.run([sys.executable, "-m", "mountfmi", "sweep", "--method", "linearize",
                        "--no-plots", "--freq", FAST, "--jobs", "1", "--out", str(out),
                        "--resume"], env=_env(), capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    lines = [x for x in r.stderr.splitlines() if not x.startswith("warning:")]
    assert len(lines) == 1 and journal[0].name in lines[0], r.stderr
    assert "12 curves (1 run, 11 resumed)" in r.stdout
    assert (out / "transmissibility.csv").read_bytes() == fast_reference.table_path.read_bytes()


def test_two_jobs_equal_one(tmp_path, fast_reference):
    res = sweep.run_sweep(sweep.article_study(freq=FAST, method="linearize"),
                          tmp_path / "j2", jobs=2, plots=False, progress=False)
    assert res.table_path.read_bytes() == fast_reference.table_path.read_bytes()
    workers = {json.loads(p.read_text())["worker"] for p in (tmp_path / "j2" / "journal").glob("*.json")}
    assert all(int(w.rsplit(":", 1)[1]) != os.getpid() for w in workers)  # other processes


def test_dask_local_cluster_equals_serial(tmp_path, fast_reference):
    distributed = pytest.importorskip("distributed")
    worker_tmp = tmp_path / "worker-tmp"
    worker_tmp.mkdir()
    with distributed.LocalCluster(processes=True, n_workers=2, threads_per_worker=1,
                                  host="127.0.0.1", dashboard_address=None,
                                  env={"TMPDIR": str(worker_tmp)}) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        res = sweep.run_sweep(sweep.article_study(freq=FAST, method="linearize"),
                              tmp_path / "dask", executor="dask",
                              scheduler=cluster.scheduler_address, plots=False,
                              progress=False)
    assert res.executor == "dask" and res.jobs == 2
    assert res.table_path.read_bytes() == fast_reference.table_path.read_bytes()
    # the FMUs were shipped to the workers and extracted there, once, keyed by hash, with
    # what the workers read the catalogue from: the manifest and the body's FMU
    shipped = list(worker_tmp.glob("mountfmi-dask-fmus-*"))
    assert len(shipped) == 1
    assert sorted(p.name for p in shipped[0].glob("*.fmu")) == [
        "Body.fmu", "QuarterCarParallel.fmu", "QuarterCarSeries.fmu", "QuarterCarTypeI.fmu",
        "QuarterCarTypeII.fmu"]
    assert (shipped[0] / "manifest.json").is_file()


def test_resume_refuses_changed_fmus(tmp_path):
    fdir = tmp_path / "fmus"
    fdir.mkdir()
    (fdir / "QuarterCarSeries.fmu").write_bytes((REPO / "fmus" / "QuarterCarSeries.fmu").read_bytes())
    tasks = sweep.SweepSpec(["series"], fixed={"C": 900.0}, freq=FAST, method="linearize").tasks()
    out = tmp_path / "run"
    sweep.run_sweep(tasks, out, jobs=1, plots=False, fmu_dir=fdir, progress=False)
    manifest = json.loads((out / "sweep.json").read_text())
    assert set(manifest["fmu_sha256"]) == {"QuarterCarSeries.fmu"}
    assert len(manifest["code_sha256"]) == 64
    with open(fdir / "QuarterCarSeries.fmu", "ab") as fh:
        fh.write(b"\0")
    with pytest.raises(ValueError, match="QuarterCarSeries.fmu changed since the sweep"):
        sweep.run_sweep(tasks, out, jobs=1, resume=True, fmu_dir=fdir, progress=False)
