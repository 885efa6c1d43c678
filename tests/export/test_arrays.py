"""Modelica arrays in the exporter: flattening to scalars f[1] ... f[n], for equations,
reductions, clear errors for what stays unsupported; FMI 3 array variables and
fmi3Get/SetFloat64 with nValues = the total number of elements (the source FMUs
BaseMultisine and BaseRandom, whose line parameters are arrays)."""
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from mountfmi.export import frontend, structure

FMUS = Path(__file__).resolve().parents[2] / "fmus"

ARRAYS = """
package L "t"
  model M "arrays"
    parameter Real f[n](each unit="Hz", each min=0) = {1, 2, 3} "frequencies";
    parameter Real A[n](each unit="m") = cat(1, {0.5}, fill(0.25, n - 1)) "amplitudes";
    parameter Real phi[n](each unit="rad") = zeros(n) "phases";
    output Real s(unit="m");
    output Real y;
  protected
    constant Integer n = 3;
    Real th[n](each unit="rad") "phase angles";
    Real c[n];
  equation
    for k in 1:n loop
      th[k] = 2*pi*f[k]*time + phi[k];
      c[k] = cos(th[k]);
    end for;
    s = sum(A[k]*c[k] for k in 1:n);
    y = A*c + product({f[k] for k in 2:3}) + max(f) + A[2] + size(f, 1);
  end M;
end L;
"""


def _flat(make_library, text, name="L.M"):
    return frontend.flatten(frontend.load_library(make_library({"package.mo": text})), name)


def test_arrays_flatten_to_scalars_named_the_modelica_way(make_library):
    m = _flat(make_library, ARRAYS)
    assert m.arrays == {a: [f"{a}[{k}]" for k in (1, 2, 3)] for a in ("f", "A", "phi", "th", "c")}
    assert [v.name for v in m.of_kind("parameter")] == \
        ["f[1]", "f[2]", "f[3]", "A[1]", "A[2]", "A[3]", "phi[1]", "phi[2]", "phi[3]"]
    f2, a3 = m.variables["f[2]"], m.variables["A[3]"]
    assert (f2.unit, f2.min, f2.binding, f2.description) == ("Hz", 0.0, 2.0, "frequencies")
    assert (a3.unit, a3.min, a3.binding) == ("m", -np.inf, 0.25)
    assert m.variables["A[1]"].binding == 0.5 and m.variables["phi[3]"].binding == 0.0
    assert m.variables["th[2]"].kind == "local" and m.variables["th[2]"].unit == "rad"
    assert len(m.equations) == 3 + 3 + 2
    assert m.equation_text[2] == "th[k] = ((((2 * pi) * f[k]) * time) + phi[k]) (k = 2)"


def test_for_equations_and_reductions_are_what_the_scalars_say(make_library):
    m = _flat(make_library, ARRAYS)
    e = structure.reduce(m)
    p = {v.name: v.binding for v in e.parameters}
    fn = ca.Function("y", [e.p, e.t], [ca.vertcat(*[x for _, x in e.outputs])])
    t = 0.37
    s, y = np.array(fn([p[v.name] for v in e.parameters], t)).ravel()
    f, A = np.array([1, 2, 3.0]), np.array([0.5, 0.25, 0.25])
    c = np.cos(2 * np.pi * f * t)
    assert s == pytest.approx(A @ c, abs=1e-15)
    assert y == pytest.approx(A @ c + 2 * 3 + 3 + 0.25 + 3, abs=1e-14)


def test_a_reduction_keeps_its_iterator(make_library):
    """pymoca's parser drops `for k in 1:n` of sum(...) silently; the front end keeps it."""
    m = _flat(make_library, """
    package L "t"
      model M
        parameter Real a[4] = {1, 2, 3, 4};
        output Real y;
      equation
        y = sum(a[k]^2 for k in 2:2:4);
      end M;
    end L;
    """)
    assert str(m.equations[0]) == "(y-(sq(a[2])+sq(a[4])))"


@pytest.mark.parametrize("body, message", [
    ("parameter Real a[2, 2] = {{1, 2}, {3, 4}};\n output Real y;\nequation\n y = a[1, 1];",
     "only one-dimensional arrays"),
    ("parameter Real a[3] = {1, 2, 3};\n output Real y;\nequation\n y = a[4];",
     r"subscript 4 out of range 1..3 in a\[4\]"),
    ("parameter Real a[3] = {1, 2, 3};\n output Real y;\nequation\n y = sum(a[1:2]);",
     "slices are not supported"),
    ("parameter Real a[3] = {1, 2};\n output Real y;\nequation\n y = a[1];",
     "has 2 elements for an array of 3"),
    ("parameter Real a[3] = {1, 2, 3};\n output Real y;\nequation\n y = a;",
     "sets an array equal to a scalar"),
    ("parameter Real a[3] = {1, 2, 3};\n parameter Real b[2] = {1, 2};\n output Real y;\n"
     "equation\n y = a*b;", "scalar product of arrays of sizes 3 and 2"),
    ("parameter Real a[3] = {1, 2, 3};\n output Real y;\nequation\n y = sum(a[k] for k in 1:0:3);",
     "a range step of 0"),
    ("parameter Real a[3] = {1, 2, 3};\n output Real y;\nequation\n y = a[k];",
     "unknown name 'k'"),
    ("parameter Real a[3] = {1, 2, 3};\n output Real y;\nequation\n y = a[1] + a;",
     "of an array and a scalar"),
])
def test_unsupported_arrays_are_clear_errors(make_library, body, message):
    with pytest.raises(frontend.ModelicaError, match=message):
        _flat(make_library, f'package L "t"\nmodel M\n {body}\nend M;\nend L;\n')


def test_the_source_classes_are_short_and_use_arrays():
    lib = Path(__file__).resolve().parents[2] / "modelica" / "MountFMI" / "FMUs"
    for name, n in (("BaseMultisine", 32), ("BaseRandom", 128)):
        text = (lib / f"{name}.mo").read_text()
        assert len(text.splitlines()) < 60, name
        assert "parameter Real f[n]" in text and f"constant Integer n = {n}" in text


# ------------------------------------------------------------------ the FMUs

def _md(path):
    from fmpy import read_model_description
    return read_model_description(str(path))


@pytest.mark.parametrize("name, n", [("BaseMultisine", 32), ("BaseRandom", 128)])
def test_fmi2_has_scalars_and_fmi3_one_array_per_modelica_array(name, n):
    md2, md3 = _md(FMUS / f"{name}.fmu"), _md(FMUS / "fmi3" / f"{name}.fmu")
    names2 = [v.name for v in md2.modelVariables if v.causality == "parameter"]
    assert names2[:3 * n] == [f"{a}[{k}]" for a in ("f", "A", "phi") for k in range(1, n + 1)]
    v3 = {v.name: v for v in md3.modelVariables}
    for a, unit, start in (("f", "Hz", 1.0), ("A", "m", 0.001), ("phi", "rad", 0.0)):
        v = v3[a]
        assert v.causality == "parameter" and v.unit == unit and v.shape == (n,)
        assert [float(x) for x in v.start.split()] == [start] + [0.0] * (n - 1)
        assert f"{a}[1]" not in v3
    for a in ("th", "c", "sn"):
        assert v3[a].causality == "local" and v3[a].shape == (n,)
    # the scalars keep their names and attributes in both versions
    for s in ("offset", "fade_in", "s", "v", "a"):
        assert v3[s].shape in (None, ()) or not v3[s].shape


def test_the_catalogue_reads_array_parameters():
    from mountfmi import mounts
    p2 = {p.name: p for p in mounts._read_parameters(FMUS / "BaseRandom.fmu")}
    p3 = {p.name: p for p in mounts._read_parameters(FMUS / "fmi3" / "BaseRandom.fmu")}
    assert (p2["f[1]"].start, p2["f[1]"].unit, p2["f[128]"].size) == (1.0, "Hz", 1)
    assert (p3["f"].start, p3["f"].unit, p3["f"].size, p3["A"].start) == (1.0, "Hz", 128, 0.001)
    assert p3["offset"].size == 1 and "f[1]" not in p3


@pytest.mark.parametrize("name", ["BaseMultisine", "BaseRandom"])
def test_fmi3_array_fmus_validate(name):
    from fmpy.validation import validate_fmu
    assert validate_fmu(str(FMUS / "fmi3" / f"{name}.fmu")) == []
    assert validate_fmu(str(FMUS / f"{name}.fmu")) == []


@pytest.fixture
def multisine3():
    from fmpy import extract
    from fmpy.fmi3 import FMU3Slave
    path = FMUS / "fmi3" / "BaseMultisine.fmu"
    md = _md(path)
    d = extract(str(path))
    s = FMU3Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier)
    messages = []
    s.instantiate(loggingOn=True, logMessage=lambda env, st, cat, msg: messages.append(msg.decode()))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    yield s, vr, messages
    s.freeInstance()


def test_fmi3_get_and_set_of_array_variables(multisine3):
    from fmpy.fmi1 import FMICallException
    s, vr, messages = multisine3
    f = list(np.linspace(1.0, 4.1, 32))
    A = [1e-3] + [2e-4] * 31
    s.setFloat64([vr["f"], vr["A"], vr["offset"]], f + A + [0.5])
    s.enterInitializationMode()
    s.exitInitializationMode()
    got = s.getFloat64([vr["offset"], vr["f"], vr["A"]], 65)
    assert got == [0.5] + f + A
    assert s.getFloat64([vr["phi"]], 32) == [0.0] * 32
    s.doStep(0.0, 0.01)
    th = s.getFloat64([vr["th"]], 32)
    np.testing.assert_allclose(th, 2 * np.pi * np.array(f) * 0.01, rtol=1e-15)
    want = 0.5 + sum(a * np.cos(2 * np.pi * fk * 0.01) for a, fk in zip(A, f))
    assert s.getFloat64([vr["s"]])[0] == pytest.approx(want, abs=1e-15)
    with pytest.raises(FMICallException):
        s.getFloat64([vr["f"]], 31)
    assert 'nValues = 31 but the 1 value references have 32 values ("f", vr 0, is an array ' \
        'of 32)' in messages[-1]


@pytest.mark.parametrize("vrs, values, message", [
    (["f"], [1.0] * 3, r'nValues = 3 but the 1 value references have 32 values \("f"'),
    (["f", "offset"], [1.0] * 32, 'nValues = 32 but the 2 value references have 33'),
    ([5], [1.0], r"vr 5 is not a variable of this FMU \(it is the element f\[6\]"),
    (["f"], [-1.0] + [1.0] * 31, r"f\[1\] = -1 is outside its bounds"),
    (["A"], [float("nan")] * 32, r'value nan for "A\[1\]" .* is not finite'),
])
def test_fmi3_wrong_array_calls_are_errors_naming_the_variable(multisine3, vrs, values, message):
    import re
    from fmpy.fmi1 import FMICallException
    s, vr, messages = multisine3
    with pytest.raises(FMICallException):
        s.setFloat64([vr[v] if isinstance(v, str) else v for v in vrs], values)
    assert re.search(message, messages[-1]), messages[-1]


def test_fmi3_scalar_fmus_keep_scalar_checks():
    """A model without arrays: nValues must equal nValueReferences, as before."""
    from fmpy import extract
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi3 import FMU3Slave
    path = FMUS / "fmi3" / "BaseExcitation.fmu"
    md = _md(path)
    s = FMU3Slave(guid=md.guid, unzipDirectory=extract(str(path)),
                  modelIdentifier=md.coSimulation.modelIdentifier)
    messages = []
    s.instantiate(loggingOn=True, logMessage=lambda env, st, cat, msg: messages.append(msg.decode()))
    try:
        vr = {v.name: v.valueReference for v in md.modelVariables}
        with pytest.raises(FMICallException):
            s.setFloat64([vr["amplitude"]], [1.0, 2.0])
        assert "every variable of this FMU is a scalar" in messages[-1]
    finally:
        s.freeInstance()


def test_an_array_binding_is_converted_once_for_all_its_elements(make_library, monkeypatch):
    """{e for i in 1:n} binds n elements: converted once, not once per element (that was
    quadratic: 96 s to flatten BaseRoad's arrays of 300, 0.9 s now)."""
    calls = []
    original = frontend._Converter.__call__

    def counting(self, e):
        if isinstance(e, frontend.mast.Expression) and e.operator == frontend._REDUCE:
            calls.append(e)
        return original(self, e)

    monkeypatch.setattr(frontend._Converter, "__call__", counting)
    m = _flat(make_library, """
    package L "t"
      model M
        parameter Real b = 2;
        parameter Real a[50] = {b*i for i in 1:50};
        output Real y;
      equation
        y = a[50]*time;
      end M;
    end L;
    """)
    assert len(calls) == 1
    e = structure.reduce(m)
    assert float(ca.DM(ca.substitute(e.outputs[0][1], ca.vertcat(e.p, e.t),
                                     ca.DM([2.0, 1.0])))) == 100.0
