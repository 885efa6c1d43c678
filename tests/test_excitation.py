"""Excitation signals: exact derivatives against finite differences, spectra, ISO 8608."""
import numpy as np
import pytest
from scipy import signal

from mountfmi import excitation as ex

SIGNALS = [
    ex.Sine(2e-3, 3.0, 0.4),
    ex.Multisine.for_band(0.1, 100.0, 40, 20.0),
    ex.Multisine.for_band(0.5, 50.0, 20, 10.0, flat="acceleration"),
    ex.LogChirp(0.1, 100.0, 30.0, 1e-3, 0.2),
    ex.LinearChirp(0.1, 20.0, 30.0, 1e-3, 0.2),
    ex.Pulse(1e-3, 0.05, start=0.1),
    ex.Pulse(0.1, 0.05, start=0.1, kind="velocity"),
    ex.BandLimitedRandom(1e-3, 0.5, 20.0, 0.05, seed=1),
    ex.ISO8608Road("C", 20.0, dn=0.01),
]


@pytest.mark.parametrize("sig", SIGNALS, ids=lambda s: type(s).__name__)
def test_derivatives_match_finite_differences(sig):
    t = np.linspace(0.05, 0.3, 41) if isinstance(sig, ex.Pulse) else np.linspace(0.0, 5.0, 41)
    h = 1e-6
    D = sig.derivatives(t, 3)
    assert D.shape == (4, t.size)
    np.testing.assert_array_equal(D[0], sig.s(t))
    np.testing.assert_array_equal(D[1], sig.v(t))
    np.testing.assert_array_equal(D[2], sig.a(t))
    for n in (1, 2, 3):
        fd = (sig.derivatives(t + h, n - 1)[n - 1] - sig.derivatives(t - h, n - 1)[n - 1]) / (2 * h)
        scale = np.max(np.abs(D[n])) + 1e-300
        # 1e-4: at a Pulse's ends the 4th derivative jumps, so the FD error there is O(h)
        np.testing.assert_allclose(D[n], fd, atol=1e-4 * scale, err_msg=f"order {n}")


def test_vectorised_over_any_shape():
    sig = SIGNALS[1]
    t = np.linspace(0, 1, 12).reshape(3, 4)
    assert sig.s(t).shape == (3, 4) and sig.derivatives(t, 2).shape == (3, 3, 4)
    assert np.ndim(sig.s(0.3)) == 0


def test_sine_values():
    s = ex.Sine(2.0, 1.5, 0.3)
    t = np.linspace(0, 2, 9)
    w = 2 * np.pi * 1.5
    np.testing.assert_allclose(s.s(t), 2 * np.sin(w * t + 0.3), atol=1e-15)
    np.testing.assert_allclose(s.a(t), -2 * w**2 * np.sin(w * t + 0.3), atol=1e-12)
    assert s.band_hz == (1.5, 1.5) and s.period == pytest.approx(1 / 1.5)


def test_multisine_on_exact_bins_no_leakage():
    ms = ex.Multisine.for_band(0.1, 100.0, 60, 20.0)
    assert len(ms.harmonics) == 60 and len(set(ms.harmonics)) == 60
    assert ms.frequencies_hz[0] == pytest.approx(0.1) and ms.frequencies_hz[-1] == pytest.approx(100)
    fs = 400.0
    n = ms.samples_per_period(fs)
    X = np.fft.rfft(ms.s(np.arange(n) / fs))
    lines = np.zeros(X.size, bool)
    lines[list(ms.harmonics)] = True
    np.testing.assert_allclose(2 * np.abs(X[lines]) / n, ms.amplitudes, rtol=1e-9)
    assert np.max(np.abs(X[~lines])) < 1e-10 * np.max(np.abs(X))   # no leakage
    with pytest.raises(ValueError, match="not an integer"):
        ms.samples_per_period(333.33)


def test_multisine_schroeder_and_errors():
    ms = ex.Multisine(10.0, (1, 2, 3, 4, 5), 1.0)
    k = np.arange(1, 6)
    np.testing.assert_allclose(ms.phases, -np.pi * k * (k - 1) / 5, atol=1e-12)
    t = np.linspace(0, 10, 20001)
    big = ex.Multisine.for_band(0.1, 100.0, 60, 20.0)
    zero = ex.Multisine(20.0, big.harmonics, big.amplitudes, (0.0,) * 60)
    crest = lambda x: np.max(np.abs(x)) / np.std(x)
    assert crest(big.s(t)) < 0.5 * crest(zero.s(t))        # found 3.6 against 11.0
    with pytest.raises(ValueError, match="lengthen the period"):
        ex.Multisine.for_band(0.1, 1.0, 50, 10.0)
    with pytest.raises(ValueError, match="first bin"):
        ex.Multisine.for_band(0.01, 1.0, 5, 10.0)
    with pytest.raises(ValueError):
        ex.Multisine(10.0, (1, 1, 2))


def test_log_chirp():
    c = ex.LogChirp(0.5, 50.0, 10.0, 1e-3)
    assert c.instantaneous_frequency_hz(10.0) == pytest.approx(50.0)
    assert c.instantaneous_frequency_hz(5.0) == pytest.approx(5.0)
    assert c.v(0.0) == pytest.approx(1e-3 * 2 * np.pi * 0.5)
    with pytest.raises(ValueError):
        c.derivatives(0.0, 4)


def test_linear_chirp():
    c = ex.LinearChirp(0.5, 50.0, 10.0, 1e-3)
    assert c.instantaneous_frequency_hz(10.0) == pytest.approx(50.0)
    assert c.instantaneous_frequency_hz(5.0) == pytest.approx(25.25)
    assert c.v(0.0) == pytest.approx(1e-3 * 2 * np.pi * 0.5)
    # the phase is the integral of 2 pi f: zero crossings of s where it is a multiple of pi
    t = np.linspace(0.0, 10.0, 200001)
    phi = 2 * np.pi * (0.5 * t + 0.5 * 4.95 * t**2)
    np.testing.assert_allclose(c.s(t), 1e-3 * np.sin(phi), atol=1e-15)
    with pytest.raises(ValueError):
        c.derivatives(0.0, 4)


def test_pulse_shape_spectrum_and_smoothness():
    tau = 0.01
    p = ex.Pulse(1e-3, tau, start=0.02)
    t = np.array([0.0, 0.02, 0.0301, 0.05])
    assert np.all(p.derivatives(t, 3) == 0.0)               # outside the contact
    # C^3 at the ends: near contact sin^4 ~ (pi u/tau)^4, so the jerk -> 0 like
    # 24 A (pi/tau)^4 u and velocity, acceleration faster: nothing jumps
    eps = 1e-7
    d = p.derivatives(np.array([0.02 + eps, 0.03 - eps]), 3)
    np.testing.assert_allclose(np.abs(d[3]), 24e-3 * (np.pi / tau) ** 4 * eps, rtol=1e-5)
    np.testing.assert_allclose(np.abs(d[1]), 4e-3 * (np.pi / tau) ** 4 * eps**3, rtol=1e-2)
    assert p.s(0.025) == pytest.approx(1e-3)
    # analytic spectrum against a fine numerical Fourier integral
    fs = 1e5
    tt = np.arange(0, 0.1, 1 / fs)
    f = np.array([0.0, 10.0, 100.0, 250.0])
    num = np.array([np.sum(p.s(tt) * np.exp(-2j * np.pi * fk * tt)) / fs for fk in f])
    np.testing.assert_allclose(p.spectrum(f), num, rtol=1e-6, atol=1e-12)
    assert abs(p.spectrum(3 / tau)) < 1e-15                  # first zero at 3/tau
    lo, hi = p.band_hz
    assert lo == 0 and 100 < hi < 200                        # found 164 Hz for 10 ms
    v = ex.Pulse(0.2, tau, kind="velocity")
    assert v.s(1.0) == pytest.approx(3 / 8 * 0.2 * tau)      # displacement ends offset
    assert v.v(1.0) == 0.0 and v.v(tau / 2) == pytest.approx(0.2)


def test_band_limited_random_deterministic():
    a = ex.BandLimitedRandom(1e-3, 1.0, 10.0, 0.1, seed=7)
    b = ex.BandLimitedRandom(1e-3, 1.0, 10.0, 0.1, seed=7)
    c = ex.BandLimitedRandom(1e-3, 1.0, 10.0, 0.1, seed=8)
    t = np.linspace(0, 3, 101)
    np.testing.assert_array_equal(a.s(t), b.s(t))
    assert not np.allclose(a.s(t), c.s(t))
    assert a.frequencies_hz.size == 91 and a.band_hz == pytest.approx((1.0, 10.0))
    fs = 100.0
    x = a.s(np.arange(0, a.period, 1 / fs))
    assert np.sqrt(np.mean(x**2)) == pytest.approx(1e-3, rel=1e-9)   # one exact period
    assert a == b and hash(a) == hash(b)


def test_iso8608_psd_formula():
    assert ex.iso8608_psd(0.1, "A") == pytest.approx(16e-6)
    assert ex.iso8608_psd(0.1, "B") == pytest.approx(64e-6)
    assert ex.iso8608_psd(0.1, "H") == pytest.approx(16e-6 * 4**7)
    assert ex.iso8608_psd(1.0, "C") == pytest.approx(256e-6 / 100)
    r = ex.ISO8608Road("D", 25.0, dn=0.01)
    assert r.psd_time(2.5) == pytest.approx(ex.iso8608_psd(0.1, "D") / 25.0)
    np.testing.assert_allclose(r.frequencies_hz, r.spatial_frequencies * 25.0)
    with pytest.raises(ValueError, match="road_class"):
        ex.ISO8608Road("Z", 10.0)


def test_park_miller_is_the_minimal_standard_generator():
    """Park & Miller (1988)'s own check: from 1 the 10,000th state is 1043618065, the
    start x_0 of seed 0 (the road skips 10,000 states after seed + 1); a loop in
    integers gives the same states for other seeds."""
    M, x = 2**31 - 1, 1
    for _ in range(10_000):
        x = x * 16807 % M
    assert x == 1043618065
    for seed in (0, 4, 2**31 - 3):
        x = seed + 1
        for _ in range(10_000):
            x = x * 16807 % M
        want = []
        for _ in range(5):
            x = x * 16807 % M
            want.append(x)
        assert ex.park_miller_states(seed, 5).tolist() == want
    for bad in (-1, 2**31 - 2, 1.5, True, "3"):
        with pytest.raises(ValueError, match="seed must be an integer 0..2147483645"):
            ex.park_miller_states(bad, 3)


def test_iso8608_road_phases_come_from_park_miller():
    """Line i (from the bottom of the band) has the phase x_i (2 pi / M) of the seed's
    states, whatever the band: the road the BaseRoad source FMU makes."""
    r = ex.ISO8608Road("C", 20.0, n_min=0.5, n_max=1.0, dn=0.01, seed=9)
    assert r.frequencies_hz.size == 51
    want = ex.park_miller_states(9, 51) * (2 * np.pi / (2**31 - 1))
    assert np.array_equal(r.phases, want)
    assert not np.array_equal(r.phases, ex.ISO8608Road("C", 20.0, 0.5, 1.0, 0.01, seed=10).phases)
    with pytest.raises(ValueError, match="seed"):
        ex.ISO8608Road("C", 20.0, seed=-1)


def test_iso8608_welch_matches_formula():
    """Welch PSD of a generated class C road at 20 m/s against Gd(f/v)/v.

    Tolerance: each third-octave band from 0.5 Hz to the top of the band within 15 %,
    and the mean absolute deviation over the bands below 5 % (found 1.2 %, max 3.6 % with the
    Park-Miller phases; 1.8 %, 4.8 % with the numpy phases before).
    """
    r = ex.ISO8608Road("C", 20.0, dn=0.004, seed=3)
    fs = 200.0
    z = r.s(np.arange(0, 100.0, 1 / fs))
    f, P = signal.welch(z, fs=fs, nperseg=2048)
    edges = 2 ** (np.arange(-3, 3 * np.log2(r.band_hz[1] / 1.5)) / 3)
    ratios = []
    for a, b in zip(edges[:-1], edges[1:]):
        m = (f >= a) & (f < b)
        if m.any():
            ratios.append(P[m].mean() / r.psd_time(f[m]).mean())
    ratios = np.array(ratios)
    assert ratios.size >= 15
    assert np.all(np.abs(ratios - 1) < 0.15), ratios
    assert np.mean(np.abs(ratios - 1)) < 0.05


@pytest.mark.parametrize("make", [
    lambda: ex.Sine(0.0, 1.0), lambda: ex.Sine(1.0, -1.0), lambda: ex.LogChirp(1, 1, 10),
    lambda: ex.LinearChirp(1, 1, 10), lambda: ex.LinearChirp(1, 2, -1),
    lambda: ex.Pulse(1.0, 0.01, kind="force"), lambda: ex.BandLimitedRandom(1.0, 5, 6, 10),
    lambda: ex.ISO8608Road("A", float("nan"))])
def test_invalid_arguments(make):
    with pytest.raises(ValueError):
        make()
