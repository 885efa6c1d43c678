"""`python -m mountfmi release --out dist/`: every file a release publishes, byte-reproducible.

From a checkout it writes, into one new folder:

* the wheel and the sdist (``python -m build``: the sdist first, then the wheel built from
  the unpacked sdist, so the sdist provably rebuilds the wheel);
* ``mountfmi-<version>-fmus.zip`` for tool users: every FMU (``fmi2/``, ``fmi3/``), the
  manifest, the SSP files of the stitched quarter cars (``ssp/``), a README of what each
  FMU is and how to import it, and the LICENSE;
* ``MountFMI-<version>.zip``: the Modelica library as Modelica tools open it (a top-level
  ``MountFMI/`` folder holding ``package.mo``);
* ``SHA256SUMS`` over the four (``sha256sum -c`` reads it).

Every byte follows from the commit: ``SOURCE_DATE_EPOCH`` is the last commit's time (unless
set), zip entries are sorted with that date and fixed modes, and hatchling (pinned in
pyproject's build-system) writes the wheel and sdist the same way.  Two runs give the same
files (a test checks it).
"""
from __future__ import annotations

import datetime
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from .. import __version__, data
from ..atomic import write_zip

__all__ = ["ReleaseError", "ReleaseInputError", "source_date_epoch", "build_dists", "fmu_bundle",
           "modelica_bundle", "write_sums", "release", "register_cli"]


class ReleaseError(Exception):
    """A release step failed; the message names the step."""


class ReleaseInputError(ReleaseError):
    """No release can be made from what was given (not a checkout, a folder not empty):
    the user's to fix (CLI: exit 2), checked before anything is written."""


def source_date_epoch(root: Path) -> int:
    """$SOURCE_DATE_EPOCH, else the last commit's time (``git log -1 --format=%ct``)."""
    env = os.environ.get("SOURCE_DATE_EPOCH")
    if env:
        try:
            return int(env)
        except ValueError:
            raise ReleaseError(f"SOURCE_DATE_EPOCH={env!r} is not a whole number of seconds") from None
    try:
        out = subprocess.run(["git", "-C", str(root), "log", "-1", "--format=%ct"],
                             capture_output=True, text=True, check=True).stdout.strip()
        return int(out)
    except (OSError, subprocess.CalledProcessError, ValueError):
        raise ReleaseError(f"{root} is no git checkout with a commit: set SOURCE_DATE_EPOCH "
                           "to the release's time") from None


def _zip_date(epoch: int) -> tuple:
    t = datetime.datetime.fromtimestamp(max(epoch, 315532800), datetime.timezone.utc)
    return (t.year, t.month, t.day, t.hour, t.minute, t.second)


def _write_zip(path: Path, entries: dict[str, bytes], epoch: int) -> Path:
    """A release archive: `atomic.write_zip` dated at the release's epoch, deflated at 9."""
    return write_zip(path, entries, date_time=_zip_date(epoch), compresslevel=9)


def _folder_entries(folder: Path, prefix: str, suffixes=None) -> dict[str, bytes]:
    return {f"{prefix}{p.relative_to(folder).as_posix()}": p.read_bytes()
            for p in sorted(folder.rglob("*"))
            if p.is_file() and "__pycache__" not in p.parts
            and (suffixes is None or p.suffix in suffixes)}


def _build_backend_pinned(root: Path) -> bool:
    """True when the pinned build backend is importable here (build without isolation,
    offline); else `python -m build` fetches it into an isolated environment."""
    import tomllib
    from importlib import metadata
    requires = tomllib.loads((root / "pyproject.toml").read_text())["build-system"]["requires"]
    for req in requires:
        name, _, pin = req.partition("==")
        try:
            if not pin or metadata.version(name.strip()) != pin.strip():
                return False
        except metadata.PackageNotFoundError:
            return False
    return True


def build_dists(root: Path, out: Path, epoch: int) -> tuple[Path, Path]:
    """(wheel, sdist) of the checkout `root`, the wheel built from the sdist."""
    env = {**os.environ, "SOURCE_DATE_EPOCH": str(epoch)}
    cmd = [sys.executable, "-m", "build", "--outdir", str(out)]
    if _build_backend_pinned(root):
        cmd.append("--no-isolation")
    try:
        proc = subprocess.run([*cmd, str(root)], capture_output=True, text=True, env=env)
    except OSError as exc:
        raise ReleaseError(f"cannot run {cmd[0]} -m build: {exc.strerror}") from None
    if proc.returncode != 0:
        tail = (proc.stderr or proc.stdout).strip().splitlines()
        if "No module named build" in (proc.stderr or ""):
            raise ReleaseError("the release builds with `build`: pip install build")
        raise ReleaseError("python -m build failed: " + (tail[-1] if tail else f"exit {proc.returncode}"))
    wheels = sorted(out.glob(f"mountfmi-{__version__}-*.whl"))
    sdists = sorted(out.glob(f"mountfmi-{__version__}.tar.gz"))
    if len(wheels) != 1 or len(sdists) != 1:
        raise ReleaseError(f"python -m build wrote {[p.name for p in out.iterdir()]}, not one "
                           f"wheel and one sdist of version {__version__}")
    return wheels[0], sdists[0]


def _fmu_readme(manifest: dict, ssps: list[str]) -> str:
    """The bundle's README: what each FMU is and how to import it (from the manifest and
    the FMUs' own descriptions)."""
    from fmpy import read_model_description
    fmus = data.fmu_dir()
    roles = {ident: f"{mount} {role}" for mount, entry in manifest.get("mounts", {}).items()
             for role, ident in entry.items() if role != "description" and ident}
    roles.update({ident: role for role, ident in manifest.get("roles", {}).items() if ident})
    roles.update({ident: f"{signal} base motion" for signal, ident in
                  manifest.get("sources", {}).items() if ident not in roles})
    rows, platforms = [], {}
    for ident in sorted(manifest.get("models", {})):
        md = read_model_description(fmus / f"{ident}.fmu")
        m3 = manifest.get("fmi3_models", {}).get(ident)
        for fmi, entry in (("FMI 2", manifest["models"][ident]), ("FMI 3", m3)):
            if entry:
                found = ", ".join(data.platforms(entry))
                platforms.setdefault(fmi, {}).setdefault(found, []).append(ident)
        rows.append(f"| `{ident}` | {roles.get(ident, '-')} | {md.description or ''} | "
                    f"{'2.0, 3.0' if m3 else '2.0'} |")
    plat_lines = "\n".join(
        f"- {fmi}: {found}" + ("" if len(by) == 1 else f" ({', '.join(idents)})")
        for fmi, by in platforms.items() for found, idents in by.items())
    ssp_lines = "\n".join(f"- `ssp/{s}`" for s in ssps)
    return f"""# MountFMI {__version__}: the FMUs

The FMUs of MountFMI {__version__}, exported from the Modelica library `MountFMI` (in
`MountFMI-{__version__}.zip` beside this file) by the project's own exporter. Every FMU has
Co-Simulation and Model Exchange, its C sources (`sources/`, with a `CMakeLists.txt`), a
`documentation/index.html` with its variables, units, defaults and limits, and the licence
(BSD-3-Clause, `LICENSE` here and `documentation/licenses/` in each FMU).

- `fmi2/`: FMI 2.0 FMUs; `fmi3/`: the FMI 3.0 variants of the same classes.
- `manifest.json`: the catalogue (which FMU plays which role for which mount, the exact
  transfer function of each linear mount) and the hashes each FMU was built from.
- `ssp/`: the stitched quarter car of each mount (base motion -> mount -> body) as an SSP
  1.0 file with its three FMUs inside, every input connected.

## Importing

- **fmpy**: `fmpy.simulate_fmu("fmi2/SeriesMount.fmu", input=...)`; an SSP file:
  `fmpy.ssp.simulation.simulate_ssp("ssp/quarter-car-series.ssp", stop_time=5, step_size=1e-3)`.
- **OpenModelica (OMEdit)**: File > Import > FMU (Model Exchange or Co-Simulation);
  OMSimulator reads the SSP files. OMSimulator reads every FMI 3 variable as a scalar: use
  the FMI 2 variants of `BaseMultisine`, `BaseRandom` and `BaseRoad` there.
- **Dymola**: File > Import > FMU; **Simulink**: the FMU Import block; **PyFMI**:
  `pyfmi.load_fmu(path)`.
- Python users: `pip install mountfmi=={__version__}` installs these FMUs with the harness
  that runs and checks them (`python -m mountfmi sweep`).

## The FMUs

Binaries (the platform folders of each FMU's `binaries/`):

{plat_lines}

| FMU | role | description | FMI |
|---|---|---|---|
{chr(10).join(rows)}

## SSP files

{ssp_lines}
"""


def fmu_bundle(out: Path, epoch: int) -> Path:
    """``mountfmi-<version>-fmus.zip``: the FMUs, manifest, SSP files, README, LICENSE."""
    from .. import mounts
    from ..cosim.assembly import quarter_car
    from ..cosim.ssp import write_ssp
    fmus = data.fmu_dir()
    manifest = json.loads((fmus / "manifest.json").read_text())
    top = f"mountfmi-{__version__}-fmus/"
    entries = {f"{top}fmi2/{p.name}": p.read_bytes() for p in sorted(fmus.glob("*.fmu"))}
    entries.update({f"{top}fmi3/{p.name}": p.read_bytes() for p in sorted(fmus.glob("fmi3/*.fmu"))})
    entries[f"{top}manifest.json"] = (fmus / "manifest.json").read_bytes()
    entries[f"{top}LICENSE"] = data.license_file().read_bytes()
    ssps = []
    with tempfile.TemporaryDirectory(prefix="mountfmi-release-") as tmp:
        for name in mounts.names(fmus):
            path = write_ssp(quarter_car(name, "stitched", fmu_dir=fmus),
                             Path(tmp) / f"quarter-car-{name}.ssp", name=f"QuarterCar_{name}",
                             start_time=0.0, stop_time=10.0)
            entries[f"{top}ssp/{path.name}"] = path.read_bytes()
            ssps.append(path.name)
    entries[f"{top}README.md"] = _fmu_readme(manifest, ssps).encode()
    return _write_zip(out / f"mountfmi-{__version__}-fmus.zip", entries, epoch)


def modelica_bundle(out: Path, epoch: int) -> Path:
    """``MountFMI-<version>.zip``: the library under ``MountFMI/``, as tools open it."""
    lib = data.modelica_library()
    entries = _folder_entries(lib, "MountFMI/")
    if not any(n.endswith("/LICENSE.txt") or n == "MountFMI/LICENSE" for n in entries):
        entries["MountFMI/Resources/Licenses/LICENSE.txt"] = data.license_file().read_bytes()
    return _write_zip(out / f"MountFMI-{__version__}.zip", entries, epoch)


def write_sums(out: Path, files: list[Path]) -> Path:
    """``SHA256SUMS`` in ``sha256sum`` format, sorted by name."""
    lines = [f"{hashlib.sha256(p.read_bytes()).hexdigest()}  {p.name}\n"
             for p in sorted(files, key=lambda p: p.name)]
    path = out / "SHA256SUMS"
    path.write_text("".join(lines))
    return path


def release(out: Path, log=print) -> list[Path]:
    """Write the release into the new or empty folder `out`; the files written."""
    root = data.checkout()
    if root is None:
        raise ReleaseInputError("a release is made from a checkout (an installed package has no "
                           "pyproject.toml and no history): git clone, then run it there")
    out = Path(out)
    if out.exists() and any(out.iterdir()):
        raise ReleaseInputError(f"{out} is not empty: a release goes into a new or empty "
                                "folder")
    epoch = source_date_epoch(root)
    out.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=".release-", dir=out))
    try:
        log(f"release {__version__}: SOURCE_DATE_EPOCH={epoch}")
        wheel, sdist = build_dists(root, work, epoch)
        files = [shutil.move(str(p), out / p.name) for p in (wheel, sdist)]
        log(f"  {wheel.name}, {sdist.name}")
        files.append(fmu_bundle(out, epoch))
        files.append(modelica_bundle(out, epoch))
        files = [Path(p) for p in files]
        files.append(write_sums(out, files))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    for p in files:
        log(f"  {p.name:40s} {p.stat().st_size / 1e6:7.2f} MB")
    return files


def register_cli(sub):
    from ..cli import VERBS
    p = sub.add_parser("release", help=VERBS["release"].help,
                       description="From a checkout, write everything a release publishes "
                                   "into a new or empty folder: the wheel and the sdist "
                                   "(the wheel built from the sdist), "
                                   "mountfmi-<version>-fmus.zip (every FMU, the manifest, "
                                   "the SSP files of the stitched quarter cars, a README, "
                                   "the LICENSE), MountFMI-<version>.zip (the Modelica "
                                   "library) and SHA256SUMS. The bytes follow from the last "
                                   "commit (SOURCE_DATE_EPOCH). Needs `build` "
                                   "(pip install build). Example: python -m mountfmi "
                                   "release --out dist/")
    p.add_argument("--out", default="dist", metavar="DIR",
                   help="new or empty output folder (default: dist)")
    p.set_defaults(func=_cmd)


def _cmd(args) -> int:
    from ..cli import ComputationError, UsageError, check_out_dir
    out = check_out_dir(args.out, "release")
    try:
        release(out)
    except ReleaseInputError as exc:
        raise UsageError(f"release: {exc}") from None
    except ReleaseError as exc:
        raise ComputationError(str(exc)) from None
    return 0
