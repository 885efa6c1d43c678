"""The FMU binaries of the other platforms compute bit for bit what the host binary
computes (issue #14).

Every checked-in FMU (fmus/*.fmu, FMI 2, and fmus/fmi3/*.fmu, FMI 3) is driven by one
small C importer, fmudriver.c, built with the FMUs' own zig for each platform: natively on
x86_64 Linux, under Wine for the Windows binaries (binaries/win64, binaries/x86_64-windows)
and under qemu-user for binaries/aarch64-linux.  fmpy cannot drive a Windows binary here.

Per FMU the driver runs Co-Simulation (a sine on every input, the declared velocity input
getting the exact derivative of its position input; FMI 2 input derivatives of order 1
and 2; outputs, output derivatives, directional derivatives w.r.t. inputs and states; an
FMU-state round trip that must replay identically) and Model Exchange (Heun integration
in the driver; derivatives, outputs, directional derivatives).  It prints each double as
its IEEE bits, so the platforms' texts must be equal.  All input values are computed here
and passed as bits, so the driver evaluates no sin() of its own.

Developer override: MOUNTFMI_PLATFORM_FMUS=<folder> tests the FMUs of another folder of the
same layout (<folder>/*.fmu, <folder>/fmi3/*.fmu), e.g. a fresh `python -m mountfmi build`
output, instead of the checked-in fmus/.
"""
from __future__ import annotations

import dataclasses
import math
import os
import struct
import time
import urllib.parse
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest

from mountfmi.export import package

FMU_ROOT = Path(os.environ.get("MOUNTFMI_PLATFORM_FMUS") or package.DEFAULT_OUT)
FMUS = ([("fmi2", p) for p in sorted(FMU_ROOT.glob("*.fmu"))]
        + [("fmi3", p) for p in sorted((FMU_ROOT / "fmi3").glob("*.fmu"))])
FMU_IDS = [f"{v}/{p.stem}" for v, p in FMUS]

HOST = {"fmi2": "linux64", "fmi3": "x86_64-linux"}
# (FMI version, binaries/ folder) -> platform of the driver that loads it
OTHERS = {("fmi2", "win64"): "x86_64-windows",
          ("fmi3", "x86_64-windows"): "x86_64-windows",
          ("fmi3", "aarch64-linux"): "aarch64-linux"}
SUFFIX = {"linux64": ".so", "win64": ".dll", "x86_64-linux": ".so",
          "x86_64-windows": ".dll", "aarch64-linux": ".so"}

# The experiment every FMU gets: 200 communication / Heun steps of 1 ms.
STEPS, H = 200, 1e-3
JACOBIAN_AT = (1, STEPS // 2, STEPS)
SNAPSHOT_AT, REPLAY = STEPS // 3, 10


def bits(x: float) -> str:
    return struct.pack(">d", x).hex()


def unbits(s: str) -> float:
    return struct.unpack(">d", bytes.fromhex(s))[0]


# ---- what the driver needs from a modelDescription ----------------------------------------

@dataclasses.dataclass
class Spec:
    key: str                   # "fmi2/SeriesMount"
    fmu: Path
    version: int
    identifier: str
    token: str
    tolerance: float
    parameters: list[int]      # parameters and calculated parameters
    inputs: list[tuple[str, int, str]]   # name, vr, unit
    outputs: list[tuple[str, int]]
    states: list[tuple[str, int]]
    derivatives: list[int]
    pairs: dict[str, str]      # position input -> its velocity input
    input_order: int           # FMI 2 input derivatives set per step (0..2)
    output_order: int          # output derivatives read per step (0..1)
    parameter_values: int | None = None   # FMI 3 array parameters: their elements in all


def read_spec(version: str, fmu: Path) -> Spec:
    root = ET.fromstring(zipfile.ZipFile(fmu).read("modelDescription.xml"))
    cs = root.find("CoSimulation")
    ann = root.find(".//Tool[@name='MountFMI']/Interface" if version == "fmi2"
                    else ".//Annotation[@type='MountFMI']/Interface")
    pairs = {p.get("input"): p.get("derivative") for p in ann.iter("InputDerivative")}
    svs = list(root.find("ModelVariables"))
    if version == "fmi2":
        def attrs(v):
            return {**v.attrib, **v.find("Real").attrib}
        order = min(2, int(ann.get("maxInputDerivativeOrder", "1"))) \
            if cs.get("canInterpolateInputs") == "true" else 0
        der_vars = [svs[int(u.get("index")) - 1]
                    for u in root.findall("ModelStructure/Derivatives/Unknown")]
        state_vars = [svs[int(attrs(d)["derivative"]) - 1] for d in der_vars]
        token = root.get("guid")
    else:
        def attrs(v):
            return v.attrib
        order = 0   # FMI 3 has no input derivatives
        by_vr = {int(v.get("valueReference")): v for v in svs}
        der_vars = [by_vr[int(u.get("valueReference"))]
                    for u in root.findall("ModelStructure/ContinuousStateDerivative")]
        state_vars = [by_vr[int(d.get("derivative"))] for d in der_vars]
        token = root.get("instantiationToken")
    vs = [attrs(v) for v in svs]
    sizes = [math.prod(int(d.get("start")) for d in v.findall("Dimension")) for v in svs
             if v.get("causality") in ("parameter", "calculatedParameter")]
    experiment = root.find("DefaultExperiment")
    return Spec(
        key=f"{version}/{fmu.stem}", fmu=fmu, version=int(version[-1]),
        identifier=cs.get("modelIdentifier"), token=token,
        tolerance=float(experiment.get("tolerance", "1e-6")),
        parameters=[int(v["valueReference"]) for v in vs
                    if v.get("causality") in ("parameter", "calculatedParameter")],
        inputs=[(v["name"], int(v["valueReference"]), v.get("unit", ""))
                for v in vs if v.get("causality") == "input"],
        outputs=[(v["name"], int(v["valueReference"])) for v in vs
                 if v.get("causality") == "output"],
        states=[(v.get("name"), int(v.get("valueReference"))) for v in state_vars],
        derivatives=[int(v.get("valueReference")) for v in der_vars],
        pairs=pairs, input_order=order,
        output_order=min(1, int(cs.get("maxOutputDerivativeOrder", "0"))),
        parameter_values=sum(sizes) if sum(sizes) != len(sizes) else None)


def input_grid(spec: Spec, steps: int = STEPS, h: float = H) -> list[list[float]]:
    """Rows t, u[nu], du[nu], ddu[nu] for grid points 0..steps.  Each position input (and
    each input without a declared derivative) gets its own sine; a velocity input gets the
    exact derivative of its position's sine.  du, ddu: first and second time derivatives."""
    names = [n for n, _, _ in spec.inputs]
    velocity_of = {v: p for p, v in spec.pairs.items()}
    signals = {}   # name -> (amplitude, omega, phase, derivative order of the sine)
    for g, (name, _, unit) in enumerate(i for i in spec.inputs if i[0] not in velocity_of):
        amplitude = {"m": 0.01, "N": 50.0}.get(unit, 1.0) / (1 + g)
        signals[name] = (amplitude, 2 * math.pi * (1.5 + 0.8 * g), 0.4 * g, 0)
    for v, p in velocity_of.items():
        signals[v] = (*signals[p][:3], 1)
    def derivative(name, m, t):   # m-th derivative of A sin(w t + phi)
        a, w, phi, base = signals[name]
        m += base
        x = w * t + phi
        return a * w ** m * (math.sin(x), math.cos(x), -math.sin(x), -math.cos(x))[m % 4]

    return [[k * h] + [derivative(n, d, k * h) for d in range(3) for n in names]
            for k in range(steps + 1)]


def resource_location(spec: Spec, folder: str) -> str:
    """What an importer passes for the FMU's resources/ folder as the platform sees it
    (Platform.path): FMI 2 a percent-encoded file: URI, FMI 3 the path with a separator."""
    if spec.version == 3:
        return folder + ("\\" if folder.startswith("Z:") else "/")
    return "file:///" + urllib.parse.quote(folder.replace("\\", "/").lstrip("/"), safe="/:")


def job_text(spec: Spec, library: str, grid: list[list[float]] | None = None,
             resources: str | None = None) -> str:
    grid = grid or input_grid(spec)
    lines = [f"fmu {spec.key}", f"version {spec.version}", f"library {library}",
             f"token {spec.token}", f"tolerance {bits(spec.tolerance)}"]
    if resources:   # the table source reads resources/table.csv
        lines.append(f"resources {resource_location(spec, resources)}")
    for key, vrs in (("parameters", spec.parameters), ("inputs", [i[1] for i in spec.inputs]),
                     ("outputs", [o[1] for o in spec.outputs]),
                     ("states", [s[1] for s in spec.states]), ("derivatives", spec.derivatives)):
        lines.append(" ".join([key, str(len(vrs)), *map(str, vrs)]))
        if key == "parameters" and spec.parameter_values is not None:
            lines.append(f"parametervalues {spec.parameter_values}")
    lines += [f"inputorder {spec.input_order}", f"outputorder {spec.output_order}",
              " ".join(["jacobian", str(len(JACOBIAN_AT)), *map(str, JACOBIAN_AT)]),
              f"snapshot {SNAPSHOT_AT} {REPLAY}", f"grid {len(grid) - 1}"]
    lines += ["p " + " ".join(map(bits, row)) for row in grid]
    lines.append("run")
    return "\n".join(lines) + "\n"


def split_blocks(stdout: str) -> dict[str, str]:
    """The driver's output per job: "fmu KEY fmiN" ... "end KEY" (or up to the next job)."""
    blocks: dict[str, list[str]] = {}
    current = None
    for line in stdout.splitlines():
        if line.startswith("fmu "):
            current = line.split()[1]
            blocks[current] = []
        if current is not None:
            blocks[current].append(line)
    return {k: "\n".join(v) + "\n" for k, v in blocks.items()}


# ---- session data: FMUs extracted, one driver run per platform -----------------------------

@pytest.fixture(scope="module")
def specs() -> dict[str, Spec]:
    if not FMUS:
        pytest.fail(f"no FMUs in {FMU_ROOT}", pytrace=False)
    return {f"{v}/{p.stem}": read_spec(v, p) for v, p in FMUS}


@pytest.fixture(scope="module")
def extracted(specs, tmp_path_factory) -> dict[str, Path]:
    """key -> folder of the unzipped FMU."""
    root = tmp_path_factory.mktemp("platform-fmus")
    out = {}
    for key, spec in specs.items():
        with zipfile.ZipFile(spec.fmu) as z:
            z.extractall(root / key)
        out[key] = root / key
    return out


def binary(spec: Spec, folder: Path, platform_dir: str) -> Path:
    return folder / "binaries" / platform_dir / (spec.identifier + SUFFIX[platform_dir])


@dataclasses.dataclass
class Run:
    blocks: dict[str, str]
    returncode: int
    stderr: str
    seconds: float
    missing: dict[str, str]   # key -> binaries/ entry missing from the FMU


def run_platform(platform, jobs: list[tuple[Spec, Path, str]], workdir: Path, name: str) -> Run:
    """One driver process for all (spec, extracted folder, binaries/ folder) jobs."""
    text, missing = [], {}
    for spec, folder, bdir in jobs:
        lib = binary(spec, folder, bdir)
        if lib.is_file():
            res = folder / "resources"
            text.append(job_text(spec, platform.path(lib),
                                 resources=platform.path(res) if res.is_dir() else None))
        else:
            missing[spec.key] = f"binaries/{bdir}/{lib.name}"
    jobfile = workdir / f"jobs-{name}.txt"
    jobfile.write_text("".join(text))
    t0 = time.perf_counter()
    proc = platform.run(jobfile)
    return Run(split_blocks(proc.stdout), proc.returncode, proc.stderr,
               time.perf_counter() - t0, missing)


@pytest.fixture(scope="module")
def workdir(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("platform-jobs")


@pytest.fixture(scope="module")
def host_run(host_platform, specs, extracted, workdir) -> Run:
    jobs = [(s, extracted[k], HOST[k.split("/")[0]]) for k, s in specs.items()]
    return run_platform(host_platform, jobs, workdir, "host")


def shared(tmp_path_factory, name: str, compute) -> Run:
    """compute() once per test session, also under pytest-xdist: its workers share the
    parent of their temp folders, the first one runs the driver, the others read its result
    (one Wine boot, not one per worker)."""
    if not os.environ.get("PYTEST_XDIST_WORKER"):
        return compute()
    import fcntl
    import json
    root = tmp_path_factory.getbasetemp().parent
    result = root / f"platform-run-{name}.json"
    with open(root / f"platform-run-{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if result.exists():
            return Run(**json.loads(result.read_text()))
        run = compute()
        result.write_text(json.dumps(dataclasses.asdict(run)))
        return run


@pytest.fixture(scope="module")
def other_runs(request, specs, extracted, workdir, tmp_path_factory):
    """platform name -> Run, started on first use (Wine boots its prefix then)."""
    runs: dict[str, Run] = {}

    def compute(platform_name: str) -> Run:
        fixture = {"x86_64-windows": "wine_platform",
                   "aarch64-linux": "aarch64_platform"}[platform_name]
        platform = request.getfixturevalue(fixture)
        jobs = [(s, extracted[k], bdir) for k, s in specs.items()
                for (v, bdir), p in OTHERS.items() if p == platform_name and k.startswith(v)]
        return run_platform(platform, jobs, workdir, platform_name)

    def get(platform_name: str) -> Run:
        if platform_name not in runs:
            runs[platform_name] = shared(tmp_path_factory, platform_name,
                                         lambda: compute(platform_name))
        return runs[platform_name]

    return get


# ---- comparing ---------------------------------------------------------------------------

def ulps(a: float, b: float) -> int:
    def ordered(x):
        i = struct.unpack("<q", struct.pack("<d", x))[0]
        return i if i >= 0 else -(i & 0x7FFFFFFFFFFFFFFF)
    return abs(ordered(a) - ordered(b))


def value_names(spec: Spec, mode: str, what: str) -> list[str]:
    ins = [n for n, _, _ in spec.inputs]
    outs = [n for n, _ in spec.outputs]
    xs = [n for n, _ in spec.states]
    if what in ("y", "dy"):
        return [("d/dt " if what == "dy" else "") + n for n in outs]
    if what == "x":
        return xs
    if what == "dx":
        return [f"der({n})" for n in xs]
    if what == "J":
        unknowns, knowns = (outs, ins + xs) if mode == "cs" else \
            ([f"der({n})" for n in xs] + outs, xs + ins)
        return [f"d {u} / d {k}" for k in knowns for u in unknowns]
    return [f"parameter vr {vr}" for vr in spec.parameters] if what == "p" else []


def describe_difference(spec: Spec, host: str, other: str, limit: int = 12) -> str:
    """The differing values, named: which variable, host and other value, distance in ulps."""
    out, first = [], None
    hl, ol = host.splitlines(), other.splitlines()
    for i, (a, b) in enumerate(zip(hl, ol)):
        if a == b:
            continue
        ta, tb = a.split(), b.split()
        if first is None:
            first = a
        if len(ta) != len(tb) or ta[:3] != tb[:3] or len(ta) < 3:
            out.append(f"  line {i + 1}: host {a!r} vs {b!r}")
        else:
            names = value_names(spec, ta[0], ta[2])
            for j, (x, y) in enumerate(zip(ta[3:], tb[3:])):
                if x != y:
                    fx, fy = unbits(x), unbits(y)
                    name = names[j] if j < len(names) else f"value {j}"
                    rel = abs(fx - fy) / max(abs(fx), 1e-300)
                    out.append(f"  {ta[0]} step {ta[1]} {name}: host {fx!r} vs {fy!r} "
                               f"({ulps(fx, fy)} ulp, rel {rel:.1e})")
        if len(out) >= limit:
            break
    if len(hl) != len(ol):
        out.append(f"  host has {len(hl)} lines, the other run {len(ol)}")
    ndiff = sum(a != b for a, b in zip(hl, ol))
    return f"{ndiff} of {len(hl)} lines differ, first: {first!r}\n" + "\n".join(out[:limit])


def block_of(run: Run, key: str, what: str) -> str:
    if key in run.missing:
        pytest.fail(f"{key}: the FMU has no {run.missing[key]} (rebuild the FMUs with all "
                    "platforms: python -m mountfmi build)", pytrace=False)
    block = run.blocks.get(key)
    if block is None:
        pytest.fail(f"{key}: no output from the {what} driver (exit code {run.returncode} "
                    f"after {run.seconds:.1f} s); "
                    f"stderr:\n{run.stderr[-2000:]}", pytrace=False)
    fails = [line for line in block.splitlines() if line.startswith("FAIL")]
    assert not fails, f"{key} on {what}:\n" + "\n".join(fails)
    assert block.rstrip().endswith(f"end {key}"), f"{key} on {what}: output incomplete"
    return block


CASES = [pytest.param(key, other, id=f"{key}-{bdir}")
         for key in FMU_IDS for (v, bdir), other in OTHERS.items() if key.startswith(v + "/")]


@pytest.mark.slow
@pytest.mark.parametrize("key, platform_name", CASES)
def test_binary_matches_host_bit_for_bit(key, platform_name, specs, host_run, other_runs):
    """Windows (Wine) and aarch64 Linux (qemu) binaries: the driver's whole text -- CS and
    ME outputs, output derivatives, Jacobians, parameters -- equals the host binary's."""
    host = block_of(host_run, key, "x86_64-linux")
    run = other_runs(platform_name)
    other = block_of(run, key, platform_name)
    if other != host:
        pytest.fail(f"{key}: the {platform_name} binary differs from the x86_64-linux one: "
                    + describe_difference(specs[key], host, other), pytrace=False)


# ---- the driver drives the FMU as fmpy does -----------------------------------------------

def fmpy_cs_text(spec: Spec, folder: Path) -> str:
    """The driver's CS lines, from the same calls made through fmpy on the host binary."""
    from fmpy.fmi2 import FMU2Slave
    from fmpy.fmi3 import FMU3Slave
    grid = input_grid(spec)
    nu = len(spec.inputs)
    uvr = [i[1] for i in spec.inputs]
    yvr = [o[1] for o in spec.outputs]
    known = uvr + [s[1] for s in spec.states]
    lines = []

    def put(k, what, values):
        lines.append(" ".join([f"cs {k} {what}", *map(bits, values)]))

    cls = FMU2Slave if spec.version == 2 else FMU3Slave
    fmu = cls(guid=spec.token, unzipDirectory=str(folder), modelIdentifier=spec.identifier,
              instanceName=spec.key)
    fmu.instantiate()
    if spec.version == 2:
        fmu.setupExperiment(tolerance=spec.tolerance, startTime=grid[0][0])
        fmu.enterInitializationMode()
        get, set_ = fmu.getReal, fmu.setReal
    else:
        fmu.enterInitializationMode(tolerance=spec.tolerance, startTime=grid[0][0])
        get, set_ = fmu.getFloat64, fmu.setFloat64
    fmu.exitInitializationMode()

    def step(k):
        row = grid[k]
        if nu:
            set_(uvr, row[1:1 + nu])
            for o in range(1, spec.input_order + 1):
                fmu.setRealInputDerivatives(uvr, [o] * nu, row[1 + o * nu:1 + (o + 1) * nu])
        fmu.doStep(grid[k][0], grid[k + 1][0] - grid[k][0])
        y = get(yvr)
        if spec.output_order < 1:
            return y, None
        if spec.version == 2:
            return y, fmu.getRealOutputDerivatives(yvr, [1] * len(yvr))
        return y, fmu.getOutputDerivatives(yvr, [1] * len(yvr))

    put(0, "p", get(spec.parameters) if spec.parameter_values is None
        else fmu.getFloat64(spec.parameters, spec.parameter_values))
    put(0, "y", get(yvr))
    state, record = None, []
    for k in range(len(grid) - 1):
        if k == SNAPSHOT_AT:
            state = fmu.getFMUstate() if spec.version == 2 else fmu.getFMUState()
        y, dy = step(k)
        put(k + 1, "y", y)
        if dy is not None:
            put(k + 1, "dy", dy)
        if k + 1 in JACOBIAN_AT:
            columns = []
            for vr in known:
                if spec.version == 2:
                    columns += fmu.getDirectionalDerivative(yvr, [vr], [1.0])
                else:
                    columns += fmu.getDirectionalDerivative(yvr, [vr], [1.0], len(yvr))
            put(k + 1, "J", columns)
        if SNAPSHOT_AT <= k < SNAPSHOT_AT + REPLAY:
            record.append((y, dy))
        if k == SNAPSHOT_AT + REPLAY - 1:   # as the driver: replay from the FMU state
            (fmu.setFMUstate if spec.version == 2 else fmu.setFMUState)(state)
            replayed = [step(i) for i in range(SNAPSHOT_AT, k + 1)]
            assert [[list(map(bits, v or [])) for v in r] for r in replayed] == \
                [[list(map(bits, v or [])) for v in r] for r in record]
            (fmu.freeFMUstate if spec.version == 2 else fmu.freeFMUState)(state)
            lines.append(f"cs {k + 1} replay {REPLAY} steps from {SNAPSHOT_AT} identical")
    fmu.terminate()
    fmu.freeInstance()
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("key", ["fmi2/SeriesMount", "fmi2/QuarterCarTypeII",
                                 "fmi3/SeriesMount", "fmi3/QuarterCarTypeII",
                                 "fmi3/BaseRandom"])   # FMI 3 array parameters
def test_driver_calls_match_fmpy(key, specs, extracted, host_run):
    """The host driver's Co-Simulation numbers equal an independent fmpy run of the same
    binary with the same calls: the driver drives the FMUs correctly."""
    if key not in specs:
        pytest.fail(f"{key} is not among the FMUs in {FMU_ROOT}", pytrace=False)
    block = block_of(host_run, key, "x86_64-linux")
    driver_cs = "".join(line + "\n" for line in block.splitlines() if line.startswith("cs "))
    fmpy_cs = fmpy_cs_text(specs[key], extracted[key])
    assert driver_cs == fmpy_cs, describe_difference(specs[key], fmpy_cs, driver_cs)


# ---- the comparison can fail ---------------------------------------------------------------

def test_one_bit_of_one_input_changes_the_text(specs, extracted, host_platform, workdir):
    """Changing one input value in its last bit changes the driver's output text, and
    nothing before the steps that use it: the comparison above sees single-ulp differences."""
    key = "fmi2/SeriesMount" if "fmi2/SeriesMount" in specs else \
        next(k for k, s in specs.items() if s.inputs)
    spec = specs[key]
    grid = input_grid(spec)
    names = [n for n, _, _ in spec.inputs]
    k, i = 20, 1 + (names.index("s_b") if "s_b" in names else 0)   # u[i] at grid point k
    perturbed = [row[:] for row in grid]
    perturbed[k][i] = struct.unpack("<d", struct.pack("<q", struct.unpack(
        "<q", struct.pack("<d", grid[k][i]))[0] ^ 1))[0]
    assert ulps(perturbed[k][i], grid[k][i]) == 1
    lib = host_platform.path(binary(spec, extracted[key], HOST[key.split("/")[0]]))
    jobfile = workdir / "jobs-one-bit.txt"
    jobfile.write_text(job_text(spec, lib, grid) + job_text(spec, lib, perturbed))
    proc = host_platform.run(jobfile)
    assert proc.returncode == 0 and "FAIL" not in proc.stdout, proc.stdout[-2000:]
    start = proc.stdout.index(f"fmu {key}", 1)
    original, changed = proc.stdout[:start], proc.stdout[start:]
    assert original != changed
    report = describe_difference(spec, original, changed)
    first = next(a for a, b in zip(original.splitlines(), changed.splitlines()) if a != b)
    mode, step = first.split()[:2]
    # CS step k -> k + 1 is the first to use grid point k; ME evaluates at grid point k
    assert int(step) >= (k + 1 if mode == "cs" else k), report
    assert f"{mode} step {step} " in report
    if key == "fmi2/SeriesMount":   # s_b changes f_a, f_b at once (s_a, v_a, v_b: in ME only)
        assert first.startswith(f"cs {k + 1} y "), report


def test_driver_reports_a_failing_call(specs, extracted, host_platform, workdir):
    """A non-OK status is a FAIL line naming the function and the FMU's log message, and a
    non-zero exit code (here: a wrong GUID / instantiation token)."""
    key = next(iter(specs))
    spec = dataclasses.replace(specs[key], token="{00000000-0000-0000-0000-000000000000}")
    lib = host_platform.path(binary(spec, extracted[key], HOST[key.split("/")[0]]))
    jobfile = workdir / "jobs-wrong-token.txt"
    jobfile.write_text(job_text(spec, lib))
    proc = host_platform.run(jobfile)
    assert proc.returncode == 1
    fails = [line for line in proc.stdout.splitlines() if line.startswith("FAIL")]
    instantiate = "fmi2Instantiate" if spec.version == 2 else "fmi3InstantiateCoSimulation"
    assert fails, proc.stdout[-2000:]
    assert fails[0].startswith(f"FAIL {key} cs step -1: {instantiate} returned Error"), fails
    assert "last log message: (none)" not in fails[0], fails[0]
