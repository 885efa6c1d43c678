"""Tests of the Modelica library modelica/MountFMI, as the exporter's front end sees it.

* layout: one class a file, `within` clauses, package.order, no MSL references;
* documentation: every class has a description string and an info annotation;
* every class of FMUs flattens to a balanced model with exactly the agreed interface,
  parameter defaults, units and experiment/input-derivative annotations;
* every component is locally balanced (Modelica's rule for models with connectors);
* physics: the flat equations, linearised and solved in the frequency domain, reproduce the
  closed forms of shared/MODELS.md (dynamic stiffness and transmissibility) -- this needs no
  index reduction, so it checks the library independently of the exporter's back end;
* pymoca's modifier-scoping bug is pinned with tests/modelica/ScopeBug.mo.
"""
from __future__ import annotations

import math
import re

import casadi as ca
import numpy as np
import pymoca.parser
import pytest

from library_helpers import HERE, LIBRARY, flat, frontend, library_tree

# --------------------------------------------------------------------------- expectations

MOUNT_PARAMS = {
    "K": (16000.0, "N/m"),
    "C": (1000.0, "N.s/m"),
}
CD = {"Cd": (1000.0, "N.s/m")}
KD = {"Kd": (8000.0, "N/m")}
FORCE_IO = dict(inputs=["s_a", "v_a", "s_b", "v_b"], outputs=["f_a", "f_b"],
                inder={"s_a": "v_a", "s_b": "v_b"})
CAR_IO = dict(inputs=["s_base", "v_base"], outputs=["s_body", "v_body", "a_body", "f_mount"],
              inder={"s_base": "v_base"})
M_PARAM = {"M": (250.0, "kg")}
# two-mass quarter car: wheel, tyre and gravity (g = 0 by default: the article's convention)
WHEEL = {"m_u": (40.0, "kg"), "kt": (200000.0, "N/m"), "ct": (50.0, "N.s/m"),
         "g": (0.0, "m/s2")}
TWO_MASS_IO = dict(inputs=["s_road", "v_road"],
                   outputs=["s_body", "a_body", "s_wheel", "travel", "f_tyre"],
                   inder={"s_road": "v_road"})

FMU_SPECS = {
    "ParallelMount": dict(params={**MOUNT_PARAMS}, **FORCE_IO),
    "SeriesMount": dict(params={**MOUNT_PARAMS}, **FORCE_IO),
    "ExtendedSeriesTypeI": dict(params={**MOUNT_PARAMS, **CD}, **FORCE_IO),
    "ExtendedSeriesTypeII": dict(params={**MOUNT_PARAMS, **KD}, **FORCE_IO),
    "ExtendedSeriesTypeIII": dict(params={**MOUNT_PARAMS, **CD, **KD}, **FORCE_IO),
    "Body": dict(params={**M_PARAM}, inputs=["f"], outputs=["s", "v", "a"], inder={}),
    "BaseExcitation": dict(
        params={"amplitude": (0.01, "m"), "frequency": (1.0, "Hz"), "phase": (0.0, "rad"),
                "offset": (0.0, "m"), "fade_in": (0.0, "s"), "t_off": (-1.0, "s"),
                "fade_out": (0.0, "s"), "delay": (0.0, "s"), "period": (0.0, "s")},
        inputs=[], outputs=["s", "v", "a"], inder={}),
    "QuarterCarParallel": dict(params={**M_PARAM, **MOUNT_PARAMS}, **CAR_IO),
    "QuarterCarSeries": dict(params={**M_PARAM, **MOUNT_PARAMS}, **CAR_IO),
    "QuarterCarTypeI": dict(params={**M_PARAM, **MOUNT_PARAMS, **CD}, **CAR_IO),
    "QuarterCarTypeII": dict(params={**M_PARAM, **MOUNT_PARAMS, **KD}, **CAR_IO),
    "QuarterCarTypeIII": dict(params={**M_PARAM, **MOUNT_PARAMS, **CD, **KD}, **CAR_IO),
    "TwoMassQuarterCarParallel": dict(params={**M_PARAM, **MOUNT_PARAMS, **WHEEL}, **TWO_MASS_IO),
    "TwoMassQuarterCarSeries": dict(params={**M_PARAM, **MOUNT_PARAMS, **WHEEL}, **TWO_MASS_IO),
    "TwoMassQuarterCarTypeI": dict(params={**M_PARAM, **MOUNT_PARAMS, **CD, **WHEEL},
                                   **TWO_MASS_IO),
    "TwoMassQuarterCarTypeII": dict(params={**M_PARAM, **MOUNT_PARAMS, **KD, **WHEEL},
                                    **TWO_MASS_IO),
}
# the impact-hammer rig of the article's section 4 (Vehicles.ImpactRig, mountfmi.rig.hammer)
RIG_PARAMS = {"M": (0.285, "kg"), "K": (7000.0, "N/m"), "k_pad": (8000.0, "N/m"),
              "g_inf": (0.4117, "1"), "g_1": (0.3991, "1"), "tau_1": (0.01687, "s"),
              "g_2": (0.4846, "1"), "tau_2": (0.003984, "s"), "g_3": (2.040, "1"),
              "tau_3": (0.0006665, "s"), "m_base": (2.0, "kg"), "k_support": (1300.0, "N/m"),
              "d_support": (30.0, "N.s/m")}
RIG_IO = dict(inputs=["f_hammer"],
              outputs=["s_base", "v_base", "a_base", "s_plate", "v_plate", "a_plate"], inder={})
FMU_SPECS["RigParallel"] = dict(params=dict(RIG_PARAMS), **RIG_IO)
FMU_SPECS["RigSeries"] = dict(params=dict(RIG_PARAMS), **RIG_IO)
# parameters that must not be negative (min = 0)
NONNEGATIVE = {"K", "C", "Cd", "Kd", "M", "frequency", "m_u", "kt", "ct", "g"}
EXPERIMENT = {"StartTime": 0.0, "StopTime": 10.0, "Tolerance": 1e-8, "Interval": 0.001}

MOUNTS = ["ParallelMount", "SeriesMount", "ExtendedSeriesTypeI", "ExtendedSeriesTypeII",
          "ExtendedSeriesTypeIII"]
MOUNT_OF_CAR = {"QuarterCarParallel": "ParallelMount", "QuarterCarSeries": "SeriesMount",
                "QuarterCarTypeI": "ExtendedSeriesTypeI",
                "QuarterCarTypeII": "ExtendedSeriesTypeII",
                "QuarterCarTypeIII": "ExtendedSeriesTypeIII"}
MOUNT_OF_TWO_MASS = {"TwoMassQuarterCarParallel": "ParallelMount",
                     "TwoMassQuarterCarSeries": "SeriesMount",
                     "TwoMassQuarterCarTypeI": "ExtendedSeriesTypeI",
                     "TwoMassQuarterCarTypeII": "ExtendedSeriesTypeII"}
# the assertion messages of each mount, in order
MOUNT_ASSERTS = {
    "ParallelMount": ["K > 0 required", "C >= 0 required"],
    "SeriesMount": ["K > 0 required", "C > 0 required"],
    "ExtendedSeriesTypeI": ["K > 0 required", "C > 0 required", "Cd >= 0 required"],
    "ExtendedSeriesTypeII": ["K > 0 required", "C > 0 required", "Kd >= 0 required"],
    "ExtendedSeriesTypeIII": ["K > 0 required", "C > 0 required", "Cd >= 0 required",
                              "Kd >= 0 required"],
}


# --------------------------------------------------------------------------- library layout

def library_classes():
    """(qualified name, file) of every class of the library, from the folder layout."""
    out = []
    for path in sorted(LIBRARY.rglob("*.mo")):
        parts = list(path.relative_to(LIBRARY.parent).with_suffix("").parts)
        if parts[-1] == "package":
            parts = parts[:-1]
        out.append((".".join(parts), path))
    return out


ALL_CLASSES = [name for name, _ in library_classes()]
PACKAGES = [name for name, path in library_classes() if path.name == "package.mo"]


def _strip_strings_and_comments(text: str) -> str:
    text = re.sub(r'"(?:[^"\\]|\\.)*"', '""', text, flags=re.S)
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def test_library_loads_with_the_front_end(tree):
    cls = frontend.find_class(tree, "MountFMI")
    assert set(cls.classes) >= {"Interfaces", "Components", "Mounts", "Sources", "Vehicles",
                                "FMUs", "Examples"}


@pytest.mark.parametrize("name", ALL_CLASSES)
def test_one_class_a_file_with_within_clause(name):
    path = dict(library_classes())[name]
    text = path.read_text()
    parent, _, short = name.rpartition(".")
    first = next(ln.strip() for ln in text.splitlines() if ln.strip())
    if parent:
        assert first == f"within {parent};", f"{path}: first line must be 'within {parent};'"
    else:
        assert not first.startswith("within"), f"{path}: the top package has no within clause"
    tree = pymoca.parser.parse(text)
    scope = tree
    for part in parent.split(".") if parent else []:
        scope = scope.classes[part]
    mine = [c for c in scope.classes if c not in ("Real", "Integer", "Boolean", "String",
                                                   "StateSelect", "Clock")]
    assert mine == [short], f"{path} must define exactly the class {short}, found {mine}"


@pytest.mark.parametrize("package", PACKAGES)
def test_package_order_lists_exactly_the_children(package):
    folder = LIBRARY.parent.joinpath(*package.split("."))
    children = {p.stem for p in folder.glob("*.mo") if p.stem != "package"}
    children |= {p.name for p in folder.iterdir() if p.is_dir() and (p / "package.mo").exists()}
    order = (folder / "package.order").read_text().split()
    assert len(order) == len(set(order)), f"{package}/package.order has duplicates"
    assert set(order) == children


@pytest.mark.parametrize("name", ALL_CLASSES)
def test_no_standard_library_references(name):
    code = _strip_strings_and_comments(dict(library_classes())[name].read_text())
    assert not re.search(r"\bModelica\.", code), f"{name} refers to the MSL"
    assert not re.search(r"\bSI\.", code), f"{name} uses SI types"


@pytest.mark.parametrize("name", ALL_CLASSES)
def test_every_class_has_description_and_info(tree, name):
    cls = frontend.find_class(tree, name)
    assert (cls.comment or "").strip(), f"{name} has no description string"
    doc = frontend.class_annotation(cls).get("Documentation")
    assert isinstance(doc, dict) and isinstance(doc.get("info"), str), f"{name}: no info"
    info = doc["info"].strip()
    assert info.startswith("<html>") and info.endswith("</html>") and len(info) > 40, name


# --------------------------------------------------------------------------- FMU classes

def fmu_classes_in_package(tree):
    return [c for c in frontend.find_class(tree, "MountFMI.FMUs").classes]


def test_fmu_package_has_the_agreed_classes_and_the_manifest_describes_every_one(tree):
    """The shipped classes keep their agreed interface (FMU_SPECS); a class added to the
    library (a new mount) is fine once the build has written it into the manifest, the
    catalogue the harness reads -- the list of classes is the library's, not this test's."""
    import json
    classes = set(fmu_classes_in_package(tree))
    assert set(FMU_SPECS) <= classes
    manifest = json.loads((LIBRARY.parents[1] / "fmus" / "manifest.json").read_text())
    assert classes == set(manifest["models"]), (
        "classes of MountFMI.FMUs without a built FMU (run python -m mountfmi build): "
        f"{sorted(classes - set(manifest['models']))}; FMUs without a class: "
        f"{sorted(set(manifest['models']) - classes)}")


@pytest.mark.parametrize("fmu", sorted(FMU_SPECS))
def test_fmu_flattens_balanced(fmu):
    m = flat(f"MountFMI.FMUs.{fmu}")
    unknowns = m.of_kind("local", "output")
    assert len(m.equations) == len(unknowns), (
        f"{fmu}: {len(m.equations)} equations for {len(unknowns)} unknowns")
    # every der() is of an unknown, never of an input or parameter
    for name in m.derivatives:
        assert m.variables[name].kind == "local", f"{fmu}: der({name})"


@pytest.mark.parametrize("fmu", sorted(FMU_SPECS))
def test_fmu_interface(fmu):
    spec = FMU_SPECS[fmu]
    m = flat(f"MountFMI.FMUs.{fmu}")
    assert [v.name for v in m.of_kind("input")] == spec["inputs"]
    assert [v.name for v in m.of_kind("output")] == spec["outputs"]
    top_params = {v.name: v for v in m.of_kind("parameter") if "." not in v.name}
    assert set(top_params) == set(spec["params"])
    for name, (default, unit) in spec["params"].items():
        p = top_params[name]
        assert p.binding == pytest.approx(default), f"{fmu}.{name} default"
        assert p.unit == unit, f"{fmu}.{name} unit"
        assert p.description, f"{fmu}.{name} has no description"
        if name in NONNEGATIVE:
            assert p.min == 0.0, f"{fmu}.{name} needs min=0"
    assert m.input_derivatives == spec["inder"]
    assert m.experiment == EXPERIMENT
    assert m.description and m.info.startswith("<html>")




# (BaseExcitation has no components: it uses its parameters in its own equations)
@pytest.mark.parametrize("fmu", sorted(set(FMU_SPECS) - {"BaseExcitation"}))
def test_fmu_parameters_reach_the_components(fmu):
    """Modifiers like mount(K=K) bind the inner parameter to the top-level one (the pymoca
    scoping bug would make it refer to itself); check it for every top-level parameter."""
    m = flat(f"MountFMI.FMUs.{fmu}")
    top = {v.name for v in m.of_kind("parameter") if "." not in v.name}
    bound_to = {}
    for v in m.of_kind("parameter"):
        if "." in v.name and isinstance(v.binding, ca.SX) and v.binding.is_symbolic():
            bound_to.setdefault(v.binding.name(), []).append(v.name)
    for name in top:
        assert bound_to.get(name), f"{fmu}: no component parameter is bound to {name}"


# --------------------------------------------------------------------------- the mounts

@pytest.mark.parametrize("mount", MOUNTS)
def test_mount_parameters_and_assertions(mount):
    m = flat(f"MountFMI.Mounts.{mount}")
    params = {v.name: v for v in m.of_kind("parameter") if "." not in v.name}
    # the mount has the parameters of its force-element wrapper, with the same defaults
    expected = FMU_SPECS[mount]["params"]
    assert set(params) == set(expected)
    for name, (default, unit) in expected.items():
        assert params[name].binding == pytest.approx(default)
        assert params[name].unit == unit and params[name].min == 0.0
    messages = [msg for _, msg in m.asserts]
    assert len(messages) == len(MOUNT_ASSERTS[mount])
    for msg, start in zip(messages, MOUNT_ASSERTS[mount]):
        assert msg.startswith(start + ":"), msg
    # the assertions hold for the defaults
    values = parameter_values(m)
    for cond, msg in m.asserts:
        assert float(_evaluate(cond, m, values)) == 1.0, msg


@pytest.mark.parametrize("mount", MOUNTS)
def test_mount_interface_variables(mount):
    m = flat(f"MountFMI.Mounts.{mount}")
    names = set(m.variables)
    assert {"flange_a.s", "flange_a.f", "flange_b.s", "flange_b.f", "s_rel", "f"} <= names
    if mount != "ParallelMount":
        assert "s_node" in names, f"{mount} must expose its internal node as s_node"


@pytest.mark.parametrize("car,mount", sorted({**MOUNT_OF_CAR, **MOUNT_OF_TWO_MASS}.items()))
def test_redeclared_mount_is_exactly_the_mount_class(car, mount):
    """pymoca flattens a *component* redeclaration wrongly (both classes' equations); the
    class redeclaration QuarterCar uses must give exactly the mount's own variables."""
    inside = {n[len("car.mount."):] for n in flat(f"MountFMI.FMUs.{car}").variables
              if n.startswith("car.mount.")}
    assert inside == set(flat(f"MountFMI.Mounts.{mount}").variables)


# --------------------------------------------------------------------------- local balance

def _top_flows(m):
    return [n[:-2] for n, v in m.variables.items()
            if n.count(".") == 1 and n.endswith(".f")
            and v.description == "Cut force directed into flange"]


# (functions have no equations to balance: parkMillerStates is checked through BaseRoad)
LOCAL_BALANCE = [n for n in ALL_CLASSES
                 if n.count(".") == 2 and n.split(".")[1] in (
                     "Components", "Mounts", "Sources", "Vehicles", "FMUs", "Examples")
                 and frontend.find_class(library_tree(), n).type != "function"]


@pytest.mark.parametrize("name", LOCAL_BALANCE)
def test_class_is_locally_balanced(tree, name):
    """Modelica's balance rule: local equations = unknowns - flow variables of the
    top-level connectors (the connection supplies the rest). pymoca adds `c.f = 0` for an
    unconnected top-level connector c; those are not local equations. A partial class
    (Sources.PartialBaseMotion: the extending class sets the signal) is balanced only
    in its extensions, which are checked."""
    if getattr(frontend.find_class(tree, name), "partial", False):
        pytest.skip(f"{name} is partial")
    m = flat(name)
    flows = _top_flows(m)
    generated = sum(1 for t in m.equation_text if t in {f"{c}.f = 0" for c in flows})
    local = len(m.equations) - generated
    unknowns = len(m.of_kind("local", "output"))
    assert local == unknowns - len(flows), (
        f"{name}: {local} local equations, {unknowns} unknowns, {len(flows)} top-level flows")


@pytest.mark.parametrize("name", LOCAL_BALANCE)
def test_variables_have_units_and_descriptions(name):
    """Every variable and parameter of every flattened class (so also those the FMUs expose
    as locals) has a unit and a description (pymoca drops descriptions of variables
    declared with a user-defined type, which is why the library has none)."""
    for v in flat(name).variables.values():
        assert v.unit, f"{name}: {v.name} has no unit"
        assert v.description, f"{name}: {v.name} has no description"


@pytest.mark.parametrize("name", [n for n in ALL_CLASSES if n.startswith("MountFMI.Examples.")])
def test_examples_have_experiment(tree, name):
    m = flat(name)
    assert not m.of_kind("input")
    assert m.experiment.get("StopTime", 0) > 0 and m.experiment.get("Tolerance")


# --------------------------------------------------------------------------- physics

def _sym_name(s):
    return s.name()


def _evaluate(expr, m, values):
    syms = ca.symvar(expr)
    f = ca.Function("f", syms, [expr])
    return f(*[values[_sym_name(s)] for s in syms])


def parameter_values(m, **overrides):
    """Numeric values of every parameter (bindings may be expressions in others)."""
    values = {}
    pending = {v.name: v.binding for v in m.of_kind("parameter")}
    for k, val in overrides.items():
        pending[k] = float(val)
    while pending:
        progress = False
        for name, b in list(pending.items()):
            if isinstance(b, (int, float)):
                values[name] = float(b)
            elif all(_sym_name(s) in values for s in ca.symvar(b)):
                values[name] = float(_evaluate(b, m, values))
            else:
                continue
            del pending[name]
            progress = True
        assert progress, f"cyclic parameter bindings: {sorted(pending)}"
    return values


def linear_response(m, omega, inputs, **params):
    """Phasors of every unknown for sinusoidal inputs exp(j omega t) with the given complex
    amplitudes: the flat DAE r(der(z), z, u) = 0 is linear, so (A + j omega E) Z = -B U."""
    values = parameter_values(m, **params)
    unknowns = m.of_kind("local", "output")
    ins = m.of_kind("input")
    pvars = m.of_kind("parameter")
    z = ca.vertcat(*[v.sym for v in unknowns])
    dz = ca.vertcat(*[m.derivatives.get(v.name, ca.SX.sym("noder")) for v in unknowns])
    u = ca.vertcat(*[v.sym for v in ins]) if ins else ca.SX(0, 1)
    p = ca.vertcat(*[v.sym for v in pvars])
    r = ca.vertcat(*m.equations)
    lin = ca.Function("linearised", [p, m.time, z, dz, u],
                      [ca.jacobian(r, z), ca.jacobian(r, dz), ca.jacobian(r, u), r])
    pv = [values[v.name] for v in pvars]
    zero_z, zero_u = np.zeros(z.shape[0]), np.zeros(u.shape[0])
    A, E, B, r0 = (np.array(x) for x in lin(pv, 0.0, zero_z, zero_z, zero_u))
    assert np.allclose(r0, 0.0), "the flat equations have a constant term"
    U = np.array([inputs.get(v.name, 0.0) for v in ins], dtype=complex)
    Z = np.linalg.solve(A + 1j * omega * E, -(B @ U) if ins else np.zeros(len(unknowns)))
    return {v.name: Z[i] for i, v in enumerate(unknowns)}


def k_closed(mount, s, K=16000.0, C=1000.0, Cd=1000.0, Kd=8000.0):
    """Dynamic stiffness k(s) of MODELS.md."""
    return {
        "ParallelMount": K + C * s,
        "SeriesMount": K * C * s / (K + C * s),
        "ExtendedSeriesTypeI": (K + Cd * s) * C * s / (K + (Cd + C) * s),
        "ExtendedSeriesTypeII": K * (Kd + C * s) / (K + Kd + C * s),
        "ExtendedSeriesTypeIII": (K + Cd * s) * (Kd + C * s) / (K + Kd + (Cd + C) * s),
    }[mount]


def T_closed(mount, s, M=250.0, K=16000.0, C=1000.0, Cd=1000.0, Kd=8000.0):
    """Transmissibility X/Y as printed in MODELS.md (Eq. 6, 7, 14, 15); type III from k(s)."""
    if mount == "ParallelMount":
        return (C * s + K) / (M * s**2 + C * s + K)
    if mount == "SeriesMount":
        return C * K / (M * C * s**2 + M * K * s + C * K)
    if mount == "ExtendedSeriesTypeI":
        return C * s * (Cd * s + K) / (((Cd + C) * s + K) * (M * s**2 + Cd * s + K)
                                       - (Cd * s + K) ** 2)
    if mount == "ExtendedSeriesTypeII":
        return K * (C * s + Kd) / ((C * s + K + Kd) * (M * s**2 + K) - K**2)
    k = k_closed(mount, s, K=K, C=C, Cd=Cd, Kd=Kd)
    return k / (M * s**2 + k)


FREQUENCIES = [0.05, 0.3, 1.0, 1.273, 3.0, 10.0, 100.0]  # Hz


@pytest.mark.parametrize("mount", MOUNTS)
def test_force_element_dynamic_stiffness(mount):
    """f_b = -k(s) (S_b - S_a), f_a = -f_b: the forces the mount applies to body and base."""
    m = flat(f"MountFMI.FMUs.{mount}")
    for f_hz in FREQUENCIES:
        w = 2 * math.pi * f_hz
        sa, sb = 0.3 - 0.1j, 1.0
        Z = linear_response(m, w, {"s_a": sa, "s_b": sb, "v_a": 1j * w * sa, "v_b": 1j * w * sb})
        k = k_closed(mount, 1j * w)
        assert Z["f_b"] == pytest.approx(-k * (sb - sa), rel=1e-9), f"{mount} at {f_hz} Hz"
        assert Z["f_a"] == pytest.approx(k * (sb - sa), rel=1e-9), f"{mount} at {f_hz} Hz"


@pytest.mark.parametrize("car", sorted(MOUNT_OF_CAR))
def test_quarter_car_transmissibility(car):
    mount = MOUNT_OF_CAR[car]
    m = flat(f"MountFMI.FMUs.{car}")
    for f_hz in FREQUENCIES:
        w = 2 * math.pi * f_hz
        s = 1j * w
        Z = linear_response(m, w, {"s_base": 1.0, "v_base": s})
        T = T_closed(mount, s)
        assert Z["s_body"] == pytest.approx(T, rel=1e-8, abs=1e-14), f"{car} at {f_hz} Hz"
        assert Z["v_body"] == pytest.approx(s * T, rel=1e-8, abs=1e-12)
        assert Z["a_body"] == pytest.approx(s * s * T, rel=1e-8, abs=1e-10)
        # the force on the body: M a = f_mount = -k(s) (X - Y)
        assert Z["f_mount"] == pytest.approx(250.0 * s * s * T, rel=1e-8, abs=1e-8)
        assert Z["f_mount"] == pytest.approx(-k_closed(mount, s) * (T - 1.0), rel=1e-8,
                                             abs=1e-8)


@pytest.mark.parametrize("car", sorted(MOUNT_OF_CAR))
def test_quarter_car_parameters_take_effect(car):
    """Changing a top-level parameter changes the response as the closed form says."""
    mount = MOUNT_OF_CAR[car]
    m = flat(f"MountFMI.FMUs.{car}")
    new = dict(M=180.0, K=21000.0, C=700.0)
    if "Cd" in FMU_SPECS[car]["params"]:
        new["Cd"] = 300.0
    if "Kd" in FMU_SPECS[car]["params"]:
        new["Kd"] = 2500.0
    for f_hz in (0.3, 1.5, 7.0):
        w = 2 * math.pi * f_hz
        Z = linear_response(m, w, {"s_base": 1.0}, **new)
        assert Z["s_body"] == pytest.approx(T_closed(mount, 1j * w, **new), rel=1e-8)


def test_extended_types_reduce_to_series():
    """Cd = 0 turns type I, Kd = 0 type II (and both type III) into the series mount."""
    w = 2 * math.pi * 2.0
    ref = T_closed("SeriesMount", 1j * w)
    for car, zero in (("QuarterCarTypeI", {"Cd": 0.0}), ("QuarterCarTypeII", {"Kd": 0.0}),
                      ("QuarterCarTypeIII", {"Cd": 0.0, "Kd": 0.0})):
        Z = linear_response(flat(f"MountFMI.FMUs.{car}"), w, {"s_base": 1.0}, **zero)
        assert Z["s_body"] == pytest.approx(ref, rel=1e-9), car


def test_body_fmu():
    m = flat("MountFMI.FMUs.Body")
    for f_hz in (0.5, 5.0):
        w = 2 * math.pi * f_hz
        Z = linear_response(m, w, {"f": 100.0})
        assert Z["a"] == pytest.approx(100.0 / 250.0, rel=1e-12)
        assert Z["v"] == pytest.approx(100.0 / 250.0 / (1j * w), rel=1e-12)
        assert Z["s"] == pytest.approx(100.0 / 250.0 / (1j * w) ** 2, rel=1e-12)


def _solve_explicit(m, values, t):
    """The unknowns of a class without states at time t: Newton on its flattened
    equations (they are explicit assignments, nonlinear in earlier unknowns: the envelope
    times the signal), from 1 for every unknown."""
    unknowns = m.of_kind("local", "output")
    pvars = m.of_kind("parameter")
    z = ca.vertcat(*[v.sym for v in unknowns])
    r = ca.vertcat(*m.equations)
    fun = ca.Function("r", [ca.vertcat(*[v.sym for v in pvars]), m.time, z],
                      [ca.jacobian(r, z), r])
    pv = [values[v.name] for v in pvars]
    x = np.ones(z.shape[0])
    for _ in range(60):
        A, r0 = (np.array(q) for q in fun(pv, t, x))
        step = np.linalg.lstsq(A, -r0.ravel(), rcond=None)[0]
        x = x + step
        if np.max(np.abs(step)) <= 1e-15 * max(1.0, np.max(np.abs(x))):
            break
    A, r0 = (np.array(q) for q in fun(pv, t, x))
    assert np.max(np.abs(r0)) < 1e-14 and np.linalg.matrix_rank(A) == z.shape[0]
    return {v.name: x[i] for i, v in enumerate(unknowns)}


def test_base_excitation_is_an_exact_sine():
    m = flat("MountFMI.FMUs.BaseExcitation")
    assert not m.derivatives, "the base excitation must add no states"
    values = parameter_values(m, amplitude=0.02, frequency=3.0, phase=0.4, offset=-0.1)
    for t in (1e-3, 0.123, 1.7):     # (not t = 0: Newton's round-off in u = time
        sol = _solve_explicit(m, values, t)     # would flip the envelope's u >= 0)
        w, ph = 2 * math.pi * 3.0, 0.4
        assert sol["s"] == pytest.approx(-0.1 + 0.02 * math.sin(w * t + ph), abs=1e-15)
        assert sol["v"] == pytest.approx(0.02 * w * math.cos(w * t + ph), rel=1e-12)
        assert sol["a"] == pytest.approx(-0.02 * w**2 * math.sin(w * t + ph), rel=1e-12)
    # with a fade-in of 1 s the sine grows as the C^3 smoothstep x^4 (35 - 84x + 70x^2 - 20x^3)
    faded = parameter_values(m, amplitude=0.02, frequency=3.0, phase=0.4, offset=0.0,
                             fade_in=1.0)
    t = 0.3
    env = t**4 * (35 - 84 * t + 70 * t**2 - 20 * t**3)
    assert _solve_explicit(m, faded, t)["s"] == pytest.approx(
        env * 0.02 * math.sin(2 * math.pi * 3.0 * t + 0.4), rel=1e-12)


def test_road_source_is_short_uses_arrays_and_jumps_the_generator_right():
    """BaseRoad is written with arrays of its n = 300 lines (like BaseMultisine and
    BaseRandom), and its start x0 = 16807^10000 (seed + 1) mod M: the literal multiplier
    1043618065 = 15924 2^16 + 22801 (exact products below 2^48)."""
    road = (LIBRARY / "FMUs" / "BaseRoad.mo").read_text()
    assert len(road.splitlines()) < 80
    assert "constant Integer n = 300" in road and "parameter Real x[n]" in road
    hi, lo = divmod(pow(16807, 10_000, 2**31 - 1), 2**16)
    assert (hi, lo) == (15924, 22801)
    assert f"mod(mod((seed + 1)*{hi}, M_lcg)*65536 + (seed + 1)*{lo}, M_lcg)" in road


def test_static_stiffness():
    """k(0): K parallel, 0 series and type I, K Kd/(K + Kd) types II and III (limit w -> 0)."""
    w = 2 * math.pi * 1e-6
    expected = {"ParallelMount": 16000.0, "SeriesMount": 0.0, "ExtendedSeriesTypeI": 0.0,
                "ExtendedSeriesTypeII": 16000.0 * 8000.0 / 24000.0,
                "ExtendedSeriesTypeIII": 16000.0 * 8000.0 / 24000.0}
    for mount, k0 in expected.items():
        Z = linear_response(flat(f"MountFMI.FMUs.{mount}"), w, {"s_b": 1.0})
        assert -Z["f_b"].real == pytest.approx(k0, abs=1e-3), mount


# --------------------------------------------------------------------------- pymoca scoping bug

def _scope_bug_tree():
    return pymoca.parser.parse((HERE / "ScopeBug.mo").read_text(), bypass_cache=True)


def test_scope_bug_fixed_by_front_end():
    """With the front end's fix, sub(K=K) binds sub.K to the OUTER K, and d(K=G) binds d.K
    to the outer G even though the inner class has a G of its own."""
    m = frontend.flatten(_scope_bug_tree(), "ScopeBug.Outer")
    sub_k, d_k = m.variables["sub.K"].binding, m.variables["d.K"].binding
    assert isinstance(sub_k, ca.SX) and sub_k.name() == "K"
    assert isinstance(d_k, ca.SX) and d_k.name() == "G"
    values = parameter_values(m)
    assert values["sub.K"] == 5.0 and values["d.K"] == 7.0
    assert values["sub.G"] == 2.0 and values["d.G"] == 2.0


def test_scope_bug_still_present_in_plain_pymoca():
    """Documents why the fix exists. If this fails, pymoca resolves modifiers correctly
    by itself and the front end's workaround may be dropped."""
    m = frontend.flatten(_scope_bug_tree(), "ScopeBug.Outer", fix_scoping=False)
    sub_k, d_k = m.variables["sub.K"].binding, m.variables["d.K"].binding
    names = (getattr(sub_k, "name", lambda: None)(), getattr(d_k, "name", lambda: None)())
    if names == ("K", "G"):
        pytest.skip("pymoca no longer has the modifier scoping bug")
    assert names == ("sub.K", "d.G")


def test_scope_bug_in_bindings_of_non_parameters():
    # pymoca re-resolves a variable's modifier binding with the component prefix too
    # (src(u=u) -> src.u = src.u); the front end's fix covers that path as well
    m = frontend.flatten(_scope_bug_tree(), "ScopeBug.OuterInput")
    assert "src.u = u" in m.equation_text
    with pytest.raises(frontend.ModelicaError, match="identity"):
        frontend.flatten(_scope_bug_tree(), "ScopeBug.OuterInput", fix_scoping=False)


@pytest.mark.parametrize("name", sorted(set(LOCAL_BALANCE)))
def test_no_trivial_equations(name):
    """An equation `x = x` is the signature of the scoping bug (and leaves x undetermined)."""
    for text in flat(name).equation_text:
        left, _, right = text.partition(" = ")
        assert left != right, f"{name}: {text}"


# --------------------------------------------------------------------------- two-mass car

def _two_mass_closed(mount, s, M=250.0, m_u=40.0, kt=200000.0, ct=50.0, **mount_params):
    """Body X and wheel W per unit road R: M s^2 X = -k (X - W),
    m_u s^2 W = k (X - W) - (kt + ct s)(W - R)."""
    k = k_closed(mount, s, **mount_params)
    kT = kt + ct * s
    D = M * s**2 * k + (M * s**2 + k) * (m_u * s**2 + kT)
    return k * kT / D, (M * s**2 + k) * kT / D


@pytest.mark.parametrize("car", sorted(MOUNT_OF_TWO_MASS))
@pytest.mark.parametrize("which", ["defaults", "other"])
def test_two_mass_quarter_car_responses(car, which):
    """Flat equations against the two-mass closed form; the tyre load is checked as the
    inertia of both masses, f_tyre = M s^2 X + m_u s^2 W (a second, independent form)."""
    mount = MOUNT_OF_TWO_MASS[car]
    m = flat(f"MountFMI.FMUs.{car}")
    new = {} if which == "defaults" else dict(M=300.0, K=21000.0, C=700.0, m_u=35.0,
                                                kt=180000.0, ct=120.0)
    if which == "other" and "Cd" in FMU_SPECS[car]["params"]:
        new["Cd"] = 300.0
    if which == "other" and "Kd" in FMU_SPECS[car]["params"]:
        new["Kd"] = 2500.0
    M, m_u = new.get("M", 250.0), new.get("m_u", 40.0)
    for f_hz in FREQUENCIES:
        w = 2 * math.pi * f_hz
        s = 1j * w
        Z = linear_response(m, w, {"s_road": 1.0, "v_road": s}, **new)
        X, W = _two_mass_closed(mount, s, **new)
        assert Z["s_body"] == pytest.approx(X, rel=1e-8, abs=1e-14), f"{car} at {f_hz} Hz"
        assert Z["a_body"] == pytest.approx(s * s * X, rel=1e-8, abs=1e-10)
        assert Z["s_wheel"] == pytest.approx(W, rel=1e-8, abs=1e-14)
        assert Z["travel"] == pytest.approx(X - W, rel=1e-8, abs=1e-14)
        assert Z["f_tyre"] == pytest.approx(M * s * s * X + m_u * s * s * W, rel=1e-8, abs=1e-8)


@pytest.mark.parametrize("car", sorted(MOUNT_OF_TWO_MASS))
def test_two_mass_gravity_is_off_by_default_and_loads_both_masses(car):
    """g = 0 by default (the article's convention); the weights are -M g on the body and
    -m_u g on the wheel, written once each."""
    m = flat(f"MountFMI.FMUs.{car}")
    assert parameter_values(m)["car.g"] == 0.0
    eqs = " ; ".join(m.equation_text)
    assert "car.weightBody.f = " in eqs and "car.weightWheel.f = " in eqs


# --------------------------------------------------------------------------- the test rig

PAD = {k: v for k, (v, _) in RIG_PARAMS.items() if k.startswith(("g_", "tau_"))}


def k_pad_closed(s, k_pad=8000.0, **shape):
    """Prony pad k_pad [g_inf + sum g_i tau_i s / (1 + tau_i s)] (Mounts.PronyPad)."""
    p = {**PAD, **shape}
    k = p["g_inf"]
    for i in (1, 2, 3):
        k = k + p[f"g_{i}"] * p[f"tau_{i}"] * s / (1 + p[f"tau_{i}"] * s)
    return k_pad * k


@pytest.mark.parametrize("mount", ["PronyPad", "SpringsBesidePad", "SpringsOnPad"])
def test_rig_suspension_dynamic_stiffness(mount):
    """f = k(s) s_rel between two prescribed flange motions, with the Prony pad's k(s)."""
    m = flat(f"MountFMI.Mounts.{mount}")
    for f_hz in [1.0, 10.0, 31.62, 100.0, 300.0]:
        s = 2j * math.pi * f_hz
        kp = k_pad_closed(s)
        k = {"PronyPad": kp, "SpringsBesidePad": 7000.0 + kp,
             "SpringsOnPad": 7000.0 * kp / (7000.0 + kp)}[mount]
        unknowns = m.of_kind("local", "output")
        names = [v.name for v in unknowns]
        assert "flange_a.s" in names and "flange_b.s" in names
        values = parameter_values(m)
        z = ca.vertcat(*[v.sym for v in unknowns])
        dz = ca.vertcat(*[m.derivatives.get(v.name, ca.SX.sym("noder")) for v in unknowns])
        p = ca.vertcat(*[v.sym for v in m.of_kind("parameter")])
        r = ca.vertcat(*m.equations)
        lin = ca.Function("lin", [p, m.time, z, dz], [ca.jacobian(r, z), ca.jacobian(r, dz)])
        A, E = (np.array(x) for x in lin([values[v.name] for v in m.of_kind("parameter")],
                                         0.0, np.zeros(len(names)), np.zeros(len(names))))
        # a mount alone has two equations fewer than unknowns (its flanges' connections
        # are missing): pin the flange positions
        pin = np.zeros((2, len(names)))
        pin[0, names.index("flange_a.s")] = 1.0
        pin[1, names.index("flange_b.s")] = 1.0
        M_ = np.vstack([A + s * E, pin])
        rhs = np.concatenate([np.zeros(A.shape[0]), [0.0, 1.0]]).astype(complex)
        assert M_.shape[0] == M_.shape[1], f"{mount}: {A.shape[0]} equations, {len(names)} unknowns"
        Z = np.linalg.solve(M_, rhs)
        assert Z[names.index("f")] == pytest.approx(k, rel=1e-9), f"{mount} at {f_hz} Hz"


@pytest.mark.parametrize("fmu,config", [("RigParallel", "parallel"), ("RigSeries", "series")])
def test_rig_transmissibility(fmu, config):
    """A_plate / A_base = k(s) / (M s^2 + k(s)) for a hammer force on the base."""
    m = flat(f"MountFMI.FMUs.{fmu}")
    for f_hz in [5.0, 18.0, 37.0, 100.0]:
        w = 2 * math.pi * f_hz
        s = 1j * w
        Z = linear_response(m, w, {"f_hammer": 1.0})
        kp = k_pad_closed(s)
        k = 7000.0 + kp if config == "parallel" else 7000.0 * kp / (7000.0 + kp)
        T = k / (0.285 * s**2 + k)
        assert Z["a_plate"] / Z["a_base"] == pytest.approx(T, rel=1e-9), f"{fmu} at {f_hz} Hz"
        assert Z["a_base"] == pytest.approx(s**2 * Z["s_base"], rel=1e-9)

