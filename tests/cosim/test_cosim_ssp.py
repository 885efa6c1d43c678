"""SSP files: XSD-valid writing, round trip, and agreement with fmpy.ssp."""
import hashlib
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from lxml import etree

import mountfmi
from mountfmi import data, mounts
from mountfmi.cosim import AssemblyError, quarter_car, simulate
from mountfmi.cosim.ssp import (DERIVATIVE_ANNOTATION, NS, SSPError, parameter_set, read_ssp,
                                validate_ssd, write_ssp)
from mountfmi.estimate import sine_fit
from mountfmi.excitation import Sine

FMUS = data.fmu_dir()
ASSEMBLIES = ("monolithic", "stitched-external", "stitched")


def _ssd(path):
    with zipfile.ZipFile(path) as z:
        return etree.fromstring(z.read("SystemStructure.ssd"))


def _edited(src, dst, edit):
    """`dst`: the SSP file `src` with SystemStructure.ssd replaced by edit(its bytes)."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w") as zout:
        for item in zin.infolist():
            body = zin.read(item)
            zout.writestr(item, edit(body) if item.filename == "SystemStructure.ssd" else body)
    return dst


def _same_assembly(a, b):
    """b is a: the same components (FMU bytes, parameters), connections, external inputs
    with their signals, aliases, and so every input driven by the same thing."""
    def key(x):
        return [(c.name, hashlib.sha256(Path(c.fmu).read_bytes()).hexdigest(),
                 dict(c.parameters)) for c in x.components]
    assert key(a) == key(b)
    assert a.connections == b.connections
    assert [(e.dst, e.signal) for e in a.external_inputs] == \
        [(e.dst, e.signal) for e in b.external_inputs]
    assert a.aliases == b.aliases
    assert a.drivers() == b.drivers()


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
    bad = _edited(write_ssp(a, tmp_path / "good.ssp"), tmp_path / "bad.ssp",
                  lambda ssd: ssd.replace(b'version="1.0"', b'version="2.0"', 1))
    with pytest.raises(AssemblyError, match="not valid against SystemStructureDescription.xsd"):
        read_ssp(bad)


@pytest.mark.parametrize("assembly", ASSEMBLIES)
@pytest.mark.parametrize("mount", ["parallel", "typeII"])
def test_every_driven_input_is_connected_and_reads_back(tmp_path, mount, assembly):
    """Every input the assembly drives -- the velocity inputs the master derives from the
    signal (v_base, v_a) too -- has a connection in the SSD, the file validates against
    the SSP schema, carries the experiment and the generation tool, and read_ssp gives
    the same assembly back."""
    a = quarter_car(mount, assembly, params={"M": 260.0, "C": 900.0}, fmu_dir=FMUS,
                    base=Sine(0.02, 2.5, 0.3))
    path = write_ssp(a, tmp_path / "qc.ssp")
    validate_ssd(path)
    root = _ssd(path)
    ends = {f"{c.get('endElement')}.{c.get('endConnector')}"
            for c in root.iterfind("ssd:System/ssd:Connections/ssd:Connection", NS)}
    assert ends == set(a.drivers())
    assert not a.unconnected_inputs()
    assert root.get("generationTool") == f"MountFMI {mountfmi.__version__}"
    de = root.find("ssd:DefaultExperiment", NS)
    latest = max(float(a.fmu(c.name).md.defaultExperiment.stopTime) for c in a.components)
    assert float(de.get("startTime")) == 0.0 and float(de.get("stopTime")) == latest
    _same_assembly(a, read_ssp(path))


def test_the_experiment_is_always_written_and_checked(tmp_path):
    a = quarter_car("series", "stitched", fmu_dir=FMUS)
    de = _ssd(write_ssp(a, tmp_path / "a.ssp", stop_time=2.0)).find("ssd:DefaultExperiment", NS)
    assert (de.get("startTime"), de.get("stopTime")) == ("0.0", "2.0")
    de = _ssd(write_ssp(a, tmp_path / "b.ssp", start_time=1.0, stop_time=3.5)).find(
        "ssd:DefaultExperiment", NS)
    assert (de.get("startTime"), de.get("stopTime")) == ("1.0", "3.5")
    with pytest.raises(ValueError, match="start_time < stop_time"):
        write_ssp(a, tmp_path / "c.ssp", start_time=2.0, stop_time=1.0)
    with pytest.raises(ValueError, match="start_time < stop_time"):
        write_ssp(a, tmp_path / "d.ssp", stop_time=float("nan"))


def test_a_derivative_connector_must_drive_a_declared_derivative(tmp_path):
    """A connector annotated as a derivative that drives anything else is refused (it
    would be left undriven by the master)."""
    a = quarter_car("parallel", "monolithic", fmu_dir=FMUS)
    def swap(ssd):      # the signal's connector to v_base, its derivative's to s_base
        v = b'startConnector="car_v_base" endElement="car" endConnector="v_base"'
        s = b'startConnector="car_s_base" endElement="car" endConnector="s_base"'
        return ssd.replace(v, b"@V@").replace(s, v.replace(b"car_v_base", b"car_s_base")) \
            .replace(b"@V@", s.replace(b"car_s_base", b"car_v_base"))

    bad = _edited(write_ssp(a, tmp_path / "good.ssp"), tmp_path / "bad.ssp", swap)
    with pytest.raises(SSPError, match="annotated as a derivative"):
        read_ssp(bad)


# ------------------------------------------------- a generic SSP tool: fmpy's runner

GENERIC_FREQ, GENERIC_AMP = 2.0, 0.01   # Hz (above resonance: the damper's v_base matters)
GENERIC_STOP = 8.0     # s; the parallel car's transient decays as e^-2t: 6e-6 at 6 s
GENERIC_TOL = 1e-3


def _system_inputs(path, signal):
    """What a generic user feeds each system input connector: the signal, or, for the
    connectors the SSD annotates as its derivative of order n, that derivative."""
    inputs = {}
    for c in _ssd(path).iterfind("ssd:System/ssd:Connectors/ssd:Connector", NS):
        der = c.find(f"ssd:Annotations/ssc:Annotation[@type='{DERIVATIVE_ANNOTATION}']/*", NS)
        n = 0 if der is None else int(der.get("order"))
        inputs[c.get("name")] = lambda t, n=n: float(signal.derivatives(np.array([t]), n)[n][0])
    return inputs


def _generic_T(path, signal, body_s, step):
    """|T| from fmpy.ssp.simulation.simulate_ssp: the body's steady-state amplitude over
    the last two seconds over the base amplitude."""
    res = simulate_ssp(str(path), stop_time=GENERIC_STOP, step_size=step,
                       parameter_set=parameter_set(path), input=_system_inputs(path, signal))
    last = res["time"] >= GENERIC_STOP - 2.0
    return sine_fit(res["time"][last], res[body_s][last], GENERIC_FREQ).amplitude / GENERIC_AMP


def _without_velocity_connection(path, out):
    """The SSP file as write_ssp wrote it before: v_base / v_a not connected."""
    def cut(ssd):
        root = etree.fromstring(ssd)
        cons = root.find("ssd:System/ssd:Connections", NS)
        for c in cons.findall("ssd:Connection", NS):
            if c.get("endConnector") in ("v_base", "v_a"):
                cons.remove(c)
        return etree.tostring(root)

    return _edited(path, out, cut)


@pytest.mark.parametrize("assembly, body_s", [("monolithic", "car.s_body"),
                                              ("stitched-external", "body.s")])
def test_a_generic_ssp_run_of_the_parallel_mount_matches_the_closed_form(tmp_path, assembly,
                                                                         body_s):
    """fmpy's SSP runner, which drives exactly what the SSD connects (inputs it does not
    connect stay 0), reproduces the closed-form |T| of the parallel mount, whose force
    depends directly on the base velocity, within 1e-3.

    Monolithic: one FMU, at h = 1 ms (measured -6.8e-6; held inputs lose (w h)^2/24).
    Stitched-external: fmpy's Jacobi couples mount and body at first order (measured
    relative error 13.3 h/s: 2.7e-2 at 2 ms, 1.3e-2 at 1 ms, 6.6e-3 at 0.5 ms), so the
    Richardson extrapolation 2 T(1 ms) - T(2 ms) is compared (measured -1.7e-4).
    Without the velocity connection -- what write_ssp wrote before -- |T| is 0.16
    (monolithic) and 0.14 (stitched-external) off."""
    signal = Sine(GENERIC_AMP, GENERIC_FREQ)
    a = quarter_car("parallel", assembly, fmu_dir=FMUS, base=signal)
    m = mounts.get("parallel", FMUS)
    exact = abs(m.transmissibility(GENERIC_FREQ, **m.defaults))
    path = write_ssp(a, tmp_path / "p.ssp", stop_time=GENERIC_STOP)
    if assembly == "monolithic":
        T = _generic_T(path, signal, body_s, 1e-3)
    else:
        T = 2 * _generic_T(path, signal, body_s, 1e-3) - _generic_T(path, signal, body_s, 2e-3)
    assert abs(T / exact - 1) < GENERIC_TOL, (T, exact)
    cut = _without_velocity_connection(path, tmp_path / "cut.ssp")
    T_cut = _generic_T(cut, signal, body_s, 2e-3)
    assert abs(T_cut / exact - 1) > 100 * GENERIC_TOL, (T_cut, exact)


def test_write_ssp_gives_the_same_bytes_for_the_same_assembly(tmp_path):
    """A release ships SSP files: the same assembly must give the same file (no clock in
    the entries, a fixed order)."""
    import time
    from mountfmi.cosim import quarter_car
    a = write_ssp(quarter_car("series", "stitched"), tmp_path / "a.ssp")
    time.sleep(2.1)                        # the zip's clock has a 2 s resolution
    b = write_ssp(quarter_car("series", "stitched"), tmp_path / "b.ssp")
    assert a.read_bytes() == b.read_bytes()
