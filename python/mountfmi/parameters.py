"""Mount parameters as data (defaults and limits) and the one check every entry runs.

Why one place: closedform, experiment, static, sweep, twomass, fit, rig and
cosim.quarter_car() used to check parameters each in its own way. Here the limits are a
table -- per model, parameter name -> Limit (default, unit, admissible range) -- and
`check` knows no mount, only tables. The table of a mount is filled from the catalogue
(mountfmi.mounts): the parameters its FMUs' model descriptions declare, with their start
values, units and min/max. Callers keep their own words where they have them
(`messages`), and their own exception class (`error`).

From a modelDescription's min/max to a Limit: the value must be <= max, and >= min --
except that a declared min of 0 (a spring, a damper, a mass: the FMUs say min=0) is
excluded, value > 0: an element of zero stiffness or damping is a different mount (zero
Cd of type I is the series mount) and is studied as that one. A parameter without a
declared min may take any finite value. Every value must be a normal float: a subnormal
one (|v| < 2.2e-308, e.g. K = 5e-324) underflows to zero in the products of the model
and gave an all-zero curve with a NaN error.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping, Optional, Sequence

import numpy as np

from . import mounts as _mounts

__all__ = ["Limit", "MESSAGES", "limit_of", "table_of", "any_mount", "defaults", "check"]


@dataclass(frozen=True)
class Limit:
    """Default and admissible range of one parameter: low < value <= high (low <= value
    when `closed`). default None: the caller must give the value."""

    default: Optional[float] = None
    unit: str = ""
    low: float = 0.0
    closed: bool = False
    high: float = math.inf
    description: str = ""

    @property
    def bound(self) -> str:
        """The range in words, e.g. "> 0" or ">= 0"."""
        if self.low == -math.inf:
            return "finite" if self.high == math.inf else f"<= {self.high:g}"
        text = f"{'>=' if self.closed else '>'} {self.low:g}"
        return text if self.high == math.inf else f"{text} and <= {self.high:g}"

    def admits(self, value) -> bool:
        """Inside the range (every element, for an array; NaN is not)."""
        v = np.asarray(value, dtype=float)
        above = v >= self.low if self.closed else v > self.low
        return bool(np.all(above) and np.all(v <= self.high))


def limit_of(p: "_mounts.Parameter") -> Limit:
    """The Limit of a catalogue parameter (see the module docstring)."""
    low = -math.inf if p.min is None else p.min
    return Limit(p.start, p.unit, low, not (p.min == 0), math.inf if p.max is None else p.max,
                 p.description)


_TABLES: dict = {}


def _table(mount: "_mounts.Mount") -> Mapping[str, Limit]:
    key = id(mount)
    hit = _TABLES.get(key)
    if hit is None or hit[0] is not mount:
        hit = (mount, MappingProxyType({p.name: limit_of(p) for p in mount.parameters}))
        _TABLES[key] = hit
    return hit[1]


def any_mount(fmu_dir=None) -> dict:
    """Every name some mount of the catalogue takes, with its limit (the first mount's,
    in catalogue order)."""
    return {name: limit_of(p) for name, p in _mounts.catalogue(fmu_dir).all_parameters().items()}


def defaults(fmu_dir=None) -> dict:
    """Default of every mount parameter by name (the modelDescriptions' start values)."""
    return {name: lim.default for name, lim in any_mount(fmu_dir).items()}


#: Default wording (closedform's); placeholders: model, choices, name, allowed, value,
#: bound.
MESSAGES: Mapping[str, str] = MappingProxyType({
    "model": "unknown mount {model!r}; expected one of {choices}",
    "name": "parameter {name!r} is not used by the {model} mount (it takes {allowed})",
    "number": "parameter {name!r} must be a real number, got {value!r}",
    "finite": "parameter {name!r} must be finite, got {value!r}",
    "range": "parameter {name!r} must be {bound}, got {value!r}",
    "subnormal": "parameter {name!r} must be 0 or of magnitude >= 2.2e-308 (a normal "
                 "float: smaller ones underflow in the model), got {value!r}",
    "missing": "the {model} mount needs {name}",
})


def table_of(model: str, models: Optional[Sequence[str]] = None, messages=None,
             error=ValueError, fmu_dir=None) -> Mapping[str, Limit]:
    """The parameter table of mount `model` from the catalogue of `fmu_dir` (default
    fmus/), the quarter car's: M and the mount's own; `models` restricts the names
    accepted (default: every mount of the catalogue)."""
    cat = _mounts.catalogue(fmu_dir)
    choices = cat.names if models is None else tuple(m for m in models if m in cat)
    if model not in choices:
        msg = {**MESSAGES, **(messages or {})}["model"]
        kind = _mounts.UnknownMount if error is ValueError else error   # still a ValueError
        raise kind(msg.format(model=model, choices=", ".join(choices)))
    return _table(cat[model])


def check(model: str, params: Optional[Mapping] = None, *,
          table: Optional[Mapping[str, Limit]] = None,
          models: Optional[Sequence[str]] = None, defaults: bool = True,
          arrays: bool = False, values: bool = True,
          messages: Optional[Mapping[str, str]] = None, error=ValueError,
          fmu_dir=None) -> dict:
    """`params` checked against the model's table; a new dict of floats in table order.

    table: the table to check against (default: table_of(model, models, fmu_dir=fmu_dir),
    the catalogue's); when given,
    `model` only names the model in messages. defaults: fill the names not given from the
    table (a name whose default is None is then required); False checks only what is
    given. arrays: values may be arrays (kept, for broadcasting); otherwise each must
    convert with float(). values=False checks the names only (for a caller that leaves
    the values to the FMU, which reports its own errors). The values returned are
    converted; a caller that must pass the given objects on uses the check only.
    Raises `error` with the first problem: unknown model, a name not in the table, a
    value that is not a number, not finite or outside its limit, a required name missing.
    """
    msg = {**MESSAGES, **(messages or {})}
    spec = table_of(model, models, msg, error, fmu_dir) if table is None else table
    params = dict(params or {})
    allowed = ", ".join(spec)
    for name in params:
        if name not in spec:
            raise error(msg["name"].format(model=model, name=name, allowed=allowed))
    out = {}
    for name, lim in spec.items():
        if name in params:
            value = params[name]
        elif not defaults:
            continue
        elif lim.default is None:
            raise error(msg["missing"].format(model=model, name=name))
        else:
            value = lim.default
        if not values:
            out[name] = value
            continue
        try:
            v = np.asarray(value, dtype=float) if arrays else float(value)
        except (TypeError, ValueError):
            raise error(msg["number"].format(name=name, value=value, bound=lim.bound)) from None
        if not np.all(np.isfinite(v)):
            raise error(msg["finite"].format(name=name, value=value, bound=lim.bound))
        if not lim.admits(v):
            raise error(msg["range"].format(name=name, value=value, bound=lim.bound))
        if np.any((v != 0) & (np.abs(v) < np.finfo(float).tiny)):
            raise error(msg["subnormal"].format(name=name, value=value, bound=lim.bound))
        out[name] = (float(v) if v.ndim == 0 else v) if arrays else v
    return out
