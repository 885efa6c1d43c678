"""The stitched quarter car as one container FMU (fmpy's container builder) runs in fmpy
and matches a fixed-step Jacobi reference loop at the same step."""
import numpy as np
import pytest

import fmpy
from fmpy.validation import validate_fmu

from mountfmi.cosim import container as C

pytestmark = pytest.mark.skipif(C.container_available() is not None,
                                reason=str(C.container_available()))

STEP, STOP = 1e-3, 1.0


def _components(d):
    return {"base": d / "BaseExcitation.fmu", "mount": d / "SeriesMount.fmu", "body": d / "Body.fmu"}


@pytest.mark.parametrize("container_version, component_dir", [(2, ""), (3, "fmi3")])
def test_container_matches_jacobi_reference(interop_fmus, tmp_path, container_version,
                                            component_dir):
    params = {"mount.K": 17000.0, "body.M": 240.0, "base.frequency": 1.5}
    path = C.quarter_car_container(tmp_path / "QC.fmu", "series",
                                   fmu_dir=interop_fmus / component_dir, step=STEP,
                                   parameters=params, fmi_version=container_version)
    assert validate_fmu(str(path)) == []
    md = fmpy.read_model_description(str(path))
    assert md.fmiVersion == f"{container_version}.0"
    assert {v.name for v in md.modelVariables if v.causality == "output"} == set(C.QUARTER_CAR_OUTPUTS)
    res = fmpy.simulate_fmu(str(path), stop_time=STOP, output_interval=10 * STEP,
                            relative_tolerance=1e-10)
    # the reference drives the FMI 2 components with fmpy's FMU2Slave
    t, ref = C.reference_loop(_components(interop_fmus), C.QUARTER_CAR_CONNECTIONS,
                              C.QUARTER_CAR_OUTPUTS, STEP, round(STOP / STEP), params,
                              tolerance=1e-10, stop_time=STOP)
    assert np.allclose(res["time"], t[::10], rtol=0, atol=1e-12)
    for n in C.QUARTER_CAR_OUTPUTS:
        scale = np.abs(ref[n]).max()
        assert np.abs(res[n] - ref[n][::10]).max() <= 1e-12 * scale, n   # measured: 0
    # and it is a quarter car: the body follows the 1.5 Hz road with some amplitude
    assert 0.002 < np.abs(res["body.s"]).max() < 0.03


def test_container_is_deterministic_and_checks_its_input(interop_fmus, tmp_path):
    a = C.quarter_car_container(tmp_path / "a.fmu", fmu_dir=interop_fmus)
    b = C.quarter_car_container(tmp_path / "b.fmu", fmu_dir=interop_fmus)
    assert a.read_bytes() == b.read_bytes()
    with pytest.raises(C.ContainerError, match="unknown parameter"):
        C.quarter_car_container(tmp_path / "c.fmu", fmu_dir=interop_fmus, parameters={"mount.X": 1})
    with pytest.raises(C.ContainerError, match="must go from an output to an input"):
        C.build_container(tmp_path / "d.fmu", _components(interop_fmus),
                          [("mount.s_a", "body.f")], ["body.s"], STEP)
    with pytest.raises(C.ContainerError, match="unknown mount"):
        C.quarter_car_container(tmp_path / "e.fmu", "hydraulic", fmu_dir=interop_fmus)
