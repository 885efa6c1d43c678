"""Every checked-in FMU reproduces its cross-check reference inside the tolerance tube,
and the check bites: a model with K one percent off is rejected."""
from pathlib import Path

import pytest

from mountfmi.tools import regression

FMUS = sorted(regression.FMU_DIR.glob("*.fmu"))
OUT = Path(__file__).resolve().parents[2] / "ci-output" / "regression"


@pytest.mark.parametrize("path", FMUS, ids=lambda p: p.stem)
def test_fmu_reproduces_its_reference(path):
    deviations, rel_out = regression.compare(path, plot_dir=OUT)
    assert not deviations, "\n".join(map(str, deviations))
    assert rel_out == 0  # fmpy.util.validate_result, the ecosystem's own (coarser) check


@pytest.mark.parametrize("model", ["QuarterCarSeries", "ParallelMount", "ExtendedSeriesTypeII"])
def test_one_percent_stiffness_error_is_rejected(model, tmp_path):
    path = regression.FMU_DIR / f"{model}.fmu"
    deviations, _ = regression.compare(path, start_values={"K": 16000 * 1.01}, plot_dir=tmp_path)
    assert deviations, "a 1 % change of K went unnoticed"
    assert "left the tolerance tube" in str(deviations[0])
    assert (tmp_path / f"{model}_regression.png").stat().st_size > 1000


def test_references_are_not_overwritten_unless_asked(tmp_path):
    regression.write_references(names=["Body"], ref_dir=tmp_path)
    before = (tmp_path / "Body_ref.csv").read_bytes()
    with pytest.raises(FileExistsError, match="--overwrite"):
        regression.write_references(names=["Body"], ref_dir=tmp_path)
    regression.write_references(names=["Body"], ref_dir=tmp_path, overwrite=True)
    assert (tmp_path / "Body_ref.csv").read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["Body_in.csv", "Body_ref.csv", "Body_ref.opt"]


@pytest.mark.parametrize("spec", regression.curves(), ids=lambda c: f"{c[0]}-{c[1]}-{c[2]}")
def test_transmissibility_curve_reproduces_its_reference(spec):
    problems = regression.compare_curve(*spec)
    assert not problems, "\n".join(problems)


def test_transmissibility_reference_check_bites():
    mount, assembly, method, grid = next(c for c in regression.curves()
                                         if c[:3] == ("series", "monolithic", "multisine"))
    problems = regression.compare_curve(mount, assembly, method, grid,
                                        params={"K": 16000 * 1.01})
    assert problems and "from its reference" in problems[0]
