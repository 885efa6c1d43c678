"""Experiments: every method recovers the closed form, and the accuracy targets hold.

Targets (issue): over 200 log-spaced points 0.1-100 Hz at default settings the
monolithic FMU reproduces the closed form within 0.1 % in |T|, the stitched
co-simulation within 0.5 % and 0.5 deg. The 200-point stitched curves take tens of
seconds each through the co-simulation master, so they are marked slow; a fast
representative (coarse grid, same settings) stays in the unit suite.
"""

import numpy as np
import pytest

from mountfmi import closedform as cf
from mountfmi import experiment as E

GRID = np.geomspace(0.1, 100.0, 200)
ARTICLE = ("parallel", "series", "typeI", "typeII")


def _check(res, mag_tol, phase_tol):
    assert res.closed_form is not None
    assert res.max_magnitude_error <= mag_tol, (
        f"{res.mount} {res.method} {res.assembly}: |T| error {res.max_magnitude_error:.2e} "
        f"at {res.frequency_hz[np.argmax(np.abs(res.magnitude_error))]:.3g} Hz")
    assert res.max_phase_error_deg <= phase_tol, (
        f"{res.mount} {res.method} {res.assembly}: phase error {res.max_phase_error_deg:.2e} "
        f"deg at {res.frequency_hz[np.argmax(np.abs(res.phase_error_deg))]:.3g} Hz")


# ---------------------------------------------------------------- parsing, validation

def test_parse_freq():
    f = E.parse_freq("0.1:100:200:log")
    np.testing.assert_allclose(f, GRID)
    np.testing.assert_allclose(E.parse_freq("1:5:5:lin"), [1, 2, 3, 4, 5])
    np.testing.assert_allclose(E.parse_freq("2:20:3"), [2, np.sqrt(40), 20])  # log default
    np.testing.assert_allclose(E.parse_freq("7.5"), [7.5])
    for bad, word in [("0:10:5:log", "START"), ("10:1:5:log", "STOP"), ("1:10:x:log", "N"),
                      ("1:10:0:log", "N"), ("1:10:5:cubic", "spacing"), ("a:10:5", "number"),
                      ("1:2", "expected"), ("", "START:STOP")]:
        with pytest.raises(ValueError, match=word):
            E.parse_freq(bad)


def test_parse_set():
    assert E.parse_set(["K=16000", " C = 1e3 "]) == {"K": 16000.0, "C": 1000.0}
    assert E.parse_set([]) == {}
    for bad, word in [(["K"], "NAME=VALUE"), (["K=abc"], "not a number"),
                      (["=3"], "parameter name"), (["K=1", "K=2"], "twice")]:
        with pytest.raises(ValueError, match=word):
            E.parse_set(bad)


def test_validate_params():
    assert E.validate_params("typeIII") == {"M": 250.0, "K": 16000.0, "C": 1000.0,
                                            "Cd": 1000.0, "Kd": 8000.0}
    assert E.validate_params("series", {"C": 400})["C"] == 400.0
    with pytest.raises(ValueError, match="'Kd'.*series"):
        E.validate_params("series", {"Kd": 1.0})
    with pytest.raises(ValueError, match="'M'.*> 0"):
        E.validate_params("parallel", {"M": -250})
    with pytest.raises(ValueError, match="'C'.*> 0"):
        E.validate_params("parallel", {"C": 0})
    with pytest.raises(ValueError, match="unknown mount"):
        E.validate_params("hydraulic")


def test_transmissibility_rejects_bad_requests():
    with pytest.raises(ValueError, match="'Cd'"):
        E.transmissibility("parallel", [1.0], {"Cd": 3.0})
    with pytest.raises(ValueError, match="'M'"):
        E.transmissibility("series", [1.0], {"M": -1.0}, method="linearize")
    with pytest.raises(ValueError, match="unknown method"):
        E.transmissibility("series", [1.0], method="hammer")
    with pytest.raises(ValueError, match="unknown assembly"):
        E.transmissibility("series", [1.0], assembly="glued")
    with pytest.raises(ValueError, match="increasing"):
        E.transmissibility("series", [2.0, 1.0], method="linearize")
    with pytest.raises(ValueError, match="unknown option"):
        E.transmissibility("series", [1.0], method="multisine", colour="red")
    # the random source FMU takes 128 lines: decade-wide Welch bands need ~1300
    with pytest.raises(ValueError, match="at most 128.*stitched-external"):
        E.transmissibility("series", [1.0, 5.0], method="random", assembly="stitched",
                           decade_bands=10.0)


# ------------------------------------------------------------------------ linearize

@pytest.mark.parametrize("assembly", ["monolithic", "stitched"])
@pytest.mark.parametrize("mount", ARTICLE)
def test_linearize_is_exact(mount, assembly):
    res = E.transmissibility(mount, GRID, method="linearize", assembly=assembly)
    _check(res, 1e-9, 1e-7)
    assert "exact T(s) derived from QuarterCar" in res.info["closed_form_source"]
    assert ("separately" in res.info["linearized"]) == (assembly != "monolithic")


def test_typeIII_reference_is_its_derived_transfer_function():
    res = E.transmissibility("typeIII", GRID, method="linearize", assembly="stitched")
    assert "derived from QuarterCarTypeIII" in res.info["closed_form_source"]
    _check(res, 1e-9, 1e-7)     # stitched linear coupling = the exact T(s)
    # the limit Cd -> 0 is the type II mount
    near2 = E.transmissibility("typeIII", GRID[::10], {"Cd": 1e-6}, method="linearize")
    np.testing.assert_allclose(near2.response, cf.transmissibility("typeII", GRID[::10]),
                               rtol=1e-6)


# ------------------------------------------- accuracy targets, monolithic (200 points)

@pytest.mark.parametrize("mount", ARTICLE)
def test_monolithic_multisine_meets_target(mount):
    res = E.transmissibility(mount, GRID)          # defaults: multisine, monolithic
    _check(res, 1e-3, 0.1)
    assert res.frequency_hz.size == 200
    assert res.info["max_frequency_offset"] <= 0.005
    assert all(b["converged"] for b in res.info["bands"])
    # the lines are the requested grid moved to the nearest harmonic of each band
    np.testing.assert_allclose(res.frequency_hz, GRID, rtol=0.005)
    assert res.info["seconds"] < 30


def test_monolithic_stepped_sine_meets_target():
    res = E.transmissibility("typeII", GRID, {"Kd": 1600.0}, method="stepped-sine")
    _check(res, 1e-3, 0.1)
    np.testing.assert_array_equal(res.frequency_hz, GRID)
    assert not res.info.get("warnings")


@pytest.mark.slow
@pytest.mark.parametrize("mount", ARTICLE + ("typeIII",))
def test_monolithic_stepped_sine_all_mounts(mount):
    _check(E.transmissibility(mount, GRID, method="stepped-sine"), 1e-3, 0.1)


def test_typeII_slow_pole_settles():
    """Kd = 1600: pole at -0.92 +/- 4.7j rad/s, the slowest transient of all mounts."""
    f = np.array([0.3, 0.75, 0.8, 1.0])
    res = E.transmissibility("typeII", f, {"Kd": 1600.0}, method="stepped-sine")
    _check(res, 1e-4, 0.01)


def test_multisine_at_requested_frequencies():
    f = np.geomspace(0.5, 20, 40)
    res = E.transmissibility("parallel", f, {"C": 400.0}, at="requested")
    np.testing.assert_array_equal(res.frequency_hz, f)
    assert "interpolated" in res.info
    _check(res, 2e-3, 0.2)


# --------------------------------------------------- the other methods (looser, coarse)

def test_chirp_h1_with_coherence():
    f = np.geomspace(0.3, 30, 30)
    res = E.transmissibility("parallel", f, method="chirp")
    _check(res, 2e-3, 0.1)
    assert res.coherence is not None and np.min(res.coherence) > 0.999
    assert res.info["h2_h1_max_deviation"] < 2e-3       # noise free: H2 = H1


def test_impulse_fft_ratio():
    f = np.geomspace(0.2, 50, 30)
    res = E.transmissibility("typeII", f, method="impulse")
    _check(res, 1e-3, 0.05)
    assert res.info["tail_level"] < 1e-6 and res.info["s_real"] == 0.0


def test_random_h1_with_coherence():
    f = np.geomspace(1.0, 50, 25)
    res = E.transmissibility("series", f, method="random")
    _check(res, 0.02, 1.0)
    assert np.min(res.coherence) > 0.99


def test_random_iso8608_road():
    f = np.geomspace(2.0, 20, 12)
    res = E.transmissibility("parallel", f, method="random", signal="iso8608")
    _check(res, 0.03, 1.5)
    assert np.min(res.coherence) > 0.98


def test_random_iso8608_road_on_the_stitched_assembly():
    """The road from the road source FMU (BaseRoad makes each Welch band's ISO 8608 road,
    up to 300 lines, from class, speed, band and seed) through the mount and Body FMUs:
    within the random method's tolerance (measured 0.35 %, 0.75 deg), and the same curve
    as the stitched-external car driven by the harness's own road, to 1e-9 (measured
    7e-15): the FMU's road is the harness's."""
    f = np.geomspace(2.0, 20, 12)
    kw = dict(method="random", signal="iso8608", decade_bands=1.5)
    res = E.transmissibility("parallel", f, assembly="stitched", **kw)
    _check(res, 0.03, 1.5)
    ext = E.transmissibility("parallel", f, assembly="stitched-external", **kw)
    assert np.max(np.abs(res.response / ext.response - 1)) <= 1e-9


# ------------------------------------------------------------------ stitched (fast)

def test_stitched_stepped_sine_fast_representative():
    """The 3-FMU co-simulation (BaseExcitation -> mount -> Body), coarse grid, faded in
    by the source FMU's own envelope."""
    f = np.array([0.1, 1.0, 1.3, 10.0, 100.0])
    res = E.transmissibility("series", f, method="stepped-sine", assembly="stitched")
    _check(res, 5e-3, 0.5)
    assert res.info["engine"]["engine"] == "master"


def test_stitched_external_multisine_fast_representative():
    f = np.geomspace(10.0, 100.0, 30)
    res = E.transmissibility("parallel", f, assembly="stitched-external")
    _check(res, 5e-3, 0.5)


#: every time-domain method through the 3-FMU stitched assembly (the catalogue's source
#: FMU of each method's signal): grid, method, and the method's own tolerance against the
#: closed form (those of the monolithic tests above: random and chirp estimate on an FFT
#: grid); the stitched and stitched-external curves must agree within 0.5 %, 0.5 deg
STITCHED_METHODS = {
    "stepped-sine": (np.array([0.1, 1.0, 1.3, 10.0, 100.0]), {}, 5e-3, 0.5),
    "multisine": (np.geomspace(0.1, 100.0, 40), {}, 5e-3, 0.5),
    "chirp": (np.geomspace(0.3, 30, 30), {}, 5e-3, 0.5),
    "impulse": (np.geomspace(0.2, 50, 30), {}, 5e-3, 0.5),
    # 1.5:1 Welch bands (the stitched default: the random source takes 128 lines) give
    # this estimator 1.0-1.1 deg on this grid whatever runs the car (monolithic: 1.01)
    "random": (np.geomspace(1.0, 50, 25), {"decade_bands": 1.5}, 0.02, 1.5),
}


@pytest.mark.parametrize("method", STITCHED_METHODS)
def test_every_method_runs_on_the_stitched_assembly(method):
    f, opts, mag_tol, ph_tol = STITCHED_METHODS[method]
    mount = "typeII" if method == "impulse" else "series"
    res = E.transmissibility(mount, f, method=method, assembly="stitched", **opts)
    _check(res, mag_tol, ph_tol)
    ext = E.transmissibility(mount, f, method=method, assembly="stitched-external", **opts)
    np.testing.assert_allclose(res.frequency_hz, ext.frequency_hz, rtol=1e-12)
    ratio = res.response / ext.response
    assert np.max(np.abs(np.abs(ratio) - 1)) <= 5e-3
    assert np.max(np.abs(np.angle(ratio, deg=True))) <= 0.5
    assert res.info["engine"]["masters_built"] == 1     # one source FMU per method


@pytest.mark.slow
@pytest.mark.parametrize("mount", ARTICLE)
def test_stitched_multisine_meets_target(mount):
    res = E.transmissibility(mount, GRID, assembly="stitched")
    _check(res, 5e-3, 0.5)
    ext = E.transmissibility(mount, GRID, assembly="stitched-external")
    ratio = res.response / ext.response
    assert np.max(np.abs(np.abs(ratio) - 1)) <= 5e-3
    assert np.max(np.abs(np.angle(ratio, deg=True))) <= 0.5


@pytest.mark.slow
@pytest.mark.parametrize("mount", ARTICLE)
def test_stitched_external_multisine_meets_target(mount):
    _check(E.transmissibility(mount, GRID, assembly="stitched-external"), 5e-3, 0.5)


@pytest.mark.slow
@pytest.mark.parametrize("mount", ["series", "parallel"])   # type I/II: see the report
def test_stitched_stepped_sine_meets_target(mount):
    _check(E.transmissibility(mount, GRID, method="stepped-sine", assembly="stitched"),
           5e-3, 0.5)


# ----------------------------------------------------------------- result, plotting

def test_result_rows_and_phase_convention():
    res = E.transmissibility("typeII", GRID, method="linearize")
    rows = res.rows()
    assert list(rows[0]) == list(E.CSV_COLUMNS)
    assert rows[0]["coherence"] is None
    assert abs(rows[0]["phase_deg"]) < 5                    # starts near 0 ...
    assert np.all(np.abs(np.diff(res.phase_deg)) < 30)      # ... and is continuous
    assert res.phase_deg[-1] == pytest.approx(-180, abs=5)  # -40 dB/dec: towards -180
    assert rows[-1]["closed_form_magnitude"] == pytest.approx(
        abs(cf.transmissibility("typeII", 100.0)))
    assert res.magnitude_error.shape == GRID.shape


def test_write_csv_atomic(tmp_path):
    res = E.transmissibility("series", GRID[::20], method="linearize")
    out = tmp_path / "r.csv"
    res.write_csv(out)
    lines = out.read_text().splitlines()
    assert lines[0] == ",".join(E.CSV_COLUMNS)
    assert len(lines) == 11
    assert [p.name for p in tmp_path.iterdir()] == ["r.csv"]


def test_bode_figure_draws_the_data(tmp_path):
    from mountfmi.plots import bode_figure
    a = E.transmissibility("parallel", GRID[::5], method="linearize")
    b = E.transmissibility("series", GRID[::5], method="multisine")
    lines = bode_figure([a, b], tmp_path / "bode.png", "parallel vs series")
    assert (tmp_path / "bode.png").stat().st_size > 10_000
    mags, phs = lines["magnitude"], lines["phase"]
    assert len(mags) == len(phs) == 4                  # estimate + closed form, each
    np.testing.assert_allclose(mags[2]["y"], b.magnitude)
    np.testing.assert_allclose(mags[2]["x"], b.frequency_hz)
    np.testing.assert_allclose(mags[3]["y"], b.closed_form_magnitude)
    assert mags[3]["linestyle"] == "--" and mags[2]["linestyle"] == "-"
    np.testing.assert_allclose(phs[0]["y"], a.phase_deg)


@pytest.mark.parametrize("opt, value, msg", [
    ("h_max", -1.0, "h_max must be > 0"), ("h_limit", 0.0, "h_limit must be > 0"),
    ("spp", "x", "spp must be a number"), ("spp", 2.5, "spp must be an integer"),
    ("tolerance", float("nan"), "tolerance must be finite"),
    ("band_ratio", 1.0, "band_ratio must be > 1"), ("settle_guess", -1, "settle_guess must be >= 0"),
    ("check_periods", True, "check_periods must be a number"),
])
def test_numeric_options_are_checked_before_anything_runs(opt, value, msg):
    with pytest.raises(ValueError, match=msg):
        E.transmissibility("series", [1.0], method="stepped-sine", assembly="stitched",
                           **{opt: value})


@pytest.mark.parametrize("assembly", ["stitched", "stitched-external"])
def test_a_diverging_coupling_is_an_error_not_a_number(assembly):
    # h = 0.25 s: omega_n h = 2 at the quarter car's 8 rad/s -- the explicit coupling
    # grows without bound; the experiment must say so instead of fitting the blow-up
    with pytest.raises(RuntimeError, match="co-simulation diverged.*communication step 0.25"):
        E.transmissibility("series", [0.1], method="stepped-sine", assembly=assembly,
                           h_limit=0.25, h_max=0.25)


@pytest.mark.parametrize("method", ["multisine", "stepped-sine"])
def test_direct_driver_compiled_loop_is_bitwise_the_python_loop(method, monkeypatch):
    from mountfmi.cosim import kernel as K
    if K.load() is None:
        pytest.skip(K.status())
    f = np.geomspace(0.5, 50.0, 12)
    fast = E.transmissibility("typeII", f, method=method)
    monkeypatch.setattr(K, "load", lambda: None)       # the Python loop
    slow = E.transmissibility("typeII", f, method=method)
    assert np.array_equal(fast.frequency_hz, slow.frequency_hz)
    assert np.array_equal(fast.response, slow.response)
    assert fast.info["communication_steps"] == slow.info["communication_steps"]
