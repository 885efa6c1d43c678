"""Co-simulation assemblies: which FMUs, with which parameters, wired how.

An `Assembly` is plain data (components, connections, external inputs) plus the checks
that make it runnable: every referenced component and variable exists, connections go
from an output to an input, no input is driven twice, parameters exist.  It also knows
the FMUs' direct feedthrough (``ModelStructure/Outputs`` dependencies) and from it
derives

* the variable-level dependency graph (connection edges ``src -> dst`` plus feedthrough
  edges ``comp.u -> comp.y`` inside an FMU) -- a cycle in it is an **algebraic loop**;
* the Gauss-Seidel order of the components (`gauss_seidel_order`).

External inputs drive an FMU input from a harness signal (any object with
``derivatives(t, order)``).  When the FMU declares that input's derivative input (the
MountFMI vendor annotation, e.g. ``s_a -> v_a``), the derivative input is driven from the
signal's next derivative automatically; it must then not be connected.

`quarter_car` builds the three standard quarter-car assemblies of any mount of the
catalogue (mountfmi.mounts: which FMU is the mount's force element, its quarter car, the
body and the base excitation).
"""
from __future__ import annotations

import contextlib
import dataclasses
import os
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from .. import data, mounts
from ..fmu import FMUError, LoadedFMU, open_fmu
from ..parameters import any_mount, check as check_parameters

__all__ = ["AssemblyError", "Component", "Connection", "ExternalInput", "Assembly",
           "FMUInfo", "fmu_info", "quarter_car", "default_fmu_dir", "base_source",
           "source_lines", "road_lines", "LINE_ARRAYS", "SOURCE_ENVELOPE", "base_table",
           "table_fmu", "source_key"]


class AssemblyError(ValueError):
    """An assembly that cannot be run; the message names the offending variable."""


# ----------------------------------------------------------------------------- data

@dataclass(frozen=True)
class Component:
    """One FMU instance: `name` (no dots), the `.fmu` path, parameter values by name."""

    name: str
    fmu: str | os.PathLike
    parameters: Mapping[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class Connection:
    """``src`` output ("comp.var") drives ``dst`` input ("comp.var")."""

    src: str
    dst: str


@dataclass(frozen=True)
class ExternalInput:
    """A harness signal drives the input ``dst`` ("comp.var").

    `signal` is any object with ``derivatives(t, order)`` returning the stacked
    derivatives 0..order (mountfmi.excitation signals do).  None is allowed in the
    assembly (e.g. read from an SSP file) but not when running it.
    """

    dst: str
    signal: object = None


@dataclass(frozen=True)
class FMUInfo:
    """What the master needs from a modelDescription beyond fmpy's reading of it."""

    feedthrough: Mapping[str, frozenset]  # output -> inputs it depends on directly
    max_input_derivative_order: int  # 0 if the FMU cannot interpolate inputs
    max_output_derivative_order: int
    input_derivatives: Mapping[str, str]  # input -> the input that is its derivative


def _split(name: str) -> tuple[str, str]:
    comp, dot, var = name.partition(".")
    if not dot or not comp or not var:
        raise AssemblyError(f"{name!r} is not a 'component.variable' name")
    return comp, var


def default_fmu_dir() -> Path:
    """The project's FMUs, or $MOUNTFMI_FMU_DIR (`mountfmi.data.default_fmu_dir`)."""
    return data.default_fmu_dir()


def _open_with_retry(path: Path, what: str, attempts: int = 20, wait: float = 0.25) -> LoadedFMU:
    """open_fmu, retrying a little while: the lead rebuilds the FMUs now and then.

    A missing file is waited for (up to attempts * wait); a broken zip only while it is
    still changing (being written), so a file that is simply not an FMU fails fast.
    """
    last = None
    for i in range(attempts):
        try:
            return open_fmu(path, need="cs")
        except FMUError as exc:
            text = str(exc)
            missing = "not found" in text
            broken = "zip" in text or "damaged" in text
            try:
                st = path.stat()
                sig = (st.st_size, st.st_mtime_ns)
            except OSError:
                sig = None
            changing = broken and last is not None and sig != last
            if i == attempts - 1 or not (missing or (broken and (last is None or changing))):
                raise AssemblyError(f"{what}: {exc}") from None
            last = sig
            time.sleep(wait)
    raise AssertionError("unreachable")


def _max_input_order(md_path: Path) -> int | None:
    """maxInputDerivativeOrder from the MountFMI vendor annotation (FMI 2 Tool or FMI 3
    Annotation element), None when the FMU does not say."""
    root = ET.parse(md_path).getroot()
    for el in root.iter():
        if el.tag in ("Tool", "Annotation") and "MountFMI" in (el.get("name"), el.get("type")):
            for itf in el.iter("Interface"):
                if itf.get("maxInputDerivativeOrder") is not None:
                    return int(itf.get("maxInputDerivativeOrder"))
    return None


def fmu_info(loaded: LoadedFMU) -> FMUInfo:
    """Feedthrough and input/output derivative orders of a loaded FMU (cached).

    Read from fmpy's parsed ModelStructure, so FMI 2 (dependencies as indices) and
    FMI 3 (value references) are handled alike; no dependencies attribute means the
    output depends on every input.
    """
    key = id(loaded)
    if key in _info_memo and _info_memo[key][0] is loaded:
        return _info_memo[key][1]
    md = loaded.md
    inputs = frozenset(v.name for v in md.modelVariables if v.causality == "input")
    feed = {}
    for u in md.outputs:
        deps = u.dependencies
        feed[u.variable.name] = (inputs if deps is None else
                                 frozenset(d.name for d in deps if d.causality == "input"))
    for v in md.modelVariables:  # outputs not listed: assume full dependence
        if v.causality == "output" and v.name not in feed:
            feed[v.name] = inputs
    cs = md.coSimulation
    if md.fmiVersion.startswith("3"):
        order = 0  # FMI 3 CS has no input derivatives: inputs are held over a step
        max_out = int(getattr(cs, "maxOutputDerivativeOrder", 0) or 0) if cs else 0
    else:
        can = bool(cs and cs.canInterpolateInputs)
        order = _max_input_order(Path(loaded.unzipdir) / "modelDescription.xml")
        order = 0 if not can else (1 if order is None else order)
        max_out = int(cs.maxOutputDerivativeOrder) if cs else 0
    info = FMUInfo(feed, order, max_out, dict(loaded.input_derivatives))
    _info_memo[key] = (loaded, info)
    return info


_info_memo: dict = {}


# ------------------------------------------------------------------------- assembly

@dataclass
class Assembly:
    """Components, connections and external inputs, validated on construction.

    `aliases` maps convenience names to "comp.var" names (the monolithic quarter car
    maps "body.s" to "car.s_body") so experiments can record the same names whatever
    the assembly.
    """

    components: Sequence[Component]
    connections: Sequence[Connection] = ()
    external_inputs: Sequence[ExternalInput] = ()
    aliases: Mapping[str, str] = field(default_factory=dict)
    _fmus: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self):
        self.components = tuple(self.components)
        self.connections = tuple(self.connections)
        self.external_inputs = tuple(self.external_inputs)
        self.aliases = dict(self.aliases)
        self._validate()

    # --- look-ups
    def component(self, name: str) -> Component:
        for c in self.components:
            if c.name == name:
                return c
        raise AssemblyError(f"unknown component {name!r}; components are "
                            + ", ".join(c.name for c in self.components))

    def fmu(self, comp: str) -> LoadedFMU:
        return self._fmus[comp]

    def info(self, comp: str) -> FMUInfo:
        return fmu_info(self._fmus[comp])

    def resolve(self, name: str) -> tuple[str, str]:
        """(component, variable) of a "comp.var" name or alias; checks it exists."""
        name = self.aliases.get(name, name)
        comp, var = _split(name)
        if comp not in self._fmus:
            raise AssemblyError(f"{name}: unknown component {comp!r}; components are "
                                + ", ".join(c.name for c in self.components))
        if var not in self._fmus[comp].vr:
            raise AssemblyError(f"{name}: component {comp!r} ({Path(self.component(comp).fmu).name}) "
                                f"has no variable {var!r}")
        return comp, var

    def causality(self, name: str) -> str:
        comp, var = self.resolve(name)
        return self._fmus[comp].variable(var).causality

    def derived_inputs(self) -> list[tuple[int, str, int]]:
        """Inputs driven by external signals: (external index, "comp.var", derivative n).

        n = 0 is the declared `dst`; n = 1, 2... follow the FMU's derivative pairing
        (s_a -> v_a ...).
        """
        out = []
        for i, e in enumerate(self.external_inputs):
            comp, var = _split(e.dst)
            pairs = self.info(comp).input_derivatives
            n, cur, seen = 0, var, set()
            while cur is not None and cur not in seen:
                out.append((i, f"{comp}.{cur}", n))
                seen.add(cur)
                cur, n = pairs.get(cur), n + 1
        return out

    def drivers(self) -> dict[str, str]:
        """Every driven input -> a description of what drives it."""
        out = {}
        for c in self.connections:
            out[c.dst] = f"connection {c.src} -> {c.dst}"
        for i, dst, n in self.derived_inputs():
            src = self.external_inputs[i].dst
            out[dst] = (f"external input {src}" if n == 0
                        else f"derivative {n} of external input {src}")
        return out

    # --- validation
    def _validate(self):
        names = [c.name for c in self.components]
        if not names:
            raise AssemblyError("an assembly needs at least one component")
        for c in self.components:
            if not isinstance(c.name, str) or not c.name or "." in c.name:
                raise AssemblyError(f"component name {c.name!r} must be non-empty without dots")
            if names.count(c.name) > 1:
                raise AssemblyError(f"component name {c.name!r} is used twice")
            loaded = _open_with_retry(Path(c.fmu), f"component {c.name!r}")
            self._fmus[c.name] = loaded
            for p, value in dict(c.parameters).items():
                if not loaded.has(p):
                    params = ", ".join(loaded.names("parameter"))
                    raise AssemblyError(f"{c.name}.{p}: {Path(c.fmu).name} has no parameter "
                                        f"{p!r}; its parameters are {params}")
                caus = loaded.variable(p).causality
                if caus not in ("parameter", "input"):
                    raise AssemblyError(f"{c.name}.{p} is a {caus} variable, not a parameter")
                try:
                    loaded.refs(p, value)  # a number, or all values of an array parameter
                except (TypeError, ValueError):
                    raise AssemblyError(f"{c.name}.{p} = {value!r} is not a number") from None
                except FMUError as exc:
                    raise AssemblyError(f"{c.name}.{p}: {exc}") from None

        driven: dict[str, str] = {}

        def drive(dst: str, by: str):
            if dst in driven:
                raise AssemblyError(f"input {dst} is driven twice: by {driven[dst]} and by {by}")
            driven[dst] = by

        for con in self.connections:
            for end, want in ((con.src, "output"), (con.dst, "input")):
                comp, var = self.resolve(end)
                v = self._fmus[comp].variable(var)
                if v.causality != want:
                    role = "source" if want == "output" else "destination"
                    raise AssemblyError(
                        f"connection {con.src} -> {con.dst}: {role} {end} is a {v.causality} "
                        f"variable, a connection goes from an output to an input")
                if v.type not in ("Real", "Float64"):
                    raise AssemblyError(f"connection {con.src} -> {con.dst}: {end} is "
                                        f"{v.type}; only Real connections are supported")
            drive(con.dst, f"connection {con.src} -> {con.dst}")
        for e in self.external_inputs:
            comp, var = self.resolve(e.dst)
            v = self._fmus[comp].variable(var)
            if v.causality != "input":
                raise AssemblyError(f"external input {e.dst} is a {v.causality} variable, "
                                    "not an input")
            if e.signal is not None and not callable(getattr(e.signal, "derivatives", None)):
                raise AssemblyError(f"external input {e.dst}: the signal {e.signal!r} has no "
                                    "derivatives(t, order) method")
        for i, dst, n in self.derived_inputs():
            self.resolve(dst)
            src = self.external_inputs[i].dst
            drive(dst, f"external input {src}" if n == 0
                  else f"derivative {n} of external input {src} (declared by the FMU)")
        for alias, target in self.aliases.items():
            self.resolve(target)

    def unconnected_inputs(self) -> list[str]:
        """Inputs nothing drives (they keep their start values)."""
        driven = self.drivers()
        return [f"{c.name}.{n}" for c in self.components
                for n in self._fmus[c.name].names("input") if f"{c.name}.{n}" not in driven]

    def with_parameters(self, updates: Mapping[str, float]) -> "Assembly":
        """A copy with parameters changed, keys "comp.param"."""
        params = {c.name: dict(c.parameters) for c in self.components}
        for key, value in updates.items():
            comp, var = self.resolve(key)
            params[comp][var] = value
        comps = [dataclasses.replace(c, parameters=params[c.name]) for c in self.components]
        return Assembly(comps, self.connections, self.external_inputs, self.aliases)

    # --- structure
    def dependency_graph(self):
        """Variable-level graph (a networkx.DiGraph): connections src -> dst, feedthrough
        comp.u -> comp.y."""
        import networkx as nx   # lazily, as in every function here: 0.1-0.3 s of import
        g = nx.DiGraph()
        for c in self.components:
            info = self.info(c.name)
            for out, ins in info.feedthrough.items():
                g.add_node(f"{c.name}.{out}", kind="output", comp=c.name)
                for u in ins:
                    g.add_node(f"{c.name}.{u}", kind="input", comp=c.name)
                    g.add_edge(f"{c.name}.{u}", f"{c.name}.{out}", kind="feedthrough")
        for con in self.connections:
            g.add_edge(con.src, con.dst, kind="connection")
        for n in g.nodes:
            g.nodes[n].setdefault("comp", n.split(".", 1)[0])
        return g

    def algebraic_loops(self) -> list[list[str]]:
        """Cycles of direct feedthrough through connections (each a list of variables)."""
        import networkx as nx
        g = self.dependency_graph()
        loops = []
        for scc in nx.strongly_connected_components(g):
            if len(scc) > 1 or any(g.has_edge(n, n) for n in scc):
                cycle = nx.find_cycle(g.subgraph(scc))
                loops.append([a for a, _ in cycle])
        return loops

    def check_algebraic_loops(self) -> None:
        loops = self.algebraic_loops()
        if loops:
            text = "; ".join(" -> ".join(loop + [loop[0]]) for loop in loops)
            raise AssemblyError(
                f"algebraic loop (direct feedthrough around a cycle of connections): {text}. "
                "A co-simulation master cannot solve it; put a component without direct "
                "feedthrough (e.g. a body) into the loop or merge the FMUs.")

    def _feeds_through(self, comp: str, var: str, used_outputs: set) -> bool:
        info = self.info(comp)
        return any(var in ins for out, ins in info.feedthrough.items()
                   if f"{comp}.{out}" in used_outputs)

    def gauss_seidel_order(self) -> list[str]:
        """Component names in the order a Gauss-Seidel master steps them.

        A connection A.y -> B.u is a *hard* precedence A before B when u feeds through
        to an output of B that is itself connected (B's coupling output at the new time
        then sees A's new value).  Connections into inputs without such feedthrough are
        *soft*: B may step first and extrapolate (e.g. the body before the mount: the
        body's position does not depend on the force at the same instant).  Hard edges
        are added first, then soft ones, each only if it keeps the component graph
        acyclic; remaining ties keep the order of `components`.  Raises AssemblyError on
        an algebraic loop.
        """
        import networkx as nx
        self.check_algebraic_loops()
        used = {c.src for c in self.connections}
        index = {c.name: i for i, c in enumerate(self.components)}
        g = nx.DiGraph()
        g.add_nodes_from(index)
        hard, soft = [], []
        for con in self.connections:
            a, _ = _split(con.src)
            b, u = _split(con.dst)
            if a == b:
                continue
            (hard if self._feeds_through(b, u, used) else soft).append((a, b))
        for a, b in hard + soft:
            if not g.has_edge(a, b) and not nx.has_path(g, b, a):
                g.add_edge(a, b)
        return list(nx.lexicographical_topological_sort(g, key=index.get))


# --------------------------------------------------------------------- quarter car

#: The parameter arrays of a line-spectrum source FMU (Modelica `f[n]`, `A[n]`, `phi[n]`:
#: one FMI 3 array variable each, FMI 2 scalars f[1] ... f[n]); n, the fixed maximum of
#: lines, is read from each FMU's modelDescription (`source_lines`).
LINE_ARRAYS = ("f", "A", "phi")
_LINES_CACHE: dict = {}
#: ISO 8608 classes A..H as the road source's road_class 1..8
_ROAD_CLASS = {c: float(i + 1) for i, c in enumerate("ABCDEFGH")}


def _source_dir(fmu_dir) -> Path:
    d = data.resolve_fmu_dir(fmu_dir)
    return d


def _array_size(path: Path, name: str) -> int | None:
    """Elements of the parameter array `name` in an FMU's modelDescription (FMI 3: the
    array's Dimension, FMI 2: the scalars name[1] ... name[n]); cached per file version."""
    st = path.stat()
    key = (str(path), st.st_mtime_ns, st.st_size, name)
    if key not in _LINES_CACHE:
        from ..fmu import read_entry
        root = ET.fromstring(read_entry(path))
        mv = root.find("ModelVariables")
        names = [v.get("name") for v in mv] if mv is not None else []
        n = None
        for v in (mv if mv is not None else []):
            if v.get("name") == name and v.find("Dimension") is not None:
                n = 1
                for d in v.findall("Dimension"):
                    n *= int(d.get("start"))
        if n is None:
            k = 0
            while f"{name}[{k + 1}]" in names:
                k += 1
            n = k or None
        _LINES_CACHE[key] = n
    return _LINES_CACHE[key]


def source_lines(fmu_dir=None) -> dict[str, int]:
    """The line-spectrum sources of the catalogue in `fmu_dir` (default: fmus/) and the
    number of lines each takes: signal -> size of its parameter arrays f, A, phi as its
    modelDescription declares them; sources without them are not listed."""
    d = _source_dir(fmu_dir)
    out = {}
    try:
        sources = mounts.catalogue(d).sources
    except mounts.CatalogueError as exc:
        raise AssemblyError(str(exc)) from None
    for kind, ident in sources.items():
        path = d / f"{ident}.fmu"
        if not path.is_file():
            continue
        sizes = {_array_size(path, a) for a in LINE_ARRAYS}
        if len(sizes) == 1 and None not in sizes:
            out[kind] = sizes.pop()
    return out


def road_lines(fmu_dir=None) -> int:
    """The most lines the catalogue's road source in `fmu_dir` (default: fmus/) makes: the
    size of its array `x` (the generator states, one a line) as its modelDescription
    declares it."""
    d = _source_dir(fmu_dir)
    try:
        path = d / f"{mounts.catalogue(d).source('road')}.fmu"
    except mounts.CatalogueError as exc:
        raise AssemblyError(str(exc)) from None
    n = _array_size(path, "x") if path.is_file() else None
    if n is None:
        raise AssemblyError(f"{path.name}: no road source FMU with a state array x")
    return n


def base_source(signal, fmu_dir=None) -> tuple[str, dict]:
    """(signal, parameters) of the base-motion source FMU that makes `signal`, a harness
    signal of mountfmi.excitation: the catalogue's source of that signal name
    (``__MountFMI(role="baseExcitation", signal=...)``) with these parameter values makes
    the same s, v, a (tests/cosim/test_sources.py, to 1e-12).

    The wrappers map onto the envelope every source shares (Sources.PartialBaseMotion):
    Repeated(period) of Faded(fade_in from 0, t_off, fade_out) of Shifted(delay) of the
    signal, each optional and in that order; Tabulated and Slot stand for what they hold.
    A Table (a record) goes to the table source with the envelope only: its data travels
    in a copy of the FMU's resources/ (`table_fmu`; quarter_car does it).
    An ISO 8608 road goes to the road source (class, speed, band and seed: the FMU makes
    its lines itself, with the same phases, up to `road_lines`).
    A multisine goes to the multisine source when it fits in its lines (32), else to the
    random one (128), which makes the band-limited random signal of any size up to its
    lines; the numbers of lines are those of the source FMUs in `fmu_dir`
    (`source_lines`), and the lines are the values of their parameter arrays ``f``, ``A``,
    ``phi`` (each a list of all n values, unused lines 0; `fmu.LoadedFMU.refs` sets them
    as one FMI 3 array or the FMI 2 scalars f[1] ... f[n]). Anything else is an
    AssemblyError saying what the source FMUs cannot make.
    """
    from .. import excitation as ex
    what = type(signal).__name__
    env: dict = {}
    sig = signal
    while isinstance(sig, (ex.Slot, ex.Tabulated)):
        sig = sig.target if isinstance(sig, ex.Slot) else sig.signal
    if isinstance(sig, ex.Repeated):
        env["period"], sig = float(sig.period), sig.signal
    while isinstance(sig, ex.Tabulated):
        sig = sig.signal
    if isinstance(sig, ex.Faded):
        if sig.t_on != 0.0:
            raise AssemblyError(f"the base-motion source FMUs fade in from time 0 only, not "
                                f"from t_on = {sig.t_on:g} s ({what})")
        env["fade_in"] = float(sig.fade_in)
        if sig.t_off is not None:
            env["t_off"], env["fade_out"] = float(sig.t_off), float(sig.fade_out)
        sig = sig.signal
    while isinstance(sig, ex.Tabulated):
        sig = sig.signal
    if isinstance(sig, ex.Shifted):
        env["delay"], sig = float(sig.delay), sig.signal
    if isinstance(sig, ex.Table):   # the data goes into the FMU's resources (table_fmu)
        return "table", dict(env)
    if isinstance(sig, ex.Sine):
        return "sine", {"amplitude": float(sig.amplitude), "frequency": float(sig.frequency_hz),
                        "phase": float(sig.phase), "offset": 0.0, **env}
    if isinstance(sig, (ex.LogChirp, ex.LinearChirp)):
        kind = "logChirp" if isinstance(sig, ex.LogChirp) else "linearChirp"
        return kind, {"f0": float(sig.f0), "f1": float(sig.f1), "duration": float(sig.duration),
                      "amplitude": float(sig.amplitude), "phase": float(sig.phase), **env}
    if isinstance(sig, ex.Pulse):
        if sig.kind != "displacement":
            raise AssemblyError("the pulse source FMU makes a displacement pulse only, not a "
                                f"{sig.kind} pulse")
        return "pulse", {"amplitude": float(sig.amplitude),
                         "contact_time": float(sig.contact_time), "start": float(sig.start),
                         **env}
    if isinstance(sig, ex.ISO8608Road):
        n, most = sig.frequencies_hz.size, road_lines(fmu_dir)
        if n > most:
            raise AssemblyError(
                f"ISO8608Road has {n} lines; the road source FMU makes at most {most}: use a "
                f"larger dn (at least {(sig.n_max - sig.n_min) / (most - 1):.3g} cycles/m for "
                f"{sig.n_min:g}..{sig.n_max:g}), a narrower band or "
                "assembly='stitched-external'")
        return "road", {"road_class": _ROAD_CLASS[sig.road_class], "speed": float(sig.speed_mps),
                        "seed": float(sig.seed), "n_min": float(sig.n_min),
                        "n_max": float(sig.n_max), "dn": float(sig.dn),
                        "waviness": float(sig.waviness), **env}
    if all(hasattr(sig, a) for a in ("frequencies_hz", "amplitudes", "phases")):
        f = np.asarray(sig.frequencies_hz, float)
        amp = np.asarray(sig.amplitudes, float)
        ph = np.asarray(sig.phases, float)
        random = isinstance(sig, ex.BandLimitedRandom)
        lines = source_lines(fmu_dir)
        kind = next((k for k, n in lines.items() if f.size <= n
                     and not (random and k == "multisine")), None)
        if kind is None:
            most = max(lines.items(), key=lambda kv: kv[1], default=None)
            raise AssemblyError(
                f"{type(sig).__name__} has {f.size} lines; the base-motion source FMUs take "
                + (f"at most {most[1]} ({mounts.catalogue(_source_dir(fmu_dir)).sources[most[0]]})"
                   if most else "none (no source FMU with line arrays f, A, phi)")
                + ": use fewer lines (the random method: a smaller decade_bands) or "
                "assembly='stitched-external'")
        n = lines[kind]
        p = {}
        for name, values in zip(LINE_ARRAYS, (f, amp, ph)):
            p[name] = [float(x) for x in values] + [0.0] * (n - f.size)
        return kind, {**p, **env}
    raise AssemblyError(f"no base-motion source FMU makes {what} "
                        f"({type(sig).__name__} inside); use assembly='stitched-external'")


def base_table(signal):
    """The excitation.Table that `signal` plays (through the wrappers base_source
    follows), or None."""
    from .. import excitation as ex
    sig = signal
    for _ in range(16):
        if isinstance(sig, ex.Table):
            return sig
        if isinstance(sig, ex.Slot):
            sig = sig.target
        elif isinstance(sig, (ex.Tabulated, ex.Repeated, ex.Faded, ex.Shifted)):
            sig = sig.signal
        else:
            return None
    return None


def source_key(signal, fmu_dir=None):
    """What decides which source FMU file plays `signal`: its kind, and for a table the
    record (a master built for one table cannot play another by parameters)."""
    kind, _ = base_source(signal, fmu_dir)
    return (kind, base_table(signal).digest) if kind == "table" else kind


#: how many records' table FMU copies `table_fmu` keeps (the least recently used go)
TABLE_COPIES = 32


def table_fmu(fmu, table) -> Path:
    """A copy of the table source FMU `fmu` whose resources/table.csv is `table`
    (excitation.Table), made once per record in this user's private temporary folder:
    the FMU reads its table from resources/ at instantiation.  The folder keeps the
    TABLE_COPIES most recently used copies (a reuse counts as a use); older ones are
    removed when a new one is made, so a study over many records does not fill it."""
    import hashlib
    import zipfile
    from ..cache import private_tmp, write_private
    fmu = Path(fmu)
    data, text = fmu.read_bytes(), table.csv_text().encode()
    key = hashlib.sha256(data + b"\0" + text).hexdigest()[:20]
    folder = private_tmp() / "tables" / key
    out = folder / fmu.name
    if out.is_file():
        with contextlib.suppress(OSError):
            os.utime(out)   # used now: the pruning below keeps it
        return out
    folder.mkdir(parents=True, exist_ok=True, mode=0o700)
    import io
    buf = io.BytesIO()
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as dst:
        if "resources/table.csv" not in src.namelist():
            raise AssemblyError(f"{fmu.name} has no resources/table.csv: not a table source FMU")
        for info in src.infolist():
            body = text if info.filename == "resources/table.csv" else src.read(info)
            dst.writestr(info, body)
    write_private(out, buf.getvalue())
    _prune_tables(folder.parent, keep=folder)
    return out


def _prune_tables(root: Path, keep: Path) -> None:
    """Remove all but the TABLE_COPIES most recently used copies under `root` (by the
    time of their FMU file; a folder without one is a leftover and goes too)."""
    import shutil
    used = []
    for d in root.iterdir():
        if not d.is_dir() or d == keep:
            continue
        times = [f.stat().st_mtime for f in d.glob("*.fmu") if f.is_file()]
        used.append((max(times) if times else float("-inf"), d))
    used.sort(reverse=True)
    for _, d in used[TABLE_COPIES - 1:]:
        shutil.rmtree(d, ignore_errors=True)


#: the envelope parameters every source FMU has, at their neutral values (set on every
#: reuse of an instance, so one signal's fade does not stay for the next)
SOURCE_ENVELOPE = {"offset": 0.0, "fade_in": 0.0, "t_off": -1.0, "fade_out": 0.0,
                   "delay": 0.0, "period": 0.0}


def quarter_car(mount: str, assembly: str = "stitched", params: Mapping[str, float] | None = None,
                fmu_dir: str | os.PathLike | None = None, base=None) -> Assembly:
    """The quarter car (base -> mount -> body) as an assembly.

    * ``"stitched"``: base-motion source -> mount -> Body, three FMUs; `base` is a harness
      signal (`base_source`: the catalogue's source FMU of that signal and its
      parameters), or None for the BaseExcitation sine at its defaults.
    * ``"stitched-external"``: mount + Body, the base motion an ExternalInput on
      ``mount.s_a`` (``v_a`` follows from the signal's derivative).
    * ``"monolithic"``: the QuarterCar FMU, ExternalInput on ``car.s_base``.

    Parameters: the body's (M, its FMU's) go to the body, the mount's own (K, C, Cd,
    Kd, or whatever its force element declares) to the mount; the monolithic quarter car
    takes both. Components are named "base", "mount", "body" (or "car", with aliases
    body.s/v/a and mount.f_b so the same names can be recorded from every assembly).
    """
    d = data.resolve_fmu_dir(fmu_dir)
    try:
        m = mounts.get(mount, d)
        body_names = {p.name for p in m.body_parameters}
        names = any_mount(d)
    except mounts.CatalogueError as exc:
        raise AssemblyError(str(exc)) from None
    params = dict(params or {})
    # names any mount of the catalogue takes (the FMU then says which it lacks); the values
    # go to the FMUs as given, which report their own errors (M = 0: "M must be non-zero")
    check_parameters(mount, params, table=names, defaults=False, values=False,
                     error=AssemblyError,
                     messages={"name": "unknown quarter-car parameter {name!r} ({allowed})"})
    body_p = {k: v for k, v in params.items() if k in body_names}
    mount_p = {k: v for k, v in params.items() if k not in body_names}
    try:
        fmus = {role: d / f"{m.fmu(role)}.fmu"
                for role in mounts.ASSEMBLY_ROLES.get(assembly, ())}
    except mounts.CatalogueError as exc:
        raise AssemblyError(str(exc)) from None
    if base is None and assembly != "stitched":
        from ..excitation import Sine
        base = Sine(amplitude=0.01, frequency_hz=1.0)
    if assembly == "monolithic":
        car = Component("car", fmus["quarterCar"], params)
        _check_mount_params(car, mount)
        return Assembly([car], [], [ExternalInput("car.s_base", base)],
                        aliases={"body.s": "car.s_body", "body.v": "car.v_body",
                                 "body.a": "car.a_body", "mount.f_b": "car.f_mount"})
    if assembly not in mounts.ASSEMBLY_ROLES:
        raise AssemblyError(f"unknown quarter-car assembly {assembly!r}; expected 'stitched', "
                            "'stitched-external' or 'monolithic'")
    mount_c = Component("mount", fmus["forceElement"], mount_p)
    body_c = Component("body", fmus["body"], body_p)
    _check_mount_params(mount_c, mount)
    body_links = [Connection("body.s", "mount.s_b"), Connection("body.v", "mount.v_b"),
                  Connection("mount.f_b", "body.f")]
    if assembly == "stitched":
        if base is None:
            base_c = Component("base", fmus["baseExcitation"], {})
        else:
            kind, base_p = base_source(base, d)
            try:
                ident = m.catalogue.source(kind)
            except mounts.CatalogueError as exc:
                raise AssemblyError(str(exc)) from None
            path = d / f"{ident}.fmu"
            if kind == "table":   # the record travels in the FMU's resources/
                path = table_fmu(path, base_table(base))
            base_c = Component("base", path, {**SOURCE_ENVELOPE, **base_p})
        return Assembly([base_c, mount_c, body_c],
                        [Connection("base.s", "mount.s_a"), Connection("base.v", "mount.v_a")]
                        + body_links)
    if assembly == "stitched-external":
        return Assembly([mount_c, body_c], body_links, [ExternalInput("mount.s_a", base)])
    raise AssemblyError(f"unknown quarter-car assembly {assembly!r}; expected 'stitched', "
                        "'stitched-external' or 'monolithic'")


def _check_mount_params(comp: Component, mount: str) -> None:
    loaded = _open_with_retry(Path(comp.fmu), f"{mount} mount")
    for k in comp.parameters:
        if k not in loaded.vr:
            raise AssemblyError(f"the {mount} mount ({Path(comp.fmu).name}) has no parameter "
                                f"{k!r}; it takes {', '.join(loaded.names('parameter'))}")
