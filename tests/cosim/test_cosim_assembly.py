"""Assemblies: builders, validation messages, dependency structure, algebraic loops."""
from pathlib import Path

import pytest

from mountfmi.cosim import (Assembly, AssemblyError, Component, Connection, ExternalInput,
                            Master, quarter_car)
from mountfmi.cosim.assembly import SOURCE_ENVELOPE
from mountfmi.excitation import (BandLimitedRandom, Faded, ISO8608Road, LogChirp, Multisine, Pulse,
                                 Sine)

FMUS = Path(__file__).resolve().parents[2] / "fmus"
MOUNTS = ["parallel", "series", "typeI", "typeII", "typeIII"]


@pytest.mark.parametrize("mount", MOUNTS)
@pytest.mark.parametrize("kind", ["stitched", "stitched-external", "monolithic"])
def test_quarter_car_builds(mount, kind):
    a = quarter_car(mount, kind, fmu_dir=FMUS, base=Sine(0.01, 2.0))
    names = [c.name for c in a.components]
    assert names == {"stitched": ["base", "mount", "body"],
                     "stitched-external": ["mount", "body"], "monolithic": ["car"]}[kind]
    assert a.unconnected_inputs() == []
    a.resolve("body.s")  # the same record names work for every assembly


def test_parameter_routing_and_base_sine():
    a = quarter_car("typeII", "stitched", params={"M": 300, "K": 2e4, "C": 900, "Kd": 5000},
                    fmu_dir=FMUS, base=Sine(0.02, 3.0, 0.4))
    assert a.component("body").parameters == {"M": 300}
    assert a.component("mount").parameters == {"K": 2e4, "C": 900, "Kd": 5000}
    assert a.component("base").parameters == {**SOURCE_ENVELOPE, "amplitude": 0.02,
                                              "frequency": 3.0, "phase": 0.4, "offset": 0.0}
    mono = quarter_car("typeII", "monolithic", params={"M": 300, "Kd": 5000}, fmu_dir=FMUS)
    assert mono.component("car").parameters == {"M": 300, "Kd": 5000}


def test_stitched_base_is_the_catalogue_source_of_the_signal():
    """Each harness signal picks its source FMU (the manifest's "sources") and parameters."""
    ms = Multisine(period=2.0, harmonics=(1, 3, 7), amplitudes=0.01)
    a = quarter_car("series", "stitched", fmu_dir=FMUS, base=Faded(ms, 1.5))
    base = a.component("base")
    assert Path(base.fmu).name == "BaseMultisine.fmu"
    p = base.parameters
    # the line arrays f, A, phi: all 32 values (FMI 2 f[1]..f[32], FMI 3 one array)
    assert p["f"][:4] == [0.5, 1.5, 3.5, 0.0] and len(p["f"]) == 32
    assert (p["A"][2], p["A"][3], p["A"][31]) == (0.01, 0.0, 0.0)
    assert (p["phi"][1], p["fade_in"], p["t_off"]) == (ms.phases[1], 1.5, -1.0)
    blr = BandLimitedRandom(1e-3, 1.0, 10.0, df=0.1)     # 91 lines: over 32, within 128
    assert Path(quarter_car("series", "stitched", fmu_dir=FMUS, base=blr)
                .component("base").fmu).name == "BaseRandom.fmu"
    road = quarter_car("series", "stitched", fmu_dir=FMUS,
                       base=ISO8608Road("E", 25.0, dn=0.01, seed=4)).component("base")
    assert Path(road.fmu).name == "BaseRoad.fmu"       # 282 lines, made by the FMU itself
    assert {k: road.parameters[k] for k in ("road_class", "speed", "seed", "dn")} == {
        "road_class": 5.0, "speed": 25.0, "seed": 4.0, "dn": 0.01}
    for sig, fmu in ((LogChirp(1.0, 10.0, 5.0), "BaseLogChirp.fmu"),
                     (Pulse(1e-3, 0.01), "BasePulse.fmu"), (Sine(1e-3, 2.0), "BaseExcitation.fmu")):
        assert Path(quarter_car("series", "stitched", fmu_dir=FMUS, base=sig)
                    .component("base").fmu).name == fmu
    assert Path(quarter_car("series", "stitched", fmu_dir=FMUS)
                .component("base").fmu).name == "BaseExcitation.fmu"


def test_external_input_drives_declared_derivative():
    a = quarter_car("parallel", "stitched-external", fmu_dir=FMUS)
    drivers = a.drivers()
    assert drivers["mount.s_a"] == "external input mount.s_a"
    assert drivers["mount.v_a"] == "derivative 1 of external input mount.s_a"
    assert drivers["mount.s_b"] == "connection body.s -> mount.s_b"


def test_builder_errors():
    with pytest.raises(AssemblyError, match="unknown mount 'bogus'"):
        quarter_car("bogus", fmu_dir=FMUS)
    with pytest.raises(AssemblyError, match="parallel mount .* has no parameter 'Kd'"):
        quarter_car("parallel", params={"Kd": 1.0}, fmu_dir=FMUS)
    with pytest.raises(AssemblyError, match="unknown quarter-car parameter 'X'"):
        quarter_car("parallel", params={"X": 1.0}, fmu_dir=FMUS)
    with pytest.raises(AssemblyError, match="at most 128.*stitched-external"):
        quarter_car("parallel", "stitched", fmu_dir=FMUS,
                    base=Multisine(period=1.0, harmonics=tuple(range(1, 200)),
                                   amplitudes=0.01))
    with pytest.raises(AssemblyError, match="unknown quarter-car assembly"):
        quarter_car("parallel", "hybrid", fmu_dir=FMUS)


def _two():
    return [Component("mount", FMUS / "ParallelMount.fmu"), Component("body", FMUS / "Body.fmu")]


@pytest.mark.parametrize("connections, externals, message", [
    ([Connection("nobody.s", "mount.s_b")], [], "nobody.s: unknown component 'nobody'"),
    ([Connection("body.x", "mount.s_b")], [], "body.x: component 'body' .* has no variable 'x'"),
    ([Connection("body.f", "mount.s_b")], [], "source body.f is a input variable"),
    ([Connection("body.s", "mount.f_a")], [], "destination mount.f_a is a output variable"),
    ([Connection("body.s", "mount.s_b"), Connection("body.v", "mount.s_b")], [],
     "input mount.s_b is driven twice: by connection body.s -> mount.s_b and by "
     "connection body.v -> mount.s_b"),
    ([Connection("body.v", "mount.v_a")], [ExternalInput("mount.s_a", Sine(0.01, 1.0))],
     "input mount.v_a is driven twice: by connection body.v -> mount.v_a and by "
     "derivative 1 of external input mount.s_a"),
    ([], [ExternalInput("mount.f_a", Sine(0.01, 1.0))], "external input mount.f_a is a output"),
    ([], [ExternalInput("mount.s_a", 3.0)], "has no derivatives\\(t, order\\) method"),
    ([Connection("body", "mount.s_b")], [], "'body' is not a 'component.variable' name"),
])
def test_validation_messages(connections, externals, message):
    with pytest.raises(AssemblyError, match=message):
        Assembly(_two(), connections, externals)


def test_component_errors(tmp_path):
    with pytest.raises(AssemblyError, match="component name 'body' is used twice"):
        Assembly([Component("body", FMUS / "Body.fmu")] * 2)
    with pytest.raises(AssemblyError, match="must be non-empty without dots"):
        Assembly([Component("a.b", FMUS / "Body.fmu")])
    with pytest.raises(AssemblyError, match="body.Mass: Body.fmu has no parameter 'Mass'"):
        Assembly([Component("body", FMUS / "Body.fmu", {"Mass": 1.0})])
    with pytest.raises(AssemblyError, match="body.s is a output variable, not a parameter"):
        Assembly([Component("body", FMUS / "Body.fmu", {"s": 1.0})])
    bad = tmp_path / "bad.fmu"
    bad.write_text("not a zip")
    with pytest.raises(AssemblyError, match="component 'x'.*not an FMU"):
        Assembly([Component("x", bad)])


def test_gauss_seidel_order_puts_non_feedthrough_first():
    a = quarter_car("series", "stitched", fmu_dir=FMUS)
    # the body's s, v do not depend on its force input: it steps before the mount,
    # whose force feeds through from s_b, v_b; the base has no inputs
    assert a.gauss_seidel_order() == ["base", "body", "mount"]
    assert quarter_car("series", "stitched-external", fmu_dir=FMUS).gauss_seidel_order() == \
        ["body", "mount"]
    assert a.algebraic_loops() == []


def test_algebraic_loop_between_two_mounts():
    a = Assembly([Component("m1", FMUS / "ParallelMount.fmu"),
                  Component("m2", FMUS / "ParallelMount.fmu")],
                 [Connection("m1.f_b", "m2.s_a"), Connection("m2.f_a", "m1.s_b")])
    loops = a.algebraic_loops()
    assert len(loops) == 1 and set(loops[0]) == {"m1.f_b", "m2.s_a", "m2.f_a", "m1.s_b"}
    with pytest.raises(AssemblyError, match="algebraic loop") as err:
        Master(a)
    for name in ("m1.f_b", "m2.s_a", "m2.f_a", "m1.s_b"):
        assert name in str(err.value)


def test_algebraic_self_loop():
    a = Assembly([Component("m", FMUS / "SeriesMount.fmu")], [Connection("m.f_b", "m.s_b")])
    with pytest.raises(AssemblyError, match="algebraic loop.*m.f_b -> m.s_b -> m.f_b|"
                                            "algebraic loop.*m.s_b -> m.f_b -> m.s_b"):
        a.gauss_seidel_order()


def test_loop_through_body_is_not_algebraic():
    # mount <-> body is a cycle of connections, but body.s does not feed through from f
    a = quarter_car("parallel", "stitched-external", fmu_dir=FMUS)
    assert a.algebraic_loops() == []


def test_with_parameters_copy():
    a = quarter_car("series", "stitched", fmu_dir=FMUS)
    b = a.with_parameters({"mount.C": 500.0, "body.M": 100.0})
    assert b.component("mount").parameters["C"] == 500.0
    assert b.component("body").parameters == {"M": 100.0}
    assert "C" not in a.component("mount").parameters
