"""Static load: what each mount does under the body's weight (the article has no gravity).

A mount carries a constant force F = M g only through its static stiffness k(0), taken
from the exact k(s) the catalogue holds for the mount (mountfmi.mounts):

    parallel   k(0) = K                 sag  M g / K
    type II    k(0) = K Kd / (K + Kd)    sag  M g (1/K + 1/Kd)
    type III   k(0) = K Kd / (K + Kd)    sag  M g (1/K + 1/Kd)   (Cd carries nothing at rest)
    series     k(0) = 0                 no equilibrium: creeps at M g / C
    type I     k(0) = 0                 no equilibrium: creeps at M g / C

Creep: a spring in series with a damper (a Maxwell element) holds a constant force only
while the damper moves. Near s = 0 such a mount's k(s) = k'(0) s: it acts as the damping
k'(0) in the load path, and sinks at the velocity F / k'(0) -- C for the series mount and
for type I (in steady creep body and node move together, Cd beside the spring carries no
force and the main damper C carries all of M g).

tests/vehicle/test_static.py checks both numbers against time simulations of the two-mass
FMUs with g = 9.81 (the travel settles at -sag, or falls at -M g / C).
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, replace
from typing import Optional

from .. import mounts, parameters

__all__ = ["StaticResponse", "static_response"]

_LOAD = {"g": parameters.Limit(9.81, "m/s^2", closed=True)}


@dataclass(frozen=True)
class StaticResponse:
    """The mount under the constant load M g.

    static_stiffness k(0) [N/m] (0 for series and type I); sag [m], the static
    compression of the mount (None when there is no equilibrium); creep_velocity [m/s],
    the steady sinking speed M g / C (None when the mount stands); message: one plain
    sentence or two for a report.
    """
    mount: str
    load: float
    static_stiffness: float
    sag: Optional[float]
    creep_velocity: Optional[float]
    message: str

    @property
    def stands(self) -> bool:
        return self.sag is not None

    def as_dict(self) -> dict:
        return asdict(self)


def static_response(mount: str, g: float = 9.81, **params) -> StaticResponse:
    """Static equilibrium (sag) or creep of `mount` (a linear mount of the catalogue)
    under the weight M g.

    params: the quarter car's parameters (defaults: the FMUs' start values). At rest a
    mount element may be zero (Kd = 0 turns type II into the series mount, which is
    reported as creeping), so every mount parameter may be >= its declared minimum here;
    the body mass must be > 0. A name None, or one that only other mounts of the
    catalogue take, is ignored (one call fits every mount). Values in SI units.
    """
    m = mounts.get(mount)
    body = {p.name for p in m.body_parameters}
    spec = {n: (lim if n in body else replace(lim, closed=True))
            for n, lim in parameters.table_of(mount).items()}
    known = parameters.any_mount()
    given = {}
    for n, v in params.items():
        if v is None or (n not in spec and n in known):
            continue
        given[n] = v
    p = parameters.check(mount, given, table=spec)
    g = parameters.check("load", {"g": g}, table=_LOAD)["g"]
    M = p[m.body_parameters[0].name]
    F = M * g
    k0 = m.static_stiffness(**p)   # NoClosedForm (a ValueError) for a mount not linear
    if k0 > 0:
        sag = F / k0
        msg = (f"The {mount} mount carries the body's weight M g = {F:.1f} N on its static "
               f"stiffness k(0) = {k0:.0f} N/m: it settles with the static sag "
               f"M g / k(0) = {sag * 1000:.1f} mm.")
        return StaticResponse(mount, F, k0, sag, None, msg)
    c0 = m.creep_damping(**p)
    if F == 0:
        msg = f"The {mount} mount has no static stiffness; with no load (g = 0) it does not creep."
        return StaticResponse(mount, F, 0.0, None, 0.0, msg)
    creep = F / c0
    msg = (f"The {mount} mount has no static stiffness (k(0) = 0): its load path holds a "
           f"constant load only while a damper in it moves. Under the body's weight "
           f"M g = {F:.1f} N there is no static equilibrium and no sag to quote; the body "
           f"sinks without end at the creep velocity M g / k'(0) = {creep:.3g} m/s "
           f"(k'(0) = {c0:.4g} N s/m, the damping in the load path). A parallel load path "
           f"(type II's Kd, or a coil spring beside the mount) is needed to carry it.")
    return StaticResponse(mount, F, 0.0, None, creep, msg)
