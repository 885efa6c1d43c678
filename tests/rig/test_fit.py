"""Fitting mount parameters to a measured transmissibility (mountfmi.rig.fit).

* noise-free data of every closed-form mount: the parameters come back to 1e-6 from the
  automatic start (guess from the peak, multistart);
* synthetic type II data with known parameters plus iid log-normal noise, 20 seeds: the
  true value lies inside the reported 95 % interval (cov = s^2 (J^T J)^-1) for at least
  17 of 20 seeds per parameter, and the intervals are neither far too wide nor too narrow;
* coherence weighting and the exponential-window shift s_real are used as documented;
* the rig models, and an FMU linearised through its directional derivatives, recover
  K and k_pad of a virtual hammer test inside the window-corrected intervals;
* argument checks and `python -m mountfmi fit`.
"""
import json
from pathlib import Path

import numpy as np
import pytest

from mountfmi import cli, closedform as cf
from mountfmi.rig import fit, measured, hammer as rig
from mountfmi.estimate import FRF

REPO = Path(__file__).resolve().parents[2]
F = np.arange(10.0, 100.0 + 1e-9, 0.5)
TRUTH_II = dict(M=0.285, K=7000.0, C=25.0, Kd=6000.0)


def _noisy(T, sigma, seed):
    rng = np.random.default_rng(seed)
    return T * np.exp(sigma * (rng.standard_normal(T.size) + 1j * rng.standard_normal(T.size)))


@pytest.mark.parametrize("mount,truth", [
    ("parallel", dict(M=0.285, K=15000.0, C=20.0)),
    ("series", dict(M=0.285, K=9000.0, C=40.0)),
    ("typeI", dict(M=0.285, K=9000.0, C=60.0, Cd=8.0)),
    ("typeII", TRUTH_II),
])
def test_noise_free_data_give_the_parameters_back(mount, truth):
    frf = FRF(F, cf.transmissibility(mount, F, **truth))
    res = fit.fit(frf, mount, fixed={"M": truth["M"]})
    for n in res.names:
        assert res.values[n] == pytest.approx(truth[n], rel=1e-6), n
    assert res.rms_db < 1e-5 and res.success
    assert res.covariance == "iid" and res.inflation == 1.0


def test_synthetic_type_ii_truth_inside_the_95_percent_intervals():
    T = cf.transmissibility("typeII", F, **TRUTH_II)
    inside = {n: 0 for n in ("K", "C", "Kd")}
    z = {n: [] for n in inside}
    for seed in range(20):
        res = fit.fit(FRF(F, _noisy(T, 0.03, seed)), "typeII", fixed={"M": 0.285})
        for n, ok in res.contains(TRUTH_II).items():
            inside[n] += ok
            z[n].append((np.log(res.values[n]) - np.log(TRUTH_II[n]))
                        / np.log(res.ci95[n][1] / res.values[n]) * 1.967)
        assert res.s2 == pytest.approx(0.03**2, rel=0.25)       # s estimates the noise
    for n in inside:
        assert inside[n] >= 17, (n, inside[n])
        # standardized errors: spread about 1 (intervals neither too wide nor too narrow)
        assert 0.6 < np.std(z[n]) < 1.5, (n, np.std(z[n]))
    assert res.rms_db == pytest.approx(20 / np.log(10) * 0.03, rel=0.2)


def test_table_and_dict():
    T = cf.transmissibility("typeII", F, **TRUTH_II)
    res = fit.fit(FRF(F, _noisy(T, 0.03, 0)), "typeII", fixed={"M": 0.285})
    txt = res.table()
    assert "95 % interval" in txt and "Kd" in txt and "(fixed)" in txt
    d = json.loads(json.dumps(res.to_dict()))
    assert set(d["fitted"]) == {"K", "C", "Kd"} and d["fixed"] == {"M": 0.285}
    assert res.params["M"] == 0.285 and set(res.params) == set(TRUTH_II)


def test_coherence_weights_follow_the_noise():
    """Noise with the standard deviation the coherence implies: the weighted fit is
    better than the unweighted one, and the weights are 1/sigma (smoothed)."""
    T = cf.transmissibility("typeII", F, **TRUTH_II)
    coh = np.where(F < 50, 0.999, 0.8)
    sigma = np.sqrt((1 - coh) / coh)
    err = {"coherence": [], "none": []}
    for seed in range(8):
        rng = np.random.default_rng(seed)
        H = T * np.exp(0.1 * sigma * (rng.standard_normal(F.size) + 1j * rng.standard_normal(F.size)))
        for wt in err:
            res = fit.fit(FRF(F, H, coh), "typeII", fixed={"M": 0.285}, weighting=wt)
            err[wt].append(abs(np.log(res.values["Kd"] / TRUTH_II["Kd"])))
    assert np.mean(err["coherence"]) < 0.7 * np.mean(err["none"])
    w = fit.coherence_weights(coh, smooth_bins=1)
    assert w[0] / w[-1] == pytest.approx(sigma[-1] / sigma[0], rel=1e-9)


def test_the_model_is_evaluated_at_s_real_plus_jw():
    T = cf.transmissibility_s("typeII", 2.0 + 2j * np.pi * F, **TRUTH_II)
    frf = FRF(F, T, None, "windowed", None, 2.0)
    res = fit.fit(frf, "typeII", fixed={"M": 0.285})
    assert res.s_real == 2.0
    assert res.values["C"] == pytest.approx(TRUTH_II["C"], rel=1e-6)
    biased = fit.fit(frf, "typeII", fixed={"M": 0.285}, s_real=0.0)
    assert abs(biased.values["C"] / TRUTH_II["C"] - 1) > 0.02   # the window adds damping
    assert biased.rms_db > 100 * res.rms_db


def test_window_inflation():
    df = 0.5
    f = np.arange(10, 100, df)
    assert fit.window_inflation(f, 2.0) == pytest.approx(8 / (1 - np.exp(-8)), rel=1e-12)
    assert fit.window_inflation(f, 0.0) == 1.0
    assert fit.window_inflation(np.geomspace(10, 100, 20), 2.0) is None


def test_rig_model_recovers_K_and_k_pad_from_synthetic_data():
    truth = dict(K=6000.0, k_pad=9000.0)
    T = rig.transmissibility("series", F, **truth)
    res = fit.fit(FRF(F, _noisy(T, 0.02, 5)), "rig-series")
    assert res.names == ("K", "k_pad") and res.fixed["M"] == 0.285
    assert all(res.contains(truth).values())


@pytest.mark.parametrize("kw,needle", [
    (dict(model="typeII", fit=("M", "K")), "M cannot be fitted"),
    (dict(model="typeII", fit=("K", "k_pad")), "not one of"),
    (dict(model="nope"), "unknown model"),
    (dict(model="typeII", fixed={"K": -1.0}), "finite and > 0"),
    (dict(model="typeII", fixed={"K": 1.0}, fit=("K",)), "both fixed and fitted"),
    (dict(model="typeII", band=(200.0, 300.0)), "too few"),
    (dict(model="typeII", covariance="bootstrap"), "covariance"),
    (dict(model="fmu"), "FMUModel"),
])
def test_bad_arguments(kw, needle):
    frf = FRF(F, cf.transmissibility("typeII", F, **TRUTH_II))
    with pytest.raises(ValueError, match=needle):
        fit.fit(frf, **kw)


# --------------------------------------------------------------------------- with FMUs

@pytest.fixture(scope="module")
def virtual_parallel(fmu_dir):
    return rig.virtual_test("parallel", test=rig.HammerTest(seed=0), fmu_dir=fmu_dir,
                            keep_records=False)


def test_virtual_test_fit_inside_the_window_corrected_intervals(virtual_parallel):
    res = fit.fit(virtual_parallel.frf, "rig-parallel")
    assert res.covariance == "window" and res.inflation == pytest.approx(8.0, rel=1e-3)
    assert all(res.contains({"K": 7000.0, "k_pad": 8000.0}).values()), res.table()
    assert abs(res.values["K"] / 7000 - 1) < 0.02 and abs(res.values["k_pad"] / 8000 - 1) < 0.02
    plain = fit.fit(virtual_parallel.frf, "rig-parallel", covariance="iid")
    assert plain.stderr["K"] == pytest.approx(res.stderr["K"] / np.sqrt(res.inflation), rel=1e-9)


def test_fmu_model_equals_the_closed_form_model(fmu_dir, virtual_parallel):
    model = fit.FMUModel(str(fmu_dir / "RigParallel.fmu"))
    assert {"K", "k_pad", "M", "m_base"} <= set(model.parameters())
    a = fit.fit(virtual_parallel.frf, "fmu", fit=("K", "k_pad"), fmu=model)
    b = fit.fit(virtual_parallel.frf, "rig-parallel")
    for n in ("K", "k_pad"):
        assert a.values[n] == pytest.approx(b.values[n], rel=1e-5)
        assert a.ci95[n][0] == pytest.approx(b.ci95[n][0], rel=1e-4)


def test_cli_fit(tmp_path, virtual_parallel, capsys):
    path = tmp_path / "measured.csv"
    measured.write_csv(path, virtual_parallel.frf)
    out = tmp_path / "fit"
    rc = cli.main(["fit", "--measured", str(path), "--mount", "parallel", "--set", "M=0.285",
                   "--band", "10", "100", "--out", str(out)])
    assert rc == 0
    d = json.loads((out / "fit.json").read_text())
    assert set(d["fitted"]) == {"K", "C"} and d["covariance"] == "window"
    assert (out / "fit.png").is_file() and (out / "fit.csv").is_file()
    assert "95 % interval" in capsys.readouterr().out


@pytest.mark.parametrize("argv,needle", [
    (["fit", "--measured", "/nonexistent.csv"], "no such file"),
    (["fit", "--measured", "X", "--mount", "typeV"], "--mount"),
    (["fit", "--measured", "X", "--set", "M"], "NAME=VALUE"),
    (["fit", "--measured", "X", "--band", "100", "10"], "--band"),
    (["fit", "--measured", "X", "--mount", "fmu"], "--fmu"),
    (["fit"], "required"),
])
def test_cli_fit_bad_arguments_exit_2(argv, needle, capsys):
    rc = cli.main(argv)
    err = capsys.readouterr().err
    assert rc == 2 and needle in err and len(err.strip().splitlines()) == 1


def test_fmu_model_with_input_derivatives():
    """A quarter-car FMU (input s_base with its declared derivative v_base): T = s_body /
    s_base from the linearisation; fitting K from another start gives the article's K."""
    path = REPO / "fmus" / "QuarterCarTypeII.fmu"
    if not path.is_file():
        pytest.skip("fmus/QuarterCarTypeII.fmu not built")
    f = np.geomspace(0.1, 10, 60)
    frf = FRF(f, cf.transmissibility("typeII", f))
    model = fit.FMUModel(str(path), input="s_base", output="s_body", reference=None)
    res = fit.fit(frf, "fmu", fit=("K", "Kd"), fmu=model, initial={"K": 10000.0, "Kd": 5000.0},
                  band=(0.1, 10.0))
    assert res.values["K"] == pytest.approx(16000.0, rel=1e-6)
    assert res.values["Kd"] == pytest.approx(8000.0, rel=1e-6)
