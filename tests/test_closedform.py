"""Closed forms against an independent solution of the governing equations, and the
article's qualitative facts (numbers found are stated in each test)."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy import signal

from mountfmi import closedform as cf

F = np.geomspace(0.01, 100.0, 3001)
#: The article's four mounts (its Eqs. 6, 7, 14, 15), whose governing equations are below.
ARTICLE = tuple(cf.ARTICLE_EQUATIONS)


def solve_governing(mount, f, M, K, C, Cd=None, Kd=None):
    """X/Y from the equations of motion of MODELS.md as a linear system per frequency.

    Unknowns [X, Xd] (the separator node Xd), base displacement Y = 1.
    """
    out = []
    for s in 2j * np.pi * np.atleast_1d(f):
        if mount == "parallel":        # M x'' + C(x' - y') + K(x - y) = 0
            out.append((C * s + K) / (M * s**2 + C * s + K))
            continue
        if mount == "series":          # M x'' + K(x - xd) = 0; C(xd' - y') + K(xd - x) = 0
            A = [[M * s**2 + K, -K], [-K, C * s + K]]
            b = [0, C * s]
        elif mount == "typeI":         # Eq. 8, 9
            A = [[M * s**2 + Cd * s + K, -(Cd * s + K)], [-(Cd * s + K), (Cd + C) * s + K]]
            b = [0, C * s]
        else:                          # Eq. 11, 12 (C y' + Kd y on the right)
            A = [[M * s**2 + K, -K], [-K, C * s + K + Kd]]
            b = [0, C * s + Kd]
        out.append(np.linalg.solve(np.array(A, complex), np.array(b, complex))[0])
    return np.array(out)


pos = st.floats(min_value=0.05, max_value=20.0)


@settings(max_examples=40, deadline=None)
@given(mount=st.sampled_from(ARTICLE), m=pos, k=pos, c=pos, cd=pos, kd=pos)
def test_transmissibility_matches_governing_equations(mount, m, k, c, cd, kd):
    p = dict(M=250 * m, K=16000 * k, C=1000 * c, Cd=1000 * cd, Kd=8000 * kd)
    use = {n: p[n] for n in cf.parameters_of(mount)}
    f = np.geomspace(0.01, 200, 60)
    ref = solve_governing(mount, f, **{**dict(Cd=None, Kd=None), **use})
    np.testing.assert_allclose(cf.transmissibility(mount, f, **use), ref, rtol=1e-10)


def hand_polynomials(mount, M, K, C, Cd=None, Kd=None):
    """Uncancelled polynomials written out from the determinant (Cramer's rule)."""
    pm, ps = np.polymul, np.polysub
    if mount == "parallel":
        return [C, K], [M, C, K]
    if mount == "series":
        return pm([K], [C, 0]), ps(pm([M, 0, K], [C, K]), [K * K])
    if mount == "typeI":
        return pm([C, 0], [Cd, K]), ps(pm([M, Cd, K], [Cd + C, K]), pm([Cd, K], [Cd, K]))
    return pm([K], [C, Kd]), ps(pm([M, 0, K], [C, K + Kd]), [K * K])


@pytest.mark.parametrize("mount", ARTICLE)
def test_against_scipy_freqs_and_tf_polynomials(mount):
    p = {n: cf.ARTICLE_VALUES[n] for n in cf.parameters_of(mount)}
    w = 2 * np.pi * F
    _, h_hand = signal.freqs(*hand_polynomials(mount, **p), worN=w)
    _, h_tf = signal.freqs(*cf.tf_polynomials(mount, **p), worN=w)
    T = cf.transmissibility(mount, F, **p)
    np.testing.assert_allclose(T, h_hand, rtol=1e-9)
    np.testing.assert_allclose(T, h_tf, rtol=1e-12)


@pytest.mark.parametrize("mount", ARTICLE)
def test_article_equations_equal_k_over_ms2_plus_k(mount):
    p = {n: cf.ARTICLE_VALUES[n] for n in cf.parameters_of(mount)}
    s = 2j * np.pi * F
    k = cf.dynamic_stiffness(mount, s, **p)
    np.testing.assert_allclose(cf.ARTICLE_EQUATIONS[mount](s, **p),
                               k / (p["M"] * s**2 + k), rtol=1e-11)
    np.testing.assert_allclose(cf.transmissibility_s(mount, s, **p),
                               k / (p["M"] * s**2 + k), rtol=1e-11)


@pytest.mark.parametrize("mount", ARTICLE)
def test_unit_transmissibility_at_dc(mount):
    assert cf.transmissibility(mount, 0.0) == pytest.approx(1.0, abs=1e-15)
    assert abs(cf.transmissibility(mount, 1e-6)) == pytest.approx(1.0, abs=1e-6)


def test_submount_limits_reduce_to_series():
    s = 2j * np.pi * F
    M, K, C = 250.0, 16000.0, 1000.0
    np.testing.assert_allclose(cf.T2e_I(s, M, K, C, 0.0), cf.T2(s, M, K, C), rtol=1e-12)
    np.testing.assert_allclose(cf.T2e_II(s, M, K, C, 0.0), cf.T2(s, M, K, C), rtol=1e-12)
    ser = cf.transmissibility("series", F)
    np.testing.assert_allclose(cf.transmissibility("typeI", F, Cd=1e-6), ser, rtol=1e-6)
    np.testing.assert_allclose(cf.transmissibility("typeII", F, Kd=1e-6), ser, rtol=1e-6)


def test_broadcasting_over_parameters():
    C = np.array([400.0, 1000.0, 2000.0])
    T = cf.transmissibility("series", F[None, :], C=C[:, None])
    assert T.shape == (3, F.size)
    for i, c in enumerate(C):
        np.testing.assert_allclose(T[i], cf.transmissibility("series", F, C=c))
    mag, ph = cf.magnitude_phase(T)
    assert mag.shape == ph.shape == T.shape


@pytest.mark.parametrize("kwargs, word", [
    (dict(Kd=1.0), "Kd"), (dict(C=0.0), "C"), (dict(M=-1.0), "M"),
    (dict(K=np.inf), "K"), (dict(C=np.nan), "C"), (dict(C=np.array([1.0, -2.0])), "C"),
    (dict(Cd="x"), "Cd")])
def test_validation_names_the_parameter(kwargs, word):
    mount = "typeI" if "Cd" in kwargs else "series"
    with pytest.raises(ValueError, match=f"'{word}'"):
        cf.transmissibility(mount, 1.0, **kwargs)


def test_unknown_mount():
    with pytest.raises(ValueError, match="unknown mount"):
        cf.transmissibility("hydro", 1.0)
    assert cf.parameters_of("typeII") == ("M", "K", "C", "Kd")


def test_static_stiffness_and_landmarks():
    assert cf.static_stiffness("parallel") == 16000
    assert cf.static_stiffness("series") == 0 and cf.static_stiffness("typeI") == 0
    assert cf.static_stiffness("typeII", Kd=16000) == pytest.approx(8000)
    s = 1e-9j
    for m in ARTICLE:
        assert cf.dynamic_stiffness(m, s).real == pytest.approx(cf.static_stiffness(m), abs=1e-3)
    assert cf.natural_frequency_hz() == pytest.approx(1.2732395, rel=1e-7)
    assert cf.series_peak_free_limit() == pytest.approx(1414.2136, rel=1e-7)
    assert cf.crossover_frequency_hz() == pytest.approx(1.8006326, rel=1e-7)


@pytest.mark.parametrize("C", [400.0, 1000.0, 2000.0])
def test_parallel_peak_and_crossover(C):
    # found: peaks 1.2609 Hz (|T| 5.123), 1.2072 Hz (2.283), 1.0894 Hz (1.468)
    e = cf.exact_features("parallel", C=C)
    assert not e.peak_at_edge and 1.0 < e.peak_hz < 1.2732
    assert e.crossing_hz == pytest.approx(cf.crossover_frequency_hz(), rel=1e-10)


def test_parallel_article_trends():
    pk = [cf.exact_features("parallel", C=c) for c in (400, 1000, 2000)]
    assert pk[0].peak_hz == pytest.approx(1.2609, abs=1e-3)   # near 1.273 Hz at low C
    assert pk[0].peak_magnitude > pk[1].peak_magnitude > pk[2].peak_magnitude
    f = np.geomspace(2.0, 100, 50)                            # above the crossover
    m = [np.abs(cf.transmissibility("parallel", f, C=c)) for c in (400, 1000, 2000)]
    assert np.all(m[0] < m[1]) and np.all(m[1] < m[2])


def test_series_peak_free_limit_and_article_cases():
    lim = cf.series_peak_free_limit()
    f = np.geomspace(1e-3, 1e3, 20001)
    for C in (400.0, 1000.0, 0.999 * lim):
        assert np.all(np.abs(cf.transmissibility("series", f, C=C)) <= 1.0 + 1e-15), C
        assert cf.exact_features("series", C=C).crossing_hz is None
    e = cf.exact_features("series", C=1.001 * lim)
    assert not e.peak_at_edge and e.peak_magnitude > 1.0
    e = cf.exact_features("series", C=2000.0)     # found: 1.1547 at 0.9003 Hz
    assert e.peak_magnitude == pytest.approx(2 / np.sqrt(3), rel=1e-9)
    assert e.peak_hz == pytest.approx(0.9003, abs=1e-3)
    assert e.crossing_hz == pytest.approx(1.27324, abs=1e-4)  # = f_n when C^2 = M K


def test_high_frequency_slopes():
    for mount, slope in [("parallel", -20), ("typeI", -20), ("series", -40), ("typeII", -40)]:
        assert cf.slope_db_per_decade(mount, 100.0) == pytest.approx(slope, abs=0.05)
        m10, m100 = np.abs(cf.transmissibility(mount, [10.0, 100.0]))
        assert 20 * np.log10(m100 / m10) == pytest.approx(slope, abs=2.5)
    # exact slope formula against a numerical derivative
    f = np.geomspace(0.05, 50, 7)
    for mount in ARTICLE:
        h = 1e-6
        num = (20 * np.log10(np.abs(cf.transmissibility(mount, f * 10**h))
                             / np.abs(cf.transmissibility(mount, f * 10**-h)))) / (2 * h)
        np.testing.assert_allclose(cf.slope_db_per_decade(mount, f), num, atol=1e-4)


def test_type_ii_secondary_peak():
    # found: Kd 1600 -> 0.3509 Hz |T| 1.326; 8000 -> 0.7427 Hz 3.004; 16000 -> 0.9083 Hz 6.030
    e = [cf.exact_features("typeII", Kd=kd) for kd in (1600.0, 8000.0, 16000.0)]
    assert e[0].peak_hz == pytest.approx(0.351, abs=0.005)
    assert 0.25 < e[0].peak_hz < 0.4 and e[0].peak_magnitude > 1
    assert e[0].peak_hz < e[1].peak_hz < e[2].peak_hz
    assert e[0].peak_magnitude < e[1].peak_magnitude < e[2].peak_magnitude


def test_type_i_cd_matters_little_at_low_frequency():
    # found: Cd 200 vs 2000 differ by at most 1.69 dB below 3 Hz, but by up to 12.0 dB at
    # 10-100 Hz (type I keeps a damper path: -20 dB/decade like the parallel mount)
    f = np.geomspace(0.01, 3.0, 500)
    a, b = (np.abs(cf.transmissibility("typeI", f, Cd=cd)) for cd in (200.0, 2000.0))
    assert np.max(np.abs(20 * np.log10(a / b))) < 1.75
    f = np.geomspace(10.0, 100.0, 50)
    a, b = (np.abs(cf.transmissibility("typeI", f, Cd=cd)) for cd in (200.0, 2000.0))
    assert np.max(np.abs(20 * np.log10(a / b))) > 10.0
    assert np.all(np.abs(cf.transmissibility("typeI", F, Cd=2000.0)) < 1.0)


def test_phase_unwrapped_from_zero():
    T = np.array([cf.transmissibility(m, F) for m in ARTICLE])
    _, ph = cf.magnitude_phase(T)
    assert np.all(np.abs(ph[:, 0]) < 1.0)
    assert np.all(np.abs(np.diff(ph, axis=1)) < 5.0)
    np.testing.assert_allclose(ph[:, -1], [-91.09, -178.54, -90.55, -178.54], atol=0.01)
    # a phase that wraps past -180 is continued, not folded back
    _, p3 = cf.magnitude_phase(T[1] ** 2)
    assert p3[-1] == pytest.approx(2 * ph[1, -1], abs=1e-6)


@pytest.mark.parametrize("mount, kw", [("parallel", dict(C=400.0)), ("series", dict(C=2000.0)),
                                       ("typeII", dict(Kd=1600.0)), ("series", dict(C=1000.0))])
def test_sampled_features_match_exact(mount, kw):
    # 150 log points over 3.3 decades (5 % steps), like an FMU sweep: the 3-point
    # parabola is second-order accurate, found errors <= 0.3 % (0.02 % at 400 points)
    f = np.geomspace(0.05, 100, 150)
    got = cf.curve_features(f, np.abs(cf.transmissibility(mount, f, **kw)))
    ref = cf.exact_features(mount, fmin=0.05, fmax=100.0, **kw)
    assert got.peak_at_edge == ref.peak_at_edge
    assert got.peak_hz == pytest.approx(ref.peak_hz, rel=5e-3)
    assert got.peak_magnitude == pytest.approx(ref.peak_magnitude, rel=5e-3)
    if ref.crossing_hz is None:
        assert got.crossing_hz is None
    else:
        assert got.crossing_hz == pytest.approx(ref.crossing_hz, rel=2e-3)
    assert got.magnitude_10hz == pytest.approx(ref.magnitude_10hz, rel=2e-3)
    assert got.magnitude_100hz == pytest.approx(ref.magnitude_100hz, rel=1e-12)
    assert set(got.as_dict()) >= {"peak_hz", "crossing_hz", "magnitude_10hz"}
