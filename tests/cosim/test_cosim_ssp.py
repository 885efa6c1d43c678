"""SSP files: XSD-valid writing, round trip, and agreement with fmpy.ssp."""
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp

from mountfmi.cosim import AssemblyError, quarter_car, simulate
from mountfmi.cosim.ssp import parameter_set, read_ssp, validate_ssd, write_ssp
from mountfmi.excitation import Sine

FMUS = Path(__file__).resolve().parents[2] / "fmus"


def _same_structure(a, b):
    assert [(c.name, Path(c.fmu).name, dict(c.parameters)) for c in a.components] == \
        [(c.name, Path(c.fmu).name, dict(c.parameters)) for c in b.components]
    assert a.connections == b.connections
    assert [e.dst for e in a.external_inputs] == [e.dst for e in b.external_inputs]
    assert a.aliases == b.aliases


@pytest.mark.parametrize("parameters", ["ssv", "inline"])
def test_round_trip_stitched(tmp_path, parameters):
    a = quarter_car("typeII", "stitched", params={"M": 300.0, "C": 800.0, "Kd": 4000.0},
                    fmu_dir=FMUS, base=Sine(0.02, 2.5, 0.3))
    path = write_ssp(a, tmp_path / "qc.ssp", parameters=parameters, stop_time=2.0)
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
    assert {"SystemStructure.ssd", "resources/BaseExcitation.fmu",
            "resources/ExtendedSeriesTypeII.fmu", "resources/Body.fmu"} <= names
    assert ("resources/parameters.ssv" in names) == (parameters == "ssv")
    validate_ssd(path)
    b = read_ssp(path)
    _same_structure(a, b)
    ps = {p.name: float(p.value) for p in parameter_set(path).parameters}
    assert ps["body.M"] == 300.0 and ps["mount.Kd"] == 4000.0 and ps["base.phase"] == 0.3
    # the file runs to the bit the same as the assembly it came from
    r1 = simulate(a, 0.5, ["body.s", "mount.f_b"], step=1e-3, extrapolation=1)
    r2 = simulate(b, 0.5, ["body.s", "mount.f_b"], step=1e-3, extrapolation=1)
    assert np.array_equal(r1["body.s"], r2["body.s"])
    assert np.array_equal(r1["mount.f_b"], r2["mount.f_b"])


def test_round_trip_external_signal_and_aliases(tmp_path):
    sig = Sine(0.005, 4.0, 1.0)
    for kind in ("stitched-external", "monolithic"):
        a = quarter_car("series", kind, fmu_dir=FMUS, base=sig)
        path = write_ssp(a, tmp_path / f"{kind}.ssp")
        validate_ssd(path)
        b = read_ssp(path)
        _same_structure(a, b)
        assert b.external_inputs[0].signal == sig  # rebuilt from the annotation
        other = Sine(0.001, 1.0)
        c = read_ssp(path, signals={b.external_inputs[0].dst: other})
        assert c.external_inputs[0].signal == other


def test_fmpy_ssp_agrees_with_jacobi_master(tmp_path):
    a = quarter_car("series", "stitched", params={"M": 300.0, "C": 800.0}, fmu_dir=FMUS,
                    base=Sine(0.01, 2.0, 0.3))
    path = write_ssp(a, tmp_path / "qc.ssp")
    h, stop = 1e-3, 2.0
    ref = simulate_ssp(str(path), stop_time=stop, step_size=h, parameter_set=parameter_set(path))
    # fmpy.ssp: fixed-step Jacobi, held inputs, connection inputs starting from 0 (their
    # start values), outputs read right after doStep, FMU tolerance left to the FMU
    names = ["body.s", "body.v", "mount.f_b", "base.s", "base.v"]
    r = simulate(read_ssp(path), stop, names, algorithm="jacobi", extrapolation=0, step=h,
                 fmu_tolerance=None, initial_inputs="start", consistent_outputs=False)
    # fmpy labels row i with the step's start time i*h but holds the values after it
    n = min(len(ref), len(r.t) - 1)
    assert n >= 1999
    assert np.allclose(ref["time"][:n], r.t[:n], rtol=0, atol=1e-12)
    for name in names:
        scale = np.max(np.abs(r[name]))
        assert np.max(np.abs(ref[name][:n] - r[name][1:n + 1])) < 1e-10 * scale, name


def test_fmpy_ssp_runs_a_chirp_road_from_its_source_fmu(tmp_path):
    """The road as an FMU too: fmpy's SSP runner drives the stitched car with the log
    chirp of BaseLogChirp.fmu, whose s is the harness's own chirp."""
    from mountfmi.excitation import Faded, LogChirp
    sig = Faded(LogChirp(0.5, 5.0, 2.0, 0.01), 0.3)
    a = quarter_car("series", "stitched", fmu_dir=FMUS, base=sig)
    path = write_ssp(a, tmp_path / "qc.ssp")
    with zipfile.ZipFile(path) as z:
        assert "resources/BaseLogChirp.fmu" in z.namelist()
    h, stop = 1e-3, 2.0
    ref = simulate_ssp(str(path), stop_time=stop, step_size=h, parameter_set=parameter_set(path))
    t = ref["time"] + h        # fmpy holds the values after each step at its start time
    np.testing.assert_allclose(ref["base.s"], sig.s(t), rtol=0, atol=1e-12 * 0.01)
    assert np.max(np.abs(ref["body.s"])) > 1e-3     # the body moves with the road


def test_invalid_ssd_is_rejected(tmp_path):
    a = quarter_car("parallel", "stitched", fmu_dir=FMUS)
    good = write_ssp(a, tmp_path / "good.ssp")
    bad = tmp_path / "bad.ssp"
    with zipfile.ZipFile(good) as zin, zipfile.ZipFile(bad, "w") as zout:
        for item in zin.infolist():
            data = zin.read(item)
            if item.filename == "SystemStructure.ssd":
                data = data.replace(b'version="1.0"', b'version="2.0"', 1)
            zout.writestr(item, data)
    with pytest.raises(AssemblyError, match="not valid against SystemStructureDescription.xsd"):
        read_ssp(bad)
