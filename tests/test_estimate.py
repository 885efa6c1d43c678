"""Each estimator recovers a known transmissibility (closed form) from simulated data.

Responses come from an exact steady-state superposition (line-spectrum inputs) or,
to include transients, a simulation from rest: the first-order-hold discretisation of
T(s) (scipy cont2discrete "foh", run by lfilter -- what lsim computes, 30x faster).
Holding the input piecewise linear costs a relative error ~ (pi f / fs)^2 / 3, kept
below 1e-3 by the sample rates used here.
"""
import numpy as np
import pytest
from scipy import signal

from mountfmi import closedform as cf
from mountfmi import estimate as est
from mountfmi import excitation as ex


def lines_on_grid(f, amp, ph, period, t):
    """sum amp cos(2 pi f t + ph) on t = n / fs (from 0) by one inverse FFT of a period.

    Exact to round-off when every line is a harmonic of 1/period and fs * period is an
    integer; 100x faster than the direct sum for the long random records below.
    """
    n = int(round(period / (t[1] - t[0])))
    X = np.zeros(n // 2 + 1, complex)
    X[np.rint(np.asarray(f) * period).astype(int)] = 0.5 * n * amp * np.exp(1j * ph)
    one = np.fft.irfft(X, n)
    return np.resize(one, t.size)


def steady_state(mount, sig, t, **p):
    """Exact steady-state body displacement for a line-spectrum base signal."""
    T = cf.transmissibility(mount, sig.frequencies_hz, **p)
    amp, ph = sig.amplitudes * np.abs(T), sig.phases + np.angle(T)
    return lines_on_grid(sig.frequencies_hz, amp, ph, sig.period, t)


def test_fast_grid_evaluation_is_exact():
    t = np.arange(0, 25.0, 1 / 128)
    u = lines_on_grid(BLR.frequencies_hz, BLR.amplitudes, BLR.phases, BLR.period, t)
    np.testing.assert_allclose(u[::37], BLR.s(t[::37]), atol=1e-12 * BLR.total_rms)


def from_rest(mount, t, u, **p):
    num, den, _ = signal.cont2discrete(cf.tf_polynomials(mount, **p), t[1] - t[0], "foh")
    return signal.lfilter(np.ravel(num), den, u)


# ----------------------------------------------------------------------- sine fitting

def test_sine_fit_exact_on_any_sampling():
    rng = np.random.default_rng(0)
    t = np.sort(rng.uniform(0, 2.37, 500))              # non-uniform, non-integer periods
    y = 0.3 + 1.7 * np.cos(2 * np.pi * 2.2 * t - 0.9)
    fit = est.sine_fit(t, y, 2.2)
    assert fit.amplitude == pytest.approx(1.7, rel=1e-12)
    assert fit.phase == pytest.approx(-0.9, abs=1e-12)
    assert fit.offset == pytest.approx(0.3, abs=1e-12) and fit.residual_rms < 1e-12
    assert fit.phasor == pytest.approx(1.7 * np.exp(-0.9j))


@pytest.mark.parametrize("mount", tuple(cf.ARTICLE_EQUATIONS))
def test_stepped_sine_from_rest_recovers_T(mount):
    records = []
    for f in (0.3, 1.2, 5.0, 30.0):
        fs = 100 * f                                     # FOH error ~3e-4
        t = np.arange(0, 8.0 + 8 / f, 1 / fs)            # 8 s: slowest pole -2 1/s
        u = ex.Sine(1e-3, f).s(t)
        records.append((f, t, u, from_rest(mount, t, u)))
    frf = est.stepped_sine_frf(records, t_start=8.0)
    ref = cf.transmissibility(mount, frf.frequency_hz)
    np.testing.assert_allclose(frf.response, ref, rtol=1e-3)
    assert frf.method == "stepped-sine" and frf.magnitude.shape == (4,)


def test_steady_state_reached_judges_from_data():
    f = 1.0
    t = np.arange(0, 20.0, 1 / 500)
    u = ex.Sine(1e-3, f).s(t)
    y = from_rest("typeII", t, u, Kd=1600.0)           # slowest pole -2.1 1/s
    early = t < 3.0
    assert not est.steady_state_reached(t[early], y[early], f, rtol=1e-3)
    assert est.steady_state_reached(t, y, f, rtol=1e-3)
    assert not est.steady_state_reached(t[:100], y[:100], f)   # too short to judge


# -------------------------------------------------------------------------- multisine

MS = ex.Multisine.for_band(0.1, 20.0, 30, 10.0)


@pytest.mark.parametrize("mount", tuple(cf.ARTICLE_EQUATIONS))
def test_multisine_exact_bins(mount):
    fs = 200.0
    t = np.arange(0, 3 * MS.period, 1 / fs)
    frf = est.multisine_frf(t, MS.s(t), steady_state(mount, MS, t), MS.period, MS.harmonics)
    np.testing.assert_allclose(frf.frequency_hz, MS.frequencies_hz)
    np.testing.assert_allclose(frf.response, cf.transmissibility(mount, frf.frequency_hz),
                               rtol=1e-9)
    assert np.all(frf.noise < 1e-12)


def test_multisine_from_rest_needs_the_transient_skipped():
    fs = 2000.0
    t = np.arange(0, 3 * MS.period, 1 / fs)
    u = MS.s(t)
    y = from_rest("parallel", t, u, C=400.0)           # slowest decay: e^{-0.8 t}
    ref = cf.transmissibility("parallel", MS.frequencies_hz, C=400.0)
    good = est.multisine_frf(t, u, y, MS.period, MS.harmonics, transient_periods=1)
    bad = est.multisine_frf(t, u, y, MS.period, MS.harmonics, transient_periods=0)
    err = lambda r: np.max(np.abs(r.response / ref - 1))
    assert err(good) < 1e-3 < err(bad)                  # found 3.6e-4 against 8.5 %
    with pytest.raises(ValueError, match="not an integer"):
        est.multisine_frf(t[::3], u[::3], y[::3], MS.period + 1e-3, MS.harmonics)


def test_multisine_noise_estimate_is_calibrated():
    fs = 200.0
    t = np.arange(0, 16 * MS.period, 1 / fs)
    y = steady_state("series", MS, t)
    ref = cf.transmissibility("series", MS.frequencies_hz)
    ratios = []
    for seed in range(4):
        yn = y + np.random.default_rng(seed).normal(0, 2e-4, t.size)
        frf = est.multisine_frf(t, MS.s(t), yn, MS.period, MS.harmonics, transient_periods=0)
        ratios.append(np.abs(frf.response - ref) / frf.noise)
    # the actual error is of the size of the standard error: rms ratio ~ 1 (found 1.03)
    assert 0.6 < np.sqrt(np.mean(np.square(ratios))) < 1.5


# --------------------------------------------------------------------------- H1 / H2

BLR = ex.BandLimitedRandom(1e-3, 0.2, 40.0, 0.05, seed=2)   # 796 lines, period 20 s
FS = 128.0


@pytest.fixture(scope="module")
def blr_record():
    t = np.arange(0, 6 * BLR.period, 1 / FS)                 # 120 s
    return t, lines_on_grid(BLR.frequencies_hz, BLR.amplitudes, BLR.phases, BLR.period, t)


@pytest.mark.parametrize("mount, kw", [("series", {}), ("parallel", {}), ("typeII", dict(Kd=1600.0))])
def test_h1_noise_free(blr_record, mount, kw):
    t, u = blr_record
    h1, h2 = est.h1_h2(u, steady_state(mount, BLR, t, **kw), FS, nperseg=2048)
    band = (h1.frequency_hz > 0.5) & (h1.frequency_hz < 30)
    r = h1.response[band] / cf.transmissibility(mount, h1.frequency_hz[band], **kw)
    # tolerance 3 %, 0.03 rad (found <= 2.1 %, 0.017 rad: parallel): Welch bias from the
    # Hann smoothing over 0.0625 Hz bins and from the impulse response length (group
    # delay / segment length, 16 s segments)
    np.testing.assert_allclose(np.abs(r), 1, atol=0.03)
    np.testing.assert_allclose(np.angle(r), 0, atol=0.03)
    assert np.all(h1.coherence[band] > 0.98)
    assert h1.method == "H1" and h2.method == "H2"


def test_h1_h2_with_output_noise(blr_record):
    """Series mount: |T| falls to ~1e-3 at 40 Hz, so output sensor noise takes over."""
    t, u = blr_record
    y = steady_state("series", BLR, t)
    yn = y + np.random.default_rng(5).normal(0, 2e-6, t.size)
    h1, h2 = est.h1_h2(u, yn, FS, nperseg=1024)
    f, coh = h1.frequency_hz, h1.coherence
    ref = cf.transmissibility("series", f)
    low, high = (f > 0.5) & (f < 5), (f > 30) & (f < 40)
    assert np.all(coh[low] > 0.95)                      # found min 0.989
    assert np.median(coh[high]) < 0.6                   # found 0.43: noise dominates
    ok = coh > 0.9                                      # H1 is unbiased by output noise
    assert ok.sum() > 100
    e = h1.response[ok] / ref[ok]
    assert np.sqrt(np.mean(np.abs(e - 1) ** 2)) < 0.06  # found 0.03 (random error)
    assert abs(np.median(np.abs(e)) - 1) < 0.02
    # H2 is biased up by output noise (found x2.4 at 30-40 Hz); H1 / H2 = coherence
    assert np.all(np.abs(h2.response[high]) > np.abs(h1.response[high]))
    assert np.median(np.abs(h2.response[high] / ref[high])) > 1.5
    np.testing.assert_allclose(np.abs(h1.response / h2.response), coh, rtol=1e-9)


# --------------------------------------------------------------------------- impulse

def pulse_record(mount, duration, fs=4000.0, **p):
    pulse = ex.Pulse(1e-3, 0.005, start=0.01)
    t = np.arange(0, duration, 1 / fs)
    ua = pulse.a(t)                                     # base acceleration, as measured
    return t, ua, from_rest(mount, t, ua, **p)          # body acceleration (same T)


@pytest.mark.parametrize("mount", tuple(cf.ARTICLE_EQUATIONS))
def test_impulse_no_window(mount):
    t, u, y = pulse_record(mount, 10.0)
    frf = est.impulse_frf(t, u, y, window="none", fmax=100.0)
    band = frf.frequency_hz >= 0.2
    ref = cf.transmissibility(mount, frf.frequency_hz[band])
    # found 0.21 % at 100 Hz = the lsim first-order-hold error (pi f / fs)^2 / 3
    np.testing.assert_allclose(frf.response[band], ref, rtol=5e-3, atol=1e-6)
    assert frf.s_real == 0.0


def test_impulse_exponential_window_is_shifted_T():
    # C = 400 decays as e^{-0.8 t}: a 2 s record truncates the ring-down (leakage)
    t, u, y = pulse_record("parallel", 2.0, C=400.0)
    plain = est.impulse_frf(t, u, y, window="none", fmax=50.0)
    expw = est.impulse_frf(t, u, y, window="exponential", decay=0.25, fmax=50.0)
    f = expw.frequency_hz
    assert expw.s_real == pytest.approx(4.0)
    shifted = cf.transmissibility_s("parallel", expw.s_real + 2j * np.pi * f, C=400.0)
    np.testing.assert_allclose(expw.response, shifted, rtol=5e-3)       # found 5e-4
    true = cf.transmissibility("parallel", f, C=400.0)
    peak = (f > 0.99) & (f < 1.51)                     # 1.0 and 1.5 Hz (0.5 Hz bins)
    assert np.max(np.abs(expw.response[peak] / true[peak] - 1)) > 0.3   # window damping
    true_p = cf.transmissibility("parallel", plain.frequency_hz, C=400.0)
    assert np.max(np.abs(plain.response / true_p - 1)) > 0.1             # leakage

    # the documented correction recovers the true mode from the windowed one
    zeta, fn = 400 / (2 * np.sqrt(16000 * 250)), cf.natural_frequency_hz()
    wn, a = 2 * np.pi * fn, 4.0
    p_w = -zeta * wn - a + 1j * wn * np.sqrt(1 - zeta**2)
    zeta_m, fn_m = -p_w.real / abs(p_w), abs(p_w) / (2 * np.pi)
    z, f0 = est.exponential_window_correction(zeta_m, fn_m, decay=0.25)
    assert z == pytest.approx(zeta, rel=1e-12) and f0 == pytest.approx(fn, rel=1e-12)


def test_impulse_force_window_rejects_input_noise():
    t, u, y = pulse_record("series", 10.0)
    un = u + np.random.default_rng(1).normal(0, 1e-4 * np.max(np.abs(u)), u.size)
    raw = est.impulse_frf(t, un, y, window="none", fmax=50.0)
    fw = est.impulse_frf(t, un, y, window="force", fmax=50.0)
    # an acceleration pulse has little low-frequency content: judge 5-50 Hz
    def err(r):
        m = r.frequency_hz >= 5.0
        return np.median(np.abs(r.response[m] / cf.transmissibility("series", r.frequency_hz[m]) - 1))
    assert err(fw) < 0.1 * err(raw) and err(fw) < 0.01   # found 0.24 % against 11.6 %


def test_frf_magnitude_phase():
    f = np.geomspace(0.1, 100, 50)
    frf = est.FRF(f, cf.transmissibility("series", f), method="x")
    np.testing.assert_allclose(frf.magnitude, np.abs(frf.response))
    assert frf.phase_deg[0] == pytest.approx(-9.0, abs=0.1) and frf.phase_deg[-1] < -170
