"""The FMI cross-check layout passes fmpy's vendor-repository validator, and its
references are reproduced by the FMUs in it (FMI 2 and FMI 3)."""
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

import fmpy
from fmpy.util import read_csv, validate_result

from mountfmi.tools import crosscheck, regression

REPO = Path(__file__).resolve().parents[2]
MODELS = ["QuarterCarSeries", "SeriesMount", "BaseExcitation"]


def test_export_layout_and_validation(interop_fmus, tmp_path):
    res = crosscheck.export_crosscheck(tmp_path / "xc", interop_fmus, regression.REFERENCE_DIR,
                                       (2, 3), MODELS)
    assert not res.skipped and len(res.model_dirs) == 2 * 2 * len(MODELS)
    v = crosscheck.tool_version()
    for fmi, platform in (("2.0", "linux64"), ("3.0", "x86_64-linux")):
        for kind in ("cs", "me"):
            d = tmp_path / "xc" / "fmus" / fmi / kind / platform / "MountFMI" / v / "QuarterCarSeries"
            names = sorted(p.name for p in d.iterdir())
            assert names == ["QuarterCarSeries.fmu", "QuarterCarSeries_in.csv",
                             "QuarterCarSeries_ref.csv", "QuarterCarSeries_ref.opt", "ReadMe.md"]
    base = tmp_path / "xc" / "fmus" / "2.0" / "cs" / "linux64" / "MountFMI" / v / "BaseExcitation"
    assert not (base / "BaseExcitation_in.csv").exists()   # no inputs, no _in.csv
    assert crosscheck.validate(tmp_path / "xc") == []
    # the validator bites: a reference column that is not a variable of the FMU
    ref = base / "BaseExcitation_ref.csv"
    ref.write_text(ref.read_text().replace('"s"', '"no_such_variable"', 1))
    problems = crosscheck.validate(tmp_path / "xc")
    assert len(problems) == 1 and "no_such_variable" in problems[0]


def test_fmi3_fmu_reproduces_the_cross_check_reference(interop_fmus, tmp_path):
    res = crosscheck.export_crosscheck(tmp_path / "xc", interop_fmus, regression.REFERENCE_DIR,
                                       (3,), ["QuarterCarSeries"])
    d = res.model_dirs[0]   # 3.0/cs
    ref = read_csv(str(d / "QuarterCarSeries_ref.csv"))
    inp = read_csv(str(d / "QuarterCarSeries_in.csv"))
    out = fmpy.simulate_fmu(str(d / "QuarterCarSeries.fmu"), stop_time=3.0, output_interval=1e-3,
                            input=inp, relative_tolerance=1e-10,
                            output=list(ref.dtype.names[1:]))
    assert validate_result(out, ref) == 0
    for n in ref.dtype.names[1:]:
        tube = regression.RTOL * (ref[n].max() - ref[n].min()) + regression.ATOL
        assert np.abs(out[n] - ref[n]).max() <= tube, n


def test_cli_writes_and_validates(interop_fmus, tmp_path):
    fmus = tmp_path / "fmus"
    shutil.copytree(interop_fmus, fmus)
    r = subprocess.run([sys.executable, "-m", "mountfmi", "export-crosscheck", str(tmp_path / "xc"),
                        "Body", "--fmu-dir", str(fmus)], capture_output=True, text=True,
                       cwd=REPO, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "cross-check validation: no problems" in r.stdout
    assert len(list((tmp_path / "xc").rglob("Body.fmu"))) == 2
