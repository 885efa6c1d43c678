"""Co-simulation of MountFMI FMUs: assemblies, a Jacobi / Gauss-Seidel master, SSP files,
container FMUs (fmpy's: an assembly as one FMU for importers without a master).

    from mountfmi.cosim import quarter_car, Master
    from mountfmi.excitation import Sine
    a = quarter_car("series", "stitched", params={"C": 1000}, base=Sine(0.01, 1.27))
    with Master(a, algorithm="gauss-seidel", extrapolation=1, step=1e-3) as m:
        r = m.run(10.0, record=["body.s", "mount.f_b"])

The names below are imported from their modules on first use (PEP 562), so that
``from mountfmi.cosim import kernel`` -- the compiled loop a single-FMU experiment
uses too -- does not import the assemblies' networkx and the SSP files' lxml.
"""
import importlib

#: name -> the submodule defining it
_EXPORTS = {
    **dict.fromkeys(("Assembly", "AssemblyError", "Component", "Connection",
                     "ExternalInput", "quarter_car"), "assembly"),
    **dict.fromkeys(("CosimError", "Master", "Result", "Stats", "simulate"), "master"),
    "benchmark_overhead": "overhead",
    **dict.fromkeys(("parameter_set", "read_ssp", "write_ssp"), "ssp"),
    **dict.fromkeys(("ContainerError", "build_container", "quarter_car_container"),
                    "container"),
}

__all__ = list(_EXPORTS)


def __getattr__(name):
    if name not in _EXPORTS:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
