"""The stitched quarter car (BaseExcitation -> mount -> Body) as one container FMU.

Built with fmpy's container builder (`fmpy.container_fmu`, fmpy >= 0.3.28): the three
component FMUs are nested in `resources/`, `resources/container.json` lists the
connections, and the binary is fmpy's prebuilt Rust `container_fmu` shared library
(shipped in the fmpy wheel for x86_64-linux, x86_64/aarch64-darwin, x86_64-windows).
The container is a Co-Simulation FMU with a fixed internal step `h`.

What the container does per fixed step (read from its source, and reproduced by
`reference_loop`, which the tests compare against):

* ExitInitializationMode: every connection once, in the listed order (get the source
  output, set the destination input), then ExitInitializationMode of every component.
* doStep(t, h): fmi2DoStep(t, h) of every component, all with the inputs of time t
  (Jacobi; inputs held over the step, no input derivatives), then every connection once
  in the listed order.  Container outputs are read from the components.

Connections (as the assignment asks): base.s -> mount.s_a, base.v -> mount.v_a,
body.s -> mount.s_b, body.v -> mount.v_b, mount.f_b -> body.f.  The container exposes
every component parameter as "<component>.<parameter>" (e.g. "mount.K", "body.M") and
the outputs body.s, body.v, body.a, mount.f_b, base.s, base.v.
"""
from __future__ import annotations

import hashlib
import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import Mapping, Sequence

import attrs
import fmpy

from .. import data, mounts
from ..atomic import write_zip

__all__ = ["ContainerError", "QUARTER_CAR_CONNECTIONS", "QUARTER_CAR_OUTPUTS",
           "build_container", "quarter_car_container", "reference_loop", "container_available"]

QUARTER_CAR_CONNECTIONS = (("base.s", "mount.s_a"), ("base.v", "mount.v_a"),
                           ("body.s", "mount.s_b"), ("body.v", "mount.v_b"),
                           ("mount.f_b", "body.f"))
QUARTER_CAR_OUTPUTS = ("body.s", "body.v", "body.a", "mount.f_b", "base.s", "base.v")


class ContainerError(Exception):
    """The container cannot be built (the message says why and what to do)."""


def container_available() -> str | None:
    """None if fmpy's container builder and its binary for this platform are there,
    else the reason."""
    try:
        from fmpy.container_fmu import Configuration, write_configuration  # noqa: F401
        from fmpy.container_fmu.cli import create_container_fmu  # noqa: F401
    except ImportError as exc:
        return (f"fmpy {fmpy.__version__} has no container builder (fmpy.container_fmu, "
                f"fmpy >= 0.3.28): {exc}")
    lib = {"linux": "container_fmu.so", "darwin": "container_fmu.dylib",
           "windows": "container_fmu.dll"}.get(fmpy.system)
    binary = Path(fmpy.__file__).parent / "container_fmu" / "binaries" / fmpy.platform_tuple / str(lib)
    if not binary.is_file():
        return (f"fmpy {fmpy.__version__} ships no container binary for {fmpy.platform_tuple} "
                f"({binary} missing)")
    return None


def _split(name: str) -> tuple[str, str]:
    comp, _, var = name.partition(".")
    if not comp or not var:
        raise ContainerError(f"{name!r} is not a 'component.variable' name")
    return comp, var


def build_container(out_path: str | os.PathLike, components: Mapping[str, str | os.PathLike],
                    connections: Sequence[tuple[str, str]], outputs: Sequence[str],
                    step: float, parameters: Mapping[str, float] | None = None,
                    fmi_version: int = 2, model_name: str = "Container",
                    description: str = "", stop_time: float = 10.0) -> Path:
    """Build a fixed-step container FMU from component FMUs (Co-Simulation, FMI 2 or 3).

    components: name -> FMU path; connections: ("comp.out", "comp.in") in the order the
    container applies them; outputs: "comp.var" exposed as container outputs of that name;
    parameters: "comp.param" -> value overriding the component's start value.  Every
    component parameter becomes a container parameter "comp.param".  The archive is
    deterministic (sorted entries, fixed time stamps).
    """
    why = container_available()
    if why:
        raise ContainerError(why)
    from fmpy.container_fmu import Configuration
    from fmpy.container_fmu.cli import create_container_fmu
    from fmpy.container_fmu.config import Component, Connection
    from fmpy.model_description import (CoSimulation, DefaultExperiment, ModelDescription,
                                        ModelVariable, Unknown)

    if fmi_version not in (2, 3):
        raise ContainerError(f"fmi_version must be 2 or 3, not {fmi_version!r}")
    if not (step > 0):
        raise ContainerError(f"step must be positive, not {step!r}")
    real = "Real" if fmi_version == 2 else "Float64"
    parameters = dict(parameters or {})

    comps, variables, mds = {}, {}, {}
    for name, path in components.items():
        path = Path(path)
        if not path.is_file():
            raise ContainerError(f"component {name}: FMU {path} not found")
        md = fmpy.read_model_description(str(path))
        if md.coSimulation is None:
            raise ContainerError(f"component {name}: {path.name} has no Co-Simulation interface")
        mds[name] = md
        variables[name] = {v.name: v for v in md.modelVariables}
        comps[name] = Component(name=name, filename=path, modelDescription=md)
    stems = [Path(p).stem for p in components.values()]
    if len(set(stems)) != len(stems):
        raise ContainerError("every component needs its own FMU file name (they are nested as "
                             "resources/<file stem>/)")

    def var(full: str):
        comp, v = _split(full)
        if comp not in variables:
            raise ContainerError(f"{full}: unknown component {comp!r}; components are "
                                 + ", ".join(variables))
        if v not in variables[comp]:
            raise ContainerError(f"{full}: {Path(components[comp]).name} has no variable {v!r}")
        return comp, variables[comp][v]

    conns = []
    for src, dst in connections:
        (cs, vs), (cd, vd) = var(src), var(dst)
        if vs.causality != "output" or vd.causality != "input":
            raise ContainerError(f"connection {src} -> {dst}: must go from an output to an input")
        # fmpy 0.3.32's write_configuration copies the connector type as is, and the Rust
        # container only knows FMI 3 type names: "Real" (FMI 2 components) must be given
        # as "Float64" or instantiation fails ("unknown variant `Real`").
        if vs.type == "Real":
            vs, vd = attrs.evolve(vs, type="Float64"), attrs.evolve(vd, type="Float64")
        conns.append(Connection(comps[cs], [vs], comps[cd], [vd]))

    time_var = ModelVariable(type=real, variability="continuous", causality="independent",
                             name="time", description="Simulation time")
    model_vars, mappings, out_vars = [time_var], {}, []
    units = {}
    for name, md in mds.items():
        for u in md.unitDefinitions:
            units.setdefault(u.name, u)
    for comp in components:
        for v in mds[comp].modelVariables:
            if v.causality != "parameter":
                continue
            full = f"{comp}.{v.name}"
            start = parameters.pop(full, None)
            cv = ModelVariable(type=real, variability="fixed", causality="parameter",
                               initial="exact", name=full, description=v.description,
                               unit=v.unit, min=v.min, max=v.max,
                               start=repr(float(start)) if start is not None else v.start)
            model_vars.append(cv)
            mappings[cv] = [(comps[comp], v)]
    if parameters:
        raise ContainerError("unknown parameter(s) " + ", ".join(sorted(parameters)))
    for full in outputs:
        comp, v = var(full)
        if v.causality not in ("output", "local"):
            raise ContainerError(f"{full} is a {v.causality}, not an output")
        cv = ModelVariable(type=real, variability="continuous", causality="output",
                           initial="calculated", name=full, description=v.description, unit=v.unit)
        model_vars.append(cv)
        out_vars.append(cv)
        mappings[cv] = [(comps[comp], v)]

    # The token hashes everything the container's behaviour depends on.
    h = hashlib.sha256()
    for comp in components:
        h.update(f"{comp}\0{mds[comp].guid}\0".encode())
    h.update(json.dumps([list(c) for c in connections]).encode())
    h.update(json.dumps([(v.name, v.start) for v in model_vars]).encode())
    h.update(f"{step!r}\0{fmi_version}".encode())
    d = h.hexdigest()
    token = "{%s-%s-%s-%s-%s}" % (d[:8], d[8:12], d[12:16], d[16:20], d[20:32])

    md = ModelDescription(
        fmiVersion=f"{fmi_version}.0", modelName=model_name, instantiationToken=token,
        description=description or f"Container of {', '.join(components)} (fixed step {step:g} s)",
        generationTool=f"MountFMI mountfmi.cosim.container with fmpy {fmpy.__version__} container_fmu",
        variableNamingConvention="structured",
        unitDefinitions=[units[k] for k in sorted(units)],
        defaultExperiment=DefaultExperiment(startTime="0", stopTime=repr(float(stop_time)),
                                            stepSize=repr(float(step))),
        coSimulation=CoSimulation(modelIdentifier="container_fmu", fixedInternalStepSize=float(step)),
        modelVariables=model_vars)
    md.outputs = [Unknown(variable=v) for v in out_vars]
    md.initialUnknowns = [Unknown(variable=v) for v in out_vars]
    config = Configuration(parallelDoStep=False, modelDescription=md,
                           components=list(comps.values()), connections=conns,
                           variableMappings=mappings)

    out_path = Path(out_path)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="mountfmi-container-") as tmp:
        unzipdir = Path(tmp) / "container"
        unzipdir.mkdir()
        raw = Path(tmp) / "raw.fmu"
        create_container_fmu(config, unzipdir, raw)
        # fmpy's archive has time stamps; repack the same tree deterministically
        entries = {}
        for p in sorted(unzipdir.rglob("*")):
            if p.is_file():
                entries[p.relative_to(unzipdir).as_posix()] = p.read_bytes()
        write_zip(out_path, entries)
    return out_path


def _fmu_dir(fmu_dir, fmi_version: int) -> Path:
    if fmu_dir is not None:
        return Path(fmu_dir)
    return data.fmu_dir() / ("fmi3" if fmi_version == 3 else "")


def quarter_car_container(out_path: str | os.PathLike, mount: str = "series",
                          fmu_dir: str | os.PathLike | None = None, step: float = 1e-3,
                          parameters: Mapping[str, float] | None = None,
                          fmi_version: int = 2, component_fmi_version: int | None = None) -> Path:
    """The stitched quarter car as one container FMU.

    `mount` is a mount of the catalogue (mountfmi.mounts); `fmu_dir` holds its stitched
    FMUs -- base excitation, force element and body (default fmus/, or fmus/fmi3/ for FMI
    3 components); `fmi_version` is the container's own FMI version. `parameters` use
    the container names ("mount.K", "body.M", "base.frequency"...)."""
    d = _fmu_dir(fmu_dir, component_fmi_version or fmi_version)
    try:
        base, element, body = mounts.get(mount, d).fmus("stitched")
    except mounts.CatalogueError as exc:
        raise ContainerError(str(exc)) from None
    components = {"base": d / f"{base}.fmu", "mount": d / f"{element}.fmu",
                  "body": d / f"{body}.fmu"}
    return build_container(out_path, components, QUARTER_CAR_CONNECTIONS, QUARTER_CAR_OUTPUTS,
                           step, parameters, fmi_version, model_name=f"QuarterCarContainer_{mount}",
                           description=f"Stitched quarter car with the {mount} mount: "
                                       "BaseExcitation -> mount -> Body, fixed-step Jacobi "
                                       f"co-simulation (h = {step:g} s) inside one FMU")


def reference_loop(components: Mapping[str, str | os.PathLike],
                   connections: Sequence[tuple[str, str]], outputs: Sequence[str], step: float,
                   n_steps: int, parameters: Mapping[str, float] | None = None,
                   tolerance: float | None = 1e-10, stop_time: float | None = None):
    """What the container computes, with fmpy FMU2Slave instances (FMI 2 components):
    connections in order at initialization, then per step every doStep with the inputs of
    the step's start (Jacobi, order 0), then the connections in order.  Returns
    (times, {output: values}) sampled at every step, including t = 0."""
    import numpy as np
    from fmpy.fmi2 import FMU2Slave

    parameters = dict(parameters or {})
    insts, vrs, tmpdirs = {}, {}, []
    try:
        for name, path in components.items():
            md = fmpy.read_model_description(str(path))
            if md.fmiVersion != "2.0":
                raise ContainerError("reference_loop drives FMI 2 components only")
            unzip = fmpy.extract(str(path))
            tmpdirs.append(unzip)
            inst = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
            inst.instantiate()
            insts[name] = inst
            vrs[name] = {v.name: v.valueReference for v in md.modelVariables}
        for inst in insts.values():
            inst.setupExperiment(tolerance=tolerance, startTime=0.0, stopTime=stop_time)
        for full, value in parameters.items():
            c, v = _split(full)
            insts[c].setReal([vrs[c][v]], [float(value)])
        for inst in insts.values():
            inst.enterInitializationMode()
        links = [(insts[_split(s)[0]], vrs[_split(s)[0]][_split(s)[1]],
                  insts[_split(d)[0]], vrs[_split(d)[0]][_split(d)[1]]) for s, d in connections]

        def update():
            for si, sv, di, dv in links:
                di.setReal([dv], si.getReal([sv]))

        def sample():
            return [insts[_split(o)[0]].getReal([vrs[_split(o)[0]][_split(o)[1]]])[0]
                    for o in outputs]

        update()
        for inst in insts.values():
            inst.exitInitializationMode()
        rows = [sample()]
        for k in range(n_steps):
            t = k * step
            for inst in insts.values():
                inst.doStep(currentCommunicationPoint=t, communicationStepSize=step)
            update()
            rows.append(sample())
        for inst in insts.values():
            inst.terminate()
        data = np.array(rows)
        return np.arange(n_steps + 1) * step, {o: data[:, i] for i, o in enumerate(outputs)}
    finally:
        for inst in insts.values():
            try:
                inst.freeInstance()
            except Exception:
                pass
        for d in tmpdirs:
            shutil.rmtree(d, ignore_errors=True)
