"""`python -m mountfmi regress`: the checked-in FMUs pass, K one percent off in a rebuilt
FMU fails with a JUnit failure and a figure, a rebuild from sources/ with fmpy's builder
passes, and bad input is one line and exit 2 with nothing written."""
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest

import fmpy

from mountfmi import cli
from mountfmi.tools import regress, regression

REPO = Path(__file__).resolve().parents[2]
FMUS = REPO / "fmus"


def _regress(capsys, *args):
    rc = cli.main(["regress", *map(str, args)])
    out, err = capsys.readouterr()
    return rc, out, err


def _cases(report: Path) -> dict:
    root = ET.parse(report).getroot()
    assert root.tag == "testsuites" and len(root.findall("testsuite")) == 1
    suite = root.find("testsuite")
    cases = {tc.get("name"): tc for tc in suite.findall("testcase")}
    assert int(suite.get("tests")) == len(cases) == len(suite.findall("testcase"))
    assert int(suite.get("failures")) == sum(tc.find("failure") is not None for tc in cases.values())
    assert int(suite.get("errors")) == sum(tc.find("error") is not None for tc in cases.values())
    return cases


def _zip(folder: Path, fmu: Path) -> None:
    fmu.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as z:
        for p in sorted(folder.rglob("*")):
            if p.is_file():
                z.write(p, p.relative_to(folder).as_posix())


def test_the_checked_in_fmus_pass_fmi2_and_fmi3(capsys, tmp_path):
    report = tmp_path / "ci" / "regress.xml"
    rc, out, err = _regress(capsys, FMUS, "--junit", report)
    assert rc == 0, err
    cases = _cases(report)
    fmi2, fmi3 = sorted(FMUS.glob("*.fmu")), sorted((FMUS / "fmi3").glob("*.fmu"))
    assert len(fmi2) >= 18 and len(fmi3) >= 18
    assert set(cases) == {p.stem for p in fmi2} | {f"fmi3/{p.stem}" for p in fmi3}
    assert all(tc.find("failure") is None and tc.find("error") is None for tc in cases.values())
    assert cases["fmi3/QuarterCarSeries"].get("classname") == "regress.fmi3"
    assert f"{len(cases)} FMUs, {len(cases)} inside the tube" in out
    assert not (tmp_path / "ci" / "regress-plots").exists()      # no failure, no figure
    assert sorted(p.name for p in (tmp_path / "ci").iterdir()) == ["regress.xml"]


@pytest.fixture(scope="module")
def rebuilt_with_k_off(tmp_path_factory):
    """QuarterCarSeries with K one percent off and a faithful SeriesMount, both built
    from a copy of the Modelica library by the build verb (FMI 2, this machine only)."""
    tmp = tmp_path_factory.mktemp("k-off")
    lib = tmp / "MountFMI"
    shutil.copytree(REPO / "modelica" / "MountFMI", lib)
    mo = lib / "FMUs" / "QuarterCarSeries.mo"
    text = mo.read_text()
    line = next(x for x in text.splitlines() if "parameter Real K(" in x)
    k = float(line.rsplit("=", 1)[1].split('"')[0])
    mo.write_text(text.replace(line, line.replace(f"= {k:g} ", f"= {k * 1.01:g} ")))
    assert f"= {k * 1.01:g} " in mo.read_text()
    out = tmp / "fmus"
    proc = subprocess.run([sys.executable, "-m", "mountfmi", "build", "QuarterCarSeries",
                           "SeriesMount", "--library", str(lib), "--out", str(out),
                           "--platforms", "host", "--fmi", "2"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return out


def test_k_one_percent_off_in_a_rebuilt_fmu_is_caught(capsys, rebuilt_with_k_off, tmp_path):
    report = tmp_path / "regress.xml"
    rc, out, err = _regress(capsys, rebuilt_with_k_off, "--junit", report)
    assert rc == 1
    assert err.strip() == "regress: 1 of 2 FMUs do not reproduce their reference: QuarterCarSeries"
    cases = _cases(report)
    assert set(cases) == {"QuarterCarSeries", "SeriesMount"}
    assert cases["SeriesMount"].find("failure") is None          # the faithful one passes
    failure = cases["QuarterCarSeries"].find("failure")
    assert failure is not None and "left the tolerance tube at t = " in failure.get("message")
    outputs = [v.name for v in fmpy.read_model_description(
        str(rebuilt_with_k_off / "QuarterCarSeries.fmu")).modelVariables if v.causality == "output"]
    assert any(failure.get("message").startswith(n + " ") for n in outputs)
    plot = tmp_path / "regress-plots" / "QuarterCarSeries_regression.png"
    assert f"plot: {plot}" in failure.text
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and plot.stat().st_size > 10_000
    assert sorted(p.name for p in plot.parent.iterdir()) == [plot.name]


def test_plots_go_where_asked_and_without_a_report(capsys, rebuilt_with_k_off, tmp_path):
    (tmp_path / "figs").mkdir()
    (tmp_path / "figs" / "SeriesMount_regression.png").write_bytes(b"a stale figure")
    rc, out, _ = _regress(capsys, rebuilt_with_k_off, "--plots", tmp_path / "figs")
    assert rc == 1 and " FAIL QuarterCarSeries: " in out
    assert [p.name for p in (tmp_path / "figs").iterdir()] == ["QuarterCarSeries_regression.png"]


@pytest.mark.parametrize("version", [2, 3])
def test_a_faithful_rebuild_from_sources_with_fmpys_builder_passes(capsys, tmp_path, version):
    from fmpy.build import build_platform_binary
    if shutil.which("cmake") is None:
        pytest.skip("cmake is not installed (fmpy's source builder needs it)")
    fmu = (FMUS / "fmi3" if version == 3 else FMUS) / "QuarterCarSeries.fmu"
    unzip = tmp_path / "unzip"
    with zipfile.ZipFile(fmu) as z:
        z.extractall(unzip)
    shutil.rmtree(unzip / "binaries")                 # nothing but sources/ left to run
    (tmp_path / "build").mkdir()
    build_platform_binary(unzip, tmp_path / "build")
    platform = fmpy.platform_tuple if version == 3 else fmpy.platform
    binary = unzip / "binaries" / platform / f"QuarterCarSeries{fmpy.sharedLibraryExtension}"
    assert binary.is_file()
    rebuilt = tmp_path / "rebuilt" / "QuarterCarSeries.fmu"
    _zip(unzip, rebuilt)
    report = tmp_path / "r.xml"
    rc, _, err = _regress(capsys, rebuilt.parent, "--junit", report)
    assert rc == 0, err
    assert list(_cases(report)) == ["QuarterCarSeries"]


def test_a_binary_that_does_not_load_is_an_error_in_the_report(capsys, tmp_path):
    fmu = FMUS / "Body.fmu"
    so = f"binaries/{fmpy.platform}/Body{fmpy.sharedLibraryExtension}"
    (tmp_path / "fmus").mkdir()
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(tmp_path / "fmus" / "Body.fmu", "w") as dst:
        for n in src.namelist():
            dst.writestr(n, b"not a shared library" if n == so else src.read(n))
    report = tmp_path / "r.xml"
    rc, out, err = _regress(capsys, tmp_path / "fmus", "--junit", report)
    assert rc == 1 and "1 failed to simulate" in out
    error = _cases(report)["Body"].find("error")
    assert error is not None and error.get("message").startswith("the simulation failed: ")


def test_an_fmu_is_matched_to_its_reference_by_model_identifier(capsys, tmp_path):
    (tmp_path / "fmus").mkdir()
    shutil.copyfile(FMUS / "SeriesMount.fmu", tmp_path / "fmus" / "vendor_mount_v2.fmu")
    report = tmp_path / "r.xml"
    rc, _, err = _regress(capsys, tmp_path / "fmus", "--junit", report)
    assert rc == 0, err
    assert "model SeriesMount" in _cases(report)["vendor_mount_v2"].find("system-out").text


def _one_line_exit_2(capsys, *args):
    rc, out, err = _regress(capsys, *args)
    assert rc == 2 and len(err.strip().splitlines()) == 1 and err.startswith("regress: "), err
    assert "Traceback" not in err and out == ""
    return err.strip()


def test_a_broken_fmu_is_one_line_exit_2_and_nothing_written(capsys, tmp_path):
    fmus = tmp_path / "fmus"
    (fmus / "fmi3").mkdir(parents=True)
    shutil.copyfile(FMUS / "Body.fmu", fmus / "Body.fmu")
    data = (FMUS / "fmi3" / "SeriesMount.fmu").read_bytes()
    (fmus / "fmi3" / "SeriesMount.fmu").write_bytes(data[:len(data) // 2])    # truncated
    report = tmp_path / "out" / "r.xml"
    err = _one_line_exit_2(capsys, fmus, "--junit", report)
    assert "cannot check 1 of 2 FMUs: fmi3/SeriesMount.fmu is not an FMU" in err
    assert not (tmp_path / "out").exists()


def test_a_missing_reference_is_one_line_exit_2(capsys, tmp_path):
    refs = tmp_path / "refs"
    refs.mkdir()
    for p in regression.REFERENCE_DIR.glob("Body_*"):
        shutil.copyfile(p, refs / p.name)
    fmus = tmp_path / "fmus"
    fmus.mkdir()
    for name in ("Body", "SeriesMount"):
        shutil.copyfile(FMUS / f"{name}.fmu", fmus / f"{name}.fmu")
    err = _one_line_exit_2(capsys, fmus, "--references", refs, "--junit", tmp_path / "r.xml")
    assert err.startswith("regress: cannot check 1 of 2 FMUs: SeriesMount.fmu (model SeriesMount): "
                          f"no reference {refs / 'SeriesMount_ref.csv'}")
    assert not (tmp_path / "r.xml").exists()
    # an _in.csv without a column for one of the FMU's inputs is as bad
    (refs / "Body_in.csv").write_text('"time","g"\n0.0,0.0\n3.0,0.0\n')
    err = _one_line_exit_2(capsys, fmus, "--references", refs)
    assert "Body.fmu (model Body): Body_in.csv" in err and "input(s) f" in err
    (refs / "Body_ref.opt").write_text("StartTime, 0.0\n")
    err = _one_line_exit_2(capsys, fmus, "--references", refs)
    assert f"{refs / 'Body_ref.opt'} is not a cross-check options file: Missing element" in err


@pytest.mark.parametrize("bad", ["references", "fmu_dir", "empty", "junit_under_a_file",
                                 "junit_is_a_folder", "plots_is_a_file"])
def test_bad_folders_and_paths_are_one_line_exit_2(capsys, tmp_path, bad):
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    (tmp_path / "empty").mkdir()
    args = {"references": [FMUS, "--references", tmp_path / "nope"],
            "fmu_dir": [tmp_path / "nope"],
            "empty": [tmp_path / "empty"],
            "junit_under_a_file": [FMUS, "--junit", a_file / "r.xml"],
            "junit_is_a_folder": [FMUS, "--junit", tmp_path / "empty"],
            "plots_is_a_file": [FMUS, "--plots", a_file]}[bad]
    err = _one_line_exit_2(capsys, *args)
    expected = {"references": "--references", "fmu_dir": "FMU_DIR", "empty": "no .fmu file",
                "junit_under_a_file": "--junit", "junit_is_a_folder": "is a folder",
                "plots_is_a_file": "is a file"}[bad]
    assert expected in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file", "empty"]
    assert list((tmp_path / "empty").iterdir()) == []


def test_find_fmus_is_recursive_and_sorted(tmp_path):
    for rel in ("b.fmu", "a/z.fmu", "a.fmu", "notes.txt"):
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text("")
    assert [p.relative_to(tmp_path).as_posix() for p in regress.find_fmus(tmp_path)] == \
        ["a.fmu", "a/z.fmu", "b.fmu"]


def test_an_output_the_reference_has_but_the_fmu_lacks_is_a_failure(capsys, tmp_path):
    import numpy.lib.recfunctions as rfn
    from fmpy.util import read_csv, write_csv
    refs = tmp_path / "refs"
    refs.mkdir()
    for p in regression.REFERENCE_DIR.glob("Body_*"):
        shutil.copyfile(p, refs / p.name)
    ref = read_csv(str(refs / "Body_ref.csv"))
    write_csv(str(refs / "Body_ref.csv"), rfn.append_fields(ref, "jerk", ref["a"], usemask=False))
    (tmp_path / "fmus").mkdir()
    shutil.copyfile(FMUS / "Body.fmu", tmp_path / "fmus" / "Body.fmu")
    report = tmp_path / "r.xml"
    rc, out, _ = _regress(capsys, tmp_path / "fmus", "--references", refs, "--junit", report)
    assert rc == 1 and " FAIL Body: jerk is missing from the result" in out
    failure = _cases(report)["Body"].find("failure")
    assert failure.get("message") == "jerk is missing from the result or has another length"
    assert not (tmp_path / "r-plots").exists()      # nothing to draw
