"""mountfmi.mounts, the one catalogue of mounts, against what it is read from: the
manifest (names, FMUs, transfer functions) and the modelDescriptions (parameters, read
here with fmpy's own parser); its derived k(s) and T(s) against the article's
hand-written closed forms; and the verbs and modules that must ask it instead of keeping
lists of their own."""
import ast
import json
import shutil
from pathlib import Path

import fmpy
import numpy as np
import pytest

from mountfmi import cli, closedform, mounts, parameters, report

REPO = Path(__file__).resolve().parents[1]
FMUS = REPO / "fmus"
MANIFEST = json.loads((FMUS / "manifest.json").read_text())
FREQ = np.logspace(-2, 3, 500)          # 0.01 .. 1000 Hz
S = 2j * np.pi * FREQ
#: Centres of the random parameter draws: the article's values.
CENTRE = closedform.ARTICLE_VALUES


# --------------------------------------------------------------------------- contents

def test_names_and_fmus_are_the_manifests():
    cat = mounts.catalogue()
    assert cat.names == tuple(MANIFEST["mounts"])            # in the library's order
    assert {"parallel", "series", "typeI", "typeII", "typeIII"} <= set(cat.names)
    assert cat.roles == MANIFEST["roles"]
    for name, entry in MANIFEST["mounts"].items():
        m = cat[name]
        assert m.description == entry["description"] and m.description
        assert m.force_element == entry["forceElement"]
        assert m.quarter_car == entry["quarterCar"]
        assert m.two_mass == entry["twoMassQuarterCar"]
        assert m.rig == entry["rig"]
        assert m.fmus("monolithic") == (entry["quarterCar"],)
        assert m.fmus("stitched") == (MANIFEST["roles"]["baseExcitation"],
                                      entry["forceElement"], MANIFEST["roles"]["body"])
        assert m.fmus("stitched-external") == (entry["forceElement"], MANIFEST["roles"]["body"])
        assert m.linear is MANIFEST["models"][entry["forceElement"]]["linear"]
        assert m.stiffness_transfer == MANIFEST["models"][entry["forceElement"]]["transfer"]
        assert m.transmissibility_transfer == MANIFEST["models"][entry["quarterCar"]]["transfer"]
    assert mounts.names() == cat.names and mounts.get("typeII") is cat["typeII"]
    assert cat.with_role("rig") == tuple(n for n, e in MANIFEST["mounts"].items() if e["rig"])


def test_the_shipped_roles():
    m = mounts.get("typeIII")
    assert (m.force_element, m.quarter_car, m.two_mass, m.rig) == (
        "ExtendedSeriesTypeIII", "QuarterCarTypeIII", None, None)
    with pytest.raises(mounts.CatalogueError, match='mount="typeIII", role="twoMassQuarterCar"'):
        m.fmu("twoMassQuarterCar")
    assert mounts.get("series").rig == "RigSeries"


def test_unknown_mount_is_one_line_listing_the_known_ones():
    with pytest.raises(ValueError) as exc:
        mounts.get("hydraulic")
    text = str(exc.value)
    assert "\n" not in text and "unknown mount 'hydraulic'" in text
    assert text.endswith("expected one of " + ", ".join(mounts.names()))
    with pytest.raises(mounts.UnknownMount):
        parameters.check("hydraulic", {})


def _md_parameters(ident, fmi3=False):
    """The top-level parameters of an FMU as fmpy reads them."""
    md = fmpy.read_model_description(str(FMUS / ("fmi3" if fmi3 else "") / f"{ident}.fmu"))
    return [v for v in md.modelVariables if v.causality == "parameter" and "." not in v.name]


@pytest.mark.parametrize("fmi3", [False, True], ids=["fmi2", "fmi3"])
@pytest.mark.parametrize("name", mounts.names())
def test_parameters_are_the_model_descriptions(name, fmi3):
    m = mounts.get(name, FMUS / "fmi3" if fmi3 else FMUS)
    expected = _md_parameters(MANIFEST["roles"]["body"], fmi3) + _md_parameters(m.force_element, fmi3)
    assert [p.name for p in m.parameters] == [v.name for v in expected]
    for p, v in zip(m.parameters, expected):
        assert p.unit == (v.unit or "")
        assert p.start == float(v.start)
        assert p.min == (None if v.min is None else float(v.min))
        assert p.max == (None if v.max is None else float(v.max))
        assert p.description == v.description and p.description
    assert m.defaults == {v.name: float(v.start) for v in expected}
    # a quarter car takes exactly the body's and the mount's parameters
    qc = _md_parameters(m.quarter_car, fmi3)
    assert sorted(v.name for v in qc) == sorted(m.names)


def test_shipped_parameters():
    m = mounts.get("typeII")
    assert m.names == ("M", "K", "C", "Kd")
    K = m.parameters[1]
    assert (K.unit, K.start, K.min, K.max) == ("N/m", 16000.0, 0.0, None)
    assert m.parameters[0].unit == "kg" and m.parameters[2].unit == "N.s/m"


def test_parameter_tables_are_filled_from_the_catalogue():
    t = parameters.table_of("typeI")
    assert list(t) == ["M", "K", "C", "Cd"]
    lim = t["Cd"]
    assert lim.default == 1000.0 and lim.unit == "N.s/m" and lim.low == 0.0
    assert not lim.closed and lim.bound == "> 0"       # min = 0 declared: 0 excluded
    assert lim.description == "Sub-mount damper coefficient, parallel to the main spring"
    # the shipped mounts' names first, in catalogue order (a mount added later may add more)
    assert list(parameters.any_mount())[:5] == ["M", "K", "C", "Cd", "Kd"]
    assert list(parameters.any_mount()) == list(mounts.catalogue().all_parameters())
    assert {k: v for k, v in parameters.defaults().items() if k in CENTRE} == dict(CENTRE)
    with pytest.raises(ValueError, match="'Cd' must be > 0"):
        parameters.check("typeI", {"Cd": 0.0})
    assert report.param_columns()[:5] == ("M", "K", "C", "Cd", "Kd")
    assert report.param_columns() == tuple(parameters.any_mount())
    assert report.unit_text("C") == "N·s/m"


# ------------------------------------------------------------ derived against hand forms

def _draws(names, n, seed):
    rng = np.random.default_rng(seed)
    return [{k: CENTRE[k] * 10 ** rng.uniform(-1, 1) for k in names} for _ in range(n)]


def _rel(a, b):
    return float(np.max(np.abs(a / b - 1)))


@pytest.mark.parametrize("name", [n for n in closedform.HAND_WRITTEN])
def test_derived_k_and_T_equal_the_hand_written_forms(name):
    """0.01 - 1000 Hz, parameters log-uniform over two decades around the article's."""
    m = mounts.get(name)
    assert m.linear and not m.no_closed_form
    worst_k = worst_T = 0.0
    for p in _draws(m.names, 8, seed=sum(map(ord, name))):
        q = {k: v for k, v in p.items() if k != "M"}
        worst_k = max(worst_k, _rel(m.dynamic_stiffness(S, **q),
                                    closedform.dynamic_stiffness(name, S, **q)))
        worst_T = max(worst_T, _rel(m.transmissibility(FREQ, **p),
                                    closedform.transmissibility(name, FREQ, **p)))
        assert _rel(m.transmissibility_s(S, **p), closedform.transmissibility_s(name, S, **p)) < 1e-12
    assert worst_k < 1e-12, worst_k
    assert worst_T < 1e-12, worst_T


@pytest.mark.parametrize("name", [n for n in closedform.HAND_WRITTEN])
def test_static_stiffness_creep_and_polynomials(name):
    m = mounts.get(name)
    p = m.defaults
    assert m.static_stiffness(**p) == pytest.approx(closedform.static_stiffness(name, **p), abs=1e-9)
    num, den = m.polynomials(**p)
    hn, hd = closedform.tf_polynomials(name, **p)
    w = 2 * np.pi * np.array([0.3, 3.0, 30.0])
    np.testing.assert_allclose(np.polyval(num, 1j * w) / np.polyval(den, 1j * w),
                               np.polyval(hn, 1j * w) / np.polyval(hd, 1j * w), rtol=1e-12)
    if m.static_stiffness(**p) == 0:      # a Maxwell chain: k(s) ~ C s at rest
        assert m.creep_damping(**p) == pytest.approx(p["C"], rel=1e-12)


def test_the_article_sweep_is_unchanged_by_the_derived_reference():
    """The closed_form_* columns come from the derived T(s): at the article's parameters
    they are bit for bit the hand-written forms' (so every output stays byte-identical)."""
    f = np.geomspace(0.1, 100, 200)
    for name, sweeps in closedform.ARTICLE_SWEEPS.items():
        (pname, values), = sweeps.items()
        for v in values:
            p = {**mounts.get(name).defaults, pname: v}
            assert np.array_equal(mounts.get(name).transmissibility(f, **p),
                                  closedform.transmissibility(name, f, **p))


# --------------------------------------------------------------------- other folders

def _copy(tmp_path, names, manifest_edit=None):
    d = tmp_path / "fmus"
    d.mkdir()
    for n in names:
        shutil.copy2(FMUS / f"{n}.fmu", d / f"{n}.fmu")
    data = json.loads((FMUS / "manifest.json").read_text())
    if manifest_edit:
        manifest_edit(data)
    (d / "manifest.json").write_text(json.dumps(data))
    return d


def test_missing_and_damaged_manifests_name_the_command_that_rebuilds_them(tmp_path):
    d = _copy(tmp_path, ["Body"])
    (d / "manifest.json").write_text("{not json")
    with pytest.raises(mounts.CatalogueError) as exc:
        mounts.catalogue(d)
    assert "damaged" in str(exc.value) and f"python -m mountfmi build --out {d}" in str(exc.value)
    (d / "manifest.json").write_text(json.dumps({"models": {}}))
    with pytest.raises(mounts.CatalogueError, match="no catalogue of mounts.*python -m mountfmi build"):
        mounts.catalogue(d)
    empty = tmp_path / "empty"
    empty.mkdir()
    assert mounts.catalogue(empty).names == mounts.names()   # FMUs copied without one
    import os
    old = os.environ.get("MOUNTFMI_FMU_DIR")
    os.environ["MOUNTFMI_FMU_DIR"] = str(empty)
    try:
        with pytest.raises(mounts.CatalogueError) as exc:
            mounts.catalogue()
        assert "missing" in str(exc.value) and "python -m mountfmi build" in str(exc.value)
        assert "\n" not in str(exc.value)
        assert "cannot be read" in mounts.help_list()      # --help still works
    finally:
        if old is None:
            del os.environ["MOUNTFMI_FMU_DIR"]
        else:
            os.environ["MOUNTFMI_FMU_DIR"] = old


def test_cached_per_folder_until_the_manifest_changes(tmp_path):
    d = _copy(tmp_path, ["Body", "SeriesMount", "QuarterCarSeries"])
    a = mounts.catalogue(d)
    assert mounts.catalogue(d) is a and a is not mounts.catalogue()
    assert a["series"].path("forceElement") == d / "SeriesMount.fmu"
    data = json.loads((d / "manifest.json").read_text())
    data["mounts"]["series"]["description"] = "changed"
    (d / "manifest.json").write_text(json.dumps(data) + " ")
    b = mounts.catalogue(d)
    assert b is not a and b["series"].description == "changed"
    # a mount whose FMUs are not in the folder (nor elsewhere) says what to build
    with pytest.raises(mounts.CatalogueError, match="ParallelMount.fmu.*not found.*build"):
        b["parallel"].parameters


def _not_linear(data):
    for key in ("models", "fmi3_models"):
        for ident in ("SeriesMount", "QuarterCarSeries"):
            data[key][ident]["linear"] = False
            data[key][ident]["transfer"] = None


def test_a_mount_that_is_not_linear_has_no_closed_form_and_every_output_says_so(tmp_path, capsys):
    """The series FMUs under a manifest that calls them nonlinear (as a progressive spring's
    would be): run and sweep work, the closed_form_* cells stay empty, and the terminal,
    summary.md and summary.json say "no closed form: series is not linear"."""
    from mountfmi import experiment as E
    from mountfmi import sweep
    d = _copy(tmp_path, ["Body", "BaseExcitation", "SeriesMount", "QuarterCarSeries"], _not_linear)
    m = mounts.get("series", d)
    assert m.linear is False and m.no_closed_form == "no closed form: series is not linear"
    with pytest.raises(mounts.NoClosedForm, match="not linear"):
        m.transmissibility(FREQ)
    f = np.geomspace(0.5, 20, 12)
    res = E.transmissibility("series", f, method="linearize", fmu_dir=d)
    assert res.closed_form is None and res.info["no_closed_form"] == m.no_closed_form
    assert all(r["closed_form_magnitude"] is None for r in res.rows())
    out = tmp_path / "r.csv"
    assert cli.main(["run", "--mount", "series", "--method", "linearize", "--freq", "0.5:20:12",
                     "--fmu-dir", str(d), "--out", str(out)]) == 0
    assert "no closed form: series is not linear" in capsys.readouterr().out
    header, row = (ln.split(",") for ln in out.read_text().splitlines()[:2])
    assert [row[header.index(c)] for c in ("closed_form_magnitude", "closed_form_phase_deg")
            ] == ["", ""]                                       # empty closed-form cells
    sw = tmp_path / "sweep"
    assert cli.main(["sweep", "--mount", "series", "--method", "linearize", "--freq",
                     "0.5:20:12:log", "--jobs", "1", "--fmu-dir", str(d), "--out", str(sw)]) == 0
    assert "no closed form: series is not linear" in capsys.readouterr().out
    rows = report.read_table(sw / "transmissibility.csv")
    assert rows and all(r["closed_form_magnitude"] is None for r in rows)
    summary = json.loads((sw / "summary.json").read_text())
    assert summary["no_closed_form"] == ["no closed form: series is not linear"]
    assert summary["curves"][0]["max_magnitude_rel_error"] is None
    assert "no closed form: series is not linear" in (sw / "summary.md").read_text()
    assert (sw / "fig2b_series.png").stat().st_size > 1000     # drawn, without a closed form


# ------------------------------------------------------ the verbs ask the catalogue

def _subparsers():
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    return sub.choices


def test_every_option_of_every_verb_has_a_help_text():
    verbs = _subparsers()
    assert {"build", "run", "sweep", "fit", "design", "rig", "references", "bench",
            "export-crosscheck"} <= set(verbs)
    missing = [f"{name} {a.option_strings or a.dest}" for name, p in verbs.items()
               for a in p._actions if not (a.help or "").strip()]
    assert not missing, missing


@pytest.mark.parametrize("verb", ["run", "sweep", "fit", "build"])
def test_help_lists_the_catalogues_mounts(verb, capsys):
    with pytest.raises(SystemExit):
        cli.main([verb, "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert ", ".join(mounts.names()) in text
    assert "%%" not in text


def test_fit_help_says_95_percent(capsys):
    with pytest.raises(SystemExit):
        cli.main(["fit", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "95 % confidence" in text and "%%" not in text


def test_sweep_takes_every_mount_of_the_catalogue(tmp_path):
    from mountfmi import sweep
    tasks = sweep.SweepSpec(list(mounts.names()), freq="1:10:5:log", method="linearize").tasks()
    assert [t.mount for t in tasks if t.mount == "typeIII"] == ["typeIII"]


def _code_strings(path):
    """String constants of a module that are not docstrings."""
    tree = ast.parse(path.read_text())
    docs = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.FunctionDef, ast.ClassDef, ast.AsyncFunctionDef)):
            if node.body and isinstance(node.body[0], ast.Expr) \
                    and isinstance(node.body[0].value, ast.Constant):
                docs.add(id(node.body[0].value))
    return [(n.lineno, n.value) for n in ast.walk(tree)
            if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in docs]


def test_no_harness_module_names_an_fmu_of_the_catalogue():
    """The FMU of each role is the catalogue's: no module after the exporter keeps an FMU
    name of its own (a dict of mount -> FMU would show up here)."""
    idents = set(MANIFEST["models"])
    found = []
    for path in sorted((REPO / "python" / "mountfmi").rglob("*.py")):
        if "export" in path.relative_to(REPO / "python" / "mountfmi").parts:
            continue
        for line, text in _code_strings(path):
            if text in idents or text.removesuffix(".fmu") in idents:
                found.append(f"{path.name}:{line}: {text!r}")
    assert not found, found
