"""Interoperability tests: FMI 3 variants, source-code FMUs, container FMU, cross-check
layout.  The FMUs under test are built once per session into a temporary folder (both FMI
versions from one front-end pass), so the tests do not depend on the checked-in FMUs
being rebuilt yet."""
from pathlib import Path

import pytest

from mountfmi.export import package

from interop_helpers import MODELS


@pytest.fixture(scope="session")
def interop_fmus(tmp_path_factory) -> Path:
    """<dir>/<Model>.fmu (FMI 2) and <dir>/fmi3/<Model>.fmu (FMI 3) for MODELS."""
    out = tmp_path_factory.mktemp("interop-fmus")
    package.build_all(package.DEFAULT_LIBRARY, out, MODELS, fmi_version=(2, 3), platforms="host")
    return out
