"""Mount parameters as data (defaults and limits) and the one check every entry runs.

Why one place: closedform, experiment, static, sweep, twomass, fit, rig and
cosim.quarter_car() used to check parameters each in its own way. Here the limits are a
table -- per model, parameter name -> Limit (default, unit, admissible range) -- so a
catalogue read from the FMUs' model descriptions (start, unit, min, max) can fill it
later without new code: `check` knows no mount, only tables. Callers keep their own
words where they have them (`messages`), and their own exception class (`error`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping, Optional, Sequence

import numpy as np

__all__ = ["Limit", "MOUNTS", "DEFAULTS", "MESSAGES", "table_of", "any_mount", "check"]


@dataclass(frozen=True)
class Limit:
    """Default and admissible range of one parameter: low < value <= high (low <= value
    when `closed`). default None: the caller must give the value."""

    default: Optional[float] = None
    unit: str = ""
    low: float = 0.0
    closed: bool = False
    high: float = math.inf

    @property
    def bound(self) -> str:
        """The range in words, e.g. "> 0" or ">= 0"."""
        text = f"{'>=' if self.closed else '>'} {self.low:g}"
        return text if self.high == math.inf else f"{text} and <= {self.high:g}"

    def admits(self, value) -> bool:
        """Inside the range (every element, for an array; NaN is not)."""
        v = np.asarray(value, dtype=float)
        above = v >= self.low if self.closed else v > self.low
        return bool(np.all(above) and np.all(v <= self.high))


# The article's Tables 1 and 2 (SI units). Zero Cd or Kd is outside the range: those
# limits are the series mount, to be studied as that mount.
_M = Limit(250.0, "kg")
_K = Limit(16000.0, "N/m")
_C = Limit(1000.0, "N s/m")
_CD = Limit(1000.0, "N s/m")
_KD = Limit(8000.0, "N/m")

#: Each mount's parameters (with the body mass M of its quarter car), in their order.
MOUNTS: Mapping[str, Mapping[str, Limit]] = MappingProxyType({
    "parallel": MappingProxyType({"M": _M, "K": _K, "C": _C}),
    "series": MappingProxyType({"M": _M, "K": _K, "C": _C}),
    "typeI": MappingProxyType({"M": _M, "K": _K, "C": _C, "Cd": _CD}),
    "typeII": MappingProxyType({"M": _M, "K": _K, "C": _C, "Kd": _KD}),
    "typeIII": MappingProxyType({"M": _M, "K": _K, "C": _C, "Cd": _CD, "Kd": _KD}),
})


def any_mount() -> dict:
    """Every name some mount takes, with its limit (first mount's, in table order)."""
    out: dict = {}
    for spec in MOUNTS.values():
        for name, lim in spec.items():
            out.setdefault(name, lim)
    return out


#: Default of every mount parameter by name (M, K, C, Cd, Kd).
DEFAULTS: Mapping[str, float] = MappingProxyType(
    {name: lim.default for name, lim in any_mount().items()})

#: Default wording (closedform's); placeholders: model, choices, name, allowed, value,
#: bound.
MESSAGES: Mapping[str, str] = MappingProxyType({
    "model": "unknown mount {model!r}; expected one of {choices}",
    "name": "parameter {name!r} is not used by the {model} mount (it takes {allowed})",
    "number": "parameter {name!r} must be a real number, got {value!r}",
    "finite": "parameter {name!r} must be finite, got {value!r}",
    "range": "parameter {name!r} must be {bound}, got {value!r}",
    "missing": "the {model} mount needs {name}",
})


def table_of(model: str, models: Optional[Sequence[str]] = None, messages=None,
             error=ValueError) -> Mapping[str, Limit]:
    """The parameter table of `model`, one of `models` (default: every key of MOUNTS)."""
    choices = tuple(MOUNTS) if models is None else tuple(models)
    if model not in choices or model not in MOUNTS:
        msg = {**MESSAGES, **(messages or {})}["model"]
        raise error(msg.format(model=model, choices=", ".join(choices)))
    return MOUNTS[model]


def check(model: str, params: Optional[Mapping] = None, *,
          table: Optional[Mapping[str, Limit]] = None,
          models: Optional[Sequence[str]] = None, defaults: bool = True,
          arrays: bool = False, values: bool = True,
          messages: Optional[Mapping[str, str]] = None, error=ValueError) -> dict:
    """`params` checked against the model's table; a new dict of floats in table order.

    table: the table to check against (default: table_of(model, models)); when given,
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
    spec = table_of(model, models, msg, error) if table is None else table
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
        out[name] = (float(v) if v.ndim == 0 else v) if arrays else v
    return out
