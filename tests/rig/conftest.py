"""The rig tests' FMUs: the checked-in rig FMUs ($MOUNTFMI_FMU_DIR overrides), or, where a
folder lacks them, built once from the Modelica library for every test module here."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from mountfmi.rig import hammer as rig

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def fmu_dir(tmp_path_factory):
    d = Path(os.environ.get("MOUNTFMI_FMU_DIR") or REPO / "fmus")
    names = [rig.fmu_name(c) for c in rig.configs()]
    if all((d / f"{n}.fmu").is_file() for n in names):
        return d
    out = tmp_path_factory.getbasetemp() / "rig-fmus"      # shared by the test modules
    if not all((out / f"{n}.fmu").is_file() for n in names):
        from mountfmi.export import package
        package.build_all(package.DEFAULT_LIBRARY, out, names)
    return out
