"""Static load: what each mount does under the body's weight (the article has no gravity).

A mount carries a constant force F = M g only through its static stiffness k(0):

    parallel   k(0) = K                 sag  M g / K
    type II    k(0) = K Kd / (K + Kd)    sag  M g (1/K + 1/Kd)
    type III   k(0) = K Kd / (K + Kd)    sag  M g (1/K + 1/Kd)   (Cd carries nothing at rest)
    series     k(0) = 0                 no equilibrium: creeps at M g / C
    type I     k(0) = 0                 no equilibrium: creeps at M g / C

Creep: a spring in series with a damper (a Maxwell element) holds a constant force only
while the damper moves, at the velocity F / C. In type I the sub-mount damper Cd sits
beside the spring: in steady creep body and node move together, Cd carries no force and
the main damper C carries all of M g, so the creep velocity is M g / C as well.

tests/test_static.py checks both numbers against time simulations of the two-mass
FMUs with g = 9.81 (the travel settles at -sag, or falls at -M g / C).
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, replace
from typing import Optional

from . import parameters

__all__ = ["StaticResponse", "static_response", "MOUNTS"]

MOUNTS = ("parallel", "series", "typeI", "typeII", "typeIII")
_NAMES = {"parallel": "parallel mount", "series": "series mount",
          "typeI": "extended series mount type I", "typeII": "extended series mount type II",
          "typeIII": "extended series mount type III"}
#: Under a constant load a zero sub-mount element is meaningful (Kd = 0: type II is the
#: series mount, and creeps), so Cd and Kd may be 0 here; they have no default.
_AT_REST = {"Cd": replace(parameters.MOUNTS["typeIII"]["Cd"], default=None, closed=True),
            "Kd": replace(parameters.MOUNTS["typeIII"]["Kd"], default=None, closed=True)}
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


def static_response(mount: str, M: float = 250.0, K: float = 16000.0, C: float = 1000.0,
                    Cd: Optional[float] = None, Kd: Optional[float] = None,
                    g: float = 9.81) -> StaticResponse:
    """Static equilibrium (sag) or creep of `mount` under the weight M g.

    Cd is needed for type I/III and Kd for type II/III (Kd = 0 turns type II into the
    series mount, which is reported as creeping). Values in SI units.
    """
    spec = parameters.table_of(mount, MOUNTS)
    spec = {n: _AT_REST.get(n, lim) for n, lim in spec.items()}
    given = {n: v for n, v in dict(M=M, K=K, C=C, Cd=Cd, Kd=Kd).items()
             if n in spec and not (v is None and n in _AT_REST)}
    p = parameters.check(mount, given, table=spec)
    M, K, C, Cd, Kd = p["M"], p["K"], p["C"], p.get("Cd"), p.get("Kd")
    g = parameters.check("load", {"g": g}, table=_LOAD)["g"]
    F = M * g
    name = _NAMES[mount]
    if mount == "parallel":
        k0 = K
    elif mount in ("typeII", "typeIII") and Kd > 0:
        k0 = K * Kd / (K + Kd)
    else:
        k0 = 0.0
    if k0 > 0:
        sag = F / k0
        formula = "M g / K" if mount == "parallel" else "M g (1/K + 1/Kd)"
        msg = (f"The {name} carries the body's weight M g = {F:.1f} N on its static "
               f"stiffness k(0) = {k0:.0f} N/m: it settles with the static sag "
               f"{formula} = {sag * 1000:.1f} mm.")
        return StaticResponse(mount, F, k0, sag, None, msg)
    creep = F / C
    why = ("a spring in series with a damper" if mount in ("series", "typeII", "typeIII")
           else "a spring (with the damper Cd beside it) in series with the damper C")
    msg = (f"The {name} has no static stiffness: it is {why}, which carries a constant "
           f"load only while the damper moves. Under the body's weight M g = {F:.1f} N "
           f"there is no static equilibrium and no sag to quote; the body sinks without "
           f"end at the creep velocity M g / C = {creep:.3g} m/s. A parallel load path "
           f"(type II's Kd, or a coil spring beside the mount) is needed to carry it.")
    if F == 0:
        msg = f"The {name} has no static stiffness; with no load (g = 0) it does not creep."
        creep = 0.0
    return StaticResponse(mount, F, 0.0, None, creep, msg)
