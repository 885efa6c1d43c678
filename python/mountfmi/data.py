"""Where the project's data live: the FMUs, the Modelica library, the regression
references and the licence.  This module is the only one that knows.

An installed wheel carries them inside the package, under ``mountfmi/_data/`` (the build
maps the repository's top-level folders there: ``hatch_build.py``).  A checkout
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
           "default_fmu_dir", "resolve_fmu_dir", "modelica_library", "reference_dir",
           "license_file", "default_build_out", "platforms", "fmu_set", "FMU_DIR_ENV"]

#: Environment variable naming the FMU folder the verbs read by default.
FMU_DIR_ENV = "MOUNTFMI_FMU_DIR"
#: The folder inside the installed package that holds the data.
PACKAGED_DIR = "_data"
#: What the wheel carries: key -> (name under PACKAGED_DIR, path in a checkout).  The build
#: hook (hatch_build.py) reads this table to fill the wheel.
PACKAGED_LAYOUT = {"fmus": ("fmus", "fmus"),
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
    if (pkg / PACKAGED_DIR).is_dir():
        return None
    root = pkg.parent.parent                        # <root>/python/mountfmi
    if pkg.parent.name == "python" and (root / "modelica" / "MountFMI" / "package.mo").is_file():
        return root
    return None


def installed() -> bool:
    """True when the data are the ones a wheel put inside the package."""
    return (package_dir() / PACKAGED_DIR).is_dir()


def _data(key: str) -> Path:
    packaged, in_checkout = PACKAGED_LAYOUT[key]
    if installed():
        return package_dir().joinpath(PACKAGED_DIR, *packaged.split("/"))
    root = checkout()
    if root is None:
        raise DataError(f"the mountfmi package in {package_dir()} holds no data "
                        f"(no {PACKAGED_DIR}/ and not in a checkout): reinstall it from a wheel "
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


def resolve_fmu_dir(folder=None) -> Path:
    """`folder` as given, or `default_fmu_dir()` when None.  A relative path that is no
    folder here is taken relative to the data's root (``"fmus/fmi3"`` names the project's
    FMI 3 FMUs from any folder, in a checkout and an installed package alike)."""
    d = Path(folder) if folder is not None else default_fmu_dir()
    if not d.is_dir() and not d.is_absolute():
        d = fmu_dir().parent / d
    return d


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


def platforms(entry: dict) -> list[str]:
    """The FMI platform folders (``linux64``, ``x86_64-windows``...) a manifest entry of one
    FMU lists binaries for: the folder after ``binaries/`` of each binary's path."""
    return sorted({b.split("/")[1] for b in entry.get("binaries_sha256", {})})


def fmu_set(folder=None) -> dict:
    """What `--version` reports of an FMU folder (default: the project's): how many FMUs
    (FMI 2, FMI 3 in ``fmi3/``), one SHA-256 over their names and bytes (sorted), and the
    platforms their manifest lists binaries for, per FMI version."""
    import hashlib
    import json
    d = Path(folder) if folder is not None else fmu_dir()
    files = sorted([*d.glob("*.fmu"), *d.glob("fmi3/*.fmu")])
    h = hashlib.sha256()
    for p in files:
        h.update(p.relative_to(d).as_posix().encode() + b"\0" + p.read_bytes() + b"\0")
    by_fmi: dict[str, list[str]] = {}
    try:
        manifest = json.loads((d / "manifest.json").read_text())
    except (OSError, ValueError):
        manifest = {}
    for key, fmi in (("models", "FMI 2"), ("fmi3_models", "FMI 3")):
        found = {p for m in manifest.get(key, {}).values() for p in platforms(m)}
        if found:
            by_fmi[fmi] = sorted(found)
    return {"folder": d, "fmi2": sum(1 for p in files if p.parent == d),
            "fmi3": sum(1 for p in files if p.parent != d), "sha256": h.hexdigest(),
            "platforms": by_fmi}
