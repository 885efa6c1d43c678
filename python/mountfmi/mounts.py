"""The one catalogue of mounts, read from the FMUs: what the Modelica library declares.

Every wrapper class of MountFMI.FMUs says what it is (``__MountFMI(mount="series",
role="forceElement")``); the build writes those declarations, with the exact transfer
function of every linear force element and quarter car, into each modelDescription and
into ``fmus/manifest.json``.  This module reads them back -- nothing here (and nothing
that asks it) keeps a list of mounts of its own:

    from mountfmi import mounts
    mounts.names()                     # ('parallel', 'series', 'typeI', 'typeII', 'typeIII')
    m = mounts.get("typeII")           # a Mount (ValueError naming the known ones if unknown)
    m.description                      # the force element's class description
    m.force_element, m.quarter_car     # 'ExtendedSeriesTypeII', 'QuarterCarTypeII'
    m.two_mass, m.rig                  # 'TwoMassQuarterCarTypeII', None
    m.fmus("stitched")                 # ('BaseExcitation', 'ExtendedSeriesTypeII', 'Body')
    m.parameters                       # (Parameter('M', 'kg', 250.0, 0.0, None, ...), K, C, Kd)
    m.mount_parameters, m.body_parameters, m.names, m.defaults
    m.linear                           # True: k(s) and T(s) are known exactly
    m.dynamic_stiffness(s, **p), m.transmissibility(freq_hz, **p), m.transmissibility_s(s, **p)
    m.static_stiffness(**p), m.creep_damping(**p), m.polynomials(**p)

Where the data come from: names (in the library's package order), descriptions and the
FMU of each role from the manifest's "mounts" and "roles"; linearity and the transfer
functions from the manifest entries of the FMUs ("linear", "transfer", the same as each
modelDescription's VendorAnnotations); the parameters -- names, units, defaults (start),
min/max and descriptions -- from the modelDescriptions: the mount's from its force
element, the body mass from the Body FMU (a quarter car's parameters are the body's and
the mount's).  The transfer functions are evaluated by `export.transfer.evaluate` (a safe
evaluator of the stored coefficient text; no SymPy, no eval).

`catalogue(fmu_dir)` reads the catalogue of one FMU folder (cached until its manifest
changes): a folder with a ``manifest.json`` (what `python -m mountfmi build --out DIR`
writes), its ``fmi3/`` subfolder (the FMI 3 variants, entries "fmi3_models"), or a folder
of FMUs copied without a manifest, which is read with the default catalogue's names
(the project's FMUs, `mountfmi.data`, or $MOUNTFMI_FMU_DIR) and opens its own FMU files.
A missing or damaged manifest is an error that names the command that rebuilds it.
"""
from __future__ import annotations

import json
import math
import textwrap
import threading
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Optional

import numpy as np

from . import data
from .export.transfer import coefficients as _coefficients, evaluate as _evaluate

__all__ = ["CatalogueError", "UnknownMount", "NoClosedForm", "Parameter", "Mount",
           "Catalogue", "catalogue", "names", "get", "default_fmu_dir", "ASSEMBLY_ROLES",
           "MANIFEST"]

MANIFEST = "manifest.json"
FMI3_SUBDIR = "fmi3"

#: The roles of one mount (the manifest's "mounts" entries) and the shared ones.
MOUNT_ROLES = ("forceElement", "quarterCar", "twoMassQuarterCar", "rig")
SHARED_ROLES = ("body", "baseExcitation")
#: Which roles' FMUs make up each assembly of the quarter car.
ASSEMBLY_ROLES = {"monolithic": ("quarterCar",),
                  "stitched": ("baseExcitation", "forceElement", "body"),
                  "stitched-external": ("forceElement", "body")}


class CatalogueError(ValueError):
    """The catalogue cannot be read (missing or damaged manifest, missing FMU); the
    message names the command that rebuilds it."""


class UnknownMount(CatalogueError):
    """A mount name the catalogue does not know; the message lists the known ones."""


class NoClosedForm(ValueError):
    """The mount has no exact transfer function (its equations are not linear)."""


def default_fmu_dir() -> Path:
    """The project's FMUs ($MOUNTFMI_FMU_DIR overrides): the default catalogue."""
    return data.default_fmu_dir()


def _build_command(folder: Path) -> str:
    try:
        same = folder.resolve() == data.default_build_out().resolve()
    except OSError:
        same = False
    return "python -m mountfmi build" + ("" if same else f" --out {folder}")


# ------------------------------------------------------------------------- parameters

@dataclass(frozen=True)
class Parameter:
    """One parameter as its modelDescription declares it (SI units; min/max None when
    not declared). `fmu`: the FMU it was read from."""

    name: str
    unit: str
    start: Optional[float]
    min: Optional[float]
    max: Optional[float]
    description: str
    fmu: str
    size: int = 1  # elements of an FMI 3 array parameter (start: its first element's)


def _float(text):
    if text is None:
        return None
    try:
        return float(text)
    except ValueError:
        return None


def _read_parameters(path: Path) -> tuple:
    """The top-level Real parameters (causality "parameter") of an FMI 2 or 3 FMU, in
    modelDescription order."""
    from . import fmu   # its bounded reader: a damaged or encrypted archive is named
    try:
        root = ET.fromstring(fmu.read_entry(path))
    except fmu.FMUError as exc:
        raise CatalogueError(f"cannot read the modelDescription of {path}: {exc}") from None
    except ET.ParseError as exc:
        raise CatalogueError(f"cannot read the modelDescription of {path}: {exc}") from None
    out = []
    mv = root.find("ModelVariables")
    for v in (mv if mv is not None else ()):
        name = v.get("name", "")
        if v.get("causality") != "parameter" or "." in name:
            continue
        if v.tag == "ScalarVariable":       # FMI 2: the type is a child element
            t = v.find("Real")
            if t is None:
                continue
        elif v.tag in ("Float64", "Float32"):   # FMI 3: one element
            t = v
        else:
            continue
        size = 1
        for d in v.findall("Dimension"):   # FMI 3 arrays (FMI 2: scalars f[1] ... f[n])
            size *= int(d.get("start") or 0)
        start = (t.get("start") or "").split() or [None]
        out.append(Parameter(name, t.get("unit") or "", _float(start[0]),
                             _float(t.get("min")), _float(t.get("max")),
                             v.get("description") or "", path.stem, size))
    return tuple(out)


# ----------------------------------------------------------------------------- mounts

class Mount:
    """One mount of the catalogue: its FMUs, parameters and exact transfer functions."""

    def __init__(self, cat: "Catalogue", name: str, entry: Mapping):
        self.catalogue = cat
        self.name = name
        self.description = entry.get("description") or ""
        self.roles = {r: entry.get(r) for r in MOUNT_ROLES}
        self._params = None

    def __repr__(self):
        return f"Mount({self.name!r}, force element {self.force_element}, " \
               f"quarter car {self.quarter_car})"

    # --- FMUs
    @property
    def force_element(self) -> Optional[str]:
        return self.roles["forceElement"]

    @property
    def quarter_car(self) -> Optional[str]:
        return self.roles["quarterCar"]

    @property
    def two_mass(self) -> Optional[str]:
        return self.roles["twoMassQuarterCar"]

    @property
    def rig(self) -> Optional[str]:
        return self.roles["rig"]

    def fmu(self, role: str) -> str:
        """The FMU (model identifier) of a role of this mount or a shared role (body,
        baseExcitation); CatalogueError when the library declares none."""
        ident = (self.roles.get(role) if role in MOUNT_ROLES
                 else self.catalogue.roles.get(role) if role in SHARED_ROLES else None)
        if role not in MOUNT_ROLES + SHARED_ROLES:
            raise ValueError(f"unknown role {role!r}; the roles are "
                             f"{', '.join(MOUNT_ROLES + SHARED_ROLES)}")
        if ident is None:
            owner = f'mount="{self.name}", ' if role in MOUNT_ROLES else ""
            raise CatalogueError(
                f"the {self.name} mount has no {role} FMU: no class of MountFMI.FMUs "
                f"declares __MountFMI({owner}role=\"{role}\")")
        return ident

    def fmus(self, assembly: str) -> tuple:
        """The FMUs (model identifiers) of the quarter car in one assembly:
        monolithic (quarter car), stitched (base excitation, force element, body),
        stitched-external (force element, body)."""
        if assembly not in ASSEMBLY_ROLES:
            raise ValueError(f"unknown assembly {assembly!r}; expected one of "
                             f"{', '.join(ASSEMBLY_ROLES)}")
        return tuple(self.fmu(r) for r in ASSEMBLY_ROLES[assembly])

    def path(self, role: str) -> Path:
        """Where the FMU of `role` is opened: <fmu folder>/<identifier>.fmu."""
        return self.catalogue.fmu_dir / f"{self.fmu(role)}.fmu"

    # --- parameters
    def _read(self):
        if self._params is None:
            cat = self.catalogue
            body = cat.parameters_of(cat.roles.get("body")) if cat.roles.get("body") else None
            own = cat.parameters_of(self.force_element) if self.force_element else None
            if own is None and self.quarter_car:
                qc = cat.parameters_of(self.quarter_car)
                if qc is not None and body is not None:
                    skip = {p.name for p in body}
                    own = tuple(p for p in qc if p.name not in skip)
            if own is None or body is None:
                want = [n for n, got in ((self.force_element, own),
                                         (cat.roles.get("body"), body)) if n and got is None]
                raise CatalogueError(
                    f"cannot read the parameters of the {self.name} mount: "
                    f"{' and '.join(w + '.fmu' for w in want)} not found in {cat.fmu_dir}"
                    f"{'' if cat.fmu_dir == cat.home else ' or ' + str(cat.home)}; "
                    f"build them with `{_build_command(cat.home)}`")
            self._params = (tuple(body), tuple(own))
        return self._params

    @property
    def body_parameters(self) -> tuple:
        """The body's parameters (the Body FMU's: M)."""
        return self._read()[0]

    @property
    def mount_parameters(self) -> tuple:
        """The mount's own parameters (its force element's), in declaration order."""
        return self._read()[1]

    @property
    def parameters(self) -> tuple:
        """The quarter car's parameters: the body's, then the mount's."""
        body, own = self._read()
        return body + own

    @property
    def names(self) -> tuple:
        """Parameter names of the quarter car, e.g. ("M", "K", "C", "Kd")."""
        return tuple(p.name for p in self.parameters)

    @property
    def defaults(self) -> dict:
        """The modelDescription start values by name."""
        return {p.name: p.start for p in self.parameters}

    # --- linearity and transfer functions
    def _entry(self, ident):
        return self.catalogue.entries.get(ident) or {} if ident else {}

    @property
    def linear(self) -> Optional[bool]:
        """True when the force element's (else the quarter car's) equations are linear,
        False when not, None when the manifest does not say."""
        for ident in (self.force_element, self.quarter_car):
            e = self._entry(ident)
            if e.get("linear") is not None:
                return bool(e["linear"])
        return None

    @property
    def stiffness_transfer(self) -> Optional[dict]:
        """The stored k(s) (the force element's transfer function), None if none."""
        return self._entry(self.force_element).get("transfer")

    @property
    def transmissibility_transfer(self) -> Optional[dict]:
        """The stored T(s) (the quarter car's transfer function), None if none."""
        return self._entry(self.quarter_car).get("transfer")

    @property
    def no_closed_form(self) -> Optional[str]:
        """None for a mount with an exact transfer function, else the sentence every
        output prints instead of comparing against one."""
        if self.stiffness_transfer or self.transmissibility_transfer:
            return None
        if self.linear is False:
            return f"no closed form: {self.name} is not linear"
        return (f"no closed form: the manifest has no transfer function of {self.name} "
                f"(rebuild it with `{_build_command(self.catalogue.home)}`)")

    @property
    def closed_form_source(self) -> str:
        """Which stored transfer function `transmissibility` evaluates."""
        if self.transmissibility_transfer:
            return f"the exact T(s) derived from {self.quarter_car} (fmus/manifest.json)"
        return f"the exact k(s) derived from {self.force_element} (fmus/manifest.json)"

    def _need(self):
        if self.no_closed_form:
            raise NoClosedForm(self.no_closed_form)

    def dynamic_stiffness(self, s, **params):
        """Complex k(s) = F/Z of the mount at complex s (f_b = -k(s) (S_b - S_a));
        extra parameters (M) are ignored."""
        self._need()
        k = self.stiffness_transfer
        if k is None:   # from T = k / (M s^2 + k): k = M s^2 T / (1 - T)
            s = np.asarray(s, complex)
            T = self.transmissibility_s(s, **params)
            return self._mass(params) * s ** 2 * T / (1.0 - T)
        return _evaluate(k, s, **params)

    def transmissibility_s(self, s, **params):
        """Complex T(s) = X/Y = S_body / S_base of the quarter car at complex s."""
        self._need()
        T = self.transmissibility_transfer
        if T is not None:
            return _evaluate(T, s, **params)
        s = np.asarray(s, complex)
        k = _evaluate(self.stiffness_transfer, s, **params)
        return k / (self._mass(params) * s ** 2 + k)

    def transmissibility(self, freq_hz, **params):
        """Complex T(j 2 pi f) at frequencies in Hz (the closed_form_* columns)."""
        f = np.asarray(freq_hz, dtype=float)
        if not np.all(np.isfinite(f)):
            raise ValueError("freq_hz must be finite")
        return self.transmissibility_s(2j * np.pi * f, **params)

    def _mass(self, params):
        name = self.body_parameters[0].name
        if name not in params:
            raise ValueError(f"the transmissibility needs the body's {name}")
        return params[name]

    def polynomials(self, of: str = "transmissibility", **params) -> tuple:
        """(numerator, denominator) coefficients, highest power of s first, of the stored
        T(s) (of="transmissibility") or k(s) (of="stiffness"), as float arrays (scalar
        parameters) -- ready for numpy.roots or scipy.signal."""
        self._need()
        stored = (self.transmissibility_transfer if of == "transmissibility"
                  else self.stiffness_transfer)
        if stored is None:
            raise NoClosedForm(f"the manifest has no {of} function of {self.name}")
        num, den = _coefficients(stored, **params)
        return (np.array([float(c) for c in num]), np.array([float(c) for c in den]))

    def static_stiffness(self, **params):
        """k(0) [N/m]: 0 for a mount that cannot carry a constant load, inf for none."""
        num, den = self.polynomials("stiffness", **params)
        if den[-1] == 0:
            return math.inf if num[-1] != 0 else self._slope(num, den, 1)
        return float(num[-1] / den[-1])

    def creep_damping(self, **params):
        """dk/ds at s = 0 [N s/m]: a mount without static stiffness (k(0) = 0) sinks
        under a constant load F at the velocity F / k'(0) (its dampers in the load path)."""
        num, den = self.polynomials("stiffness", **params)
        return self._slope(num, den, 1)

    @staticmethod
    def _slope(num, den, order):
        n0, n1 = num[-1], (num[-2] if len(num) > 1 else 0.0)
        d0, d1 = den[-1], (den[-2] if len(den) > 1 else 0.0)
        if d0 == 0:
            return math.inf
        return float((n1 * d0 - n0 * d1) / d0 ** 2)


# -------------------------------------------------------------------------- catalogue

class Catalogue:
    """The mounts of one FMU folder, in the library's package order."""

    def __init__(self, fmu_dir: Path, home: Path, manifest: Path, fmi_version: int,
                 data: Mapping):
        self.fmu_dir = Path(fmu_dir)      # where the FMUs are opened
        self.home = Path(home)            # the folder the manifest describes (same version)
        self.manifest = Path(manifest)
        self.fmi_version = fmi_version
        self.entries = dict(data.get("fmi3_models" if fmi_version == 3 else "models") or {})
        self.roles = {r: (data.get("roles") or {}).get(r) for r in SHARED_ROLES}
        #: the base-motion sources by signal (the manifest's "sources": sine, multisine,
        #: random, logChirp, linearChirp, pulse, road -> FMU identifier)
        self.sources = dict(data.get("sources") or {})
        self.mounts = {n: Mount(self, n, e) for n, e in (data.get("mounts") or {}).items()}
        self._param_cache: dict = {}
        self._lock = threading.Lock()

    @property
    def names(self) -> tuple:
        return tuple(self.mounts)

    def __iter__(self):
        return iter(self.mounts.values())

    def __contains__(self, name) -> bool:
        return name in self.mounts

    def __getitem__(self, name: str) -> Mount:
        try:
            return self.mounts[name]
        except (KeyError, TypeError):
            raise UnknownMount(f"unknown mount {name!r}; expected one of "
                               f"{', '.join(self.mounts) or '(none: the catalogue is empty)'}"
                               ) from None

    get = __getitem__

    def source(self, signal: str) -> str:
        """The FMU (model identifier) of the baseExcitation source making `signal`."""
        ident = self.sources.get(signal)
        if ident is None:
            raise CatalogueError(
                f"no base-motion source FMU makes the signal {signal!r}: no class of "
                f"MountFMI.FMUs declares __MountFMI(role=\"baseExcitation\", "
                f"signal=\"{signal}\") (the sources are: "
                f"{', '.join(f'{k} ({v})' for k, v in self.sources.items()) or 'none'})")
        return ident

    def with_role(self, role: str) -> tuple:
        """Names of the mounts that have an FMU of `role` (e.g. "twoMassQuarterCar")."""
        return tuple(n for n, m in self.mounts.items() if m.roles.get(role))

    def parameters_of(self, ident: str):
        """The top-level parameters of FMU `ident` (None when it is nowhere to be read):
        from fmu_dir, else from the manifest's own folder."""
        with self._lock:
            if ident not in self._param_cache:
                found = None
                for folder in dict.fromkeys((self.fmu_dir, self.home)):
                    p = folder / f"{ident}.fmu"
                    if p.is_file():
                        found = _read_parameters(p)
                        break
                self._param_cache[ident] = found
            return self._param_cache[ident]

    def all_parameters(self) -> dict:
        """Every parameter name some mount's quarter car takes -> its Parameter (the first
        mount's, in catalogue order); mounts whose FMUs are not in the folder (a partial
        build) are left out."""
        out: dict = {}
        for m in self:
            try:
                params = m.parameters
            except CatalogueError:
                continue
            for p in params:
                out.setdefault(p.name, p)
        return out


_CACHE: dict = {}
_CACHE_LOCK = threading.Lock()


def _locate(fmu_dir: Path):
    """(manifest, home folder, FMI version) of an FMU folder, or None without one."""
    if (fmu_dir / MANIFEST).is_file():
        return fmu_dir / MANIFEST, fmu_dir, 2
    if fmu_dir.name == FMI3_SUBDIR and (fmu_dir.parent / MANIFEST).is_file():
        return fmu_dir.parent / MANIFEST, fmu_dir, 3
    return None


def catalogue(fmu_dir=None) -> Catalogue:
    """The catalogue of an FMU folder (default: `default_fmu_dir()`), cached until its
    manifest changes.  CatalogueError (one line, with the command that rebuilds it) when
    the manifest is missing, damaged or holds no catalogue."""
    d = Path(fmu_dir) if fmu_dir is not None else default_fmu_dir()
    found = _locate(d)
    version = 3 if d.name == FMI3_SUBDIR else 2
    if found is None:   # FMUs copied without a manifest: the default catalogue's names
        base = default_fmu_dir()
        found = _locate(base / FMI3_SUBDIR if version == 3 else base)
        if found is None:
            where = base / MANIFEST
            if d.is_dir() and d.resolve() != base.resolve():
                raise CatalogueError(
                    f"{d} has no {MANIFEST} and the default catalogue {where} is missing "
                    f"too: rebuild it with `{_build_command(base)}`")
            raise CatalogueError(
                f"{where} is missing: it is the catalogue of mounts, written by the build; "
                f"rebuild it with `{_build_command(base)}`")
    manifest, home, version = found
    try:
        st = manifest.stat()
        key = (str(d.resolve()), str(manifest.resolve()), st.st_mtime_ns, st.st_size)
    except OSError as exc:
        raise CatalogueError(f"cannot read {manifest}: {exc.strerror or exc}; rebuild it "
                             f"with `{_build_command(manifest.parent)}`") from None
    with _CACHE_LOCK:
        cat = _CACHE.get(key)
        if cat is not None:
            return cat
    try:
        data = json.loads(manifest.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise CatalogueError(f"{manifest} is damaged ({str(exc).splitlines()[0]}); rebuild "
                             f"it with `{_build_command(manifest.parent)}`") from None
    if not isinstance(data, dict) or not isinstance(data.get("mounts"), dict):
        raise CatalogueError(f"{manifest} holds no catalogue of mounts (no \"mounts\"): it "
                             "was written by an older build; rebuild it with "
                             f"`{_build_command(manifest.parent)}`")
    cat = Catalogue(d, home, manifest, version, data)
    with _CACHE_LOCK:
        _CACHE[key] = cat
    return cat


def names(fmu_dir=None) -> tuple:
    """The mount names of the catalogue, in the library's package order."""
    return catalogue(fmu_dir).names


def get(name: str, fmu_dir=None) -> Mount:
    """One mount of the catalogue; UnknownMount (a ValueError) listing the known ones."""
    return catalogue(fmu_dir)[name]


def help_list(fmu_dir=None, role: Optional[str] = None, detail: str = "names") -> str:
    """The catalogue for a --help text, or why it cannot be read (the verbs' parsers are
    built even then). detail: "names" ("parallel, series, ..."), "parameters" ("parallel
    (K, C); series (...)"), or "paragraph" (a line per mount with its parameters, then the
    units and start values, for an epilog)."""
    try:
        cat = catalogue(fmu_dir)
    except CatalogueError as exc:
        return f"(the catalogue cannot be read: {exc})"
    if detail == "parameters":
        return "; ".join(f"{m.name} ({', '.join(m.names)})" for m in cat) or "(none)"
    if detail == "paragraph":
        every = cat.all_parameters()
        lines = ["Mounts (the catalogue, fmus/manifest.json) and their parameters:"]
        lines += [f"  {m.name}: {', '.join(m.names)}" for m in cat]
        units = ", ".join(f"{n} {p.unit}" for n, p in every.items())
        starts = " ".join(f"{n}={p.start:g}" for n, p in every.items() if p.start is not None)
        lines += textwrap.wrap(f"Units (SI): {units}; unset parameters take the FMUs' start "
                               f"values {starts}.", 88)
        return "\n".join(lines)
    found = cat.with_role(role) if role else cat.names
    return ", ".join(found) or "(none)"
