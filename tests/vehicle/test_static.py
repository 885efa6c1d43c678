"""Static load: mountfmi.vehicle.static against time simulations of the two-mass FMUs with
gravity (g = 9.81): the travel (mount compression) settles at -sag for the parallel mount
and type II, and falls at the creep velocity M g / C for the series mount and type I;
the tyre carries (M + m_u) g and deflects by (M + m_u) g / kt. fmpy Co-Simulation with the
road input at rest; the closed-form numbers of mountfmi.vehicle.static are never compared with
themselves.
"""
import fmpy
import numpy as np
import pytest

from mountfmi.vehicle import static, twomass
from test_twomass import two_mass_fmus

G = 9.81
CASES = {  # mount: parameters
    "parallel": dict(M=250.0, K=16000.0, C=1000.0),
    "series": dict(M=250.0, K=16000.0, C=1000.0),
    "typeI": dict(M=250.0, K=16000.0, C=1000.0, Cd=1000.0),
    "typeII": dict(M=250.0, K=16000.0, C=1000.0, Kd=8000.0),
}
OTHER_TYPE_II = dict(M=320.0, K=20000.0, C=1500.0, Kd=5000.0, m_u=45.0, kt=230000.0)


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    return two_mass_fmus(tmp_path_factory, [twomass.fmu_name(m) for m in twomass.two_mass_mounts()])


def _simulate(path, params, stop=40.0):
    r = fmpy.simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=stop,
                          output_interval=0.01, start_values={**params, "g": G},
                          output=["travel", "s_wheel", "s_body", "f_tyre"])
    return r


def test_formulas():
    p = static.static_response("parallel", M=250, K=16000, C=1000)
    assert p.sag == pytest.approx(250 * 9.81 / 16000) and p.creep_velocity is None
    t2 = static.static_response("typeII", M=250, K=16000, C=1000, Kd=8000)
    assert t2.sag == pytest.approx(250 * 9.81 * (1 / 16000 + 1 / 8000))
    assert t2.static_stiffness == pytest.approx(16000 * 8000 / 24000)
    for mount in ("series", "typeI"):
        r = static.static_response(mount, M=250, K=16000, C=1000, Cd=500)
        assert r.sag is None and not r.stands
        assert r.creep_velocity == pytest.approx(250 * 9.81 / 1000)
        assert "no static stiffness" in r.message and "creep velocity" in r.message
        assert "sag" in r.message and " mm" not in r.message  # says so instead of a number
    # Kd = 0: type II is the series mount
    assert static.static_response("typeII", Kd=0.0).sag is None


@pytest.mark.parametrize("bad", [dict(mount="typeIV"), dict(mount="typeII", Kd=-1.0),
                                 dict(mount="parallel", M=0.0), dict(mount="series", C=-1.0)])
def test_bad_input(bad):
    with pytest.raises(ValueError):
        static.static_response(**bad)


@pytest.mark.parametrize("mount", list(CASES))
def test_against_fmu_with_gravity(fmus, mount):
    params = CASES[mount]
    r = _simulate(fmus[twomass.fmu_name(mount)], params)
    t, travel = r["time"], r["travel"]
    ref = static.static_response(mount, g=G, **params)
    M, m_u, kt = params["M"], 40.0, 200000.0
    # the tyre carries both weights whether the mount stands or creeps
    assert r["f_tyre"][-1] == pytest.approx((M + m_u) * G, rel=1e-6)
    assert r["s_wheel"][-1] == pytest.approx(-(M + m_u) * G / kt, rel=1e-6)
    late = t >= t[-1] - 5.0
    slope = np.polyfit(t[late], travel[late], 1)[0]
    if ref.stands:
        assert travel[-1] == pytest.approx(-ref.sag, rel=1e-6)
        assert abs(slope) < 1e-8
    else:
        assert slope == pytest.approx(-ref.creep_velocity, rel=1e-6)
        assert travel[-1] < -50.0  # it has sunk by metres, and keeps sinking


def test_type_ii_other_parameters(fmus):
    r = _simulate(fmus["TwoMassQuarterCarTypeII"], OTHER_TYPE_II, stop=60.0)
    p = {k: OTHER_TYPE_II[k] for k in ("M", "K", "C", "Kd")}
    assert r["travel"][-1] == pytest.approx(-static.static_response("typeII", g=G, **p).sag,
                                            rel=1e-6)
    assert r["s_body"][-1] == pytest.approx(
        r["travel"][-1] - (OTHER_TYPE_II["M"] + OTHER_TYPE_II["m_u"]) * G / OTHER_TYPE_II["kt"],
        rel=1e-9)
