"""The experiment harness and the sweep on the FMI 3 FMUs (fmus/fmi3/): `fmi=3` /
`--fmi 3`. FMI 3 CS holds inputs over a step; the direct driver makes three
hold-compensated FMU steps a communication step, so the monolithic accuracy targets of
FMI 2 still hold."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mountfmi import experiment as E

REPO = Path(__file__).resolve().parents[2]
ARTICLE = ("parallel", "series", "typeI", "typeII")
GRID = np.geomspace(0.1, 100.0, 200)

pytestmark = pytest.mark.skipif(not (E.default_fmu_dir() / "fmi3").is_dir(),
                                reason="no fmus/fmi3")


def _cli(*args, cwd=None):
    env = {"PYTHONPATH": str(REPO / "python"), "PATH": "/usr/bin:/bin"}
    return subprocess.run([sys.executable, "-m", "mountfmi", *args], capture_output=True,
                          text=True, env=env, cwd=cwd, timeout=600)


@pytest.mark.parametrize("mount", ARTICLE)
def test_linearize_fmi3_equals_fmi2_and_closed_form(mount):
    r3 = E.transmissibility(mount, GRID, method="linearize", fmi=3)
    r2 = E.transmissibility(mount, GRID, method="linearize")
    assert r3.info["fmi"] == 3 and r2.info["fmi"] == 2
    assert r3.max_magnitude_error <= 1e-9 and r3.max_phase_error_deg <= 1e-7
    np.testing.assert_allclose(r3.response, r2.response, rtol=1e-12, atol=0)


@pytest.mark.parametrize("mount", ARTICLE)
def test_multisine_monolithic_fmi3_meets_target(mount):
    res = E.transmissibility(mount, GRID, method="multisine", fmi=3)
    assert res.info["engine"]["engine"] == "direct" and res.info["engine"]["fmi"] == 3
    assert res.max_magnitude_error <= 1e-3, res.max_magnitude_error
    assert res.max_phase_error_deg <= 0.1, res.max_phase_error_deg


def test_fmi_argument_checked():
    with pytest.raises(ValueError, match="fmi must be 2 or 3"):
        E.transmissibility("series", GRID, method="linearize", fmi=4)


def test_run_cli_fmi3(tmp_path):
    out = tmp_path / "s.csv"
    r = _cli("run", "--fmi", "3", "--mount", "series", "--method", "linearize",
             "--freq", "0.1:100:20:log", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert out.read_text().splitlines()[0].startswith("frequency_hz,magnitude")
    assert len(out.read_text().splitlines()) == 21


@pytest.mark.parametrize("verb", ["run", "sweep"])
def test_bad_fmi_exits_2_one_line(tmp_path, verb):
    extra = (["--out", str(tmp_path / "x.csv")] if verb == "run" else
             ["--out", str(tmp_path / "sw")])
    r = _cli(verb, "--fmi", "4", "--mount", "series", "--method", "linearize", *extra)
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and "--fmi" in r.stderr
    assert not (tmp_path / "sw").exists()


def test_sweep_cli_fmi3_and_resume_refuses_other_fmi(tmp_path):
    out = tmp_path / "sw"
    args = ["sweep", "--method", "linearize", "--mount", "series", "--freq",
            "0.1:100:20:log", "--no-plots", "--jobs", "1", "--out", str(out)]
    r = _cli(*args, "--fmi", "3")
    assert r.returncode == 0, r.stderr
    man = json.loads((out / "sweep.json").read_text())
    assert man["fmi"] == 3 and all(t["options"] == {"fmi": 3} for t in man["tasks"])
    assert json.loads((out / "summary.json").read_text())["run"]["fmi"] == 3
    header = (out / "transmissibility.csv").read_text().splitlines()[0]
    assert "fmi" not in header.split(",")
    r = _cli(*args, "--resume")          # default --fmi 2: refused
    assert r.returncode == 2 and "--fmi" in r.stderr
    r = _cli(*args, "--fmi", "3", "--resume")
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("assembly", ["stitched", "stitched-external"])
def test_stitched_fmi3_meets_the_stitched_tolerance(assembly):
    """FMI 3 CS holds inputs over a step; the master holds them at step means (second-
    order coupling), so the FMI 3 stitched quarter car meets the tolerance the FMI 2 one
    is held to (0.5 %, 0.5 deg). Measured on 200 points: 3.9e-3 / 0.29 deg (stitched),
    3.9e-3 / 0.37 deg (stitched-external); with a zero-order hold it was 3 % / 3.6 deg."""
    f = np.geomspace(0.1, 100.0, 24)
    res = E.transmissibility("series", f, method="stepped-sine", assembly=assembly, fmi=3)
    assert res.info["fmi"] == 3
    assert res.max_magnitude_error <= 5e-3 and res.max_phase_error_deg <= 0.5


def test_stitched_fmi3_multisine_from_the_fmi3_source():
    """The FMI 3 stitched car takes its multisine from fmus/fmi3/BaseMultisine.fmu
    (measured on 24 points: 3.4e-3 / 0.16 deg)."""
    f = np.geomspace(0.1, 100.0, 24)
    res = E.transmissibility("series", f, method="multisine", assembly="stitched", fmi=3)
    assert res.info["fmi"] == 3
    assert res.max_magnitude_error <= 5e-3 and res.max_phase_error_deg <= 0.5
