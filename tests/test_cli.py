"""Argument errors of every verb: one line on stderr, exit code 2."""
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def run(*args, cwd=REPO):
    return subprocess.run([sys.executable, "-m", "mountfmi", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=300)


@pytest.mark.parametrize("args", [
    ["no-such-verb"],
    ["build", "NoSuchModel", "--out", "/tmp/mountfmi-never"],
    ["build", "--library", "/nonexistent"],
    ["build", "--tool", "matlab"],
    ["build", "--platforms", "solaris64", "--out", "/tmp/mountfmi-never"],
    ["build", "--platforms", "", "--out", "/tmp/mountfmi-never"],
    ["references", "--fmu-dir", "/nonexistent"],
])
def test_argument_errors_exit_2_with_one_line(args):
    r = run(*args)
    assert r.returncode == 2, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert not Path("/tmp/mountfmi-never").exists()


def test_build_list_names_every_fmu():
    r = run("build", "--list")
    assert r.returncode == 0
    names = {line.split()[0] for line in r.stdout.splitlines()}
    assert {"SeriesMount", "Body", "BaseExcitation", "QuarterCarTypeII"} <= names


def test_omc_missing_is_said_clearly():
    r = run("build", "--tool", "omc", "--out", "/tmp/mountfmi-omc")
    if r.returncode == 0:
        pytest.skip("an OpenModelica omc is installed here")
    assert r.returncode == 1
    assert "omc" in r.stderr and "PATH" in r.stderr or "OMPython" in r.stderr


def test_build_without_the_cross_toolchain_names_the_pip_package(tmp_path):
    """A missing ziglang is one line naming what to install, exit 2, and nothing written."""
    hide = tmp_path / "hide"
    hide.mkdir()
    (hide / "ziglang.py").write_text("raise ImportError('hidden for the test')\n")
    import os
    env = dict(os.environ, PYTHONPATH=f"{hide}{os.pathsep}{os.environ.get('PYTHONPATH', '')}")
    out = tmp_path / "fmus"
    r = subprocess.run([sys.executable, "-m", "mountfmi", "build", "Body", "--out", str(out)],
                       capture_output=True, text=True, cwd=REPO, timeout=300, env=env)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "pip install ziglang==0.17.1" in lines[0], r.stderr
    assert not out.exists() or not any(out.rglob("*.fmu"))
