"""The package's data and version: one module knows where the data are, one string is
the version, one LICENSE is the licence (its copies are the same bytes).

The wheel, the sdist and the release themselves are tested by test_wheel.py.
"""
from __future__ import annotations

import ast
import re
import tomllib
from pathlib import Path

import pytest

import mountfmi
from mountfmi import cli, data

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "python" / "mountfmi"


def test_a_checkout_finds_its_own_folders():
    assert data.checkout() == ROOT
    assert not data.installed()
    assert data.fmu_dir() == ROOT / "fmus"
    assert data.modelica_library() == ROOT / "modelica" / "MountFMI"
    assert data.reference_dir() == ROOT / "tests" / "regression" / "references"
    assert data.license_file() == ROOT / "LICENSE"
    assert data.default_build_out() == ROOT / "fmus"
    assert data.package_file("cosim/kernel.c").is_file()


def test_fmu_dir_env_overrides_the_default(monkeypatch, tmp_path):
    monkeypatch.setenv(data.FMU_DIR_ENV, str(tmp_path))
    assert data.default_fmu_dir() == tmp_path
    monkeypatch.delenv(data.FMU_DIR_ENV)
    assert data.default_fmu_dir() == data.fmu_dir()


def test_relative_fmu_dirs_resolve_against_the_data_from_any_folder(monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    assert data.resolve_fmu_dir("fmus/fmi3") == ROOT / "fmus" / "fmi3"
    (tmp_path / "fmus").mkdir()                     # a folder of the user's wins
    assert data.resolve_fmu_dir("fmus") == Path("fmus")


def test_no_module_but_data_computes_a_path_from_its_file():
    """`mountfmi.data` is the one place that knows where the data live."""
    offenders = []
    for path in sorted(PACKAGE.rglob("*.py")):
        if path == PACKAGE / "data.py":
            continue
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Name) and node.id == "__file__":
                offenders.append(f"{path.relative_to(ROOT)}:{node.lineno}")
    assert not offenders, offenders


def _modelica_version() -> str:
    text = (data.modelica_library() / "package.mo").read_text()
    m = re.search(r'annotation\s*\(\s*version\s*=\s*"([^"]+)"', text)
    assert m, "package.mo has no version annotation"
    return m.group(1)


def test_one_version_everywhere_in_the_sources():
    assert re.fullmatch(r"\d+\.\d+\.\d+", mountfmi.__version__)
    assert _modelica_version() == mountfmi.__version__
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert "version" not in project["project"] and "version" in project["project"]["dynamic"]
    assert project["tool"]["hatch"]["version"]["path"] == "python/mountfmi/__init__.py"
    changelog = (ROOT / "CHANGELOG.md").read_text()
    assert f"## [{mountfmi.__version__}]" in changelog, "CHANGELOG.md has no entry for the version"


def test_the_licence_is_one_text():
    text = data.license_file().read_bytes()
    assert text.startswith(b"BSD 3-Clause License")
    copy = data.modelica_library() / "Resources" / "Licenses" / "LICENSE.txt"
    assert copy.read_bytes() == text, "the Modelica library's LICENSE.txt differs from LICENSE"
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["license"] == "BSD-3-Clause" and project["license-files"] == ["LICENSE"]


def test_version_option_reports_the_fmu_set(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["--version"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert out.splitlines()[0] == f"MountFMI {mountfmi.__version__}"
    fs = data.fmu_set()
    assert fs["sha256"] in out and str(data.fmu_dir()) in out
    assert fs["fmi2"] == len(list(data.fmu_dir().glob("*.fmu"))) > 0
    assert "linux64" in fs["platforms"]["FMI 2"] and "x86_64-linux" in fs["platforms"]["FMI 3"]


def test_fmu_set_hash_changes_with_a_byte(tmp_path):
    import shutil
    shutil.copy(data.fmu_dir() / "Body.fmu", tmp_path / "Body.fmu")
    before = data.fmu_set(tmp_path)["sha256"]
    blob = bytearray((tmp_path / "Body.fmu").read_bytes())
    blob[-1] ^= 1
    (tmp_path / "Body.fmu").write_bytes(bytes(blob))
    assert data.fmu_set(tmp_path)["sha256"] != before


def test_release_refuses_a_folder_that_is_not_empty(tmp_path, capsys):
    (tmp_path / "x").write_text("x")
    assert cli.main(["release", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not empty" in err


def test_release_input_errors_come_before_any_write(tmp_path, monkeypatch, capsys):
    """The API says it with ReleaseInputError, the CLI with one line and exit 2, and
    neither writes anything: a folder that is not empty, and no checkout to release."""
    from mountfmi.tools import release
    (tmp_path / "x").write_text("x")
    with pytest.raises(release.ReleaseInputError, match="not empty"):
        release.release(tmp_path, log=lambda *_: None)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x"]
    monkeypatch.setattr(data, "checkout", lambda: None)
    out = tmp_path / "new"
    assert cli.main(["release", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "from a checkout" in err and not out.exists()


def test_the_fmus_and_ssp_files_carry_the_package_version(tmp_path):
    """One version: the package's, the library's, every FMU's and the SSP files'."""
    import zipfile
    import xml.etree.ElementTree as ET
    from mountfmi.cosim import quarter_car
    from mountfmi.cosim.ssp import write_ssp
    fmus = sorted(data.fmu_dir().rglob("*.fmu"))
    assert len(fmus) == data.fmu_set()["fmi2"] + data.fmu_set()["fmi3"] > 0
    for path in fmus:
        with zipfile.ZipFile(path) as z:
            md = ET.fromstring(z.read("modelDescription.xml"))
        assert md.get("version") == mountfmi.__version__ == _modelica_version(), path
        assert md.get("generationTool", "").startswith(f"MountFMI {mountfmi.__version__} "), path
    ssp = write_ssp(quarter_car("series", "monolithic"), tmp_path / "q.ssp")
    with zipfile.ZipFile(ssp) as z:
        ssd = ET.fromstring(z.read("SystemStructure.ssd"))
    assert ssd.get("generationTool") == f"MountFMI {mountfmi.__version__}"


def test_platforms_of_a_manifest_entry_are_the_fmus_binary_folders():
    """data.platforms (what --version, the release README and the FMU pages list) against
    the binaries/ folders inside each FMU file."""
    import json
    import zipfile
    d = data.fmu_dir()
    manifest = json.loads((d / "manifest.json").read_text())
    for key, sub in (("models", ""), ("fmi3_models", "fmi3/")):
        for ident, entry in manifest[key].items():
            with zipfile.ZipFile(d / f"{sub}{ident}.fmu") as z:
                inside = sorted({n.split("/")[1] for n in z.namelist()
                                 if n.startswith("binaries/") and n.count("/") >= 2
                                 and not n.endswith("/")})
            assert data.platforms(entry) == inside, ident
    assert data.platforms({}) == []
