"""The ModelStructure of every checked-in FMU says at initialization what the FMU does.

FMI 2.0 (2.2.8) and FMI 3.0 (2.4.8): every <InitialUnknown> lists its `dependencies` on the
knowns of Initialization Mode -- the inputs, the variables with initial="exact" (free
parameters, states with a literal start) and, in FMI 3, the independent variable time.
Without the attribute an importer must assume a dependency on every known: for the
stitched quarter car that is a false algebraic loop body.s -> mount.s_b -> mount.f_b ->
body.f -> body.s at initialization (OMSimulator iterates it, a strict master refuses it).

The check is numerical, in Initialization Mode of each FMU: from a random point (random
inputs and start values, parameters at their defaults) every known in turn is moved a
little, and every initial unknown that changes must declare it, every one that does not
must not -- exactly, for inputs and start values.  For parameters only the first half is
asserted: a declared parameter can leave an unknown unchanged at one point (a branch such
as `if fade_in > 0`, or `ceil` of a band edge); the exporter declares what the equations
can depend on, which is what an importer needs.
"""
from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from interop_helpers import edited_copy

from mountfmi import data
from mountfmi.fmu import instantiate, open_fmu, read_entry

FMU_DIR = data.fmu_dir()
FMUS = sorted(FMU_DIR.glob("*.fmu")) + sorted((FMU_DIR / "fmi3").glob("*.fmu"))
START_SHIFT = 1e-3     # s: FMI 3's second instance, whose start time is the known moved


@dataclasses.dataclass
class Var:
    ref: int            # what ModelStructure names it by: FMI 2 index (1-based), FMI 3 vr
    vr: int
    name: str
    causality: str
    initial: str | None
    size: int           # FMI 3 array variables: their elements
    lo: float
    hi: float


def structure(path: Path):
    """(FMI major version, variables by ref, {initial unknown ref: declared refs or None})."""
    root = ET.fromstring(read_entry(path))
    v3 = root.get("fmiVersion").startswith("3")
    variables = {}
    for pos, v in enumerate(root.find("ModelVariables")):
        real = v if v3 else v.find("Real")
        if real is None or (v3 and v.tag != "Float64"):
            continue
        size = int(np.prod([int(d.get("start")) for d in v.findall("Dimension")] or [1]))
        vr = int(v.get("valueReference"))
        ref = vr if v3 else pos + 1
        variables[ref] = Var(ref, vr, v.get("name"), v.get("causality", "local"),
                             v.get("initial"), size, float(real.get("min", "-inf")),
                             float(real.get("max", "inf")))
    ms = root.find("ModelStructure")
    entries = ms.findall("InitialUnknown") if v3 else ms.findall("InitialUnknowns/Unknown")
    declared = {}
    for u in entries:
        ref = int(u.get("valueReference" if v3 else "index"))
        deps = u.get("dependencies")
        declared[ref] = None if deps is None else {int(d) for d in deps.split()}
    return (3 if v3 else 2), variables, declared


def knowns(variables: dict) -> list[Var]:
    """The knowns of Initialization Mode: inputs and variables with initial="exact"
    (a parameter's default initial)."""
    return [v for v in variables.values()
            if v.causality == "input"
            or v.initial == "exact" or (v.causality == "parameter" and v.initial is None)]


class Initialized:
    """One instance in Initialization Mode, read and written by value reference."""

    def __init__(self, path: Path, start_time: float = 0.0):
        self.fmu = open_fmu(path)
        self.v3 = self.fmu.fmi_major == 3
        self.inst = instantiate(self.fmu, "cs", name=path.stem)
        self.inst.setupExperiment(startTime=start_time)
        self.inst.enterInitializationMode()

    def get(self, v: Var) -> np.ndarray:
        if self.v3:
            return np.array(self.inst._fmu.getFloat64([v.vr], v.size))
        return np.array(self.inst.getReal([v.vr]))

    def set(self, v: Var, values) -> None:
        values = [float(x) for x in np.atleast_1d(values)]
        if self.v3:
            self.inst._fmu.setFloat64([v.vr], values)
        else:
            self.inst.setReal([v.vr], values)

    def close(self):
        self.inst.freeInstance()      # allowed in any state (Terminate is not, here)


def _random_point(inst: Initialized, variables, rng) -> dict:
    """Random inputs and start values (inside their bounds); parameters stay at their
    defaults, which the FMUs' checks accept."""
    point = {}
    for v in knowns(variables):
        if v.causality == "parameter":
            continue
        x = rng.uniform(0.5, 1.5, v.size) * rng.choice([-1.0, 1.0], v.size)
        point[v.ref] = np.clip(x, v.lo, v.hi)
        inst.set(v, point[v.ref])
    return point


def _moved(value: np.ndarray, v: Var, sign: float) -> np.ndarray:
    step = np.where(value != 0, 1e-3 * np.abs(value), 1e-3)
    out = value + sign * step
    return np.where((out < v.lo) | (out > v.hi), value - sign * step, out)


def check(path: Path, seed: int = 25) -> list[str]:
    """What the declared initial dependencies of `path` get wrong (empty: nothing)."""
    major, variables, declared = structure(path)
    problems = [f"{variables[r].name}: no dependencies attribute (FMI reads: depends on every "
                "known)" for r, d in declared.items() if d is None]
    if problems:
        return problems
    unknowns = [variables[r] for r in declared]
    rng = np.random.default_rng(seed)
    inst = Initialized(path)
    try:
        point = _random_point(inst, variables, rng)
        base = {u.ref: inst.get(u) for u in unknowns}
        for k in knowns(variables):
            value = inst.get(k)
            after = None
            for sign in (1.0, -1.0):
                try:
                    inst.set(k, _moved(value, k, sign))
                    after = {u.ref: inst.get(u) for u in unknowns}
                    break
                except Exception:      # a value the model cannot evaluate: the other side
                    inst.set(k, value)
            inst.set(k, value)
            if after is None:
                problems.append(f"{k.name}: no value near {value} can be evaluated")
                continue
            for u in unknowns:
                changed = not np.array_equal(after[u.ref], base[u.ref])
                says = k.ref in declared[u.ref]
                if changed and not says:
                    problems.append(f"{u.name} changes with {k.name}, which it does not declare")
                elif says and not changed and k.causality != "parameter":
                    problems.append(f"{u.name} declares {k.name}, but does not change with it")
        again = {u.ref: inst.get(u) for u in unknowns}
        assert all(np.array_equal(again[r], base[r]) for r in base), "restoring failed"
    finally:
        inst.close()
    time = next((v for v in variables.values() if v.causality == "independent"), None)
    if major == 3 and time is not None:        # time: a second instance, started later
        later = Initialized(path, START_SHIFT)
        try:
            for ref, x in point.items():
                later.set(variables[ref], x)
            for u in unknowns:
                if (not np.array_equal(later.get(u), base[u.ref])
                        and time.ref not in declared[u.ref]):
                    problems.append(f"{u.name} changes with the start time, which it does "
                                    "not declare")
        finally:
            later.close()
    return problems


@pytest.mark.parametrize("path", FMUS, ids=lambda p: f"{p.parent.name}-{p.stem}")
def test_initial_unknowns_declare_exactly_what_they_depend_on(path):
    problems = check(path)
    assert not problems, "\n".join(problems[:20])


def test_no_initial_unknown_of_body_or_mounts_makes_a_loop():
    """The quarter car's coupling outputs at initialization: the body's position and
    velocity depend on no input (only on their start values), so no loop runs through
    the body; the mount's force depends on the flange motion it is given."""
    for sub in ("", "fmi3"):
        _, variables, declared = structure(FMU_DIR / sub / "Body.fmu")
        name = {v.ref: v for v in variables.values()}
        deps = {variables[r].name: {name[d].name for d in ds} for r, ds in declared.items()}
        assert deps["s"] == {"mass.s"} and deps["v"] == {"mass.v"}
        assert deps["a"] == {"M", "f"}


@pytest.mark.parametrize("old, new, says", [
    # a on M and f: drop f
    (b'<Unknown index="6" dependencies="1 3" dependenciesKind="dependent dependent" />',
     b'<Unknown index="6" dependencies="1" dependenciesKind="dependent" />',
     "a changes with f, which it does not declare"),
    # s on its start value: add the input f
    (b'<Unknown index="4" dependencies="7" dependenciesKind="dependent" />\n      '
     b'<Unknown index="5"',
     b'<Unknown index="4" dependencies="3 7" dependenciesKind="dependent dependent" />\n'
     b'      <Unknown index="5"', "s declares f, but does not change with it"),
    # the attribute missing: "depends on every known"
    (b'<Unknown index="2" dependencies="1" dependenciesKind="dependent" />',
     b'<Unknown index="2" />', "mass.m: no dependencies attribute"),
])
def test_the_check_catches_a_false_declaration(tmp_path, old, new, says):
    """The check bites: Body.fmu with one InitialUnknowns entry made false."""
    md = read_entry(FMU_DIR / "Body.fmu")
    init = md[md.index(b"<InitialUnknowns>"):]
    assert old in init
    def edit(body):
        head, tail = body.split(b"<InitialUnknowns>")
        return head + b"<InitialUnknowns>" + tail.replace(old, new, 1)

    problems = check(edited_copy(FMU_DIR / "Body.fmu", tmp_path / "Body.fmu", edit))
    assert any(says in p for p in problems), problems
