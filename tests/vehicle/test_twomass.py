"""Two-mass quarter car: the closed forms of mountfmi.vehicle.twomass against the FMUs.

The FMUs (FMUs.TwoMassQuarterCar<Mount>) are linearised with their own directional
derivatives (mountfmi.fmu.linearize); every output (body, body acceleration, wheel,
travel, tyre load) must equal the closed form to 1e-8 relative from 0.1 to 100 Hz, at
the defaults and at another parameter set. The closed forms are also checked against
identities that do not use them (tyre load = inertia of both masses; the article's
single-mass T(s) in the limit of a massless wheel on a rigid tyre) and the mode
frequencies against the eigenvalues of the FMU's A matrix.

FMUs come from fmus/ (or MOUNTFMI_FMU_DIR); missing ones are built into a temporary
folder first (slow: ~10 s each).
"""
import os
from pathlib import Path

import numpy as np
import pytest

from mountfmi import fmu, mounts
from mountfmi.vehicle import comfort, twomass

REPO = Path(__file__).resolve().parents[2]
FREQ = np.logspace(-1, 2, 150)
OTHER = {"parallel": dict(M=300.0, K=21000.0, C=650.0, m_u=35.0, kt=180000.0, ct=120.0),
         "series": dict(M=180.0, K=9000.0, C=2500.0, m_u=45.0, kt=250000.0, ct=0.0),
         "typeI": dict(M=300.0, K=20000.0, C=800.0, Cd=450.0, m_u=30.0, kt=150000.0, ct=80.0),
         "typeII": dict(M=220.0, K=12000.0, C=1500.0, Kd=3000.0, m_u=50.0, kt=220000.0,
                        ct=10.0)}
#: The catalogue's mounts with a two-mass FMU (a new one is tested like these).
MOUNTS = twomass.two_mass_mounts()


def other(mount):
    """Another parameter set than the defaults: OTHER, or the defaults scaled."""
    if mount in OTHER:
        return OTHER[mount]
    p = {n: 1.3 * v for n, v in mounts.get(mount).defaults.items()}
    return {**p, "m_u": 35.0, "kt": 180000.0, "ct": 120.0}


def two_mass_fmus(tmp_path_factory, names):
    """{name: path}: fmus/ (or MOUNTFMI_FMU_DIR) where present, else built into tmp."""
    d = Path(os.environ.get("MOUNTFMI_FMU_DIR") or REPO / "fmus")
    paths = {n: d / f"{n}.fmu" for n in names}
    missing = [n for n, p in paths.items() if not p.is_file()]
    if missing:
        from mountfmi.export import package
        out = tmp_path_factory.mktemp("fmus")
        package.build_all(package.DEFAULT_LIBRARY, out, missing)
        paths.update({n: out / f"{n}.fmu" for n in missing})
    return paths


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    return two_mass_fmus(tmp_path_factory, [twomass.fmu_name(m) for m in MOUNTS])


def _rel(a, b):
    return float(np.max(np.abs(a - b) / np.abs(b)))


@pytest.mark.parametrize("mount", MOUNTS)
@pytest.mark.parametrize("which", ["defaults", "other"])
def test_closed_forms_equal_linearised_fmu(fmus, mount, which):
    params = {} if which == "defaults" else other(mount)
    lin = fmu.linearize(fmus[twomass.fmu_name(mount)], params)
    assert lin.inputs == ["s_road", "v_road"] and lin.input_derivatives == {"s_road": "v_road"}
    ref = twomass.responses_s(mount, 2j * np.pi * FREQ, **params)
    for out in twomass.OUTPUTS:
        got = lin.frequency_response(FREQ, "s_road", out)
        assert _rel(got, ref[out]) < 1e-8, f"{mount} {which}: {out}"


def test_fmu_defaults_are_the_documented_ones(fmus):
    loaded = fmu.open_fmu(fmus["TwoMassQuarterCarTypeII"])
    start = {v.name: float(v.start) for v in loaded.md.modelVariables
             if v.causality == "parameter" and "." not in v.name}
    assert start == {"M": 250.0, "K": 16000.0, "C": 1000.0, "Kd": 8000.0, "m_u": 40.0,
                     "kt": 200000.0, "ct": 50.0, "g": 0.0}
    assert {k: start[k] for k in twomass.WHEEL_DEFAULTS} == dict(twomass.WHEEL_DEFAULTS)


@pytest.mark.parametrize("mount", MOUNTS)
def test_tyre_load_is_the_inertia_of_both_masses(mount):
    s = 2j * np.pi * FREQ
    p = other(mount)
    r = twomass.responses_s(mount, s, **p)
    inertia = p["M"] * s**2 * r["s_body"] + p["m_u"] * s**2 * r["s_wheel"]
    assert _rel(r["f_tyre"], inertia) < 1e-10
    assert _rel(r["travel"], r["s_body"] - r["s_wheel"]) < 1e-10


@pytest.mark.parametrize("mount", MOUNTS)
def test_massless_wheel_on_rigid_tyre_is_the_article_quarter_car(mount):
    p = mounts.get(mount).defaults
    T2 = twomass.transmissibility(mount, FREQ, m_u=1e-9, kt=1e13, ct=0.0, **p)
    T1 = mounts.get(mount).transmissibility(FREQ, **p)
    assert _rel(T2, T1) < 1e-6


@pytest.mark.parametrize("mount", MOUNTS)
def test_mode_frequencies_are_the_fmu_eigenvalues(fmus, mount):
    lin = fmu.linearize(fmus[twomass.fmu_name(mount)], other(mount))
    ev = np.linalg.eigvals(lin.A)
    ref = np.sort(np.abs(ev[ev.imag > 1e-9].imag) / (2 * np.pi))
    assert twomass.mode_frequencies_hz(mount, **other(mount)) == pytest.approx(ref, rel=1e-9)


def test_default_modes_body_and_wheel_hop():
    body, hop = twomass.mode_frequencies_hz("parallel")
    assert 1.1 < body < 1.3 and 11.0 < hop < 12.0


def test_batched_linearisation_frf_equals_fmu_module(fmus):
    """comfort.frf_from_linearization (one batched solve) against Linearization's own
    per-frequency loop."""
    lin = fmu.linearize(fmus["TwoMassQuarterCarTypeI"], OTHER["typeI"])
    frf = comfort.frf_from_linearization(lin)
    for out in twomass.OUTPUTS:
        assert _rel(frf(FREQ, out), lin.frequency_response(FREQ, "s_road", out)) < 1e-12


@pytest.mark.parametrize("bad", [dict(m_u=0.0), dict(kt=-1.0), dict(ct=-0.1),
                                 dict(ct=float("nan")), dict(K=0.0), dict(Kd=1.0)])
def test_parameter_checks(bad):
    with pytest.raises(ValueError):
        twomass.responses_s("parallel", 1j, **bad)


def test_unknown_output():
    with pytest.raises(ValueError, match="unknown output"):
        twomass.frequency_response("series", [1.0], "v_body")


@pytest.mark.parametrize("mount", MOUNTS)
def test_mode_damping_is_the_fmu_eigenvalues(fmus, mount):
    lin = fmu.linearize(fmus[twomass.fmu_name(mount)], other(mount))
    ev = np.linalg.eigvals(lin.A)
    ev = ev[ev.imag > 1e-9]
    ref = sorted((abs(z) / (2 * np.pi), -z.real / abs(z)) for z in ev)
    assert np.allclose(twomass.modes(mount, **other(mount)), ref, rtol=1e-9)
