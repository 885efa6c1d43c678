"""Closed forms of the two-mass quarter car (body on the mount, wheel on the tyre).

Model (Modelica: ``Vehicles.TwoMassQuarterCar``; its FMUs are the catalogue's
"twoMassQuarterCar" role, ``FMUs.TwoMassQuarterCar<Mount>``, `fmu_name`):
road r -> tyre (kt, ct) -> wheel w (mass m_u) -> mount k(s) -> body x (mass M). Every
mount is a massless two-port whose force depends only on x - w through its dynamic
stiffness k(s) -- the exact k(s) the exporter derived from the mount's equations
(`mountfmi.mounts`), so every linear mount of the catalogue has these closed forms,
whether or not the library has a two-mass FMU of it. With kT(s) = kt + ct s,
in the Laplace domain, displacements from the static equilibrium (no gravity):

    body:   M s^2 X   = -k(s) (X - W)
    wheel:  m_u s^2 W =  k(s) (X - W) - kT(s) (W - R)

Solving (X = k W / (M s^2 + k) from the first line, into the second):

    D(s)   = M s^2 k(s) + (M s^2 + k(s)) (m_u s^2 + kT(s))
    X / R  = k(s) kT(s) / D(s)                              road -> body transmissibility
    W / R  = (M s^2 + k(s)) kT(s) / D(s)                    road -> wheel
    (X - W) / R = -M s^2 kT(s) / D(s)                       suspension travel
    F_tyre / R  = kT(s) (1 - W/R)                           dynamic tyre load on the wheel
                = kT(s) (M s^2 k + m_u s^2 (M s^2 + k)) / D(s)
    A_body / R  = s^2 X / R

Checks: F_tyre = M s^2 X + m_u s^2 W (the tyre carries the inertia of both masses);
m_u -> 0 and kt -> infinity give back the article's T(s) = k / (M s^2 + k).
The series mount and type I have k(0) = 0: D(0) = 0 and X/R is 0/0 at s = 0
(the body and the separator node drift together relative to the wheel); every
function here is meant for s != 0 (frequencies > 0).

The checked counterpart is the linearised FMU: tests/vehicle/test_twomass.py compares every
output of the two-mass FMUs with these forms to 1e-8 relative from 0.1 to 100 Hz.
"""
from __future__ import annotations

from types import MappingProxyType
from typing import Mapping

import numpy as np

from .. import closedform as cf
from .. import mounts
from .. import parameters

__all__ = ["two_mass_mounts", "fmu_name", "OUTPUTS", "WHEEL_DEFAULTS", "DEFAULTS", "split_parameters",
           "responses_s", "frequency_response", "transmissibility", "mode_frequencies_hz",
           "modes",
           "static_wheel_load"]



def two_mass_mounts(fmu_dir=None) -> tuple:
    """The catalogue's mounts with a two-mass quarter-car FMU."""
    return mounts.catalogue(fmu_dir).with_role("twoMassQuarterCar")


def fmu_name(mount: str, fmu_dir=None) -> str:
    """The two-mass quarter-car FMU of a mount (Modelica class MountFMI.FMUs.<name>)."""
    return mounts.get(mount, fmu_dir).fmu("twoMassQuarterCar")

#: Outputs of the FMUs, per unit road displacement in `responses_s`.
OUTPUTS = ("s_body", "a_body", "s_wheel", "travel", "f_tyre")

#: Wheel and tyre defaults (the FMUs' defaults): typical passenger-car corner values of
#: quarter-car ride studies (Gillespie, Fundamentals of Vehicle Dynamics, SAE 1992, ch. 5;
#: Wong, Theory of Ground Vehicles, ch. 7): body/wheel mass ratio 250/40 = 6.25, tyre
#: 12.5 times stiffer than the article's main spring, wheel hop near 11.7 Hz.
WHEEL_DEFAULTS: Mapping[str, float] = MappingProxyType({"m_u": 40.0, "kt": 200000.0, "ct": 50.0})

#: Their limits: m_u and kt > 0, ct >= 0 (0: an undamped tyre).
_WHEEL = MappingProxyType({
    "m_u": parameters.Limit(WHEEL_DEFAULTS["m_u"], "kg"),
    "kt": parameters.Limit(WHEEL_DEFAULTS["kt"], "N/m"),
    "ct": parameters.Limit(WHEEL_DEFAULTS["ct"], "N s/m", closed=True)})

#: The body mass of the article and the wheel defaults (the mount's defaults are its
#: FMUs', mountfmi.mounts).
DEFAULTS: Mapping[str, float] = MappingProxyType({"M": cf.ARTICLE_VALUES["M"],
                                                  **WHEEL_DEFAULTS})


def split_parameters(mount: str, **params) -> tuple[dict, dict]:
    """(mount parameters with M, wheel parameters m_u/kt/ct), defaults filled, checked.

    The mount's names and limits are the catalogue's (M, K, C and Cd or Kd, all > 0 for
    the shipped ones); m_u and kt must be > 0, ct >= 0 (0: an undamped tyre).
    """
    spec = {**parameters.table_of(mount), **_WHEEL}
    p = parameters.check(mount, params, table=spec, arrays=True)
    wheel = {name: p.pop(name) for name in _WHEEL}
    return p, wheel


def responses_s(mount: str, s, **params) -> dict:
    """Complex transfer functions per unit road displacement at complex s.

    Keys: OUTPUTS (s_body, a_body, s_wheel, travel, f_tyre) plus "k" (the mount's
    dynamic stiffness) and "D" (the characteristic polynomial D(s)). Broadcasts s
    against array-valued parameters like closedform does.
    """
    mp, wp = split_parameters(mount, **params)
    s = np.asarray(s, dtype=complex)
    M, mu = mp["M"], wp["m_u"]
    mount_params = {k: v for k, v in mp.items()}
    k = mounts.get(mount).dynamic_stiffness(s, **mount_params)
    kT = wp["kt"] + wp["ct"] * s
    Ms2 = M * s**2
    D = Ms2 * k + (Ms2 + k) * (mu * s**2 + kT)
    X = k * kT / D
    W = (Ms2 + k) * kT / D
    travel = -Ms2 * kT / D
    f_tyre = kT * (Ms2 * k + mu * s**2 * (Ms2 + k)) / D
    return {"s_body": X, "a_body": s**2 * X, "s_wheel": W, "travel": travel,
            "f_tyre": f_tyre, "k": k, "D": D}


def frequency_response(mount: str, freq_hz, output: str = "s_body", **params):
    """One output of `responses_s` at s = j 2 pi f (f in Hz, > 0)."""
    if output not in OUTPUTS:
        raise ValueError(f"unknown output {output!r}; expected one of {OUTPUTS}")
    f = np.asarray(freq_hz, dtype=float)
    if not np.all(np.isfinite(f) & (f > 0)):
        raise ValueError("freq_hz must be finite and > 0")
    return responses_s(mount, 2j * np.pi * f, **params)[output]


def transmissibility(mount: str, freq_hz, **params):
    """Road -> body displacement (= acceleration) transmissibility X/R."""
    return frequency_response(mount, freq_hz, "s_body", **params)


def mode_frequencies_hz(mount: str, **params) -> np.ndarray:
    """Damped natural frequencies |Im p| / (2 pi) of the oscillatory poles (roots of the
    numerator polynomial of D(s) after clearing the mount's denominator), ascending.
    Scalar parameters only. Parallel, article values: about 1.2 Hz (body) and 11.4 Hz
    (wheel hop)."""
    return np.sort(np.abs(_oscillatory_poles(mount, **params).imag) / (2 * np.pi))


def modes(mount: str, **params) -> list:
    """[(undamped frequency |p|/(2 pi) [Hz], damping ratio -Re p/|p|)] of the oscillatory
    poles, ascending in frequency: the body mode and the wheel-hop mode."""
    p = _oscillatory_poles(mount, **params)
    out = [(float(abs(z) / (2 * np.pi)), float(-z.real / abs(z))) for z in p]
    return sorted(out)


def _oscillatory_poles(mount: str, **params) -> np.ndarray:
    mp, wp = split_parameters(mount, **params)
    M, mu, kt, ct = mp["M"], wp["m_u"], wp["kt"], wp["ct"]
    # k = n/d as polynomials in s (highest power first): the catalogue's derived k(s)
    n, d = mounts.get(mount).polynomials("stiffness", **mp)
    Ms2 = [M, 0.0, 0.0]
    wheel = [mu, ct, kt]
    # D * d = Ms2 n + (Ms2 d + n) wheel
    poly = np.polyadd(np.polymul(Ms2, n), np.polymul(np.polyadd(np.polymul(Ms2, d), n), wheel))
    roots = np.roots(np.trim_zeros(np.asarray(poly, float), "f"))
    return roots[roots.imag > 1e-9]


def static_wheel_load(M: float = DEFAULTS["M"], m_u: float = DEFAULTS["m_u"],
                      g: float = 9.81) -> float:
    """(M + m_u) g [N]: the static tyre load the dynamic tyre load is compared with."""
    return float((M + m_u) * g)
