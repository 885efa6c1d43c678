"""The quick tier: `pytest --quick` (what `bash ci/test.sh --quick` passes on).

The whole suite is what CI and the README's test command run. The quick tier is for the
edit loop: every package's unit tests, but each parametrised test only for one FMU of
every kind, one mount and one method per assembly, and none of the tests that rebuild
every FMU, run the binaries under Wine or qemu, fuzz, kill processes or build a copy of
the repository. It is defined here, in one place, by what it leaves out, so a new test
file joins it by default.
"""
from __future__ import annotations

import json
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

#: Whole files left out of the quick tier, each for what makes it slow.
LEFT_OUT = {
    "tests/test_adding_a_mount.py": "builds a copy of the repository with two new mounts",
    "tests/regression/test_freshness.py": "rebuilds every FMU for every platform",
    "tests/platforms/test_platform_run.py": "runs every binary under Wine and qemu",
    "tests/export/runtime/test_runtime_sanitizer.py": "an AddressSanitizer/UBSan build",
    "tests/reliability/test_call_sequence_fuzz.py": "a call-sequence fuzzer",
    "tests/reliability/test_call_sequence_fuzz_fmi3.py": "a call-sequence fuzzer",
    "tests/reliability/test_sweep_sigkill.py": "kills sweeps at random moments",
    "tests/test_validity_property.py": "random draws of every method",
    "tests/export/test_object_cache.py": "compiles the FMUs twice",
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
    if rel in LEFT_OUT or item.get_closest_marker("slow"):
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
