"""The catalogue of mounts, declared in the Modelica library.

Each wrapper class of MountFMI.FMUs says what it is in its vendor annotation:

    annotation(__MountFMI(mount="series", role="forceElement",
                          inputDerivatives(s_a = v_a, s_b = v_b)), ...)

`mount` is the mount's short name (the name every verb takes: parallel, series, typeI,
...), `role` what the class is for that mount.  Roles and the interface each promises
(INTERFACES): `forceElement`, `quarterCar`, `twoMassQuarterCar`, `rig` (one per mount,
with `mount=`), and `body`, `baseExcitation` (shared by every mount, without `mount=`).
A class without `role=`/`mount=` is built as a plain FMU outside the catalogue.

Reading and checking the declarations (`read`) needs only the parsed tree, so the whole
package is checked (incomplete or unknown declarations, two classes with one name) even
when one class is built; the interface of a class (`check_interface`) is checked on its
explicit model when that class is built.  Every error is a ModelicaError with one line
naming the class and what to fix.
"""
from __future__ import annotations

import dataclasses
import re
import xml.etree.ElementTree as ET

from . import frontend
from .frontend import ModelicaError

__all__ = ["ROLES", "MOUNT_ROLES", "SHARED_ROLES", "INTERFACES", "Interface", "Declaration",
           "Catalogue", "read", "check_interface", "from_model_description"]

MOUNT_ROLES = ("forceElement", "quarterCar", "twoMassQuarterCar", "rig")
SHARED_ROLES = ("body", "baseExcitation")
ROLES = MOUNT_ROLES + SHARED_ROLES
_KEYS = ("mount", "role", "inputDerivatives", "signal", "table")
#: The base-motion signals a baseExcitation source can declare (`signal=`), the names
#: mountfmi.mounts and the stitched assembly look them up by.
SIGNALS = ("sine", "multisine", "random", "logChirp", "linearChirp", "pulse", "table",
           "road")
_SHORT_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


@dataclasses.dataclass(frozen=True)
class Interface:
    """What a role promises: exactly these inputs, at least these outputs and (free)
    parameters, and these inputs declared as derivatives of those (position: velocity)."""

    inputs: tuple = ()
    outputs: tuple = ()
    parameters: tuple = ()
    derivatives: tuple = ()   # ((position, velocity), ...)

    def text(self) -> str:
        parts = [f"inputs {', '.join(self.inputs) or 'none'}", f"outputs {', '.join(self.outputs)}"]
        if self.parameters:
            parts.append(f"parameter{'s' if len(self.parameters) > 1 else ''} "
                         f"{', '.join(self.parameters)}")
        return "; ".join(parts)


INTERFACES = {
    "forceElement": Interface(("s_a", "v_a", "s_b", "v_b"), ("f_a", "f_b"), (),
                              (("s_a", "v_a"), ("s_b", "v_b"))),
    "quarterCar": Interface(("s_base", "v_base"), ("s_body", "v_body", "a_body", "f_mount"),
                            ("M",), (("s_base", "v_base"),)),
    "twoMassQuarterCar": Interface(("s_road", "v_road"),
                                   ("s_body", "a_body", "s_wheel", "travel", "f_tyre"), ("M",),
                                   (("s_road", "v_road"),)),
    "rig": Interface(("f_hammer",), ("s_base", "v_base", "a_base", "s_plate", "v_plate", "a_plate"),
                     ("M",)),
    "body": Interface(("f",), ("s", "v", "a"), ("M",)),
    "baseExcitation": Interface((), ("s", "v", "a")),
}


@dataclasses.dataclass(frozen=True)
class Declaration:
    cls: str            # full class name, e.g. MountFMI.FMUs.SeriesMount
    role: str
    mount: str | None   # None for the shared roles
    description: str    # the class's description string
    signal: str | None = None   # baseExcitation only: which signal it makes

    @property
    def identifier(self) -> str:
        return self.cls.rsplit(".", 1)[-1]

    def manifest(self) -> dict:
        out = {"mount": self.mount, "role": self.role}
        if self.signal is not None:
            out["signal"] = self.signal
        return out


@dataclasses.dataclass
class Catalogue:
    """The declarations of one package, in package order."""

    package: str
    declarations: dict   # class name -> Declaration
    body_parameters: tuple = ("M",)

    def get(self, cls: str) -> Declaration | None:
        return self.declarations.get(cls)

    def mounts(self) -> dict:
        """{short name: {"description", forceElement, quarterCar, twoMassQuarterCar, rig}}
        with the FMU (model identifier) of each role, None where the mount has none; the
        description is the force element's class description (else the first class's)."""
        out: dict = {}
        for d in self.declarations.values():
            if d.mount is None:
                continue
            entry = out.setdefault(d.mount, {"description": None, **{r: None for r in MOUNT_ROLES}})
            entry[d.role] = d.identifier
            if d.role == "forceElement" or entry["description"] is None:
                entry["description"] = d.description
        return out

    def roles(self) -> dict:
        """{"body": identifier, "baseExcitation": identifier}, None where not declared;
        the base excitation is the sine source (the stitched assembly's default)."""
        out = {r: None for r in SHARED_ROLES}
        for d in self.declarations.values():
            if d.mount is None and (d.role != "baseExcitation" or d.signal == "sine"):
                out[d.role] = d.identifier
        return out

    def sources(self) -> dict:
        """{signal: identifier} of the baseExcitation sources, in SIGNALS order."""
        got = {d.signal: d.identifier for d in self.declarations.values()
               if d.role == "baseExcitation"}
        return {k: got[k] for k in SIGNALS if k in got}


def _declaration(cls_name: str, cls) -> Declaration | None:
    ann = frontend.class_annotation(cls).get("__MountFMI")
    if not isinstance(ann, dict):
        return None
    unknown = [k for k in ann if k not in _KEYS]
    if unknown:
        raise ModelicaError(f"{cls_name}: unknown argument {unknown[0]!r} in __MountFMI(...): "
                            f"the known ones are {', '.join(_KEYS)}")
    mount, role = ann.get("mount"), ann.get("role")
    if mount is None and role is None:
        return None
    for key, value in (("mount", mount), ("role", role)):
        if value is not None and not isinstance(value, str):
            raise ModelicaError(f"{cls_name}: __MountFMI({key}=...) must be a string, "
                                f"e.g. {key}=\"{'series' if key == 'mount' else 'forceElement'}\"")
    if role is None:
        raise ModelicaError(f"{cls_name}: __MountFMI(mount=\"{mount}\") has no role: add "
                            f"role=\"...\", one of {', '.join(ROLES)}")
    if role not in ROLES:
        raise ModelicaError(f"{cls_name}: unknown role \"{role}\" in __MountFMI: use one of "
                            f"{', '.join(ROLES)}")
    if role in MOUNT_ROLES and mount is None:
        raise ModelicaError(f"{cls_name}: __MountFMI(role=\"{role}\") names no mount: add "
                            "mount=\"<short name>\" (the name the verbs take, e.g. "
                            "mount=\"series\")")
    if role in SHARED_ROLES and mount is not None:
        raise ModelicaError(f"{cls_name}: role \"{role}\" is shared by every mount: remove "
                            f"mount=\"{mount}\" from its __MountFMI annotation")
    signal = ann.get("signal")
    if role == "baseExcitation":
        signal = "sine" if signal is None else signal
        if signal not in SIGNALS:
            raise ModelicaError(f"{cls_name}: unknown signal {signal!r} in __MountFMI: use one "
                                f"of {', '.join(SIGNALS)}")
    elif signal is not None:
        raise ModelicaError(f"{cls_name}: signal=\"{signal}\" is for role=\"baseExcitation\" "
                            "only: remove it")
    if mount is not None and not _SHORT_NAME.match(mount):
        raise ModelicaError(f"{cls_name}: mount=\"{mount}\" is not a short name: use letters, "
                            "digits and _ only, starting with a letter (e.g. mount=\"typeIV\")")
    return Declaration(cls_name, role, mount, cls.comment or "", signal)


def read(tree, package: str) -> Catalogue:
    """The checked declarations of every exportable class of `package` (no flattening)."""
    pkg = frontend.find_class(tree, package)
    decls: dict = {}
    claimed: dict = {}
    for n, c in pkg.classes.items():
        if c.type not in ("model", "block") or getattr(c, "partial", False):
            continue
        name = f"{package}.{n}"
        d = _declaration(name, c)
        if d is None:
            continue
        key = (d.mount, d.role, d.signal)
        if key in claimed:
            what = (f"mount=\"{d.mount}\", role=\"{d.role}\"" if d.mount is not None
                    else f"role=\"{d.role}\"")
            if d.signal is not None:
                what += f", signal=\"{d.signal}\""
            raise ModelicaError(f"{claimed[key]} and {name} both declare {what}: one class per "
                                "mount and role; change the mount name of one of them")
        claimed[key] = name
        decls[name] = d
    body = next((d for d in decls.values() if d.role == "body"), None)
    params = ("M",)
    if body is not None:
        params = _top_level_parameters(tree, body.cls) or params
    return Catalogue(package, decls, params)


def _top_level_parameters(tree, cls_name: str) -> tuple:
    """Parameter names declared in the class (flattened only when it extends another)."""
    cls = frontend.find_class(tree, cls_name)
    if getattr(cls, "extends", None):
        flat = frontend.flatten(tree, cls_name)
        return tuple(v.name for v in flat.of_kind("parameter") if "." not in v.name)
    return tuple(n for n, s in cls.symbols.items() if "parameter" in s.prefixes)


def check_interface(decl: Declaration, explicit, catalogue: Catalogue | None = None) -> None:
    """Raise ModelicaError when the built class does not have its role's interface, or
    (force element) one of its parameters is named like a parameter of the body."""
    itf = INTERFACES[decl.role]
    hidden = set(explicit.table["inputs"]) if getattr(explicit, "table", None) else set()
    inputs = [v.name for v in explicit.inputs if v.name not in hidden]   # FMU inputs
    outputs = {v.name for v, _ in explicit.outputs}
    params = [v.name for v in explicit.parameters]
    missing = ([f"input {n}" for n in itf.inputs if n not in inputs]
               + [f"output {n}" for n in itf.outputs if n not in outputs]
               + [f"parameter {n}" for n in itf.parameters if n not in params])
    where = f"{decl.cls} (__MountFMI(role=\"{decl.role}\"))"
    if missing:
        raise ModelicaError(f"{where} does not have {', '.join(missing)}: a {decl.role} has "
                            f"{itf.text()}")
    extra = [n for n in inputs if n not in itf.inputs]
    if extra:
        raise ModelicaError(f"{where} has the input{'s' if len(extra) > 1 else ''} "
                            f"{', '.join(extra)}, which a {decl.role} does not have: a "
                            f"{decl.role} has {itf.text()}")
    pairs = explicit.input_derivatives
    wrong = [(a, b) for a, b in itf.derivatives if pairs.get(a) != b]
    if wrong:
        want = ", ".join(f"{a} = {b}" for a, b in itf.derivatives)
        raise ModelicaError(f"{where} must declare its velocity inputs as derivatives: add "
                            f"inputDerivatives({want}) to its __MountFMI annotation")
    if decl.role == "forceElement":
        body = catalogue.body_parameters if catalogue is not None else ("M",)
        body_cls = next((d.identifier for d in (catalogue.declarations.values() if catalogue else ())
                         if d.role == "body"), "the body")
        clash = [n for n in params if n in body]
        if clash:
            raise ModelicaError(
                f"{where}: the parameter {clash[0]} clashes with parameter {clash[0]} of "
                f"{body_cls} (a stitched quarter car sets both from one name): rename it")


def from_model_description(xml_text) -> dict | None:
    """What a MountFMI modelDescription.xml (FMI 2 or 3) says about the catalogue:
    {"catalogue": {"mount", "role"}, "linear": bool | None, "transfer": dict | None},
    or None for an FMU outside the catalogue."""
    root = ET.fromstring(xml_text)
    for el in root.iter():
        if el.tag in ("Tool", "Annotation") and "MountFMI" in (el.get("name"), el.get("type")):
            cat = next(el.iter("Catalogue"), None)
            if cat is None:
                return None
            linear = cat.get("linear")
            entry = {"mount": cat.get("mount"), "role": cat.get("role")}
            if cat.get("signal") is not None:
                entry["signal"] = cat.get("signal")
            out = {"catalogue": entry,
                   "linear": None if linear is None else linear == "true", "transfer": None}
            tf = next(el.iter("TransferFunction"), None)
            if tf is not None:
                out["transfer"] = {
                    "of": tf.get("of"), "variable": tf.get("variable"),
                    "definition": tf.get("definition"),
                    "parameters": (tf.get("parameters") or "").split(),
                    "numerator": [c.get("value") for c in tf.find("Numerator")],
                    "denominator": [c.get("value") for c in tf.find("Denominator")]}
            return out
    return None
