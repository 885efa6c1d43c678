"""Where the project's data live: the FMUs, the Modelica library, the regression
references and the licence.  This module is the only one that knows.

An installed wheel carries them inside the package, under ``mountfmi/_data/`` (the build
maps the repository's top-level folders there: pyproject's ``force-include``).  A checkout
(and an editable install of one) has no ``_data``: the data are the repository's own
``fmus/``, ``modelica/MountFMI/``, ``tests/regression/references/`` and ``LICENSE``.  Both
are found through `importlib.resources`, so nothing else computes a path from a module's
``__file__``.

Outputs never go into the package: `default_build_out` is the checkout's ``fmus/`` (the
FMUs the repository checks in), and ``./fmus`` of the current folder for an installed
package.  ``$MOUNTFMI_FMU_DIR`` overrides the FMU folder the verbs read by default.
"""
from __future__ import annotations

import os
from functools import cache
from importlib import resources
from pathlib import Path

__all__ = ["DataError", "package_dir", "package_file", "checkout", "installed", "fmu_dir",
           "default_fmu_dir", "modelica_library", "reference_dir", "license_file",
           "default_build_out", "FMU_DIR_ENV"]

#: Environment variable naming the FMU folder the verbs read by default.
FMU_DIR_ENV = "MOUNTFMI_FMU_DIR"
_PACKAGED = "_data"
# (packaged name under _data/, path in a checkout)
_LAYOUT = {"fmus": ("fmus", "fmus"),
           "modelica": ("modelica/MountFMI", "modelica/MountFMI"),
           "references": ("references", "tests/regression/references"),
           "license": ("LICENSE", "LICENSE")}


class DataError(FileNotFoundError):
    """The package holds none of its data: neither installed from a wheel nor a checkout."""


@cache
def package_dir() -> Path:
    """The folder of the `mountfmi` package itself (its Python and C sources)."""
    return Path(str(resources.files("mountfmi")))


def package_file(relative: str) -> Path:
    """A file shipped inside the package (``"cosim/kernel.c"``, ``"export/runtime"``)."""
    return package_dir().joinpath(*relative.split("/"))


@cache
def checkout() -> Path | None:
    """The repository root when the package runs from a checkout (editable or on
    ``sys.path``), else None.  Recognised by its layout, not by a ``.git`` folder: an
    unpacked sdist is a checkout too."""
    pkg = package_dir()
    if (pkg / _PACKAGED).is_dir():
        return None
    root = pkg.parent.parent                        # <root>/python/mountfmi
    if pkg.parent.name == "python" and (root / "modelica" / "MountFMI" / "package.mo").is_file():
        return root
    return None


def installed() -> bool:
    """True when the data are the ones a wheel put inside the package."""
    return (package_dir() / _PACKAGED).is_dir()


def _data(key: str) -> Path:
    packaged, in_checkout = _LAYOUT[key]
    if installed():
        return package_dir().joinpath(_PACKAGED, *packaged.split("/"))
    root = checkout()
    if root is None:
        raise DataError(f"the mountfmi package in {package_dir()} holds no data "
                        f"(no {_PACKAGED}/ and not in a checkout): reinstall it from a wheel "
                        "or an sdist")
    return root.joinpath(*in_checkout.split("/"))


def fmu_dir() -> Path:
    """The project's own FMUs (FMI 2; FMI 3 in its ``fmi3/``) with their manifest."""
    return _data("fmus")


def default_fmu_dir() -> Path:
    """The FMU folder the verbs read unless told otherwise: ``$MOUNTFMI_FMU_DIR``, else
    the project's own (`fmu_dir`)."""
    env = os.environ.get(FMU_DIR_ENV)
    return Path(env) if env else fmu_dir()


def modelica_library() -> Path:
    """The ``MountFMI`` Modelica library (the folder holding its ``package.mo``)."""
    return _data("modelica")


def reference_dir() -> Path:
    """The regression references (``regress`` compares FMUs with them)."""
    return _data("references")


def license_file() -> Path:
    """The project's licence (BSD-3-Clause), which every FMU and release carries."""
    return _data("license")


def default_build_out() -> Path:
    """Where `build` writes by default: the checkout's ``fmus/`` (the FMUs it checks in),
    and ``./fmus`` for an installed package, never inside site-packages."""
    return fmu_dir() if checkout() is not None else Path("fmus")
