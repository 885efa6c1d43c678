"""FMI 3.0 variants: same model code and runtime as FMI 2, valid, and FMI 2 and FMI 3
give the same results (CS, ME, linearisation) -- to round-off, in practice bit for bit."""
import ctypes
import json
import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

import fmpy
from fmpy import fmi3
from fmpy.validation import validate_fmu

from mountfmi import fmu as F
from mountfmi.tools import regression
from mountfmi.export import package

from interop_helpers import MODELS

REPO = Path(__file__).resolve().parents[2]


def _simulate(path, fmi_type, stop=2.0):
    md = fmpy.read_model_description(str(path))
    t = np.round(np.arange(0.0, stop + 5e-4, 1e-3), 12)
    sig = regression.inputs_for(md, t)
    outs = [v.name for v in md.modelVariables if v.causality == "output"]
    res = fmpy.simulate_fmu(str(path), stop_time=stop, output_interval=1e-3, input=sig,
                            output=outs, fmi_type=fmi_type, relative_tolerance=1e-10)
    return res, outs


def _rel(a, b):
    return float(np.abs(a - b).max() / max(np.abs(a).max(), 1e-300))


@pytest.mark.parametrize("model", MODELS)
def test_both_versions_validate(interop_fmus, model):
    assert validate_fmu(str(interop_fmus / f"{model}.fmu")) == []
    assert validate_fmu(str(interop_fmus / "fmi3" / f"{model}.fmu")) == []


def test_fmi3_archive_layout_and_shared_model_code(interop_fmus):
    with zipfile.ZipFile(interop_fmus / "fmi3" / "QuarterCarSeries.fmu") as z3, \
            zipfile.ZipFile(interop_fmus / "QuarterCarSeries.fmu") as z2:
        n3, n2 = set(z3.namelist()), set(z2.namelist())
        assert "binaries/x86_64-linux/QuarterCarSeries.so" in n3
        assert "sources/buildDescription.xml" in n3 and "sources/fmi3.c" in n3
        assert not any(n.startswith("sources/fmi2") for n in n3)   # no FMI 2 glue or headers
        assert "binaries/linux64/QuarterCarSeries.so" in n2 and "sources/fmi3.c" in n2
        # the runtime is the same files, byte for byte (CMakeLists.txt names the version)
        for n in n3 & n2:
            if n.startswith("sources/") and n not in ("sources/model.c", "sources/CMakeLists.txt"):
                assert z3.read(n) == z2.read(n), n
        c3 = z3.read("sources/model.c").decode().splitlines()
        c2 = z2.read("sources/model.c").decode().splitlines()
        md3 = fmpy.read_model_description(interop_fmus / "fmi3" / "QuarterCarSeries.fmu")
        md2 = fmpy.read_model_description(interop_fmus / "QuarterCarSeries.fmu")
    # model.c: identical equations; only the token, the `time` row and nvars differ
    only3 = [ln for ln in c3 if ln not in c2]
    only2 = [ln for ln in c2 if ln not in c3]
    assert len(c3) == len(c2) + 1 and len(only3) == 3 and len(only2) == 2, (only3, only2)
    assert any('"time", MF_TIME' in ln for ln in only3)
    assert any(md3.guid in ln for ln in only3) and any(md2.guid in ln for ln in only2)
    # same value references for every FMI 2 variable; time is the extra one
    vr2 = {v.name: v.valueReference for v in md2.modelVariables}
    vr3 = {v.name: v.valueReference for v in md3.modelVariables}
    assert vr3.pop("time") == len(vr2) and vr3 == vr2


@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
def test_fmi2_and_fmi3_simulations_agree(interop_fmus, fmi_type):
    r2, outs = _simulate(interop_fmus / "QuarterCarSeries.fmu", fmi_type)
    r3, _ = _simulate(interop_fmus / "fmi3" / "QuarterCarSeries.fmu", fmi_type)
    assert np.array_equal(r2["time"], r3["time"])
    for n in outs:
        assert _rel(r2[n], r3[n]) <= 1e-12, n   # measured: 0 (bit-identical)


@pytest.mark.parametrize("model", ["QuarterCarSeries", "SeriesMount", "Body"])
def test_fmi2_and_fmi3_linearisations_agree(interop_fmus, model):
    a = F.linearize(interop_fmus / f"{model}.fmu")
    b = F.linearize(interop_fmus / "fmi3" / f"{model}.fmu", )
    assert (a.states, a.inputs, a.outputs) == (b.states, b.inputs, b.outputs)
    assert a.input_derivatives == b.input_derivatives
    for x, y in ((a.A, b.A), (a.B, b.B), (a.C, b.C), (a.D, b.D)):
        assert np.allclose(x, y, rtol=1e-12, atol=1e-12 * max(1.0, np.abs(x).max(initial=0)))
    # and the FMI 3 linearisation is the closed-form quarter car
    if model == "QuarterCarSeries":
        f = np.array([0.3, 1.27, 5.0])
        T = b.frequency_response(f, "s_base", "s_body")
        s = 2j * np.pi * f
        M, K, C = 250.0, 16000.0, 1000.0
        assert np.allclose(T, C * K / (M * C * s**2 + M * K * s + C * K), rtol=1e-10)


def test_fmi3_binary_exports_exactly_the_fmi3_api(interop_fmus, tmp_path):
    with zipfile.ZipFile(interop_fmus / "fmi3" / "Body.fmu") as z:
        so = tmp_path / "Body.so"
        so.write_bytes(z.read("binaries/x86_64-linux/Body.so"))
    out = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True,
                         check=True).stdout
    names = {line.split()[-1] for line in out.splitlines() if line.strip()}
    fmi3_names = {n for n in names if n.startswith("fmi3")}
    assert names - fmi3_names == {"mf_stats"}
    assert len(fmi3_names) == 75   # every function of fmi3Functions.h


def _loop(inst, vr_in, vr_out, n=200, h=0.01, k0=0):
    rows = []
    for k in range(k0, k0 + n):
        t = k * h
        inst.setReal(vr_in, [0.01 * np.sin(7 * t), 0.07 * np.cos(7 * t)])
        inst.doStep(t, h)
        rows.append(inst.getReal(vr_out))
    return np.array(rows)


def test_instantiate_adapter_behaves_like_fmi2(interop_fmus):
    f2 = F.open_fmu(interop_fmus / "QuarterCarSeries.fmu")
    f3 = F.open_fmu(interop_fmus / "fmi3" / "QuarterCarSeries.fmu")
    assert f3.fmi_major == 3 and f3.input_derivatives == {"s_base": "v_base"}
    vr_in = [f2.vr["s_base"], f2.vr["v_base"]]
    vr_out = [f2.vr[n] for n in ("s_body", "v_body", "a_body", "f_mount")]
    runs = []
    for f in (f2, f3):
        inst = F.instantiate(f, "cs", "car")
        inst.setupExperiment(tolerance=1e-10, startTime=0.0)
        inst.enterInitializationMode()
        F.set_parameters(inst, f, {"K": 17000.0})
        inst.exitInitializationMode()
        first = _loop(inst, vr_in, vr_out, n=100)
        state = inst.getFMUstate()
        second = _loop(inst, vr_in, vr_out, n=100, k0=100)
        inst.setFMUstate(state)   # back to t = 1 s
        again = _loop(inst, vr_in, vr_out, n=100, k0=100)
        inst.freeFMUstate(state)
        dd = inst.getRealOutputDerivatives([f.vr["s_body"]], [1])
        jac = inst.getDirectionalDerivative([f.vr["a_body"]], [f.vr["s_base"]], [1.0])
        runs.append((first, second, again, dd, jac))
        if f is f3:
            with pytest.raises(F.FMUError, match="not available in FMI 3"):
                inst.setRealInputDerivatives(vr_in, [1, 1], [0.0, 0.0])
            assert inst.getReal([f3.vr["time"]]) == [pytest.approx(2.0, abs=1e-12)]
            assert inst.last_do_step == (False, False, False, pytest.approx(2.0))
        inst.reset()
        inst.freeInstance()
    (a1, a2, a3, add, ajac), (b1, b2, b3, bdd, bjac) = runs
    assert np.array_equal(a1, b1) and np.array_equal(a2, b2) and np.array_equal(b2, b3)
    assert add == bdd and ajac == bjac


def test_fmi2_named_c_entries_of_the_adapter(interop_fmus):
    """Code that calls the C functions by their fmi2 names (the co-simulation master
    does) gets shims with the fmi2 argument lists."""
    f3 = F.open_fmu(interop_fmus / "fmi3" / "SeriesMount.fmu")
    inst = F.instantiate(f3, "cs", "mount")
    inst.setupExperiment(startTime=0.0)
    inst.enterInitializationMode()
    inst.exitInitializationMode()
    fn, c = inst._functions, inst.component
    vr = (ctypes.c_uint * 2)(f3.vr["s_b"], f3.vr["f_b"])
    val = (ctypes.c_double * 2)(0.01, 0.0)
    assert fn["fmi2SetReal"](c, vr, 1, val) == 0
    assert fn["fmi2DoStep"](c, 0.0, 0.001, 1) == 0
    out = (ctypes.c_double * 1)()
    assert fn["fmi2GetReal"](c, (ctypes.c_uint * 1)(f3.vr["f_b"]), 1, out) == 0
    assert out[0] < 0   # the spring pulls the body back down
    order = (ctypes.c_int * 1)(1)
    assert fn["fmi2GetRealOutputDerivatives"](c, (ctypes.c_uint * 1)(f3.vr["f_b"]), 1, order, out) == 0
    assert fn["fmi2SetRealInputDerivatives"](c, vr, 1, order, val) == 3
    assert "not available in FMI 3" in inst.mountfmi_logger.last()
    state = fmi3.fmi3FMUState()
    assert fn["fmi2GetFMUstate"](c, ctypes.byref(state)) == 0
    assert fn["fmi2SetFMUstate"](c, state) == 0
    assert fn["fmi2FreeFMUstate"](c, ctypes.byref(state)) == 0
    assert fn["fmi2Reset"](c) == 0
    inst.freeInstance()


class _Raw:
    """fmpy FMU3Slave/FMU3Model with a message list; FMI calls raise on error."""

    def __init__(self, path, kind="cs", **kw):
        self.md = fmpy.read_model_description(str(path))
        self.dir = fmpy.extract(str(path))
        self.messages = []
        cls = fmi3.FMU3Slave if kind == "cs" else fmi3.FMU3Model
        ident = (self.md.coSimulation if kind == "cs" else self.md.modelExchange).modelIdentifier
        self.fmu = cls(guid=kw.pop("guid", self.md.guid), unzipDirectory=self.dir,
                       modelIdentifier=ident, instanceName="raw")
        log = lambda env, status, cat, msg: self.messages.append(msg.decode())  # noqa: E731
        self.fmu.instantiate(logMessage=log, **kw)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}

    def close(self):
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def test_fmi3_glue_state_machine_and_checks(interop_fmus):
    path = interop_fmus / "fmi3" / "SeriesMount.fmu"
    with pytest.raises(Exception):
        _Raw(path, eventModeUsed=True)        # hasEventMode = false: the FMU must refuse
    with pytest.raises(Exception):
        _Raw(path, guid="{wrong}")
    r = _Raw(path)
    f, vr = r.fmu, r.vr
    try:
        with pytest.raises(fmpy.fmi1.FMICallException):
            f.doStep(0.0, 0.01)               # not in Step Mode yet
        assert "illegal call sequence" in r.messages[-1]
        f.reset()
        f.enterInitializationMode(startTime=0.0)
        f.setFloat64([vr["C"]], [1200.0])
        with pytest.raises(fmpy.fmi1.FMICallException):
            f.getFloat32([vr["C"]])
        assert "is a Float64 variable, not Float32" in r.messages[-1]
        f.reset()
        f.enterInitializationMode(startTime=0.0)
        with pytest.raises(fmpy.fmi1.FMICallException):
            f.setFloat64([vr["time"]], [1.0])
        f.reset()
        f.enterInitializationMode(startTime=0.5)
        f.exitInitializationMode()
        assert f.getFloat64([vr["time"]]) == [0.5]
        # nValues must equal nValueReferences (scalars only)
        values = (fmi3.fmi3Float64 * 2)()
        st = f._functions["fmi3GetFloat64"](f.component, (fmi3.fmi3ValueReference * 1)(vr["f_b"]),
                                             1, values, 2)
        assert st == fmi3.fmi3Error and "nValues = 2" in r.messages[-1]
        f.reset()
        f.enterInitializationMode(startTime=0.0)
        f.exitInitializationMode()
        f.setFloat64([vr["s_b"], vr["v_b"]], [0.01, 0.1])
        f.doStep(0.0, 0.01)
        # adjoint = transpose of the directional derivatives
        unknowns, knowns = [vr["f_a"], vr["f_b"], vr["der(mount.damperC.s_rel)"]], \
            [vr["s_a"], vr["v_a"], vr["s_b"], vr["v_b"], vr["mount.damperC.s_rel"]]
        J = np.array([f.getDirectionalDerivative(unknowns, [k], [1.0]) for k in knowns]).T
        seed = [0.3, -1.2, 2.0]
        adj = f.getAdjointDerivative(unknowns, knowns, seed, nSensitivity=len(knowns))
        assert np.allclose(adj, np.array(seed) @ J, rtol=1e-14, atol=1e-12)
        # serialized FMU state round trip
        st0 = f.getFMUState()
        blob = f.serializeFMUState(st0)
        y0 = f.getFloat64([vr["f_b"]])
        f.doStep(0.01, 0.01)
        st1 = f.deserializeFMUState(blob)
        f.setFMUState(st1)
        assert f.getFloat64([vr["f_b"]]) == y0
        f.freeFMUState(st0)
        f.freeFMUState(st1)
        f.terminate()
        assert f.getFloat64([vr["f_b"]]) == y0     # getters allowed after Terminate
    finally:
        r.close()


def test_fmi3_model_exchange_functions(interop_fmus):
    r = _Raw(interop_fmus / "fmi3" / "QuarterCarSeries.fmu", kind="me")
    f, vr = r.fmu, r.vr
    try:
        assert f.getNumberOfContinuousStates() == 3 and f.getNumberOfEventIndicators() == 0
        f.enterInitializationMode(startTime=0.0)
        f.exitInitializationMode()
        assert f.updateDiscreteStates() == (False, False, False, False, False, 0.0)
        f.enterContinuousTimeMode()
        x = (fmi3.fmi3Float64 * 3)(0.0, 0.01, 0.0)
        f.setTime(0.1)
        f.setContinuousStates(x, 3)
        dx = (fmi3.fmi3Float64 * 3)()
        f.getContinuousStateDerivatives(dx, 3)
        assert dx[2] == pytest.approx(-16000.0 * 0.01 / 250.0)   # a = -K s_body / M (s_node = 0)
        assert f.completedIntegratorStep() == (False, False)
        assert f._functions["fmi3EnterStepMode"](f.component) == fmi3.fmi3Error
        assert "only available for Co-Simulation" in r.messages[-1]
    finally:
        r.close()


def test_fmi3_logger_gets_plain_text(interop_fmus):
    """The core doubles '%' for the FMI 2 printf-style logger; FMI 3 gets plain text."""
    messages = []
    unzip = fmpy.extract(str(interop_fmus / "fmi3" / "Body.fmu"))
    try:
        f = fmi3.FMU3Slave(guid="{100%-wrong}", unzipDirectory=unzip, modelIdentifier="Body",
                           instanceName="x")
        with pytest.raises(Exception, match="Failed to instantiate"):
            f.instantiate(logMessage=lambda env, st, cat, msg: messages.append(msg.decode()))
        f.freeLibrary()
    finally:
        shutil.rmtree(unzip, ignore_errors=True)
    assert messages and '"{100%-wrong}"' in messages[-1], messages


def test_manifest_lists_fmi3_separately(interop_fmus):
    m = json.loads((interop_fmus / "manifest.json").read_text())
    assert sorted(m["models"]) == sorted(MODELS) == sorted(m["fmi3_models"])
    e = m["fmi3_models"]["Body"]
    assert e["path"] == "fmi3/Body.fmu"
    assert e["guid"] == fmpy.read_model_description(interop_fmus / "fmi3" / "Body.fmu").guid
    assert e["guid"] != m["models"]["Body"]["guid"]


def test_check_fresh_covers_fmi3(interop_fmus, tmp_path, monkeypatch):
    fmus = tmp_path / "fmus"
    shutil.copytree(interop_fmus, fmus)
    # only Body and QuarterCarSeries, and the library parsed once (speed)
    wanted = [f"{package.DEFAULT_PACKAGE}.{m}" for m in ("Body", "QuarterCarSeries")]
    manifest = json.loads((fmus / "manifest.json").read_text())
    for m in MODELS:
        if m not in ("Body", "QuarterCarSeries"):
            (fmus / f"{m}.fmu").unlink()
            (fmus / "fmi3" / f"{m}.fmu").unlink()
            del manifest["models"][m], manifest["fmi3_models"][m]
    (fmus / "manifest.json").write_text(json.dumps(manifest))
    monkeypatch.setattr(package, "list_models", lambda tree, pkg=package.DEFAULT_PACKAGE: wanted)
    tree = package.frontend.load_library(package.DEFAULT_LIBRARY)
    monkeypatch.setattr(package.frontend, "load_library", lambda path: tree)
    assert package.check_fresh(fmus, compare_binaries=False) == []

    def tamper(p):
        with zipfile.ZipFile(p) as z:
            entries = {n: z.read(n) for n in z.namelist()}
        entries["modelDescription.xml"] = entries["modelDescription.xml"].replace(b"Sprung", b"Spring")
        with zipfile.ZipFile(p, "w") as z:
            for n, d in entries.items():
                z.writestr(n, d)

    # the FMI 3 modelDescription of Body: one line, with the FMI 3 fix
    tamper(fmus / "fmi3" / "Body.fmu")
    (fmus / "fmi3" / "QuarterCarSeries.fmu").unlink()
    problems = package.check_fresh(fmus, compare_binaries=False)
    assert len(problems) == 2, problems
    body = [q for q in problems if q.startswith("fmi3/Body.fmu is stale")]
    assert body and "`python -m mountfmi build --fmi 3 Body`" in body[0]
    assert any("QuarterCarSeries: no checked-in FMU" in q and "--fmi 3 QuarterCarSeries" in q
               for q in problems)
    # both versions of Body stale: still one line per model, FMI 2 first, both fixes
    tamper(fmus / "Body.fmu")
    body = [q for q in package.check_fresh(fmus, compare_binaries=False) if "Body" in q]
    assert len(body) == 1 and body[0].startswith("Body.fmu is stale")
    assert "`python -m mountfmi build Body` and `python -m mountfmi build --fmi 3 Body`" in body[0]


def test_parse_fmi_versions_and_cli_errors(capsys):
    from mountfmi import cli

    assert package.parse_fmi_versions("2,3") == (2, 3) == package.parse_fmi_versions("all")
    assert package.parse_fmi_versions(3) == (3,) and package.parse_fmi_versions("2") == (2,)
    with pytest.raises(ValueError):
        package.parse_fmi_versions("4")
    for args in (["build", "--fmi", "4", "--out", "/tmp/mountfmi-never"],
                 ["build", "--tool", "omc", "--fmi", "3", "--out", "/tmp/mountfmi-never"],
                 ["export-crosscheck", "/tmp/mountfmi-never", "--fmi", "1"]):
        assert cli.main(args) == 2
        err = capsys.readouterr().err
        assert len(err.strip().splitlines()) == 1, err
    assert not Path("/tmp/mountfmi-never").exists()


@pytest.mark.parametrize("define", [["-DMF_FMI3"], []])
def test_fmi3_glue_compiles_warning_free(tmp_path, define):
    """With -DMF_FMI3 the glue is strict-C99 clean; without it the file is empty (the
    FMI 2 build, which compiles every .c of the runtime, gets nothing from it)."""
    if shutil.which("gcc") is None:
        pytest.skip("gcc not available")
    obj = tmp_path / "fmi3.o"
    cmd = ["gcc", "-c", "-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", *define,
           f"-I{package.RUNTIME_DIR}", f"-I{package.FMPY_HEADERS}",
           str(package.RUNTIME_DIR / "fmi3.c"), "-o", str(obj)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    syms = subprocess.run(["nm", "-g", "--defined-only", str(obj)], capture_output=True,
                          text=True, check=True).stdout.split()
    assert (len([s for s in syms if s.startswith("fmi3")]) == 75) == bool(define)
