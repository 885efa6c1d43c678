"""The virtual impact-hammer rig (mountfmi.rig.hammer, FMUs RigParallel / RigSeries).

* the Prony pad: loss factor 0.61 +- 0.002 over 10-100 Hz, storage k_pad at 31.62 Hz, and
  fit_prony reproduces the Modelica defaults;
* the rig's peaks in the bands the article describes (parallel 30-40 Hz, below 1 above
  ~55 Hz; series near 20 Hz);
* the FMUs' linearisation equals the closed form exactly (1e-9), at the defaults and at
  parameters set through the FMU;
* the impact estimator: exactly T(a + j w) after an exponential window exp(-a t) (a
  discrete system, no FMU), H1 of the FMU time simulation = linearised T(a + j w) to
  1e-4 with coherence 1 without noise; with noise the coherence drops where the plate
  signal is weak and H1 stays close;
* `python -m mountfmi rig`: files written, bad arguments exit 2 with one line.

FMUs come from fmus/ (or MOUNTFMI_FMU_DIR); if missing they are built into a temporary
folder first (~25 s).
"""
import json

import numpy as np
import pytest
from scipy import signal

from mountfmi import cli, fmu
from mountfmi.rig import hammer as rig

BAND = (10.0, 100.0)
F = np.geomspace(1.0, 300.0, 200)


# --------------------------------------------------------------------------- the pad

def test_pad_loss_factor_is_061_over_the_band():
    f = np.geomspace(*BAND, 2001)
    eta = rig.loss_factor(f)
    assert 0.6080 <= eta.min() and eta.max() <= 0.6115        # documented: 0.6086-0.6108
    assert rig.storage_stiffness(rig.F_REF) == pytest.approx(8000.0, rel=1e-4)
    k = rig.storage_stiffness(f)
    assert k[0] == pytest.approx(0.655 * 8000, rel=0.01) and k[-1] == pytest.approx(1.53 * 8000, rel=0.01)
    # the loss factor does not depend on k_pad; the pad stiffens with frequency (causal)
    assert np.allclose(rig.loss_factor(f, k_pad=123.0), eta)
    assert np.all(np.diff(k) > 0)
    # outside the band the loss factor falls, as for a real elastomer
    assert rig.loss_factor(1.0) < 0.2 and rig.loss_factor(500.0) < 0.3


def test_fit_prony_reproduces_the_defaults():
    fit = rig.fit_prony()
    assert fit.params(digits=4) == pytest.approx(dict(rig.PAD_SHAPE), rel=1e-9)
    assert 0.6085 < fit.eta_range[0] < fit.eta_range[1] < 0.611
    # a constant storage stiffness is not what the fit gives (Kramers-Kronig)
    assert fit.storage_range[1] / fit.storage_range[0] > 2.0


# --------------------------------------------------------------------------- closed form

def _peak(config, **p):
    f = np.linspace(5, 150, 14501)
    T = np.abs(rig.transmissibility(config, f, **p))
    i = int(np.argmax(T))
    cross = f[i:][np.argmax(T[i:] < 1)]
    return f[i], T[i], cross


def test_peaks_where_the_article_reports_them():
    fp, Tp, cross = _peak("parallel")
    fs, Ts, _ = _peak("series")
    assert 30.0 <= fp <= 40.0 and fp == pytest.approx(36.9, abs=0.1) and Tp > 2.5
    assert 50.0 <= cross <= 55.0                                 # 54.5 Hz
    assert 17.0 <= fs <= 21.0 and fs == pytest.approx(18.1, abs=0.1) and Ts > 2.5
    f = np.linspace(25, 50, 200)                                 # series lower below 50 Hz
    assert np.all(np.abs(rig.transmissibility("series", f))
                  < np.abs(rig.transmissibility("parallel", f)))
    assert abs(rig.transmissibility("parallel", 100.0)) == pytest.approx(0.22, abs=0.005)
    assert abs(rig.transmissibility("series", 100.0)) == pytest.approx(0.045, abs=0.002)


def test_series_module_with_kelvin_voigt_pad_is_type_ii():
    """The series module is the extended series mount of type II with the pad as Kd || C."""
    from mountfmi import closedform
    s = 2j * np.pi * F
    K, Kd, C, M = 7000.0, 5000.0, 30.0, 0.285
    kp = Kd + C * s
    k = K * kp / (K + kp)
    assert np.allclose(k / (M * s**2 + k),
                       closedform.transmissibility("typeII", F, M=M, K=K, C=C, Kd=Kd),
                       rtol=1e-12)


# --------------------------------------------------------------------------- FMUs

OTHER = dict(M=0.31, K=5200.0, k_pad=9100.0, g_inf=0.35, tau_2=0.005, m_base=3.0)


@pytest.mark.parametrize("config", rig.configs())
@pytest.mark.parametrize("which", ["defaults", "other"])
def test_fmu_linearisation_equals_closed_form(fmu_dir, config, which):
    params = {} if which == "defaults" else OTHER
    lin = fmu.linearize(fmu_dir / f"{rig.fmu_name(config)}.fmu", params)
    assert lin.inputs == ["f_hammer"]
    assert len(lin.states) == 7                 # base, plate (s, v), three pad branches
    T = rig.linearized_transmissibility(config, F, lin=lin)
    ref = rig.transmissibility(config, F, **params)
    assert np.max(np.abs(T / ref - 1)) < 1e-9
    Tw = rig.linearized_transmissibility(config, F, lin=lin, s_real=2.0)
    assert np.max(np.abs(Tw / rig.transmissibility(config, F, s_real=2.0, **params) - 1)) < 1e-9
    # a_base = s^2 s_base: the outputs are consistent
    s = 2j * np.pi * F
    assert np.allclose(rig.lti_response(lin, s, "f_hammer", "a_base"),
                       s**2 * rig.lti_response(lin, s, "f_hammer", "s_base"), rtol=1e-9)


# --------------------------------------------------------------------------- estimator

def test_exponential_window_gives_T_at_shifted_s():
    """Windowing both channels by exp(-a t) turns the estimate into T(a + j w): checked on
    a discrete system, y = filter(b, a_z, u), where T(a + jw) = H(exp((a + j w) / fs))."""
    fs, n = 512.0, 1024
    b, az = signal.butter(2, 60.0, fs=fs)
    rng = np.random.default_rng(1)
    U = []
    for _ in range(3):
        u = np.zeros(n)
        i0 = rng.integers(5, 20)
        u[i0:i0 + 6] = rng.uniform(0.5, 1.5) * np.hanning(6)
        U.append(u)
    Y = [signal.lfilter(b, az, u) for u in U]
    decay = 0.4
    h1, h2 = rig.hammer_h1(U, Y, fs, decay, fmax=150.0)
    z = np.exp((1.0 / decay + 2j * np.pi * h1.frequency_hz) / fs)
    H = np.polyval(b[::-1], 1 / z) / np.polyval(az[::-1], 1 / z)
    assert h1.s_real == pytest.approx(2.5)
    assert np.max(np.abs(h1.response / H - 1)) < 1e-6
    assert np.allclose(h1.coherence, 1.0, atol=1e-9)
    assert np.allclose(h2.response, h1.response, rtol=1e-8)


@pytest.mark.parametrize("config", rig.configs())
def test_virtual_test_without_noise_recovers_the_linearisation(fmu_dir, config):
    r = rig.virtual_test(config, test=rig.HammerTest(noise_rms=0.0, hits=3), fmu_dir=fmu_dir)
    m = r.in_band(BAND)
    assert r.frf.s_real == pytest.approx(2.0)                  # decay = duration / 4
    err = np.abs(r.frf.response[m] / r.model_windowed[m] - 1)
    assert err.max() < 1e-4                                     # ~2e-6 here
    assert np.all(r.frf.coherence[m] > 1 - 1e-8)
    # the window's bias on T(j w) is real and largest at the (series) peak
    bias = np.abs(r.frf.response[m] / r.model[m] - 1).max()
    assert 0.01 < bias < 0.15
    s = r.summary()
    assert s["model_peak_hz"] == pytest.approx({"parallel": 36.9, "series": 18.1}[config], abs=0.1)
    t, force, ab, ap = r.records
    assert force.shape == ab.shape == (3, 2048) and t[1] == pytest.approx(1 / 1024)
    assert 15.0 < force.max() < 25.0


def test_virtual_test_without_window_recovers_T_at_jw(fmu_dir):
    r = rig.virtual_test("series", test=rig.HammerTest(noise_rms=0.0, hits=2, window="none"),
                         fmu_dir=fmu_dir)
    m = r.in_band(BAND)
    assert np.abs(r.frf.response[m] / r.model[m] - 1).max() < 1e-4


def test_noise_lowers_the_coherence_where_the_plate_signal_is_weak(fmu_dir):
    res = {c: rig.virtual_test(c, test=rig.HammerTest(noise_rms=0.01, seed=3), fmu_dir=fmu_dir,
                               keep_records=False) for c in rig.configs()}
    for c, r in res.items():
        f, coh = r.frf.frequency_hz, r.frf.coherence
        low, high = (f >= 10) & (f <= 30), (f >= 80) & (f <= 100)
        assert coh[low].min() > 0.99
        assert coh[high].mean() < coh[low].mean()
        m = r.in_band(BAND)
        assert np.median(np.abs(r.frf.response[m] / r.model_windowed[m] - 1)) < 0.05
    # the series module transmits least at 100 Hz, so its plate signal is the noisiest
    hs = res["series"].frf
    hp = res["parallel"].frf
    sel = (hs.frequency_hz >= 80) & (hs.frequency_hz <= 100)
    assert hs.coherence[sel].min() < 0.97 < hp.coherence[sel].min()


def test_hammer_test_settings_are_checked():
    for bad in (dict(hits=0), dict(contact_time=0.0), dict(noise_rms=-1.0), dict(fs=-1.0),
                dict(scatter=1.5), dict(decay=0.0), dict(contact_time=1.0),
                dict(window="hann")):
        with pytest.raises(ValueError):
            rig.HammerTest(**bad)
    with pytest.raises(ValueError, match="unknown rig parameter"):
        rig.validate_params({"Kd": 1.0})
    with pytest.raises(ValueError, match="configuration"):
        rig.transmissibility("diagonal", 10.0)


# --------------------------------------------------------------------------- CLI

def test_cli_rig_writes_csv_uff_png_summary(fmu_dir, tmp_path, capsys):
    out = tmp_path / "rig"
    rc = cli.main(["rig", "--hits", "2", "--fmu-dir", str(fmu_dir), "--out", str(out),
                   "--set", "K=6500"])
    assert rc == 0
    for name in ("rig-parallel.csv", "rig-series.csv", "figure8.png", "summary.json"):
        assert (out / name).is_file(), name
    summary = json.loads((out / "summary.json").read_text())
    assert summary["params"]["K"] == 6500.0 and len(summary["results"]) == 2
    from mountfmi.rig import measured
    frf = measured.read_csv(out / "rig-series.csv")
    assert frf.s_real == pytest.approx(2.0) and frf.coherence is not None
    if (out / "rig-series.uff").exists():
        u = measured.read_uff(out / "rig-series.uff")
        assert np.allclose(u.response, frf.response, rtol=1e-9)
    assert "series" in capsys.readouterr().out


@pytest.mark.parametrize("argv,needle", [
    (["rig", "--config", "diagonal"], "unknown rig configuration"),
    (["rig", "--hits", "0"], "hits"),
    (["rig", "--set", "Kd=1"], "unknown rig parameter"),
    (["rig", "--set", "K"], "NAME=VALUE"),
    (["rig", "--fmu-dir", "/nonexistent"], "not in /nonexistent"),
])
def test_cli_rig_bad_arguments_exit_2(argv, needle, capsys, tmp_path):
    rc = cli.main(argv + ["--out", str(tmp_path / "x")])
    err = capsys.readouterr().err
    assert rc == 2 and needle in err and len(err.strip().splitlines()) == 1
