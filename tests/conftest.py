"""The quick tier: `pytest --quick` (what `bash ci/test.sh --quick` passes on).

The whole suite is what CI and the README's test command run. The quick tier is for the
edit loop, in about three minutes on the 2-core machine: each package's unit tests
(QUICK, one or two files a package), and of every parametrised test there only the
cases of one FMU of every kind, one mount and one method per assembly. It leaves out
what makes the suite long: rebuilding every FMU, running the binaries under Wine and
qemu, fuzzing, killing sweeps, the command line and the exporter's catalogue checks in
subprocesses and library copies, a copy of the repository with new mounts.
"""
from __future__ import annotations

import json
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

#: The files of the quick tier: each package's unit tests.
QUICK = {
    # the core flow
    "tests/test_closedform.py", "tests/test_mounts.py", "tests/test_excitation.py",
    "tests/test_estimate.py", "tests/test_fmu_loading.py", "tests/test_report.py",
    "tests/test_validity.py", "tests/test_experiment.py", "tests/test_layout.py",
    "tests/test_docs.py",
    # the studies
    "tests/vehicle/test_static.py", "tests/vehicle/test_twomass.py", "tests/rig/test_measured.py",
    "tests/rig/test_fit.py",
    # the exporter and its runtime
    "tests/export/test_structure.py", "tests/export/test_frontend.py",
    "tests/export/test_transfer.py", "tests/export/test_fmus.py",
    # co-simulation
    "tests/cosim/test_cosim_assembly.py", "tests/cosim/test_cosim_master.py",
    "tests/cosim/test_cosim_ssp.py", "tests/cosim/test_sources.py",
    # the library, the interfaces, the references, the platforms
    "tests/modelica/test_library.py", "tests/interop/test_interop_docs.py",
    "tests/interop/test_generic_importer.py", "tests/regression/test_references.py",
    "tests/platforms/test_platform_binaries.py",
}
#: One FMU of every kind (force element, quarter car, body, source, two-mass car, rig).
FMUS = {"SeriesMount", "QuarterCarSeries", "Body", "BaseExcitation",
        "TwoMassQuarterCarSeries", "RigSeries"}
MOUNTS = {"series"}
#: One method per assembly.
METHOD_OF = {"monolithic": "multisine", "stitched": "stepped-sine",
             "stitched-external": "multisine"}


def pytest_addoption(parser):
    parser.addoption("--quick", action="store_true",
                     help="run the quick tier only (tests/conftest.py says what it leaves out)")


def _names():
    manifest = json.loads((REPO / "fmus" / "manifest.json").read_text())
    fmus = set(manifest["models"]) | set(manifest["fmi3_models"])
    methods = {"linearize", "stepped-sine", "multisine", "chirp", "impulse", "random", "record"}
    return fmus, set(manifest["mounts"]), methods, set(METHOD_OF)


def _words(value):
    if isinstance(value, (list, tuple, set, frozenset)):
        for v in value:
            yield from _words(v)
    elif isinstance(value, dict):
        for v in value.values():
            yield from _words(v)
    else:
        text = str(value)
        yield text
        yield Path(text).stem                 # an FMU's path
        yield text.rpartition(".")[2]         # a Modelica class: MountFMI.FMUs.SeriesMount


def _in_quick_tier(item, names) -> bool:
    rel = Path(str(item.fspath)).resolve().relative_to(REPO).as_posix()
    if rel not in QUICK or item.get_closest_marker("slow"):
        return False
    callspec = getattr(item, "callspec", None)
    if callspec is None:
        return True
    fmus, mounts, methods, assemblies = names
    words = set()
    for value in callspec.params.values():
        words.update(_words(value))
    words.update(callspec.id.split("-"))
    words.add(callspec.id)
    if (words & fmus) - FMUS or (words & mounts) - MOUNTS:
        return False
    method, assembly = words & methods, words & assemblies
    if method and assembly:
        return all(METHOD_OF[a] in method for a in assembly)
    if method:
        return bool(method & set(METHOD_OF.values()))
    return True


def pytest_collection_modifyitems(config, items):
    if not config.getoption("--quick"):
        return
    names = _names()
    keep = [item for item in items if _in_quick_tier(item, names)]
    dropped = [item for item in items if item not in set(keep)]
    if dropped:
        config.hook.pytest_deselected(items=dropped)
    items[:] = keep
