"""Assemblies as SSP 1.0 files (System Structure and Parameterization).

`write_ssp` writes a zip with ``SystemStructure.ssd`` and the FMUs in ``resources/``;
parameter values go into a system-level ParameterBinding, either a
``resources/parameters.ssv`` file or inline, with names "component.variable".  Every input
the assembly drives is connected, so that a generic SSP tool, which uses only what the SSD
connects, drives it too: an external input becomes an input connector of the system
connected to the driven FMU input, and so does each input the FMU declares its
derivative (``s_a -> v_a``, which the master drives from the signal's derivative): a
connector of its own, annotated (type "org.mountfmi.derivative") with the connector and
order it is the derivative of.  The signal, when it is a mountfmi.excitation dataclass,
is kept in an annotation (type "org.mountfmi.signal") so `read_ssp` can rebuild it.  The
DefaultExperiment always has startTime and stopTime (OMSimulator's import needs both),
and the SSD names its generationTool "MountFMI <version>".  Both documents are
validated against the SSP 1.0 XSD that fmpy ships (``fmpy/ssp/schema``).

`read_ssp` reads such a file (or any flat SSP with FMU components and connections) back
into an `Assembly`, extracting the FMUs it uses into a folder of this process
(`mountfmi.fmu.scratch_dir`: private, locked while the process lives, removed when it
ends -- pool and Dask workers included -- and reclaimed after a kill).  `parameter_set`
gives the parameters as an fmpy ``ParameterSet`` for ``fmpy.ssp.simulation.simulate_ssp``
(which ignores ParameterBindings and only applies the set it is passed).

Reading is bounded like FMU loading (`mountfmi.fmu.Limits`, the MOUNTFMI_FMU_MAX_*
variables): the entry count and the total uncompressed size are checked from the central
directory before anything is read, SystemStructure.ssd and parameter files are held to the
modelDescription limit, entry names are normalised before they are looked up or checked
(``./SystemStructure.ssd`` is ``SystemStructure.ssd``; '..', absolute names, links,
duplicates once normalised, compression other than stored/deflate and encryption are
refused), and every entry is inflated by us and counted against its declared size, its
CRC and the budget.  Every refusal is an `SSPError` (an AssemblyError) of one line naming
the SSP file (and the entry).  The XML is parsed without entity expansion or network access.

Not supported: nested systems, connection transformations, signal dictionaries,
parameter mappings, system output connectors.
"""
from __future__ import annotations

import contextlib
import dataclasses
import json
import os
import shutil
from pathlib import Path
from typing import Mapping

import numpy as np
from lxml import etree

from ..atomic import write_zip
from .assembly import Assembly, AssemblyError, Component, Connection, ExternalInput, _split

__all__ = ["write_ssp", "read_ssp", "parameter_set", "validate_ssd", "SCHEMA_DIR", "SSPError"]

NS = {
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}
MF_NS = "urn:mountfmi:ssp"
SIGNAL_ANNOTATION = "org.mountfmi.signal"
DERIVATIVE_ANNOTATION = "org.mountfmi.derivative"
ALIASES_ANNOTATION = "org.mountfmi.aliases"


def _schema_dir() -> Path:
    import fmpy.ssp
    return Path(fmpy.ssp.__file__).parent / "schema"


SCHEMA_DIR = _schema_dir()


class SSPError(AssemblyError):
    """An SSP file that cannot be read: one line naming the file (and the entry)."""


def _q(prefix: str, tag: str) -> str:
    return f"{{{NS[prefix]}}}{tag}"


#: no entity expansion (billion laughs, external entities), no network, no huge trees
_PARSER = etree.XMLParser(resolve_entities=False, no_network=True, huge_tree=False,
                          load_dtd=False)


def _parse(data: bytes, fname: str, what: str):
    try:
        return etree.fromstring(data, parser=_PARSER)
    except etree.XMLSyntaxError as exc:
        first = (str(exc).splitlines() or [type(exc).__name__])[0]
        raise SSPError(f"{fname}: {what} is not well-formed XML: {first}") from None


def _validate(root, xsd: str, what: str) -> None:
    schema = etree.XMLSchema(file=str(SCHEMA_DIR / xsd))
    if not schema.validate(root):
        errors = "; ".join(f"line {e.line}: {e.message}" for e in schema.error_log)
        raise AssemblyError(f"{what} is not valid against {xsd}: {errors}")


def validate_ssd(ssd: bytes | str | os.PathLike) -> None:
    """Validate SystemStructure.ssd (bytes, or a path to an .ssd or .ssp file)."""
    if isinstance(ssd, bytes):
        root = _parse(ssd, "the document", "SystemStructure.ssd")
    elif str(ssd).endswith(".ssp"):
        with _SSPArchive(ssd) as a:
            root = a.xml("SystemStructure.ssd")
    else:
        root = etree.parse(str(ssd), parser=_PARSER).getroot()
    _validate(root, "SystemStructureDescription.xsd", "SystemStructure.ssd")


# ------------------------------------------------------------------------- signals

def _signal_to_json(signal) -> str | None:
    if signal is None or not dataclasses.is_dataclass(signal):
        return None
    cls = type(signal)
    try:
        fields = {f.name: getattr(signal, f.name) for f in dataclasses.fields(signal) if f.init}
        fields = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in fields.items()}
        return json.dumps({"module": cls.__module__, "class": cls.__qualname__,
                           "fields": fields})
    except (TypeError, ValueError):
        return None


def _signal_from_json(text: str):
    import importlib
    d = json.loads(text)
    if not d["module"].startswith("mountfmi."):
        return None  # only rebuild our own signal classes
    cls = getattr(importlib.import_module(d["module"]), d["class"])
    return cls(**d["fields"])


# -------------------------------------------------------------------------- writing

def _parameter_set_element(params: list[tuple[str, float]], name: str):
    ps = etree.Element(_q("ssv", "ParameterSet"), nsmap={"ssv": NS["ssv"]},
                       version="1.0", name=name)
    plist = etree.SubElement(ps, _q("ssv", "Parameters"))
    for pname, value in params:
        p = etree.SubElement(plist, _q("ssv", "Parameter"), name=pname)
        etree.SubElement(p, _q("ssv", "Real"), value=repr(float(value)))
    return ps


def _default_stop_time(assembly: Assembly) -> float:
    """The latest stopTime of the components' DefaultExperiments."""
    stops = []
    for c in assembly.components:
        de = assembly.fmu(c.name).md.defaultExperiment
        if de is not None and de.stopTime is not None:
            stops.append(float(de.stopTime))
    if not stops:
        raise ValueError("no component FMU has a DefaultExperiment stopTime; give stop_time")
    return max(stops)


def _experiment(assembly: Assembly, start_time, stop_time) -> tuple[float, float]:
    start = 0.0 if start_time is None else float(start_time)
    stop = _default_stop_time(assembly) if stop_time is None else float(stop_time)
    if not (np.isfinite(start) and np.isfinite(stop) and stop > start):
        raise ValueError(f"the experiment needs finite start_time < stop_time, not "
                         f"{start_time!r} .. {stop_time!r}")
    return start, stop


def _connector_name(dst: str, taken: list[str]) -> str:
    name = dst.replace(".", "_")
    while name in taken:
        name += "_"
    taken.append(name)
    return name


def write_ssp(assembly: Assembly, path: str | os.PathLike, *, parameters: str = "ssv",
              name: str = "MountFMI", start_time: float | None = None,
              stop_time: float | None = None) -> Path:
    """Write `assembly` as an SSP file; parameters "ssv" (a resource file) or "inline".

    The experiment runs from `start_time` (default 0) to `stop_time` (default: the
    latest stopTime of the components' DefaultExperiments)."""
    from .. import __version__
    if parameters not in ("ssv", "inline"):
        raise ValueError("parameters must be 'ssv' or 'inline'")
    start, stop = _experiment(assembly, start_time, stop_time)
    path = Path(path)
    resources: dict[str, str] = {}  # resolved fmu path -> resource name
    used = set()
    for c in assembly.components:
        key = str(Path(c.fmu).resolve())
        if key not in resources:
            stem, k = Path(c.fmu).stem, 1
            res = f"resources/{stem}.fmu"
            while res in used:
                k += 1
                res = f"resources/{stem}_{k}.fmu"
            used.add(res)
            resources[key] = res

    root = etree.Element(_q("ssd", "SystemStructureDescription"),
                         nsmap={"ssd": NS["ssd"], "ssc": NS["ssc"], "ssv": NS["ssv"]},
                         version="1.0", name=name, generationTool=f"MountFMI {__version__}")
    system = etree.SubElement(root, _q("ssd", "System"), name="root")

    # system input connectors: one for each external input and one for each input driven
    # from its derivative (derived_inputs: order 0 is the external input itself)
    ext_names: list[str] = []
    system_inputs = []                 # (connector name, driven "comp.var")
    if assembly.external_inputs:
        conns = etree.SubElement(system, _q("ssd", "Connectors"))
        base_of: dict[int, str] = {}
        for i, dst, order in assembly.derived_inputs():
            cname = _connector_name(dst, ext_names)
            system_inputs.append((cname, dst))
            conn = etree.SubElement(conns, _q("ssd", "Connector"), name=cname, kind="input")
            etree.SubElement(conn, _q("ssc", "Real"))
            if order == 0:
                base_of[i] = cname
                text = _signal_to_json(assembly.external_inputs[i].signal)
                if text is None:
                    continue
                anns = etree.SubElement(conn, _q("ssd", "Annotations"))
                ann = etree.SubElement(anns, _q("ssc", "Annotation"), type=SIGNAL_ANNOTATION)
                sig = etree.SubElement(ann, f"{{{MF_NS}}}Signal", nsmap={"mf": MF_NS})
                sig.text = text
            else:
                anns = etree.SubElement(conn, _q("ssd", "Annotations"))
                ann = etree.SubElement(anns, _q("ssc", "Annotation"), type=DERIVATIVE_ANNOTATION)
                etree.SubElement(ann, f"{{{MF_NS}}}Derivative", nsmap={"mf": MF_NS},
                                 of=base_of[i], order=str(order))

    # an array parameter (the sources' lines f, A, phi) as its elements f[1] ... f[n]:
    # SSP 1.0 has scalars only, and these are the FMI 2 FMUs' names
    all_params = []
    for c in assembly.components:
        for k, v in dict(c.parameters).items():
            if np.ndim(v) == 0:
                all_params.append((f"{c.name}.{k}", v))
            else:
                all_params += [(f"{c.name}.{k}[{i + 1}]", x) for i, x in enumerate(v)]
    ssv_bytes = None
    if all_params:
        pbs = etree.SubElement(system, _q("ssd", "ParameterBindings"))
        ps = _parameter_set_element(all_params, "parameters")
        _validate(ps, "SystemStructureParameterValues.xsd", "the parameter set")
        if parameters == "ssv":
            etree.SubElement(pbs, _q("ssd", "ParameterBinding"),
                             type="application/x-ssp-parameter-set",
                             source="resources/parameters.ssv")
            ssv_bytes = etree.tostring(ps, xml_declaration=True, encoding="UTF-8",
                                       pretty_print=True)
        else:
            pb = etree.SubElement(pbs, _q("ssd", "ParameterBinding"),
                                  type="application/x-ssp-parameter-set")
            pv = etree.SubElement(pb, _q("ssd", "ParameterValues"))
            pv.append(ps)

    elements = etree.SubElement(system, _q("ssd", "Elements"))
    driven = assembly.drivers()
    for c in assembly.components:
        loaded = assembly.fmu(c.name)
        comp = etree.SubElement(elements, _q("ssd", "Component"), name=c.name,
                                type="application/x-fmu-sharedlibrary",
                                source=resources[str(Path(c.fmu).resolve())],
                                implementation="CoSimulation")
        conns = etree.SubElement(comp, _q("ssd", "Connectors"))
        # fmpy.ssp sets every declared input each step and needs a connection for it:
        # declare the driven inputs, the derivative inputs included (each has one)
        for v in loaded.md.modelVariables:
            full = f"{c.name}.{v.name}"
            if v.causality == "output" or (v.causality == "input" and full in driven):
                conn = etree.SubElement(conns, _q("ssd", "Connector"), name=v.name,
                                        kind=v.causality)
                etree.SubElement(conn, _q("ssc", "Real"))
        if not len(conns):
            comp.remove(conns)

    if assembly.connections or system_inputs:
        cons = etree.SubElement(system, _q("ssd", "Connections"))
        for con in assembly.connections:
            sc, sv = _split(con.src)
            dc, dv = _split(con.dst)
            etree.SubElement(cons, _q("ssd", "Connection"), startElement=sc, startConnector=sv,
                             endElement=dc, endConnector=dv)
        for cname, dst in system_inputs:
            dc, dv = _split(dst)
            etree.SubElement(cons, _q("ssd", "Connection"), startConnector=cname,
                             endElement=dc, endConnector=dv)
    if assembly.aliases:
        anns = etree.SubElement(system, _q("ssd", "Annotations"))
        ann = etree.SubElement(anns, _q("ssc", "Annotation"), type=ALIASES_ANNOTATION)
        al = etree.SubElement(ann, f"{{{MF_NS}}}Aliases", nsmap={"mf": MF_NS})
        al.text = json.dumps(dict(assembly.aliases))
    etree.SubElement(root, _q("ssd", "DefaultExperiment"), startTime=repr(start),
                     stopTime=repr(stop))

    _validate(root, "SystemStructureDescription.xsd", "SystemStructure.ssd")
    ssd = etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)
    path.parent.mkdir(parents=True, exist_ok=True)
    entries = {"SystemStructure.ssd": ssd}
    if ssv_bytes is not None:
        entries["resources/parameters.ssv"] = ssv_bytes
    entries.update({res: Path(src).read_bytes() for src, res in resources.items()})
    return write_zip(path, entries)        # the same assembly gives the same bytes


# -------------------------------------------------------------------------- reading

class _SSPArchive:
    """An SSP file opened for bounded reading: its entries checked from the central
    directory (`mountfmi.fmu` rules and limits), read or extracted by normalised name."""

    def __init__(self, path):
        from .. import fmu
        self.path = Path(path)
        self.fname = self.path.name
        if not self.path.exists():
            raise SSPError(f"SSP file not found: {self.path}")
        if not self.path.is_file():
            raise SSPError(f"{self.path} is not a file")
        try:
            self.limits = fmu.Limits.current()
        except fmu.FMUError as exc:
            raise SSPError(str(exc)) from None
        try:
            self.fp = open(self.path, "rb")
        except OSError as exc:
            raise SSPError(f"{self.fname}: cannot read it: {exc.strerror or exc}") from None
        try:
            with self._refusals():
                self.z = fmu.open_zip(self.fp, self.path, self.limits)
                self.entries = self._checked_entries()
            self.budget = fmu._Budget(self.limits.max_bytes)
        except BaseException:
            self.fp.close()
            raise

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.fp.close()

    @contextlib.contextmanager
    def _refusals(self):
        """fmu's refusals (FMUError) as SSPError, in the words of an SSP file."""
        from .. import fmu
        try:
            yield
        except fmu.FMUError as exc:
            text = (str(exc).replace("is not an FMU", "is not an SSP file")
                    .replace("this FMU", "this SSP file").replace("extract it", "read it")
                    .replace("(FMUs cannot be)", "(SSP files cannot be)")
                    .replace("FMUs may use only", "SSP files may use only"))
            raise SSPError(text) from None

    def _checked_entries(self) -> dict:
        """fmu's entry rules and limits (names normalised, no links, devices, encryption
        or other compression methods, no duplicates, bounded sizes)."""
        from .. import fmu
        with self._refusals():
            return fmu._checked_entries(self.z, self.fname, self.limits,
                                        model_description=False)

    def entry(self, name: str, what: str):
        """The checked entry `name` (normalised like the archive's names); SSPError when
        it is missing or a folder, or the name would leave the archive."""
        from .. import fmu
        try:
            norm = fmu.normalise_entry_name(name, self.limits.max_name)
        except fmu._Refused as why:
            raise SSPError(f"{self.fname}: {what} {name!r} {why}; refusing to read this "
                           "SSP file") from None
        e = self.entries.get(norm) if norm else None
        if e is None or e.is_dir:
            if what == name:
                raise SSPError(f"{self.fname} has no {name} (not an SSP file?)")
            raise SSPError(f"{self.fname}: {what} {name!r} is not in the archive")
        return e

    def read(self, name: str, what: str) -> bytes:
        """An XML document of the archive, at most the modelDescription limit
        (MOUNTFMI_FMU_MAX_MD_BYTES), inflated and CRC-checked by fmu's extractor."""
        from .. import fmu
        e = self.entry(name, what)
        limit = self.limits.max_md_bytes
        if e.info.file_size > limit:
            raise SSPError(f"{self.fname}: {e.name} is {fmu._size(e.info.file_size)}, more "
                           f"than the limit of {fmu._size(limit)} "
                           "(MOUNTFMI_FMU_MAX_MD_BYTES); refusing to read it")
        dest = _extraction_dir("ssp-read-")
        try:
            with self._refusals():
                fmu._extract(self.fp, [e], dest, self.fname, self.budget)
            return dest.joinpath(*e.name.split("/")).read_bytes()
        finally:
            shutil.rmtree(dest, ignore_errors=True)

    def xml(self, name: str, what: str | None = None):
        return _parse(self.read(name, what or name), self.fname, what or name)

    def extract(self, name: str, dest: Path, what: str) -> Path:
        """Extract entry `name` under `dest` (bounded, CRC-checked); its path."""
        from .. import fmu
        e = self.entry(name, what)
        target = dest.joinpath(*e.name.split("/"))
        try:
            if target.is_symlink() or target.is_file():   # left by an earlier read_ssp
                target.unlink()
        except OSError as exc:
            raise SSPError(f"{self.fname}: cannot replace {target}: "
                           f"{exc.strerror or exc}") from None
        with self._refusals():
            fmu._extract(self.fp, [e], dest, self.fname, self.budget)
        return target


def _extraction_dir(prefix: str = "ssp-") -> Path:
    """A new folder for one SSP's FMUs inside this process's extraction folder."""
    from .. import fmu
    try:
        return fmu.scratch_dir(prefix)
    except fmu.FMUError as exc:
        raise SSPError(str(exc)) from None


def _parameters_from_set(ps) -> list[tuple[str, float]]:
    out = []
    for p in ps.findall("ssv:Parameters/ssv:Parameter", NS):
        real = p.find("ssv:Real", NS)
        if real is None:
            for kind in ("Integer", "Boolean", "String", "Enumeration", "Binary"):
                if p.find(f"ssv:{kind}", NS) is not None:
                    raise AssemblyError(f"parameter {p.get('name')!r}: {kind} parameters are "
                                        "not supported (Real only)")
            continue
        out.append((p.get("name"), float(real.get("value"))))
    return out


def _bindings(element, z: "_SSPArchive") -> list[tuple[str, float]]:
    out = []
    for b in element.findall("ssd:ParameterBindings/ssd:ParameterBinding", NS):
        if b.find("ssd:ParameterMapping", NS) is not None:
            raise AssemblyError("ParameterMapping is not supported")
        sets = []
        if b.get("source"):
            src = b.get("source")
            if b.get("sourceBase", "SSD") != "SSD":
                raise AssemblyError(f"ParameterBinding sourceBase={b.get('sourceBase')!r} is "
                                    "not supported")
            ps = z.xml(src, f"parameter file {src}")
            _validate(ps, "SystemStructureParameterValues.xsd", f"{z.fname}: {src}")
            sets.append(ps)
        sets += b.findall("ssd:ParameterValues/ssv:ParameterSet", NS)
        prefix = b.get("prefix", "")
        for ps in sets:
            for name, value in _parameters_from_set(ps):
                if prefix:
                    if not name.startswith(prefix):
                        continue
                    name = name[len(prefix):]
                out.append((name, value))
    return out


def _read(path):
    with _SSPArchive(path) as z:
        if "SystemStructure.ssd" not in z.entries:
            raise SSPError(f"{z.fname} has no SystemStructure.ssd (not an SSP file?)")
        root = z.xml("SystemStructure.ssd")
        _validate(root, "SystemStructureDescription.xsd", f"{Path(path).name}: SystemStructure.ssd")
        system = root.find("ssd:System", NS)
        if system.find("ssd:Elements/ssd:System", NS) is not None:
            raise AssemblyError(f"{Path(path).name}: nested systems are not supported")
        params: dict[str, dict[str, float]] = {}
        comps = []
        for c in system.findall("ssd:Elements/ssd:Component", NS):
            typ = c.get("type", "application/x-fmu-sharedlibrary")
            if typ != "application/x-fmu-sharedlibrary":
                raise AssemblyError(f"component {c.get('name')!r}: type {typ} is not supported")
            comps.append(c)
            params[c.get("name")] = dict(_bindings(c, z))
        for name, value in _bindings(system, z):
            comp, var = _split(name)
            if comp not in params:
                raise AssemblyError(f"parameter {name!r}: no component {comp!r}")
            params[comp][var] = value
        return root, system, comps, params


def parameter_set(path: str | os.PathLike):
    """All parameters of an SSP file as an fmpy ParameterSet ("comp.var" names)."""
    from fmpy.ssp.ssd import Parameter, ParameterSet
    _, _, _, params = _read(path)
    ps = ParameterSet(name="parameters")
    for comp, vals in params.items():
        for var, value in vals.items():
            ps.parameters.append(Parameter(name=f"{comp}.{var}", type="Real", value=value))
    return ps


def read_ssp(path: str | os.PathLike, signals: Mapping[str, object] | None = None,
             extract_to: str | os.PathLike | None = None) -> Assembly:
    """An SSP file as an Assembly.

    `signals` maps system input connector names (or the driven "comp.var") to signals;
    otherwise signals stored by `write_ssp` are rebuilt, else the ExternalInput has
    signal None (to be supplied before running).
    """
    path = Path(path)
    signals = dict(signals or {})
    _, system, comps, params = _read(path)
    if extract_to is not None:
        dest = Path(extract_to)
        try:
            dest.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise SSPError(f"{path.name}: cannot extract to {dest}: "
                           f"{exc.strerror or exc}") from None
    else:
        dest = _extraction_dir()
    with _SSPArchive(path) as z:
        components = []
        extracted: dict[str, Path] = {}
        try:
            for c in comps:
                src = c.get("source")
                if src is None:
                    raise SSPError(f"{path.name}: component {c.get('name')!r} has no source")
                if src not in extracted:
                    extracted[src] = z.extract(src, dest, f"component {c.get('name')!r} "
                                                          "refers to")
                components.append(Component(c.get("name"), extracted[src],
                                            params[c.get("name")]))
        except BaseException:
            if extract_to is None:
                shutil.rmtree(dest, ignore_errors=True)
            raise

    sys_signals, derivative_of = {}, {}
    for conn in system.findall("ssd:Connectors/ssd:Connector", NS):
        if conn.get("kind") != "input":
            continue
        sig = None
        el = conn.find(f"ssd:Annotations/ssc:Annotation[@type='{SIGNAL_ANNOTATION}']", NS)
        if el is not None and len(el):
            try:
                sig = _signal_from_json(el[0].text)
            except Exception:
                sig = None
        sys_signals[conn.get("name")] = sig
        el = conn.find(f"ssd:Annotations/ssc:Annotation[@type='{DERIVATIVE_ANNOTATION}']", NS)
        if el is not None and len(el):
            derivative_of[conn.get("name")] = el[0].get("of")
    connections, externals = [], []
    for con in system.findall("ssd:Connections/ssd:Connection", NS):
        if len(con.findall("ssc:LinearTransformation", NS)) or any(
                el.tag.startswith(f"{{{NS['ssc']}}}") and "Transformation" in el.tag for el in con):
            raise AssemblyError("connection transformations are not supported")
        se, sc = con.get("startElement"), con.get("startConnector")
        ee, ec = con.get("endElement"), con.get("endConnector")
        if ee is None:
            raise AssemblyError(f"connection to system output {ec!r} is not supported")
        if se is None:
            dst = f"{ee}.{ec}"
            sig = signals.get(sc, signals.get(dst, sys_signals.get(sc)))
            externals.append((sc, ExternalInput(dst, sig)))
        else:
            connections.append(Connection(f"{se}.{sc}", f"{ee}.{ec}"))
    aliases = {}
    el = system.find(f"ssd:Annotations/ssc:Annotation[@type='{ALIASES_ANNOTATION}']", NS)
    if el is not None and len(el):
        aliases = json.loads(el[0].text)
    externals = _without_derived(components, externals, derivative_of, path.name)
    return Assembly(components, connections, externals, aliases)


def _without_derived(components, externals, derivative_of: dict, fname: str) -> list:
    """The external inputs but those an FMU declares the derivative of another external
    input (``s_a -> v_a``): a generic SSP tool drives them through their own connectors,
    the master from the signal's derivative.  A connector write_ssp annotated as a
    derivative must be one of those."""
    from ..fmu import open_fmu
    pairs = {}
    for c in components:
        for u, du in open_fmu(c.fmu).input_derivatives.items():
            pairs[f"{c.name}.{u}"] = f"{c.name}.{du}"
    derived = set()
    for _, e in externals:
        cur, seen = pairs.get(e.dst), {e.dst}
        while cur is not None and cur not in seen:
            derived.add(cur)
            seen.add(cur)
            cur = pairs.get(cur)
    for cname, e in externals:
        if cname in derivative_of and e.dst not in derived:
            raise SSPError(f"{fname}: system input {cname!r} is annotated as a derivative of "
                           f"{derivative_of[cname]!r}, but {e.dst} is no input the FMU "
                           "declares the derivative of an externally driven one")
    return [e for _, e in externals if e.dst not in derived]
