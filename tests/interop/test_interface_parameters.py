"""The parameters every FMU offers an importer (causality="parameter") are exactly the
documented ones -- nothing internal like a spring's unstretched length, which importers
offered for setting and fmucontainer's -auto-parameter published as
`seriesmount.mount.springK.s_rel0` before the library made it `final`.

The documented lists come from elsewhere than the FMUs' own variable tables:
* force elements and quarter cars: the parameters of the exact transfer function the
  exporter derives from the equations (fmus/manifest.json "transfer": K, C, Cd, Kd, M) --
  so every settable parameter changes the dynamics;
* the body: the quarter car's transfer parameters less the force element's (M);
* the two-mass quarter cars: the mount's, the wheel's (mountfmi.vehicle.twomass.DEFAULTS) and
  the gravity `g` of the design study (mountfmi.vehicle.design);
* the rigs: mountfmi.rig.hammer.DEFAULTS;
* the base-motion sources: the envelope every source has (cosim.SOURCE_ENVELOPE) and the
  parameters cosim.base_source sets to make a harness signal of that kind.
Both FMI versions; an FMI 3 array parameter (f, A, phi) is one name, FMI 2 has its
scalars f[1] ... f[n].
"""
from __future__ import annotations

import json
import re
import xml.etree.ElementTree as ET

import pytest
from interop_helpers import edited_copy

from mountfmi import data, excitation as ex
from mountfmi.rig import hammer as rig
from mountfmi.vehicle import twomass
from mountfmi.cosim.assembly import SOURCE_ENVELOPE, base_source
from mountfmi.fmu import read_entry

FMU_DIR = data.fmu_dir()
MANIFEST = json.loads((FMU_DIR / "manifest.json").read_text())
MODELS = MANIFEST["models"]

#: one harness signal of each kind the source FMUs make
SIGNALS = {
    "sine": ex.Sine(0.01, 1.0),
    "multisine": ex.Multisine(period=1.0, harmonics=(1, 2, 3)),
    "random": ex.BandLimitedRandom(rms=0.01, fmin=1.0, fmax=2.0, df=0.1),
    "logChirp": ex.LogChirp(0.5, 5.0, 2.0, 0.01),
    "linearChirp": ex.LinearChirp(0.5, 5.0, 2.0, 0.01),
    "pulse": ex.Pulse(0.01, 0.003),
    "road": ex.ISO8608Road("A", 20.0, dn=0.01),
    "table": ex.Table([0.0, 1.0, 2.0, 3.0], [0.0, 0.01, 0.0, -0.01]),
}
GRAVITY = "g"   # the two-mass quarter car's, set by mountfmi.vehicle.design for the static load


def interface_parameters(path) -> set[str]:
    """The causality="parameter" variables of an FMU, an FMI 2 array's scalars f[k] as f."""
    root = ET.fromstring(read_entry(path))
    return {re.sub(r"\[\d+\]$", "", v.get("name")) for v in root.find("ModelVariables")
            if v.get("causality") == "parameter"}


def _transfer(ident) -> set[str]:
    return set(MODELS[ident]["transfer"]["parameters"])


def documented() -> dict[str, set[str]]:
    """Model identifier -> its documented parameters."""
    out = {}
    body = MANIFEST["roles"]["body"]
    for name, m in MANIFEST["mounts"].items():
        element, car = m["forceElement"], m["quarterCar"]
        out[element] = _transfer(element)
        out[car] = _transfer(car)
        out.setdefault(body, set()).update(_transfer(car) - _transfer(element))
        if m["twoMassQuarterCar"]:
            out[m["twoMassQuarterCar"]] = _transfer(element) | set(twomass.DEFAULTS) | {GRAVITY}
        if m["rig"]:
            out[m["rig"]] = set(rig.DEFAULTS)
    for kind, ident in MANIFEST["sources"].items():
        got, params = base_source(SIGNALS[kind], FMU_DIR)
        assert got == kind
        out[ident] = set(SOURCE_ENVELOPE) | set(params)
    return out


DOCUMENTED = documented()


def test_every_model_is_documented():
    assert set(DOCUMENTED) == set(MODELS) == set(MANIFEST["fmi3_models"])


@pytest.mark.parametrize("sub", ["", "fmi3"])
@pytest.mark.parametrize("ident", sorted(MODELS))
def test_fmu_parameters_are_exactly_the_documented_ones(ident, sub):
    got = interface_parameters(FMU_DIR / sub / f"{ident}.fmu")
    assert got == DOCUMENTED[ident], (f"not documented: {sorted(got - DOCUMENTED[ident])}; "
                                      f"missing: {sorted(DOCUMENTED[ident] - got)}")


def test_internal_parameters_are_calculated_ones_with_their_meaning():
    """What the mounts fix (the springs' unstretched length) is still readable, as a
    calculated parameter with its description, not settable."""
    root = ET.fromstring(read_entry(FMU_DIR / "SeriesMount.fmu"))
    v = next(v for v in root.find("ModelVariables") if v.get("name") == "mount.springK.s_rel0")
    assert v.get("causality") == "calculatedParameter"
    assert v.get("description") == "Unstretched spring length"


def test_the_check_sees_an_undocumented_parameter(tmp_path):
    """The check bites: the FMUs as built before (s_rel0 a parameter) fail it."""
    def edit(body):
        return re.sub(rb'(name="mount.springK.s_rel0"[^>]*?)causality="calculatedParameter"'
                      rb' variability="fixed" initial="calculated"',
                      rb'\1causality="parameter" variability="fixed" initial="exact"', body)

    bad = edited_copy(FMU_DIR / "SeriesMount.fmu", tmp_path / "SeriesMount.fmu", edit)
    got = interface_parameters(bad)
    assert got - DOCUMENTED["SeriesMount"] == {"mount.springK.s_rel0"}
