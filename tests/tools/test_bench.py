"""mountfmi.tools.bench: `bench --quick` runs, writes valid JSON with all five sections, and its
accuracy columns hold. No timing assertions: speeds depend on the machine and its load
(the goals' pass/miss is the benchmark's output, not a test)."""
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mountfmi import cli
from mountfmi.tools import bench
from mountfmi import closedform as cf

REPO = Path(__file__).resolve().parents[2]
PYDIR = REPO / "python"


def _env():
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(PYDIR), env.get("PYTHONPATH", "")])
    return env


@pytest.mark.parametrize("argv, word", [
    (["bench", "--repeat", "0"], "--repeat"),
    (["bench", "--sections", "curve,nope"], "nope"),
    (["bench", "--out", "bench.txt"], ".json"),
    (["bench", "--out", "/no/such/folder/b.json"], "does not exist"),
    (["bench", "--fmu-dir", "/no/such/folder"], "--fmu-dir"),
    (["bench", "--repeat", "x"], "invalid int"),
])
def test_usage_errors_exit_2_with_one_line(argv, word, capsys):
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert word in err and err.count("\n") == 1


def test_run_bench_rejects_bad_arguments():
    with pytest.raises(ValueError, match="repeat"):
        bench.run_bench(repeat=0)
    with pytest.raises(ValueError, match="section"):
        bench.run_bench(sections=["curves"])


def test_benchmarks_script_is_the_same_command():
    r = subprocess.run([sys.executable, str(REPO / "benchmarks" / "run_bench.py"),
                        "--repeat", "0"], env=_env(), capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 2
    assert "bench: --repeat must be >= 1" in r.stderr


def test_naive_point_is_the_toolchain_baseline():
    """fmpy.simulate_fmu with a held input table: magnitude close, phase lagging by
    about 180/50 = 3.6 deg (TOOLCHAIN.md), which is what the benchmark compares with."""
    f = 5.0
    H, samples = bench.naive_point(REPO / "fmus" / "QuarterCarSeries.fmu", f)
    ref = complex(cf.transmissibility("series", np.array([f]))[0])
    assert samples == round((20.0 + 10 / f) * 50 * f) + 1
    assert abs(abs(H) / abs(ref) - 1) < 5e-3
    lag = -math.degrees(np.angle(H / ref))
    assert 2.5 < lag < 4.5


def test_quick_judges_only_what_its_subset_measures():
    """A 10-point curve, four short sweep curves, two models: the speed-ups of the goals
    about the 200-point curve and the article's study are n/a, not a miss; the accuracy
    the quick curve does measure is still judged."""
    sections = {}
    for (sec, metric), value in {("curve", "speedup"): 34.7,
                                 ("curve", "stitched_multisine_speedup"): 19.6,
                                 ("curve", "fast_max_magnitude_error"): 1e-4,
                                 ("sweep", "speedup_2_workers"): 1.2,
                                 ("sweep", "dask_speedup"): 1.1,
                                 ("exporter", "build_s"): 3.0,
                                 ("startup", "help_s"): 0.05}.items():
        sections.setdefault(sec, {"median": {}})["median"][metric] = value
    quick = {(g["section"], g["metric"]): g for g in bench._evaluate(sections, quick=True)}
    full = {(g["section"], g["metric"]): g for g in bench._evaluate(sections, quick=False)}
    for key in [("curve", "speedup"), ("curve", "stitched_multisine_speedup"),
                ("sweep", "speedup_2_workers"), ("sweep", "dask_speedup")]:
        assert quick[key]["status"] == "n/a" and "quick" in quick[key]["note"], key
        assert full[key]["status"] == "miss", key
    assert quick[("curve", "fast_max_magnitude_error")]["status"] == "pass"
    assert quick[("startup", "help_s")]["status"] == "pass"
    assert "10-point" in quick[("curve", "speedup")]["note"]


def test_startup_times_every_verb_and_the_curve_sections_command(tmp_path):
    from mountfmi.experiment import parse_freq
    cmds = bench._startup_commands(REPO / "fmus", tmp_path, sweep=True)
    assert {f"{v}_help" for v in cli.VERBS} <= set(cmds)
    assert cmds["python_pass"][0] == [sys.executable, "-c", "pass"]
    argv = cmds["run_stitched_multisine"][0]
    opt = dict(zip(argv[4::2], argv[5::2]))
    assert (opt["--assembly"], opt["--method"], opt["--mount"]) == (
        "stitched", "multisine", bench.MOUNT)
    np.testing.assert_array_equal(parse_freq(opt["--freq"]),
                                  np.geomspace(bench.F_MIN, bench.F_MAX, bench.POINTS))
    assert cmds["sweep"][0][3:] == ["sweep", "--fmu-dir", str(REPO / "fmus"), "--out"]
    assert "sweep" not in bench._startup_commands(REPO / "fmus", tmp_path, sweep=False)


@pytest.mark.slow
def test_bench_quick_writes_all_sections(tmp_path):
    out = tmp_path / "bench.json"
    r = subprocess.run([sys.executable, "-m", "mountfmi", "bench", "--quick", "--out",
                        str(out)], env=_env(), cwd=tmp_path, capture_output=True, text=True,
                       timeout=900)
    assert r.returncode == 0, r.stderr[-2000:]
    data = json.loads(out.read_text())
    assert set(bench.SECTIONS) <= set(data["sections"])
    for name in bench.SECTIONS:
        sec = data["sections"][name]
        assert "error" not in sec, f"{name}: {sec.get('error')}"
        assert sec["runs"] and sec["median"], name
    assert data["meta"]["quick"] is True and data["meta"]["repeat"] == 1

    curve = data["sections"]["curve"]
    med = curve["median"]
    tol = curve["tolerance"]
    # the fast method holds its stated accuracy against the closed form
    assert med["fast_max_magnitude_error"] <= tol["magnitude"]
    assert med["fast_max_phase_error_deg"] <= tol["phase_deg"]
    assert med["fast_max_complex_error"] <= tol["magnitude"] + math.radians(tol["phase_deg"])
    # the naive baseline is what TOOLCHAIN.md describes (phase lag of the held input)
    assert 2.5 < med["naive_max_phase_error_deg"] < 5.0
    assert med["naive_extrapolated_s"] == pytest.approx(
        med["naive_s_per_point"] * curve["points"])
    assert "extrapolated" in curve["naive_extrapolated"]
    # the stitched 3-FMU multisine (base from the multisine source FMU), measured in the
    # same run beside the stitched-external one, within the stitched tolerance
    for key in ("stitched_multisine", "stitched_external_multisine"):
        assert med[f"{key}_max_magnitude_error"] <= tol["magnitude"], key
        assert med[f"{key}_max_phase_error_deg"] <= tol["phase_deg"], key
        assert med[f"{key}_speedup"] == pytest.approx(
            med["naive_extrapolated_s"] / med[f"{key}_s"])
    diag = curve["diagnostics"]
    assert diag["frequencies"] == curve["points"]
    assert diag["master_pieces"] >= diag["frequencies"]      # a run per frequency, continued
    # the pieces' steps are the experiment's steps: nothing is re-run from t = 0
    assert diag["comm_steps"] == med["fast_comm_steps"] > 0

    for key in ("gs1_ratio", "jacobi0_ratio", "jacobi0_ratio_to_raw_ctypes", "gs1_python_ratio"):
        assert data["sections"]["master"]["median"][key] > 0
    fmu = data["sections"]["fmu"]["median"]
    assert fmu["h0.001_internal_steps_per_comm_step"] >= 1
    assert fmu["closed_form_us_per_curve"] > 0 and fmu["linearize_monolithic_ms_per_curve"] > 0
    sweep = data["sections"]["sweep"]["median"]
    assert {"curves_per_s_1", "curves_per_s_2", "speedup_2_workers"} <= set(sweep)
    assert "curves_per_s_dask" in sweep          # dask[distributed] is a test extra
    assert data["sections"]["exporter"]["median"]["fmus"] == 2

    goals = {(g["section"], g["metric"]): g for g in data["goals"]}
    assert len(goals) == len(bench.GOALS)
    assert all(g["status"] in ("pass", "miss", "n/a") for g in goals.values())
    assert goals[("curve", "fast_max_magnitude_error")]["status"] == "pass"
    assert goals[("curve", "stitched_multisine_max_magnitude_error")]["status"] == "pass"
    assert goals[("exporter", "build_s")]["status"] == "n/a"     # quick: model subset
    for key in bench.QUICK_NOT_JUDGED:                             # nor what it cannot judge
        assert goals[key]["status"] == "n/a" and goals[key]["note"].startswith("quick"), key
    start = data["sections"]["startup"]["median"]
    assert {"python_pass_s", "help_s", "verb_help_max_s", "run_linearize_1_point_s",
            "run_stitched_multisine_s"} <= set(start) and "sweep_s" not in start
    assert start["help_s"] > start["python_pass_s"] > 0
    # the table went to stdout, with the goals and the extrapolation note
    assert "== goals" in r.stdout and "extrapolated per point" in r.stdout
