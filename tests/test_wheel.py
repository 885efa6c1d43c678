"""What users get: the wheel installed into a fresh virtual environment and run from a
folder outside the checkout, and the release, byte for byte.

An editable install hides every packaging bug (the data are beside the package), so
these tests build the real wheel, install it into a new venv (its dependencies from the
package registry, as a user's pip gets them) and run the verbs there with no repository
on sys.path.  They compare with the closed forms of the checkout (mountfmi.closedform,
the article's hand-written transfer functions) and with the shipped FMUs' own bytes.
"""
from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
import tarfile
import venv
import zipfile
from pathlib import Path

import numpy as np
import pytest

import mountfmi
from mountfmi import closedform, data

ROOT = Path(__file__).resolve().parents[1]
VERSION = mountfmi.__version__
pytestmark = pytest.mark.slow

pytest.importorskip("build", reason="the wheel tests build with `build` (the test extra)")


def _epoch() -> str:
    from mountfmi.tools.release import source_date_epoch
    return str(source_date_epoch(ROOT))


def _clean_env(**extra) -> dict:
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "MOUNTFMI_FMU_DIR", "VIRTUAL_ENV", "PYTHONHOME")}
    return {**env, **extra}


def _build(*args, out: Path, source=ROOT) -> None:
    subprocess.run([sys.executable, "-m", "build", "--no-isolation", *args, "--outdir", str(out),
                    str(source)], check=True, capture_output=True,
                   env=_clean_env(SOURCE_DATE_EPOCH=_epoch()))


def _release(out: Path) -> dict[str, str]:
    proc = subprocess.run([sys.executable, "-m", "mountfmi", "release", "--out", str(out)],
                          capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    sums = {}
    for line in (out / "SHA256SUMS").read_text().splitlines():
        digest, name = line.split("  ")
        assert hashlib.sha256((out / name).read_bytes()).hexdigest() == digest, name
        sums[name] = digest
    return sums


def test_release_is_complete_and_byte_reproducible(tmp_path):
    first, second = _release(tmp_path / "a"), _release(tmp_path / "b")
    names = {f"mountfmi-{VERSION}-py3-none-any.whl", f"mountfmi-{VERSION}.tar.gz",
             f"mountfmi-{VERSION}-fmus.zip", f"MountFMI-{VERSION}.zip"}
    assert set(first) == names
    assert first == second, "two releases of one commit differ"
    rel = tmp_path / "a"

    # the sdist rebuilds the wheel: the release's wheel (built from its sdist) is the one
    # built straight from the checkout
    _build("--wheel", out=tmp_path / "direct")
    direct = tmp_path / "direct" / f"mountfmi-{VERSION}-py3-none-any.whl"
    assert direct.read_bytes() == (rel / direct.name).read_bytes()
    with tarfile.open(rel / f"mountfmi-{VERSION}.tar.gz") as t:
        members = set(t.getnames())
    top = f"mountfmi-{VERSION}"
    for need in ("pyproject.toml", "LICENSE", "CHANGELOG.md", "fmus/manifest.json",
                 "modelica/MountFMI/package.mo", "python/mountfmi/data.py"):
        assert f"{top}/{need}" in members, need

    twine = subprocess.run([sys.executable, "-m", "twine", "check", "--strict",
                            *(str(rel / n) for n in sorted(names) if n.startswith("mountfmi-")
                              and not n.endswith("-fmus.zip"))], capture_output=True, text=True)
    assert twine.returncode == 0, twine.stdout + twine.stderr
    # the wheel's own layout: no stray top-level module, no empty or misplaced file
    # (W002, the licence copies and equal reference options, is ignored in pyproject.toml)
    contents = subprocess.run([sys.executable, "-m", "check_wheel_contents", "--config",
                               str(ROOT / "pyproject.toml"), str(direct)],
                              capture_output=True, text=True)
    assert contents.returncode == 0, contents.stdout + contents.stderr

    # the wheel carries the data: every FMU of the manifest, the library, the references
    manifest = json.loads((data.fmu_dir() / "manifest.json").read_text())
    with zipfile.ZipFile(direct) as z:
        wheel = set(z.namelist())
    for ident in manifest["models"]:
        assert f"mountfmi/_data/fmus/{ident}.fmu" in wheel
    for ident in manifest["fmi3_models"]:
        assert f"mountfmi/_data/fmus/fmi3/{ident}.fmu" in wheel
    assert "mountfmi/_data/modelica/MountFMI/package.mo" in wheel
    assert "mountfmi/_data/LICENSE" in wheel
    assert f"mountfmi-{VERSION}.dist-info/licenses/LICENSE" in wheel
    assert any(n.startswith("mountfmi/_data/references/") for n in wheel)

    # the FMU bundle: every FMU of the manifest as shipped, the SSP files run in fmpy
    from fmpy.ssp.simulation import simulate_ssp
    with zipfile.ZipFile(rel / f"mountfmi-{VERSION}-fmus.zip") as z:
        ftop = f"mountfmi-{VERSION}-fmus/"
        for ident in manifest["models"]:
            assert z.read(f"{ftop}fmi2/{ident}.fmu") == (data.fmu_dir() / f"{ident}.fmu").read_bytes()
        for ident in manifest["fmi3_models"]:
            assert z.read(f"{ftop}fmi3/{ident}.fmu") == (data.fmu_dir() / "fmi3" / f"{ident}.fmu").read_bytes()
        assert z.read(f"{ftop}LICENSE") == data.license_file().read_bytes()
        readme = z.read(f"{ftop}README.md").decode()
        assert all(f"`{ident}`" in readme for ident in manifest["models"])
        ssps = [n for n in z.namelist() if n.endswith(".ssp")]
        assert len(ssps) == len(manifest["mounts"])
        z.extractall(tmp_path / "bundle", ssps)
    for ssp in ssps:
        res = simulate_ssp(str(tmp_path / "bundle" / ssp), stop_time=1.0, step_size=1e-3)
        body = res["body.s"]
        assert np.all(np.isfinite(body)) and np.ptp(res["base.s"]) > 0 and np.ptp(body) > 0, ssp

    # the Modelica library as tools open it: MountFMI/package.mo with the version
    with zipfile.ZipFile(rel / f"MountFMI-{VERSION}.zip") as z:
        lib = z.namelist()
        assert "MountFMI/package.mo" in lib and "MountFMI/Resources/Licenses/LICENSE.txt" in lib
        assert f'version="{VERSION}"' in z.read("MountFMI/package.mo").decode()


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """A fresh venv with the wheel (and its build extra, for `build`) installed."""
    root = tmp_path_factory.mktemp("wheel")
    _build("--wheel", out=root / "dist")
    wheel = next((root / "dist").glob("mountfmi-*.whl"))
    venv.EnvBuilder(with_pip=True).create(root / "venv")
    py = root / "venv" / "bin" / "python"
    pip = subprocess.run([str(py), "-m", "pip", "install", "-q", "--disable-pip-version-check",
                          f"{wheel}[build]"], capture_output=True, text=True, env=_clean_env())
    assert pip.returncode == 0, pip.stderr[-2000:]
    work = root / "user"
    work.mkdir()
    return py, work


def _mf(installed, *argv, ok=True):
    py, work = installed
    proc = subprocess.run([str(py), "-m", "mountfmi", *argv], capture_output=True, text=True,
                          cwd=work, env=_clean_env())
    if ok:
        assert proc.returncode == 0, f"{argv}: {proc.stderr}"
    return proc


def _site_files(installed) -> set:
    py, _ = installed
    pkg = Path(subprocess.run([str(py), "-c", "import mountfmi, os; print(os.path.dirname(mountfmi.__file__))"],
                              capture_output=True, text=True, check=True, env=_clean_env(),
                              cwd=installed[1]).stdout.strip())
    return {p for p in pkg.rglob("*") if "__pycache__" not in p.parts}


def test_the_installed_wheel_runs_every_verb_from_any_folder(installed):
    py, work = installed
    before = _site_files(installed)
    where = subprocess.run([str(py), "-c", "import mountfmi, mountfmi.data as d; "
                            "print(mountfmi.__file__); print(d.installed(), d.checkout())"],
                           capture_output=True, text=True, cwd=work, env=_clean_env()).stdout
    assert str(ROOT) not in where and "site-packages" in where and "True None" in where

    v = _mf(installed, "--version").stdout
    assert v.splitlines()[0] == f"MountFMI {VERSION}" and "site-packages" in v
    assert data.fmu_set()["sha256"] in v        # the wheel carries the checkout's FMUs

    # the main job: the default sweep, 12 curves, the article's statements hold
    _mf(installed, "sweep", "--no-plots", "--out", "sweep")
    summary = json.loads((work / "sweep" / "summary.json").read_text())
    assert len(summary["curves"]) == 12
    assert summary["checks"] and all(c["holds"] for c in summary["checks"]), \
        [c["id"] for c in summary["checks"] if not c["holds"]]

    # run on every assembly, against the article's hand-written closed form
    for assembly in ("monolithic", "stitched", "stitched-external"):
        _mf(installed, "run", "--mount", "typeII", "--assembly", assembly, "--method",
            "multisine", "--set", "C=1000", "--set", "Kd=8000", "--out", f"{assembly}.csv")
        rows = np.genfromtxt(work / f"{assembly}.csv", delimiter=",", names=True)
        exact = np.abs(closedform.transmissibility("typeII", rows["frequency_hz"], M=250.0,
                                                   K=16000.0, C=1000.0, Kd=8000.0))
        err = np.max(np.abs(rows["magnitude"] / exact - 1))
        assert err < 5e-3, (assembly, err)

    # regress on the wheel's own FMUs, with a JUnit report
    _mf(installed, "regress", "--junit", "regress.xml")
    junit = (work / "regress.xml").read_text()
    assert f'tests="{len(list(data.fmu_dir().rglob("*.fmu")))}"' in junit
    assert 'failures="0"' in junit and 'errors="0"' in junit

    # build one FMU for the host from the packaged library: --out, and ./fmus by default
    _mf(installed, "build", "SeriesMount", "--platforms", "host", "--out", "myfmus")
    _mf(installed, "build", "SeriesMount", "--platforms", "host", "--fmi", "2")
    for built in (work / "myfmus" / "SeriesMount.fmu", work / "fmus" / "SeriesMount.fmu"):
        with zipfile.ZipFile(built) as a, zipfile.ZipFile(data.fmu_dir() / "SeriesMount.fmu") as b:
            assert a.read("modelDescription.xml") == b.read("modelDescription.xml")

    # the studies beyond the article
    _mf(installed, "rig", "--out", "rig")
    assert any((work / "rig").iterdir())
    _mf(installed, "design", "--out", "design")
    assert (work / "design" / "design.json").is_file()

    # a release needs a checkout: one line, exit 2
    bad = _mf(installed, "release", "--out", "dist", ok=False)
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "checkout" in bad.stderr

    assert _site_files(installed) == before, "a verb wrote into site-packages"
