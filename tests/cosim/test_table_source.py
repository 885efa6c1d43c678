"""The table source (MountFMI.FMUs.BaseTable): a CSV record in the FMU's resources/,
played as the natural cubic spline through its rows.

The FMU's s, v, a (FMI 2 Model Exchange and Co-Simulation, FMI 3 Co-Simulation) against
the harness's own spline (excitation.Table) to 1e-12, the harness's spline against
SciPy's (`CubicSpline(bc_type="natural")`, an independent implementation) inside the
record and the tangent lines outside it, the output derivatives (v, a and the spline's
third derivative) against the same, and every broken file as a failed instantiation
with a message naming the file and line, not a crash.
"""
import shutil
import zipfile
from pathlib import Path

import numpy as np
import pytest

from mountfmi import excitation as ex
from mountfmi import fmu as F
from mountfmi.cosim.assembly import SOURCE_ENVELOPE, base_source, base_table, source_key, table_fmu

ROOT = Path(__file__).resolve().parents[2]
FMU2, FMU3 = ROOT / "fmus" / "BaseTable.fmu", ROOT / "fmus" / "fmi3" / "BaseTable.fmu"
DEFAULT_CSV = ROOT / "modelica" / "MountFMI" / "Resources" / "Data" / "BaseTable.csv"


def _record(n=500, seed=4):
    rng = np.random.default_rng(seed)
    t = 0.2 + np.cumsum(np.r_[0.0, rng.uniform(0.002, 0.012, n - 1)])
    y = 3e-3 * np.sin(2 * np.pi * 1.3 * t) + 1e-3 * rng.standard_normal(n) * 0.1
    return ex.Table(t, y)


def _values(path, times, kind="me"):
    """(s, v, a) and, Co-Simulation, the output derivatives of s, v, a after doSteps."""
    lf = F.open_fmu(path, kind)
    inst = F.instantiate(lf, kind, "table")
    F.initialize(inst, lf, dict(SOURCE_ENVELOPE))
    vr = [lf.vr[n] for n in ("s", "v", "a")]
    out, der = [], []
    try:
        if kind == "me":
            inst.enterContinuousTimeMode()
            for t in times:
                inst.setTime(float(t))
                out.append(inst.getReal(vr))
        else:
            t = 0.0
            for t_next in times:
                inst.doStep(t, float(t_next) - t)
                t = float(t_next)
                out.append(inst.getReal(vr))
                der.append(inst.getRealOutputDerivatives(vr, [1, 1, 1]))
    finally:
        inst.terminate()
        inst.freeInstance()
    return np.array(out).T, (np.array(der).T if der else None)


def _rel(got, want):
    return np.max(np.abs(got - want), axis=-1) / np.max(np.abs(want), axis=-1)


def test_harness_spline_is_scipys_natural_spline():
    """The harness's spline (the runtime's algorithm in Python) against SciPy's natural
    cubic spline: 1e-12 of each derivative's peak inside; outside, the end tangents."""
    from scipy.interpolate import CubicSpline
    tab = _record()
    cs = CubicSpline(tab.times, tab.values, bc_type="natural")
    t = np.linspace(tab.times[0], tab.times[-1], 20001)
    got = tab.derivatives(t, 3)
    want = np.array([cs(t, k) for k in range(4)])
    assert np.all(_rel(got, want) < 1e-12), _rel(got, want)
    for end, sign in ((tab.times[0], -1), (tab.times[-1], 1)):
        tt = end + sign * np.array([0.0, 0.5, 3.0])
        d = tab.derivatives(tt, 3)
        np.testing.assert_allclose(d[0], cs(end) + cs(end, 1) * (tt - end), rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(d[1], cs(end, 1), rtol=1e-12)
        assert np.all(d[2, 1:] == 0) and np.all(d[3, 1:] == 0)
        assert abs(cs(end, 2)) < 1e-12 * np.max(np.abs(want[2]))   # natural: C2 at the end


@pytest.mark.parametrize("version,kind", [(2, "me"), (2, "cs"), (3, "cs")])
def test_fmu_plays_the_harness_table(version, kind):
    """s, v, a to 1e-12 of each peak over the record and beyond both ends (times between
    the knots and on them); Co-Simulation also the output derivatives v, a, s''' (the
    runtime's hidden-input derivatives through the Jacobian) to 1e-12."""
    tab = _record()
    path = table_fmu(FMU2 if version == 2 else FMU3, tab)
    times = np.r_[np.linspace(0.0, tab.times[-1] + 1.0, 1501)[1:], tab.times[::7]]
    times = np.sort(times)
    got, der = _values(path, times, kind)
    want = tab.derivatives(times, 3)
    assert np.all(_rel(got, want[:3]) <= 1e-12), _rel(got, want[:3])
    if der is not None:
        assert np.all(_rel(der, want[1:]) <= 1e-12), _rel(der, want[1:])


def test_shipped_fmu_plays_the_library_record():
    """The FMU's resources/table.csv is the library's file, and what it plays is
    excitation.Table.from_csv of that file (FMI 2 and 3 alike)."""
    for path in (FMU2, FMU3):
        with zipfile.ZipFile(path) as z:
            assert z.read("resources/table.csv") == DEFAULT_CSV.read_bytes()
    tab = ex.Table.from_csv(DEFAULT_CSV)
    assert tab.times.size == 401 and tab.times[-1] == 4.0
    t = np.linspace(0.0, 4.5, 901)
    for path in (FMU2, FMU3):
        got, _ = _values(path, t[1:], "cs")
        assert np.all(_rel(got, tab.derivatives(t[1:], 2)) <= 1e-12)


def test_csv_round_trip_is_exact(tmp_path):
    tab = _record()
    p = tmp_path / "t.csv"
    p.write_text(tab.csv_text())
    back = ex.Table.from_csv(p)
    assert np.array_equal(back.times, tab.times) and np.array_equal(back.values, tab.values)


def test_base_source_and_the_assembly_use_a_copy_with_the_record():
    tab = _record()
    sig = ex.Faded(ex.Shifted(tab, 0.5), 1.0, t_off=5.0, fade_out=1.0)
    kind, values = base_source(sig)
    assert kind == "table" and values == {"fade_in": 1.0, "t_off": 5.0, "fade_out": 1.0,
                                          "delay": 0.5}
    assert base_table(sig) is tab
    assert source_key(sig) == ("table", tab.digest) != source_key(ex.Faded(_record(seed=5), 1.0))
    a, b = table_fmu(FMU2, tab), table_fmu(FMU2, tab)
    assert a == b and a != FMU2
    with zipfile.ZipFile(a) as z:
        assert z.read("resources/table.csv").decode() == tab.csv_text()


def test_table_copies_are_pruned_to_the_most_recently_used(tmp_path, monkeypatch):
    """A study over many records keeps TABLE_COPIES copies, not one per record: the least
    recently used go when a new one is made, and a reused one counts as used."""
    import os
    import tempfile
    from mountfmi.cosim import assembly
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    monkeypatch.setattr(assembly, "TABLE_COPIES", 4)
    tabs = [_record(n=20, seed=k) for k in range(7)]
    paths = []
    for k, tab in enumerate(tabs[:4]):
        paths.append(table_fmu(FMU2, tab))
        os.utime(paths[-1], (1000.0 + k, 1000.0 + k))   # made in this order
    root = paths[0].parent.parent
    assert len(list(root.iterdir())) == 4
    assert table_fmu(FMU2, tabs[0]) == paths[0]          # reused: now the newest
    for tab in tabs[4:]:
        table_fmu(FMU2, tab)
    left = {d.name for d in root.iterdir()}
    assert len(left) == 4
    assert paths[0].parent.name in left                  # kept: used most recently of the old
    assert not any(p.parent.name in left for p in paths[1:])
    with zipfile.ZipFile(table_fmu(FMU2, tabs[6])) as z:  # the newest is whole
        assert z.read("resources/table.csv").decode() == tabs[6].csv_text()


@pytest.mark.parametrize("bad", [
    ([0, 1, 2], [0, 0, 0], "at least 4"),
    ([0, 1, 1, 2], [0, 0, 0, 0], "increase strictly"),
    ([0, 1, 2, 3], [0, np.nan, 0, 0], "finite"),
])
def test_harness_table_refuses_bad_data(bad):
    t, y, msg = bad
    with pytest.raises(ValueError, match=msg):
        ex.Table(t, y)


CASES = {
    "missing": (None, r"cannot open the table file .*table\.csv"),
    "unparsable": ("t,s\n0,0\n0.1,1\n0.2,x2\n0.3,0\n0.4,1\n", r"table\.csv line 4 is not two numbers.*0\.2,x2"),
    # the first line is a header when it is not two numbers: the second one is the error
    "three columns": ("0,0,1\n0.1,1,1\n0.2,2,1\n0.3,0,1\n", r"line 2 is not two numbers"),
    "decreasing": ("0,0\n0.1,1\n0.1,2\n0.3,0\n", r"line 3: time 0\.10* is not after the previous"),
    "too few": ("time,s\n0,0\n1,1\n2,0\n", r"has 3 data rows; the table needs at least 4"),
    "empty": ("", r"has 0 data rows"),
    "overflow": ("0,0\n1,1e999\n2,0\n3,1\n", r"line 2 has a value that is not finite"),
    "nan": ("0,0\n1,1\n2,nan\n3,1\n", r"line 3 is not two numbers"),
}


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("case", sorted(CASES))
def test_broken_table_is_a_clear_instantiation_error(case, version, tmp_path):
    """Each broken file: instantiation fails (fmi2Instantiate / fmi3Instantiate* return
    NULL) with an error message naming the file and the line; the process lives on."""
    text, msg = CASES[case]
    fmu = tmp_path / "BaseTable.fmu"
    with zipfile.ZipFile(FMU2 if version == 2 else FMU3) as src, \
            zipfile.ZipFile(fmu, "w") as dst:
        for info in src.infolist():
            if info.filename == "resources/table.csv":
                if text is None:
                    continue
                dst.writestr(info, text)
            else:
                dst.writestr(info, src.read(info))
    for kind in ("me", "cs"):
        lf = F.open_fmu(fmu, kind)
        with pytest.raises(F.FMUError, match=msg):
            F.instantiate(lf, kind, "broken")


@pytest.mark.parametrize("version", [2, 3])
def test_resource_folder_with_spaces_and_percent_signs(version, tmp_path):
    """fmpy passes file:///.../dir%20with%20%25%23/resources (FMI 2, percent-encoded) or
    the plain path (FMI 3): the runtime finds the file either way."""
    from fmpy import extract
    from fmpy.fmi2 import FMU2Model
    from fmpy.fmi3 import FMU3Model
    from fmpy import read_model_description
    src = FMU2 if version == 2 else FMU3
    unzip = tmp_path / "dir with %# and ü"
    extract(str(src), str(unzip))
    md = read_model_description(str(src))
    cls = FMU2Model if version == 2 else FMU3Model
    fmu = cls(guid=md.guid if version == 2 else md.instantiationToken, unzipDirectory=str(unzip),
              modelIdentifier=md.modelExchange.modelIdentifier, instanceName="x")
    fmu.instantiate()
    fmu.freeInstance()
    shutil.rmtree(unzip)


def test_stitched_quarter_car_plays_the_record_like_an_external_input():
    """The stitched quarter car (table source FMU -> series mount -> Body) and the mount
    driven directly by the harness's Table (stitched-external) converge to the same body
    motion as the step shrinks: the two differ only by their couplings' errors (the
    source's output derivatives vs the signal's own), which halve at least with h."""
    from mountfmi.cosim import Master, quarter_car
    sig = ex.Faded(_record(), 0.5, t_off=4.5, fade_out=0.5)
    gaps = []
    for h in (2e-3, 1e-3):
        runs = {}
        for kind in ("stitched", "stitched-external"):
            a = quarter_car("series", kind, fmu_dir=ROOT / "fmus", base=sig)
            if kind == "stitched":
                assert Path(a.component("base").fmu).name == "BaseTable.fmu"
                assert Path(a.component("base").fmu) != FMU2   # the copy with the record
            with Master(a, step=h, extrapolation=1) as m:
                runs[kind] = m.run(6.0, ["body.s"])["body.s"]
        peak = np.max(np.abs(runs["stitched-external"]))
        assert peak > 1e-3
        gaps.append(np.max(np.abs(runs["stitched"] - runs["stitched-external"])) / peak)
    assert gaps[1] < 0.5 * gaps[0] and gaps[1] < 3e-5, gaps


def test_experiment_engine_rebuilds_only_for_another_record():
    """The stitched experiment engine reuses its master between runs of one source FMU
    (parameters reset); for a table the FMU file depends on the record, so another
    record means another master, the same record does not."""
    from mountfmi.experiment.engines import _MasterEngine
    eng = _MasterEngine("series", "stitched", {}, ROOT / "fmus", 1e-8, {})
    try:
        for seed, built in ((4, 1), (5, 2), (5, 2)):
            sig = ex.Faded(_record(seed=seed), 0.5)
            run = eng.start(sig, 2e-3)
            run.advance(200)
            t, u = np.concatenate(run._t), np.concatenate(run._u)
            assert eng.masters_built == built
            assert np.max(np.abs(u - sig.s(t))) <= 1e-15 * np.max(np.abs(sig.s(t)))
    finally:
        eng.close()


@pytest.mark.parametrize("version", [2, 3])
def test_formats_a_spreadsheet_writes(version, tmp_path):
    """A byte order mark, CRLF line ends, semicolons, tabs, blanks, comments and no
    header: every row is data, the same for the FMU and Table.from_csv."""
    rows = [(0.0, 0.0), (0.1, 1e-3), (0.25, -2e-3), (0.4, 5e-4), (0.5, 0.0)]
    seps = [",", ";", "\t", " , ", ";"]
    text = "\ufeff" + "".join(f"{t!r}{sep}{s!r}\r\n" + ("# note\r\n\r\n" if i == 2 else "")
                              for i, ((t, s), sep) in enumerate(zip(rows, seps)))
    csv = tmp_path / "t.csv"
    csv.write_text(text, encoding="utf-8", newline="")
    tab = ex.Table.from_csv(csv)
    assert tab.times.tolist() == [r[0] for r in rows]
    fmu = tmp_path / "BaseTable.fmu"
    with zipfile.ZipFile(FMU2 if version == 2 else FMU3) as src, zipfile.ZipFile(fmu, "w") as dst:
        for info in src.infolist():
            dst.writestr(info, csv.read_bytes() if info.filename == "resources/table.csv"
                         else src.read(info))
    t = np.linspace(0.0, 0.7, 71)[1:]
    got, _ = _values(fmu, t, "cs")
    assert np.array_equal(got, tab.derivatives(t, 2))
