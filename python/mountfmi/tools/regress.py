"""`python -m mountfmi regress FMU_DIR`: check imported or rebuilt FMUs against the
cross-check references, from any CI.

Every `*.fmu` under FMU_DIR, subfolders included (so `fmus` covers `fmus/fmi3/` too), is
matched to its reference by its model identifier (the modelDescription's Co-Simulation
one, else Model Exchange), not by its file name: `<id>_ref.csv`, `<id>_ref.opt` and, when
it has inputs, `<id>_in.csv` in --references (default tests/regression/references).  FMI 2
and FMI 3 builds of one model share that reference: they give the same results.  Each FMU
is loaded through `fmu.open_fmu` (the harness's safety checks) and run and compared by
`regression.compare`: fmpy's simulate_fmu on the reference's inputs and options, the tube
|y - y_ref| <= RTOL (max y_ref - min y_ref) + ATOL at every sample.

Everything that is input is checked before any FMU runs -- the folders, that each FMU
loads, has a reference that reads and that drives all its inputs, that the report and plot
paths can be written -- and any problem is one line on stderr, exit 2, nothing written.
Then exit 0 when every FMU is inside its tube, 1 when one is outside or fails to
simulate.  --junit writes one testsuite, one testcase per FMU (a failure names each
variable outside, with time and deviation), atomically; each failure also gets a figure
of result, reference and tube in --plots (default: `<report stem>-plots/` beside the
report).
"""
from __future__ import annotations

import contextlib
import dataclasses
import datetime
import socket
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

from .. import fmu
from . import regression

__all__ = ["Case", "Outcome", "find_fmus", "prepare", "run", "junit", "write_junit",
           "register_cli", "RegressInputError"]


class RegressInputError(ValueError):
    """Input that cannot be checked (a broken FMU, a missing reference...): exit 2."""


@dataclasses.dataclass
class Case:
    name: str          # the FMU's path below FMU_DIR, without .fmu: the testcase name
    path: Path
    model: str         # model identifier = reference name
    fmi: str           # "2.0" or "3.0"
    unzipdir: Path     # checked and extracted by fmu.open_fmu
    ref_dir: Path


@dataclasses.dataclass
class Outcome:
    case: Case
    deviations: list   # of regression.Deviation; empty: inside the tube
    rel_out: float | None   # fmpy.util.validate_result's (coarser) figure
    seconds: float
    error: str | None = None   # the simulation failed
    plot: Path | None = None

    @property
    def ok(self) -> bool:
        return self.error is None and not self.deviations


def find_fmus(folder: Path) -> list[Path]:
    """Every .fmu file under `folder`, subfolders included, in a stable order."""
    return sorted((p for p in Path(folder).rglob("*.fmu") if p.is_file()),
                  key=lambda p: p.relative_to(folder).as_posix())


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def prepare(fmu_dir: Path, ref_dir: Path) -> list[Case]:
    """The FMUs under `fmu_dir`, each loaded and with its reference; RegressInputError
    naming every FMU that cannot be checked."""
    fmu_dir, ref_dir = Path(fmu_dir), Path(ref_dir)
    if not fmu_dir.is_dir():
        raise RegressInputError(f"FMU_DIR {fmu_dir} is not a folder")
    if not ref_dir.is_dir():
        raise RegressInputError(f"--references {ref_dir} is not a folder")
    paths = find_fmus(fmu_dir)
    if not paths:
        raise RegressInputError(f"no .fmu file in {fmu_dir} (nor in its subfolders)")
    cases, problems = [], []
    for path in paths:
        rel = path.relative_to(fmu_dir).as_posix()
        try:
            loaded = fmu.open_fmu(path, need="any")
        except fmu.FMUError as exc:
            msg = _one_line(exc)
            problems.append(rel + msg[len(path.name):] if msg.startswith(path.name)
                            else f"{rel}: {msg}")
            continue
        md = loaded.md
        model = (md.coSimulation or md.modelExchange).modelIdentifier
        try:
            ref = regression.read_reference(model, ref_dir)
        except (FileNotFoundError, ValueError) as exc:
            problems.append(f"{rel} (model {model}): {_one_line(exc)}")
            continue
        missing = regression.undriven_inputs(md, ref)
        if missing:
            problems.append(f"{rel} (model {model}): {model}_in.csv in {ref_dir} has no "
                            f"column for the input(s) {', '.join(missing)}")
            continue
        cases.append(Case(rel[:-len(".fmu")], path, model, md.fmiVersion, loaded.unzipdir,
                          ref_dir))
    if problems:
        raise RegressInputError(f"cannot check {len(problems)} of {len(paths)} FMUs: "
                                + "; ".join(problems))
    return cases


def run(cases: list[Case], plot_dir: Path | None = None, log=print) -> list[Outcome]:
    """Simulate and compare every case (a failed simulation is an outcome, not a raise)."""
    out = []
    for c in cases:
        t0 = time.perf_counter()
        plot_name = c.name.replace("/", "_")
        if plot_dir is not None:   # a figure in plot_dir is always one of this run's
            with contextlib.suppress(OSError):
                (Path(plot_dir) / f"{plot_name}_regression.png").unlink(missing_ok=True)
        try:
            found, rel_out = regression.compare(c.unzipdir, c.ref_dir, plot_dir=plot_dir,
                                                model=c.model, plot_name=plot_name)
            o = Outcome(c, found, float(rel_out), time.perf_counter() - t0)
            figure = Path(plot_dir) / f"{plot_name}_regression.png" if plot_dir else None
            if found and figure is not None and figure.is_file():   # none if nothing to draw
                o.plot = figure
        except Exception as exc:  # noqa: BLE001 - fmpy and the FMU raise many kinds
            first = _one_line(exc) or type(exc).__name__
            o = Outcome(c, [], None, time.perf_counter() - t0, error=first)
        out.append(o)
        if log:
            log(_summary_line(o))
    return out


def _summary_line(o: Outcome) -> str:
    if o.error:
        return f"ERROR {o.case.name}: the simulation failed: {o.error}"
    if not o.deviations:
        return f"   ok {o.case.name} ({o.seconds:.2f} s)"
    more = f" (and {len(o.deviations) - 1} more)" if len(o.deviations) > 1 else ""
    where = f"; plot {o.plot}" if o.plot else ""
    return f" FAIL {o.case.name}: {o.deviations[0]}{more}{where}"


def junit(outcomes: list[Outcome], suite: str = "mountfmi regress") -> ET.ElementTree:
    """One testsuite, one testcase per FMU: <failure> for a result outside its tube,
    <error> for a simulation that failed."""
    failures = sum(1 for o in outcomes if o.error is None and o.deviations)
    errors = sum(1 for o in outcomes if o.error is not None)
    seconds = f"{sum(o.seconds for o in outcomes):.3f}"
    root = ET.Element("testsuites", name=suite, tests=str(len(outcomes)),
                      failures=str(failures), errors=str(errors), time=seconds)
    ts = ET.SubElement(root, "testsuite", name=suite, tests=str(len(outcomes)),
                       failures=str(failures), errors=str(errors), skipped="0", time=seconds,
                       timestamp=datetime.datetime.now(datetime.timezone.utc)
                       .isoformat(timespec="seconds"), hostname=socket.gethostname())
    props = ET.SubElement(ts, "properties")
    refs = sorted({str(o.case.ref_dir) for o in outcomes})
    for name, value in (("references", ", ".join(refs)), ("rtol", repr(regression.RTOL)),
                        ("atol", repr(regression.ATOL))):
        ET.SubElement(props, "property", name=name, value=value)
    for o in outcomes:
        c = o.case
        tc = ET.SubElement(ts, "testcase", classname=f"regress.fmi{c.fmi.split('.')[0]}",
                           name=c.name, file=c.path.as_posix(), time=f"{o.seconds:.3f}")
        if o.error is not None:
            ET.SubElement(tc, "error", message=f"the simulation failed: {o.error}",
                          type="SimulationError").text = o.error
        elif o.deviations:
            more = f" (and {len(o.deviations) - 1} more)" if len(o.deviations) > 1 else ""
            lines = [str(d) for d in o.deviations] + ([f"plot: {o.plot}"] if o.plot else [])
            ET.SubElement(tc, "failure", message=f"{o.deviations[0]}{more}",
                          type="ToleranceTube").text = "\n".join(lines)
        info = [f"model {c.model}, FMI {c.fmi}, reference {c.ref_dir / (c.model + '_ref.csv')}"]
        if o.rel_out is not None:
            info.append(f"fmpy.util.validate_result: {o.rel_out:g} of the samples outside its band")
        ET.SubElement(tc, "system-out").text = "\n".join(info)
    tree = ET.ElementTree(root)
    ET.indent(tree)
    return tree


def write_junit(path: Path, outcomes: list[Outcome]) -> Path:
    """The JUnit report, complete or not at all (temporary file, then os.replace)."""
    from ..atomic import atomic_path
    with atomic_path(path, mkdir=True) as tmp:
        junit(outcomes).write(tmp, encoding="utf-8", xml_declaration=True)
    return Path(path)


def _writable(target: Path, what: str, folder: bool) -> None:
    """RegressInputError unless `target` (a file, or a folder if `folder`) can be created
    or written: tried in the nearest existing folder, which is left as it was."""
    import os
    import tempfile
    if target.exists() and target.is_dir() != folder:
        raise RegressInputError(f"{what} {target} is {'a file' if folder else 'a folder'}")
    base = target if folder else target.parent
    while not base.exists() and base != base.parent:
        base = base.parent
    if not base.is_dir():
        raise RegressInputError(f"{what} {target}: {base} is not a folder")
    try:
        fd, probe = tempfile.mkstemp(prefix=".regress-probe-", dir=str(base))
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise RegressInputError(f"{what} {target} cannot be written: "
                                f"{exc.strerror or exc}") from None


def register_cli(sub):
    from ..cli import VERBS
    p = sub.add_parser("regress", help=VERBS["regress"].help,
                       description="Simulate every .fmu under FMU_DIR (subfolders included) "
                                   "with fmpy on the inputs and options of its reference "
                                   "(<model identifier>_ref.csv, _ref.opt, _in.csv in "
                                   "--references) and check every output against the "
                                   "reference's tolerance tube. Exit 0: all inside; 1: one "
                                   "outside or a simulation failed; 2: bad input (a folder, "
                                   "an FMU that does not load, a missing reference, an "
                                   "unwritable report), one line on stderr, nothing written. "
                                   "Example: python -m mountfmi regress fmus --junit "
                                   "ci-output/regress.xml")
    p.add_argument("fmu_dir", metavar="FMU_DIR", nargs="?", default=None,
                   help="folder of the FMUs to check (FMI 2 and/or 3; subfolders too; "
                        "default: the project's own FMUs, which an installed package carries)")
    p.add_argument("--references", default=str(regression.REFERENCE_DIR), metavar="DIR",
                   help=f"folder of the cross-check references (default {regression.REFERENCE_DIR})")
    p.add_argument("--junit", default=None, metavar="FILE",
                   help="write a JUnit XML report: one testcase per FMU (default: none)")
    p.add_argument("--plots", default=None, metavar="DIR",
                   help="folder for a figure of each failure: result, reference and tube "
                        "(default: <report stem>-plots/ beside the --junit report; without "
                        "--junit, no figures)")
    p.set_defaults(func=_cmd)


def _cmd(args) -> int:
    from ..cli import UsageError

    junit_path = Path(args.junit) if args.junit else None
    plot_dir = (Path(args.plots) if args.plots else
                junit_path.with_name(junit_path.stem + "-plots") if junit_path else None)
    t0 = time.perf_counter()
    try:
        if junit_path is not None:
            _writable(junit_path, "--junit", folder=False)
        if plot_dir is not None:
            _writable(plot_dir, "--plots", folder=True)
        fmu_dir = Path(args.fmu_dir) if args.fmu_dir is not None else regression.FMU_DIR
        cases = prepare(fmu_dir, Path(args.references))
    except RegressInputError as exc:
        raise UsageError(f"regress: {exc}") from None
    outcomes = run(cases, plot_dir)
    bad = [o for o in outcomes if not o.ok]
    errors = sum(1 for o in bad if o.error)
    if junit_path is not None:
        write_junit(junit_path, outcomes)
    summary = (f"regress: {len(outcomes)} FMUs, {len(outcomes) - len(bad)} inside the tube, "
               f"{len(bad) - errors} outside, {errors} failed to simulate "
               f"({time.perf_counter() - t0:.1f} s)")
    if junit_path is not None:
        summary += f"; JUnit report {junit_path}"
    print(summary)
    if bad:
        print(f"regress: {len(bad)} of {len(outcomes)} FMUs do not reproduce their reference: "
              + ", ".join(o.case.name for o in bad), file=sys.stderr)
    return 1 if bad else 0
