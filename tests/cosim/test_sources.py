"""The base-motion source FMUs make the harness's own signals.

Each source of the catalogue (``__MountFMI(role="baseExcitation", signal=...)``) is
evaluated through its FMI 2 Model Exchange interface (no states: setTime, getReal) and
compared with the harness signal it stands for (mountfmi.excitation, through
cosim.assembly.base_source): s, v, a to 1e-12 of each quantity's peak; v and a against
central differences of the FMU's own s and v (v = der(s) exactly, as the mounts need);
the Co-Simulation interface gives the same values after doStep.

The ISO 8608 road source (BaseRoad) makes its lines itself from class, speed, band and
seed: its FMI 2 and FMI 3 FMUs against the harness road to 1e-12; one period of its s
has, line by line, the displacement PSD of the class formula (computed here, not by the
harness) and the phases of a Park-Miller generator run here in integers; a seed gives
the same bits in every instance and FMI version, another seed another road; bad
parameters are refused in the FMU's own words.
"""
from pathlib import Path

import numpy as np
import pytest

from mountfmi import excitation as ex
from mountfmi import fmu as F
from mountfmi import mounts
from mountfmi.cosim.assembly import (LINE_ARRAYS, SOURCE_ENVELOPE, AssemblyError, base_source,
                                     base_table, road_lines, source_lines, table_fmu)
from mountfmi.export.catalogue import SIGNALS

FMUS = Path(__file__).resolve().parents[2] / "fmus"


def _record():
    """A made-up road record on an uneven time grid (1.5 ms .. 6.5 ms steps): a 2 Hz and
    a 5.5 Hz component and a bump; the spline through it is what the table plays."""
    rng = np.random.default_rng(8)
    t = np.cumsum(np.r_[0.0, rng.uniform(0.0015, 0.0065, 1999)])
    y = (2e-3 * np.sin(2 * np.pi * 2.0 * t) + 6e-4 * np.cos(2 * np.pi * 5.5 * t + 0.3)
         + 4e-3 * np.exp(-((t - 3.0) / 0.15) ** 2))
    return ex.Table(t, y)

#: one harness signal per source, with the wrappers the methods use
SIGNALS_BY_SOURCE = {
    "sine": ex.Faded(ex.Sine(1e-3, 3.3, 0.4), 2.0),
    "multisine": ex.Faded(ex.Tabulated(ex.Multisine(7.0, (3, 5, 8, 13, 21, 34), 1e-3),
                                       7.0 / 700), 3.0),
    "random": ex.Faded(ex.BandLimitedRandom(1e-3, 1.0, 10.0, df=0.1, seed=3), 2.5),
    "logChirp": ex.Repeated(ex.Faded(ex.Shifted(ex.LogChirp(0.5, 20.0, 8.0, 1e-3), 1.0), 1.0,
                                     t_on=0.0, t_off=9.0, fade_out=1.0), 12.0),
    "linearChirp": ex.Repeated(ex.Faded(ex.Shifted(ex.LinearChirp(0.5, 20.0, 8.0, 1e-3, 0.3),
                                                   1.0), 1.0, t_on=0.0, t_off=9.0,
                                        fade_out=1.0), 12.0),
    "pulse": ex.Pulse(1e-3, 0.01, start=0.1),
    "table": ex.Faded(ex.Shifted(_record(), 0.25), 1.0, t_off=7.0, fade_out=1.5),
    "road": ex.Faded(ex.ISO8608Road("D", 15.0, dn=0.01, seed=5), 2.0),
}
#: highest frequency in each signal above [Hz] (the pulse: its cos(4 pi u / tau) term)
W_MAX_HZ = {"sine": 3.3, "multisine": 3.0, "random": 10.0, "logChirp": 20.0,
            "linearChirp": 20.0, "pulse": 2.0 / 0.01,
            # the spline's third derivative jumps at the knots (h ~ 4 ms): a central
            # difference across one is off by ~ d |jump| / 4, so d ~ 1e-8 s << h
            "table": 1e4, "road": 2.83 * 15.0}
TIMES = {"pulse": np.linspace(0.0, 0.3, 3001), "table": np.linspace(0.0, 10.0, 3001)}
DEFAULT_TIMES = np.linspace(0.0, 30.0, 3001)


def _path(signal, kind, folder=FMUS):
    """The source FMU that plays `signal`: the catalogue's, or for a table its copy with
    the record in resources/ (what quarter_car runs)."""
    path = folder / f"{mounts.catalogue(FMUS).source(kind)}.fmu"
    return table_fmu(path, base_table(signal)) if kind == "table" else path


def _me(path, values):
    lf = F.open_fmu(path, "me")
    inst = F.instantiate(lf, "me", "source")
    F.initialize(inst, lf, values)
    inst.enterContinuousTimeMode()
    return lf, inst


def _evaluate(signal, t, folder=FMUS, **overrides):
    """(s, v, a) of the source FMU that makes `signal`, at the times t (FMI 3: folder
    fmus/fmi3, the same parameter names: the line arrays there are FMI 3 arrays), with
    `overrides` of its parameter values."""
    kind, values = base_source(signal)
    lf, inst = _me(_path(signal, kind, folder), {**SOURCE_ENVELOPE, **values, **overrides})
    vr = [lf.vr[n] for n in ("s", "v", "a")]
    out = np.empty((3, t.size))
    try:
        for i, ti in enumerate(t):
            inst.setTime(float(ti))
            out[:, i] = inst.getReal(vr)
    finally:
        inst.terminate()
        inst.freeInstance()
    return out


def test_every_signal_has_a_source_in_the_catalogue():
    cat = mounts.catalogue(FMUS)
    assert tuple(cat.sources) == SIGNALS
    assert cat.roles["baseExcitation"] == cat.source("sine") == "BaseExcitation"
    for kind in SIGNALS:
        md = F.open_fmu(FMUS / f"{cat.source(kind)}.fmu", "me").md
        outs = {v.name for v in md.modelVariables if v.causality == "output"}
        assert outs == {"s", "v", "a"}
        assert not [v for v in md.modelVariables if v.causality == "input"]
    assert set(SIGNALS_BY_SOURCE) == set(SIGNALS)


@pytest.mark.parametrize("kind", SIGNALS)
def test_source_fmu_is_the_harness_signal(kind):
    sig = SIGNALS_BY_SOURCE[kind]
    assert base_source(sig)[0] == kind
    t = TIMES.get(kind, DEFAULT_TIMES)
    got = _evaluate(sig, t)
    want = sig.derivatives(t, 2)
    err = np.max(np.abs(got - want), axis=1) / np.max(np.abs(want), axis=1)
    assert np.all(err <= 1e-12), f"{kind}: s, v, a relative errors {err}"


@pytest.mark.parametrize("kind", ["multisine", "random"])
def test_fmi3_source_fmu_is_the_harness_signal(kind):
    """The FMI 3 variants, whose line parameters are array variables (f, A, phi)."""
    sig = SIGNALS_BY_SOURCE[kind]
    t = DEFAULT_TIMES[::3]
    got = _evaluate(sig, t, FMUS / "fmi3")
    want = sig.derivatives(t, 2)
    err = np.max(np.abs(got - want), axis=1) / np.max(np.abs(want), axis=1)
    assert np.all(err <= 1e-12), f"{kind} (FMI 3): s, v, a relative errors {err}"


def test_line_parameters_come_from_the_source_fmus():
    """base_source sets the line arrays by the names the FMUs declare: FMI 2 the scalars
    f[1] ... f[n], FMI 3 one array each; n is the FMU's, not a second list."""
    assert source_lines(FMUS) == {"multisine": 32, "random": 128}
    kind, values = base_source(SIGNALS_BY_SOURCE["multisine"])
    assert kind == "multisine"
    assert {k: len(values[k]) for k in LINE_ARRAYS} == {"f": 32, "A": 32, "phi": 32}
    assert values["A"][6:] == [0.0] * 26
    np.testing.assert_allclose(values["f"][:6], np.array([3, 5, 8, 13, 21, 34]) / 7.0, rtol=1e-15)
    for folder, refs in ((FMUS, 32), (FMUS / "fmi3", 1)):
        lf = F.open_fmu(folder / "BaseMultisine.fmu", "me")
        vrs, vals = lf.refs("f", values["f"])
        assert len(vrs) == refs and vals == values["f"]
        assert lf.array_size("A") == 32 and lf.variable("phi").causality == "parameter"
        with pytest.raises(F.FMUError, match="is an array of 32 values; given 3 values"):
            lf.refs("A", [1.0, 2.0, 3.0])
    kind, values = base_source(SIGNALS_BY_SOURCE["random"])
    assert kind == "random" and len(values["phi"]) == 128


@pytest.mark.parametrize("kind", SIGNALS)
def test_velocity_and_acceleration_are_derivatives_of_position(kind):
    """Central differences of the FMU's own s and v, step d = 1e-3 / w_max (w_max the
    signal's highest angular frequency): truncation (w d)^2 / 6 < 2e-7, round-off
    ~ eps / (w d) ~ 1e-13, so 1e-6 of the peak."""
    sig = SIGNALS_BY_SOURCE[kind]
    t = TIMES.get(kind, DEFAULT_TIMES)[1:-1:7]
    d = 1e-3 / (2 * np.pi * W_MAX_HZ[kind])
    lo, mid, hi = (_evaluate(sig, t + k * d) for k in (-1, 0, 1))
    for n, name in ((1, "v"), (2, "a")):
        fd = (hi[n - 1] - lo[n - 1]) / (2 * d)
        scale = np.max(np.abs(mid[n]))
        err = np.max(np.abs(fd - mid[n])) / scale
        assert err < 1e-6, f"{kind}: {name} vs central difference of the FMU's s: {err:.1e}"


def test_co_simulation_interface_gives_the_same_values():
    sig = SIGNALS_BY_SOURCE["logChirp"]
    kind, values = base_source(sig)
    lf = F.open_fmu(FMUS / f"{mounts.catalogue(FMUS).source(kind)}.fmu", "cs")
    inst = F.instantiate(lf, "cs", "source")
    F.initialize(inst, lf, {**SOURCE_ENVELOPE, **values})
    vr = [lf.vr[n] for n in ("s", "v", "a")]
    h, got = 0.01, []
    try:
        for k in range(1500):
            inst.doStep(k * h, h)
            got.append(inst.getReal(vr))
    finally:
        inst.terminate()
        inst.freeInstance()
    t = (np.arange(1500) + 1) * h
    want = sig.derivatives(t, 2)
    err = np.max(np.abs(np.array(got).T - want), axis=1) / np.max(np.abs(want), axis=1)
    assert np.all(err <= 1e-12), err


@pytest.mark.parametrize("kind", ["multisine", "logChirp", "pulse", "table", "road"])
def test_output_derivatives_are_exact(kind):
    """fmi2GetRealOutputDerivatives of s and v (what the master interpolates the mount's
    inputs with) are v and a of the harness signal to 1e-10 of the peak: the exporter's
    explicit time derivative, not a finite difference (which was 8e-4 late in a run)."""
    sig = SIGNALS_BY_SOURCE[kind]
    t_end = {"pulse": 0.3, "table": 10.0}.get(kind, 30.0)
    kind_, values = base_source(sig)
    lf = F.open_fmu(_path(sig, kind_), "cs")
    inst = F.instantiate(lf, "cs", "source")
    F.initialize(inst, lf, {**SOURCE_ENVELOPE, **values})
    vr = [lf.vr["s"], lf.vr["v"]]
    n, got = 600, []
    h = t_end / n
    try:
        for k in range(n):
            inst.doStep(k * h, h)
            got.append(inst.getRealOutputDerivatives(vr, [1, 1]))
    finally:
        inst.terminate()
        inst.freeInstance()
    t = (np.arange(n) + 1) * h
    want = sig.derivatives(t, 2)[1:]
    err = np.max(np.abs(np.array(got).T - want), axis=1) / np.max(np.abs(want), axis=1)
    assert np.all(err <= 1e-10), err


#: the road of the road tests below: the whole ISO 8608 band, class C at 20 m/s, on the
#: BaseRoad default grid dn = 0.01 cycles/m (282 lines, a 100 m road, period 5 s)
ROAD = ex.ISO8608Road("C", 20.0, dn=0.01, seed=11)


def _park_miller(seed, n):
    """x_1..x_n of x_(i+1) = 16807 x_i mod (2^31 - 1), in integers, 10,000 states after
    seed + 1 (BaseRoad's documented start)."""
    x, out = seed + 1, []
    for _ in range(10_000):
        x = x * 16807 % 2147483647
    for _ in range(n):
        x = x * 16807 % 2147483647
        out.append(x)
    return np.array(out, float)


@pytest.mark.parametrize("fmi", [2, 3])
def test_road_source_is_the_harness_road(fmi):
    """BaseRoad (FMI 2 and FMI 3) makes the harness's ISO8608Road from class, speed, band
    and seed alone: s, v, a to 1e-12 of each peak over six road periods."""
    kind, values = base_source(ROAD)
    assert kind == "road"     # the road's parameters, not its lines
    assert values == {"road_class": 3.0, "speed": 20.0, "seed": 11.0, "n_min": 0.011,
                      "n_max": 2.83, "dn": 0.01, "waviness": 2.0}
    t = np.linspace(0.0, 30.0, 3001)
    got = _evaluate(ROAD, t, FMUS / "fmi3" if fmi == 3 else FMUS)
    want = ROAD.derivatives(t, 2)
    err = np.max(np.abs(got - want), axis=1) / np.max(np.abs(want), axis=1)
    assert np.all(err <= 1e-12), f"FMI {fmi}: s, v, a relative errors {err}"


def test_road_source_has_the_psd_and_phases_of_its_class_and_seed():
    """One period of the road (n = 1024 samples over 5 s: line i on FFT bin k = k_min +
    i - 1 exactly): the one-sided periodogram 2 |X_k|^2 / df of the FMU's s is the ISO
    8608 class formula Gd(n) = 256e-6 (n/0.1)^-2 m^3 (class C) as a time PSD Gd(f/v)/v,
    computed here, to 1e-9 (measured 2.3e-13); the phases are 2 pi x_i / M of the
    Park-Miller states computed here in integers, to 1e-9 rad (2.2e-13); the other bins
    are empty to 1e-12 of the largest line (8e-16)."""
    v, dn, n = 20.0, 0.01, 1024
    period = 1.0 / (dn * v)
    t = np.arange(n) * period / n
    s = _evaluate(ROAD, t)[0]
    X = np.fft.rfft(s) / n
    df = 1.0 / period
    k = np.arange(2, 284)            # ceil(0.011/0.01) .. floor(2.83/0.01): 282 lines
    f = k * dn * v
    psd = 2 * np.abs(X[k]) ** 2 / df
    Gd = 16e-6 * 4.0 ** 2 * (f / v / 0.1) ** -2.0
    np.testing.assert_allclose(psd, Gd / v, rtol=1e-9)
    phases = _park_miller(11, k.size) * (2 * np.pi / 2147483647)
    dphi = np.angle(X[k] * np.exp(-1j * phases))
    assert np.max(np.abs(dphi)) < 1e-9
    off = np.setdiff1d(np.arange(1, n // 2), k)
    assert np.max(np.abs(X[off])) < 1e-12 * np.max(np.abs(X[k]))


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("seed", [0, 11, 2147483645])
def test_road_generator_states_are_the_exact_integers(fmi, seed):
    """The generator states of all 300 lines (the calculated parameters x, read after
    initialization: FMI 2 scalars x[1] ... x[300], FMI 3 one array) are exactly the
    Park-Miller integers run here: mod and floor of integers below 2^48 are exact in IEEE
    double (tests/platforms: the same bits on Windows and aarch64)."""
    road = ex.ISO8608Road("C", 20.0, dn=0.01, seed=seed)
    kind, values = base_source(road)
    n = road_lines(FMUS)
    lf, inst = _me(_path(road, kind, FMUS / "fmi3" if fmi == 3 else FMUS),
                   {**SOURCE_ENVELOPE, **values})
    try:
        if fmi == 3:
            got = inst._fmu.getFloat64([lf.vr["x"]], n)
        else:
            got = inst.getReal([lf.vr[f"x[{i}]"] for i in range(1, n + 1)])
    finally:
        inst.terminate()
        inst.freeInstance()
    assert list(got) == _park_miller(seed, n).tolist()


def test_road_source_is_reproducible_and_seeded():
    """Same seed: the same bits in a second instance and in the FMI 3 FMU; another seed:
    another road with the same lines (so the same RMS over a period, sum A^2 / 2, to
    1e-12: 1024 samples, more than twice the highest line's bin 283)."""
    t = np.linspace(0.0, 5.0, 1025)
    a = _evaluate(ROAD, t)
    assert np.array_equal(a, _evaluate(ROAD, t))
    assert np.array_equal(a, _evaluate(ROAD, t, FMUS / "fmi3"))
    b = _evaluate(ROAD, t, seed=12.0)
    assert np.max(np.abs(a[0] - b[0])) > 0.5 * ROAD.total_rms
    rms = [np.sqrt(np.mean(x[0, :-1] ** 2)) for x in (a, b)]    # one whole period
    assert rms == pytest.approx([ROAD.total_rms] * 2, rel=1e-12)


@pytest.mark.parametrize("values, message", [
    ({"road_class": 2.5}, "road_class must be an integer 1..8"),
    ({"road_class": 9.0}, "outside its bounds"),
    ({"speed": 0.0}, "speed > 0 required"),
    ({"dn": 0.0}, "dn > 0 required"),
    ({"n_min": 0.3, "n_max": 0.2}, "0 < n_min <= n_max required"),
    ({"n_min": 0.51, "n_max": 0.59, "dn": 0.1}, "no line k dn"),
    ({"dn": 0.002}, "too many lines: .* must not exceed 300, the line slots of BaseRoad"),
    ({"n_min": 0.01, "n_max": 3.01, "dn": 0.01}, "must not exceed 300"),
    ({"seed": 1.5}, "seed must be an integer"),
    ({"seed": -1.0}, "outside its bounds"),
])
def test_road_source_refuses_bad_parameters(values, message):
    lf = F.open_fmu(FMUS / "BaseRoad.fmu", "cs")
    inst = F.instantiate(lf, "cs", "road")
    try:
        with pytest.raises(F.FMUError, match=message):
            F.initialize(inst, lf, values)
    finally:
        inst.freeInstance()


def test_road_source_takes_its_maximum_and_the_harness_says_when_a_road_does_not_fit():
    """road_lines() is the FMU's own maximum (the size of its array x): a road of exactly
    300 lines runs (and is the harness road), 301 are refused by base_source, with what
    to do, before any FMU."""
    full = ex.ISO8608Road("B", 10.0, n_min=0.01, n_max=3.0, dn=0.01, seed=2)
    assert full.frequencies_hz.size == road_lines(FMUS) == 300
    assert F.open_fmu(FMUS / "fmi3" / "BaseRoad.fmu", "me").array_size("x") == 300
    t = np.linspace(0.0, 2.0, 201)
    got, want = _evaluate(full, t), full.derivatives(t, 2)
    assert np.max(np.abs(got - want) / np.max(np.abs(want), axis=1)[:, None]) <= 1e-12
    over = ex.ISO8608Road("B", 10.0, n_min=0.01, n_max=3.01, dn=0.01)
    with pytest.raises(AssemblyError, match="301 lines.*at most 300: use a larger dn"):
        base_source(over)
    with pytest.raises(AssemblyError, match="stitched-external"):
        base_source(ex.ISO8608Road("C", 20.0))      # the harness default: dn = 0.002


def test_too_many_lines_is_a_clear_error():
    big = ex.BandLimitedRandom(1e-3, 1.0, 100.0, df=0.1)
    with pytest.raises(AssemblyError, match="at most 128.*stitched-external"):
        base_source(big)
    with pytest.raises(AssemblyError, match="velocity pulse"):
        base_source(ex.Pulse(1e-3, 0.01, kind="velocity"))
    with pytest.raises(AssemblyError, match="t_on"):
        base_source(ex.Faded(ex.Sine(1e-3, 1.0), 1.0, t_on=0.5))


@pytest.mark.parametrize("folder", ["", "fmi3"])
def test_master_sets_and_resets_the_line_arrays(folder):
    """The co-simulation master sets the line arrays as the FMU has them (FMI 2 scalars
    f[k], FMI 3 arrays), also through reset(parameters=) with another signal's lines."""
    from mountfmi.cosim import Assembly, Component, Master
    first = ex.Multisine(7.0, (3, 5, 8, 13, 21, 34), 1e-3)
    second = ex.Multisine(5.0, (1, 2, 4), 2e-3)
    kind, values = base_source(first)
    path = FMUS / folder / f"{mounts.catalogue(FMUS).source(kind)}.fmu"
    a = Assembly([Component("base", path, {**SOURCE_ENVELOPE, **values})], [])
    t = np.arange(1, 201) * 0.01
    with Master(a, step=0.01) as m:
        r1 = m.run(2.0, ["base.s"])
        _, values2 = base_source(second)
        m.reset(parameters={f"base.{k}": values2[k] for k in LINE_ARRAYS})
        r2 = m.run(2.0, ["base.s"])
        with pytest.raises(AssemblyError, match="array of 32 values; given 3"):
            m.set_parameters({"base.f": [1.0, 2.0, 3.0]})
    for sig, r in ((first, r1), (second, r2)):
        want = sig.derivatives(t, 0)[0]
        got = np.asarray(r["base.s"])[-t.size:]
        assert np.max(np.abs(got - want)) <= 1e-12 * np.max(np.abs(want))
