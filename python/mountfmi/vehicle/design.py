"""Design study: type II against the parallel mount on the two-mass quarter car.

    python -m mountfmi design [--road-class C] [--speed 20] [--C VALUES] [--Kd VALUES]
                              [--source closed-form|fmu] [--out DIR]

Grid: the parallel mount over C, type II over C x Kd, and the pure series mount over C
(type II's Kd -> 0 limit) for reference, all on the two-mass quarter car (body M on the
mount, wheel m_u on the tyre kt, ct) driven by an ISO 8608 road of the given class at
the given speed. Per design point (exact, frequency-domain: sigma^2 = integral
|H(f)|^2 G_r(f) df over the road band, `mountfmi.vehicle.comfort.ride_metrics`):

    weighted_rms_acc   ISO 2631-1 Wk-weighted RMS body acceleration a_w [m/s^2]
    static_sag         M g / k(0) [m]; empty for the series mount (no static stiffness,
                       it creeps at creep_velocity = M g / C, `mountfmi.vehicle.static`)
    rms_travel         RMS suspension travel (body - wheel) [m]
    rms_tyre_load      RMS dynamic tyre load [N] and its ratio to (M + m_u) g

H(f) comes from the closed forms of `mountfmi.vehicle.twomass` (default) or from the linearised
two-mass FMUs (--source fmu); the summary records which, and cross-checks the other one
at the article's parameter points when the FMUs are there.

Output (a new folder results/design-YYYYmmdd-HHMMSS, or --out): design.csv (one row
per design point, with Pareto flags), design.png (a_w against static sag, against RMS
travel, and tyre-load ratio; Pareto fronts drawn, the article's parameter points
marked), summary.md (settings, article points, Pareto fronts and one paragraph on the
series concept, every number computed) and design.json (the same, machine-readable).
"""
from __future__ import annotations

import argparse
import csv
import io
import json
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping, Optional, Sequence

import numpy as np

from . import comfort, static, twomass
from .. import mounts
from ..excitation import ISO8608_GD0, ISO8608Road

__all__ = ["DEFAULT_C", "DEFAULT_KD", "ARTICLE_POINTS", "DesignPoint", "DesignStudy",
           "run_study", "pareto_front", "write_outputs", "register_cli", "COLUMNS"]

ARTICLE_C = (400.0, 1000.0, 2000.0)
ARTICLE_KD = (1600.0, 8000.0, 16000.0)
#: Renard R10 preferred numbers (ISO 3), which contain the article's values.
_R10 = (1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0)
DEFAULT_C = tuple(m * d for d in (100.0, 1000.0) for m in _R10 if 250.0 <= m * d <= 4000.0)
DEFAULT_KD = tuple(m * d for d in (1000.0, 10000.0) for m in _R10 if 1000.0 <= m * d <= 63000.0)
#: (mount, C, Kd) of the article's parameter points (Tables 1 and 2).
ARTICLE_POINTS = tuple([("parallel", c, None) for c in ARTICLE_C]
                       + [("series", c, None) for c in ARTICLE_C]
                       + [("typeII", 1000.0, kd) for kd in ARTICLE_KD])

#: C range [N s/m] searched for the equal-static-stiffness parallel mount of the summary.
EQUAL_STIFFNESS_C_RANGE = (10.0, 20000.0)

COLUMNS = ("mount", "C", "Kd", "M", "K", "m_u", "kt", "ct", "static_stiffness",
           "static_sag", "creep_velocity", "weighted_rms_acc", "rms_acc", "rms_travel",
           "rms_tyre_load", "tyre_load_ratio", "comfort", "article_point",
           "pareto_sag", "pareto_travel")
UNITS = {"C": "N s/m", "Kd": "N/m", "M": "kg", "K": "N/m", "m_u": "kg", "kt": "N/m",
         "ct": "N s/m", "static_stiffness": "N/m", "static_sag": "m", "creep_velocity": "m/s",
         "weighted_rms_acc": "m/s^2", "rms_acc": "m/s^2", "rms_travel": "m",
         "rms_tyre_load": "N", "tyre_load_ratio": "1"}


@dataclass
class DesignPoint:
    mount: str
    C: float
    Kd: Optional[float]
    static: static.StaticResponse
    metrics: comfort.RideMetrics
    article_point: bool = False
    pareto_sag: bool = False
    pareto_travel: bool = False

    @property
    def a_w(self) -> float:
        return self.metrics.weighted_rms_acceleration

    @property
    def sag(self) -> Optional[float]:
        return self.static.sag

    @property
    def travel(self) -> float:
        return self.metrics.rms_travel

    def label(self) -> str:
        kd = f", Kd = {self.Kd:g}" if self.Kd is not None else ""
        return f"{self.mount} (C = {self.C:g}{kd})"


@dataclass
class DesignStudy:
    road_class: str
    speed: float
    base: dict  # M, K, m_u, kt, ct, g
    source: str
    points: list
    band_hz: tuple
    cross_check: dict = field(default_factory=dict)
    seconds: float = 0.0

    def select(self, mount: str) -> list:
        return [p for p in self.points if p.mount == mount]

    def find(self, mount: str, C: float, Kd: Optional[float] = None) -> Optional[DesignPoint]:
        for p in self.points:
            if p.mount == mount and math.isclose(p.C, C, rel_tol=1e-9) and (
                    (Kd is None and p.Kd is None)
                    or (Kd is not None and p.Kd is not None and math.isclose(p.Kd, Kd, rel_tol=1e-9))):
                return p
        return None


# --------------------------------------------------------------------------- computing

def pareto_front(x: Sequence[float], y: Sequence[float]) -> np.ndarray:
    """Boolean mask of the points not dominated when minimising both x and y (points
    with a non-finite coordinate are never on the front)."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    mask = np.zeros(x.shape, bool)
    idx = np.where(ok)[0]
    order = idx[np.lexsort((y[idx], x[idx]))]
    best = math.inf
    for i in order:
        if y[i] < best:
            mask[i] = True
            best = y[i]
    return mask


def _fmu_frf(mount: str, fmu_dir: Path, params: Mapping[str, float]):
    from .. import fmu
    path = fmu_dir / f"{twomass.fmu_name(mount)}.fmu"
    return comfort.frf_from_linearization(fmu.linearize(path, dict(params)))


def _params(mount, C, Kd, base):
    p = {"M": base["M"], "K": base["K"], "C": C, "m_u": base["m_u"], "kt": base["kt"],
         "ct": base["ct"]}
    if mount == "typeII":
        p["Kd"] = Kd
    return p


def run_study(road_class: str = "C", speed: float = 20.0, C_values: Sequence[float] = DEFAULT_C,
              Kd_values: Sequence[float] = DEFAULT_KD, M: float = 250.0, K: float = 16000.0,
              m_u: float = twomass.WHEEL_DEFAULTS["m_u"], kt: float = twomass.WHEEL_DEFAULTS["kt"],
              ct: float = twomass.WHEEL_DEFAULTS["ct"], g: float = 9.81,
              source: str = "closed-form", fmu_dir=None, points: int = 8001,
              include_series: bool = True) -> DesignStudy:
    """Compute every design point (see the module docstring)."""
    t0 = time.perf_counter()
    if source not in ("closed-form", "fmu"):
        raise ValueError(f"source must be 'closed-form' or 'fmu', got {source!r}")
    road = ISO8608Road(road_class, float(speed))
    base = {"M": float(M), "K": float(K), "m_u": float(m_u), "kt": float(kt),
            "ct": float(ct), "g": float(g)}
    if fmu_dir is None:
        from ..experiment import default_fmu_dir
        fmu_dir = default_fmu_dir()
    fmu_dir = Path(fmu_dir)
    grid = [("parallel", c, None) for c in C_values]
    if include_series:
        grid += [("series", c, None) for c in C_values]
    grid += [("typeII", c, kd) for c in C_values for kd in Kd_values]
    article = {(m, c, kd) for m, c, kd in ARTICLE_POINTS}
    out = []
    for mount, C, Kd in grid:
        p = _params(mount, C, Kd, base)
        frf = (_fmu_frf(mount, fmu_dir, p) if source == "fmu"
               else comfort.closed_form_frf(mount, **p))
        met = comfort.ride_metrics(road, frf, points=points, g=g, M=M, m_u=m_u)
        st = static.static_response(mount, M=M, K=K, C=C, Kd=Kd, g=g)
        out.append(DesignPoint(mount, float(C), None if Kd is None else float(Kd), st, met,
                               article_point=(mount, C, Kd) in article))
    aw = [p.a_w for p in out]
    sag = [p.sag if p.sag is not None else math.inf for p in out]
    for p, on in zip(out, pareto_front(sag, aw)):
        p.pareto_sag = bool(on)
    for p, on in zip(out, pareto_front([p.travel for p in out], aw)):
        p.pareto_travel = bool(on)
    study = DesignStudy(road_class, float(speed), base, source, out, comfort.road_band_hz(road))
    study.cross_check = _cross_check(study, road, fmu_dir, points)
    study.seconds = time.perf_counter() - t0
    return study


#: Largest relative difference of the ride metrics between the two FRF sources (closed
#: form, linearised FMU) at the article's points before the study warns: both are exact
#: (measured 1e-12 or below), so more means one of them is wrong for these parameters.
CROSS_CHECK_TOL = 1e-6


def _cross_check(study: DesignStudy, road, fmu_dir: Path, points: int) -> dict:
    """The other FRF source at the article's points: max relative difference, and a
    "warning" sentence above CROSS_CHECK_TOL (the study's judgement of itself)."""
    other = "fmu" if study.source == "closed-form" else "closed-form"
    missing = [n for n in sorted(set(twomass.fmu_name(m) for m, _, _ in ARTICLE_POINTS))
               if not (fmu_dir / f"{n}.fmu").is_file()]
    if other == "fmu" and missing:
        return {"against": "linearised FMUs", "done": False,
                "reason": f"FMUs not found in {fmu_dir}: {', '.join(missing)}"}
    worst = 0.0
    for mount, C, Kd in ARTICLE_POINTS:
        pt = study.find(mount, C, Kd)
        if pt is None:
            continue
        p = _params(mount, C, Kd, study.base)
        frf = (_fmu_frf(mount, fmu_dir, p) if other == "fmu"
               else comfort.closed_form_frf(mount, **p))
        m = comfort.ride_metrics(road, frf, points=points, g=study.base["g"],
                                 M=study.base["M"], m_u=study.base["m_u"])
        for name in ("weighted_rms_acceleration", "rms_travel", "rms_tyre_load"):
            a, b = getattr(m, name), getattr(pt.metrics, name)
            worst = max(worst, abs(a - b) / abs(b))
    out = {"against": "linearised FMUs" if other == "fmu" else "closed form",
           "done": True, "max_relative_difference": worst}
    if not worst <= CROSS_CHECK_TOL:
        out["warning"] = (f"the ride metrics of the {study.source} and the {out['against']} "
                          f"differ by {worst:.2g} (relative) at the article's points, above "
                          f"{CROSS_CHECK_TOL:g}: one source is wrong for these parameters")
    return out


# --------------------------------------------------------------------------- outputs

def _fmt(v) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, float):
        return "" if math.isnan(v) else repr(v)
    return str(v)


def rows(study: DesignStudy) -> list:
    out = []
    for p in study.points:
        b = study.base
        out.append({"mount": p.mount, "C": p.C, "Kd": p.Kd, "M": b["M"], "K": b["K"],
                    "m_u": b["m_u"], "kt": b["kt"], "ct": b["ct"],
                    "static_stiffness": p.static.static_stiffness, "static_sag": p.sag,
                    "creep_velocity": p.static.creep_velocity,
                    "weighted_rms_acc": p.a_w, "rms_acc": p.metrics.rms_acceleration,
                    "rms_travel": p.travel, "rms_tyre_load": p.metrics.rms_tyre_load,
                    "tyre_load_ratio": p.metrics.tyre_load_ratio,
                    "comfort": comfort.comfort_reaction(p.a_w),
                    "article_point": p.article_point, "pareto_sag": p.pareto_sag,
                    "pareto_travel": p.pareto_travel})
    return out


def csv_bytes(study: DesignStudy) -> bytes:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(COLUMNS)
    for r in rows(study):
        w.writerow([_fmt(r[c]) for c in COLUMNS])
    return buf.getvalue().encode()


def _best(points, key=lambda p: p.a_w):
    return min(points, key=key) if points else None


def findings(study: DesignStudy) -> dict:
    """The numbers the summary paragraph quotes (all computed from the study)."""
    par, ser, t2 = study.select("parallel"), study.select("series"), study.select("typeII")
    f = {}
    best_par = _best(par)
    f["best_parallel"] = best_par
    ref_par = study.find("parallel", 1000.0) or best_par
    ref_ser = study.find("series", 1000.0) or _best(ser)
    ref_t2 = study.find("typeII", 1000.0, 8000.0)
    f["ref_parallel"], f["ref_series"], f["ref_typeII"] = ref_par, ref_ser, ref_t2
    f["best_series"] = _best(ser)
    f["best_typeII"] = _best(t2)
    better = [p for p in t2 if best_par is not None and p.a_w < best_par.a_w]
    f["typeII_better_than_best_parallel"] = len(better)
    f["typeII_count"] = len(t2)
    f["typeII_better_min_sag"] = (_best(better, key=lambda p: (p.sag, p.a_w))
                                  if better else None)
    f["pareto_sag"] = [p for p in study.points if p.pareto_sag]
    f["pareto_travel"] = [p for p in study.points if p.pareto_travel]
    # does softness alone explain type II's comfort? For every type II design on the
    # sag front: the parallel mount with the same static stiffness (the same sag) and
    # the C that minimises its a_w (bounded search over EQUAL_STIFFNESS_C_RANGE, not
    # limited to the grid), closed form.
    from scipy.optimize import minimize_scalar
    road = ISO8608Road(study.road_class, study.speed)
    b = study.base
    pairs = []
    lo, hi = (math.log(c) for c in EQUAL_STIFFNESS_C_RANGE)
    for v in (p for p in f["pareto_sag"] if p.mount == "typeII"):
        k_eq = v.static.static_stiffness

        def metrics(logC):
            return comfort.ride_metrics(road, comfort.closed_form_frf(
                "parallel", M=b["M"], K=k_eq, C=math.exp(logC), m_u=b["m_u"], kt=b["kt"],
                ct=b["ct"]), g=b["g"], M=b["M"], m_u=b["m_u"], points=2001)
        r = minimize_scalar(lambda x: metrics(x).weighted_rms_acceleration, bounds=(lo, hi),
                            method="bounded", options={"xatol": 1e-3})
        C_opt = math.exp(r.x)
        m = comfort.ride_metrics(road, comfort.closed_form_frf(
            "parallel", M=b["M"], K=k_eq, C=C_opt, m_u=b["m_u"], kt=b["kt"], ct=b["ct"]),
            g=b["g"], M=b["M"], m_u=b["m_u"])
        pairs.append({"typeII": v, "K": k_eq, "C": C_opt, "metrics": m,
                      "sag": b["M"] * b["g"] / k_eq})
    f["equal_stiffness"] = pairs
    return f


def _pct(a, b):
    return 100.0 * (a / b - 1.0)


def series_paragraph(study: DesignStudy, f: Mapping) -> str:
    """One paragraph on the series concept, every number from the study."""
    rp, rs, rt = f["ref_parallel"], f["ref_series"], f["ref_typeII"]
    bp, bs = f["best_parallel"], f["best_series"]
    g = study.base["g"]
    parts = []
    parts.append(
        f"On an ISO 8608 class {study.road_class} road at {study.speed:g} m/s the pure series "
        f"mount at C = {rs.C:g} N s/m gives a weighted RMS body acceleration a_w = "
        f"{rs.a_w:.3f} m/s² against {rp.a_w:.3f} m/s² for the parallel mount with the same C "
        f"({_pct(rs.a_w, rp.a_w):+.0f} %), with RMS travel {rs.travel * 1000:.1f} mm against "
        f"{rp.travel * 1000:.1f} mm ({_pct(rs.travel, rp.travel):+.0f} %) and an RMS dynamic "
        f"tyre load of {rs.metrics.tyre_load_ratio * 100:.0f} % of the static wheel load against "
        f"{rp.metrics.tyre_load_ratio * 100:.0f} %.")
    parts.append(
        f"Over the C grid the best series point (C = {bs.C:g}, a_w = {bs.a_w:.3f} m/s²) "
        + ("beats" if bs.a_w < bp.a_w else "does not beat")
        + f" the best parallel point (C = {bp.C:g}, a_w = {bp.a_w:.3f} m/s²), but a series mount "
        f"cannot be built as it stands: with no static stiffness it has no sag to compare, the "
        f"body creeps at M g / C = {rs.static.creep_velocity:.2f} m/s under its weight.")
    if rs.metrics.tyre_load_ratio > rp.metrics.tyre_load_ratio:
        b = study.base
        wheel = {k: b[k] for k in ("M", "K", "m_u", "kt", "ct")}
        hop_s = twomass.modes("series", C=rs.C, **wheel)[-1]
        hop_p = twomass.modes("parallel", C=rp.C, **wheel)[-1]
        parts.append(
            "Its damper, in series with the spring, hardly damps the wheel-hop mode "
            f"({hop_s[0]:.1f} Hz, damping ratio {hop_s[1]:.3f} against {hop_p[1]:.3f} with "
            "the parallel mount), which shows as the larger tyre-load fluctuation"
            + (f" (an RMS of {rs.metrics.tyre_load_ratio:.2f} times the static load means "
               f"the tyre would leave the road often, which the linear tyre does not model)"
               if rs.metrics.tyre_load_ratio > 1 / 3 else "") + ".")
    n_better, n_all = f["typeII_better_than_best_parallel"], f["typeII_count"]
    if rt is not None:
        parts.append(
            f"Type II, the buildable form (Kd carries the weight), at the article's C = 1000, "
            f"Kd = 8000 has a_w = {rt.a_w:.3f} m/s² for a static sag of {rt.sag * 1000:.0f} mm "
            f"against the parallel mount's {rp.sag * 1000:.0f} mm.")
    ms = f["typeII_better_min_sag"]
    if ms is not None:
        parts.append(
            f"{n_better} of the {n_all} type II designs ride better than the best parallel "
            f"design; the one with the least sag (C = {ms.C:g}, Kd = {ms.Kd:g}) needs "
            f"{ms.sag * 1000:.0f} mm of static sag ({ms.sag / bp.sag:.1f} times the parallel "
            f"mount's) and {ms.travel * 1000:.1f} mm RMS travel (parallel: "
            f"{bp.travel * 1000:.1f} mm).")
    else:
        parts.append(f"None of the {n_all} type II designs rides better than the best parallel "
                     f"design (a_w = {bp.a_w:.3f} m/s²).")
    pairs = f.get("equal_stiffness") or []
    if pairs:
        wins = [q for q in pairs if q["metrics"].weighted_rms_acceleration <= q["typeII"].a_w]
        q = min(pairs, key=lambda q: abs(q["sag"] - 2 * bp.sag))  # one with about twice the sag
        v, m = q["typeII"], q["metrics"]
        verdict = (
            "the comfort that type II gains comes from its lower static stiffness, not from the "
            "series arrangement" if len(wins) == len(pairs) else
            "the series arrangement itself is worth something at "
            f"{len(pairs) - len(wins)} of them" if wins else
            "the series arrangement adds comfort beyond what the lower static stiffness gives")
        parts.append(
            f"A parallel mount softened to the same static stiffness (same sag) rides at least "
            f"as well as type II at {len(wins)} of the {len(pairs)} type II designs on the "
            f"sag front, each with its best C in {EQUAL_STIFFNESS_C_RANGE[0]:g}–"
            f"{EQUAL_STIFFNESS_C_RANGE[1]:g} N s/m (e.g. K = {q['K']:.0f} N/m, sag "
            f"{q['sag'] * 1000:.0f} mm: a_w = "
            f"{m.weighted_rms_acceleration:.3f} m/s² at C = {q['C']:.0f} against "
            f"{v.a_w:.3f} m/s² for type II C = {v.C:g}, Kd = {v.Kd:g}, with RMS travel "
            f"{m.rms_travel * 1000:.1f} against {v.travel * 1000:.1f} mm), so {verdict}.")
    par_on_front = sum(1 for p in f["pareto_sag"] if p.mount == "parallel")
    t2_on_front = sum(1 for p in f["pareto_sag"] if p.mount == "typeII")
    parts.append(
        f"On the front of a_w against static sag lie {par_on_front} parallel and "
        f"{t2_on_front} type II designs: type II buys comfort only with sag (g = {g:g} m/s²).")
    return " ".join(parts)


def summary_markdown(study: DesignStudy, f: Optional[Mapping] = None) -> str:
    f = f if f is not None else findings(study)
    b = study.base
    L = ["# Design study: type II against the parallel mount (two-mass quarter car)", ""]
    L.append(f"- Road: ISO 8608 class {study.road_class} (Gd(n0) = "
             f"{ISO8608_GD0[study.road_class]:.3g} m³ at n0 = 0.1 cycles/m, waviness 2) at "
             f"{study.speed:g} m/s; band {study.band_hz[0]:.3g}–{study.band_hz[1]:.3g} Hz "
             f"(0.011–2.83 cycles/m).")
    L.append(f"- Car: M = {b['M']:g} kg, K = {b['K']:g} N/m, m_u = {b['m_u']:g} kg, "
             f"kt = {b['kt']:g} N/m, ct = {b['ct']:g} N s/m, g = {b['g']:g} m/s².")
    src = ("closed forms of mountfmi.vehicle.twomass" if study.source == "closed-form"
           else "linearised two-mass FMUs (directional derivatives)")
    L.append(f"- Metrics: exact frequency-domain RMS, sigma² = ∫ |H(f)|² G_r(f) df, with H from "
             f"the {src}; a_w weighted with ISO 2631-1 Wk.")
    cc = study.cross_check
    if cc.get("done"):
        L.append(f"- Cross-check against the {cc['against']} at the article's points: max "
                 f"relative difference {cc['max_relative_difference']:.1e}.")
    else:
        L.append(f"- Cross-check against the {cc.get('against')}: not done ({cc.get('reason')}).")
    if cc.get("warning"):
        L.append(f"- **warning**: {cc['warning']}")
    L.append(f"- Grid: C = {', '.join(f'{p.C:g}' for p in study.select('parallel'))} N s/m; "
             f"Kd = {', '.join(f'{k:g}' for k in sorted({p.Kd for p in study.select('typeII')}))} N/m; "
             f"{len(study.points)} design points in {study.seconds:.1f} s.")
    L += ["", "## The series concept", "", series_paragraph(study, f), ""]
    L += ["## Article parameter points", "",
          "| design | a_w [m/s²] | static sag [mm] | RMS travel [mm] | RMS tyre load [N] | tyre load / static | ISO 2631-1 reaction |",
          "|---|---|---|---|---|---|---|"]
    for m, c, kd in ARTICLE_POINTS:
        p = study.find(m, c, kd)
        if p is None:
            continue
        sag = (f"{p.sag * 1000:.0f}" if p.sag is not None
               else f"none (creeps at {p.static.creep_velocity:.2f} m/s)")
        L.append(f"| {p.label()} | {p.a_w:.3f} | {sag} | {p.travel * 1000:.1f} | "
                 f"{p.metrics.rms_tyre_load:.0f} | {p.metrics.tyre_load_ratio:.2f} | "
                 f"{comfort.comfort_reaction(p.a_w)} |")
    for key, title in (("pareto_sag", "a_w against static sag"),
                       ("pareto_travel", "a_w against RMS travel")):
        L += ["", f"## Pareto front: {title}", "",
              "| design | a_w [m/s²] | static sag [mm] | RMS travel [mm] |", "|---|---|---|---|"]
        for p in sorted(f[key], key=lambda p: p.a_w):
            sag = f"{p.sag * 1000:.0f}" if p.sag is not None else "none"
            L.append(f"| {p.label()} | {p.a_w:.3f} | {sag} | {p.travel * 1000:.1f} |")
    L += ["", "Files: design.csv (every point, Pareto flags), design.png, design.json.", ""]
    return "\n".join(L)


def plot(study: DesignStudy, path) -> Path:
    from matplotlib.figure import Figure
    from matplotlib import colors as mcolors

    fig = Figure(figsize=(15, 5), dpi=110)
    axes = fig.subplots(1, 3)
    t2 = study.select("typeII")
    par = study.select("parallel")
    ser = study.select("series")
    kd = np.array([p.Kd for p in t2])
    norm = mcolors.LogNorm(vmin=kd.min(), vmax=kd.max()) if t2 else None
    from matplotlib.ticker import NullFormatter, ScalarFormatter
    panels = [(axes[0], lambda p: None if p.sag is None else 1000 * p.sag,
               "static sag [mm]", "pareto_sag", True),
              (axes[1], lambda p: 1000 * p.travel, "RMS suspension travel [mm]",
               "pareto_travel", True),
              (axes[2], lambda p: p.metrics.tyre_load_ratio,
               "RMS dynamic tyre load / static wheel load", None, False)]
    for ax, x, xlabel, front, logx in panels:
        pts = [p for p in t2 if x(p) is not None]
        sc = ax.scatter([x(p) for p in pts], [p.a_w for p in pts], c=[p.Kd for p in pts],
                        norm=norm, cmap="viridis", s=14, label="type II (C × Kd grid)")
        ax.plot([x(p) for p in par], [p.a_w for p in par], "o-", color="tab:red", ms=4,
                label="parallel (C grid)")
        sp = [p for p in ser if x(p) is not None]
        if sp:
            ax.plot([x(p) for p in sp], [p.a_w for p in sp], "s--", color="tab:gray", ms=3,
                    label="series (C grid)")
        if front:
            fp = sorted([p for p in study.points if getattr(p, front)], key=x)
            ax.step([x(p) for p in fp], [p.a_w for p in fp], where="post", color="k", lw=1.2,
                    label="Pareto front")
        for p in study.points:
            if p.article_point and x(p) is not None:
                ax.plot(x(p), p.a_w, marker="*", ms=13, mfc="none", color="k")
                if ax is axes[0] or p.mount == "series":
                    ax.annotate(
                        f"{'P' if p.mount == 'parallel' else 'S' if p.mount == 'series' else 'II'}"
                        f" {p.C:g}" + (f"/{p.Kd:g}" if p.Kd else ""),
                        (x(p), p.a_w), fontsize=7, xytext=(4, 3), textcoords="offset points")
        ax.plot([], [], "*", ms=10, mfc="none", color="k",
                label="article parameter points (P C, S C, II C/Kd)")
        if logx:
            ax.set_xscale("log")
            lo, hi = ax.get_xlim()
            ticks = [t for t in (2, 5, 10, 20, 50, 100, 150, 200, 300, 500, 1000, 2000, 5000)
                     if lo <= t <= hi]
            ax.set_xticks(ticks)
            ax.xaxis.set_major_formatter(ScalarFormatter())
            ax.xaxis.set_minor_formatter(NullFormatter())
        else:
            ax.axvline(1.0, color="tab:orange", lw=1, ls=":")
            ax.text(1.0, ax.get_ylim()[1], " lift-off likely", color="tab:orange", fontsize=7,
                    va="top")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("Wk-weighted RMS body acceleration a_w [m/s²]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_title("comfort vs static sag (series: no sag, not shown)", fontsize=9)
    axes[1].set_title("comfort vs suspension travel", fontsize=9)
    axes[2].set_title("comfort vs road holding", fontsize=9)
    axes[1].legend(fontsize=7, loc="best")
    if t2:
        cb = fig.colorbar(sc, ax=axes[2])
        cb.set_label("type II Kd [N/m]")
    fig.suptitle(f"Type II vs parallel mount, two-mass quarter car, ISO 8608 class "
                 f"{study.road_class} at {study.speed:g} m/s ({study.source})", fontsize=11)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    from ..report import atomic_write_bytes
    return atomic_write_bytes(path, buf.getvalue())


def study_json(study: DesignStudy, f: Optional[Mapping] = None) -> dict:
    f = f if f is not None else findings(study)
    return {"road_class": study.road_class, "speed_mps": study.speed, "band_hz": study.band_hz,
            "car": study.base, "source": study.source, "cross_check": study.cross_check,
            "units": UNITS, "points": rows(study),
            "series_paragraph": series_paragraph(study, f)}


def write_outputs(study: DesignStudy, out_dir, plots: bool = True,
                  f: Optional[Mapping] = None) -> dict:
    from ..report import atomic_write_bytes
    f = f if f is not None else findings(study)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = {"csv": atomic_write_bytes(out / "design.csv", csv_bytes(study)),
             "summary": atomic_write_bytes(out / "summary.md",
                                           summary_markdown(study, f).encode()),
             "json": atomic_write_bytes(out / "design.json", json.dumps(
                 study_json(study, f), indent=1, default=float).encode())}
    if plots:
        files["png"] = plot(study, out / "design.png")
    return files


# --------------------------------------------------------------------------- CLI

_EPILOG = """examples:
  python -m mountfmi design
  python -m mountfmi design --road-class D --speed 25 --out results/design-D
  python -m mountfmi design --C log:300:3000:10 --Kd 2000,8000,32000 --source fmu"""


def register_cli(subparsers) -> None:
    from ..cli import VERBS
    p = subparsers.add_parser(
        "design", help=VERBS["design"].help,
        description="Grid over C (parallel, series) and C x Kd (type II) on the two-mass "
                    "quarter car on an ISO 8608 road: weighted RMS acceleration (ISO 2631-1 "
                    "Wk), static sag, RMS travel and tyre load, Pareto fronts; writes "
                    "design.csv, design.png, summary.md. The mounts' k(s) are the exact ones "
                    "the catalogue holds; two-mass FMUs (--source fmu) for: "
                    f"{mounts.help_list(role='twoMassQuarterCar')}.",
        epilog=_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--road-class", default="C", metavar="A-H",
                   help="ISO 8608 road class (default C). Example: --road-class D")
    p.add_argument("--speed", default="20", metavar="M/S",
                   help="vehicle speed in m/s (default 20). Example: --speed 25")
    p.add_argument("--C", dest="C", default=None, metavar="VALUES",
                   help="main damper values: v1,v2,... or log:START:STOP:N (default: the "
                        "R10 preferred numbers 250..4000, which hold the article's 400, 1000, 2000)")
    p.add_argument("--Kd", dest="Kd", default=None, metavar="VALUES",
                   help="type II sub-mount spring values (default: the R10 preferred numbers "
                        "1000..63000, which hold the article's 1600, 8000, 16000)")
    for name, default, unit in (("M", 250.0, "kg"), ("K", 16000.0, "N/m"),
                                ("m-u", twomass.WHEEL_DEFAULTS["m_u"], "kg"),
                                ("kt", twomass.WHEEL_DEFAULTS["kt"], "N/m"),
                                ("ct", twomass.WHEEL_DEFAULTS["ct"], "N s/m"),
                                ("g", 9.81, "m/s^2")):
        p.add_argument(f"--{name}", dest=name.replace("-", "_"), default=str(default),
                       metavar="VALUE", help=f"{name.replace('-', '_')} [{unit}] (default {default:g})")
    p.add_argument("--source", default="closed-form", metavar="closed-form|fmu",
                   help="frequency responses from the closed forms (default) or the "
                        "linearised two-mass FMUs")
    p.add_argument("--fmu-dir", default=None, metavar="DIR",
                   help="folder with the two-mass FMUs of parallel, series and typeII "
                        "(default: fmus/)")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="output folder, new or empty (default results/design-YYYYmmdd-HHMMSS)")
    p.add_argument("--no-plots", action="store_true", help="skip design.png")
    p.set_defaults(func=_cmd_design)


def _number(name, text, positive=True, allow_zero=False):
    from ..cli import UsageError
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise UsageError(f"design: --{name} {text!r} is not a number") from None
    if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        raise UsageError(f"design: --{name} must be {'>= 0' if allow_zero else '> 0'}, got {text}")
    return v


def _values(name, text, default):
    from ..cli import UsageError
    from ..sweep import parse_values
    if text is None:
        return list(default)
    try:
        vals = parse_values(text)
    except ValueError as exc:
        raise UsageError(f"design: --{name}: {exc}") from None
    if not all(math.isfinite(v) and v > 0 for v in vals):
        raise UsageError(f"design: --{name} values must be > 0, got {text}")
    return sorted(set(vals))


def _new_out_dir() -> Path:
    base = Path("results") / f"design-{time.strftime('%Y%m%d-%H%M%S')}"
    cand, i = base, 1
    while cand.exists():
        cand = Path(f"{base}-{i}")
        i += 1
    return cand


def _cmd_design(args) -> int:
    from ..cli import UsageError
    rc = str(args.road_class).upper()
    if rc not in ISO8608_GD0:
        raise UsageError(f"design: --road-class must be one of {', '.join(ISO8608_GD0)}, "
                         f"got {args.road_class!r}")
    speed = _number("speed", args.speed)
    num = {n: _number(n.replace("_", "-"), getattr(args, n), allow_zero=(n == "ct"))
           for n in ("M", "K", "m_u", "kt", "ct", "g")}
    C = _values("C", args.C, DEFAULT_C)
    Kd = _values("Kd", args.Kd, DEFAULT_KD)
    if args.source not in ("closed-form", "fmu"):
        raise UsageError(f"design: --source must be closed-form or fmu, got {args.source!r}")
    fmu_dir = Path(args.fmu_dir) if args.fmu_dir else None
    if args.source == "fmu":
        from ..experiment import default_fmu_dir
        d = fmu_dir or default_fmu_dir()
        need = dict.fromkeys(twomass.fmu_name(m) for m, _, _ in ARTICLE_POINTS)
        missing = [n for n in need if not (d / f"{n}.fmu").is_file()]
        if missing:
            raise UsageError(f"design: --source fmu needs {', '.join(m + '.fmu' for m in missing)} "
                             f"in {d}; build them with python -m mountfmi build "
                             f"{' '.join(missing)} --out DIR and pass --fmu-dir DIR")
    from ..cli import check_out_dir
    out = check_out_dir(args.out if args.out else _new_out_dir(), "design")
    if out.exists() and any(out.iterdir()):
        raise UsageError(f"design: --out {out} exists and is not an empty folder")
    study = run_study(rc, speed, C, Kd, source=args.source, fmu_dir=fmu_dir, **num)
    f = findings(study)
    files = write_outputs(study, out, plots=not args.no_plots, f=f)
    print(f"{len(study.points)} design points ({study.source}) in {study.seconds:.1f} s -> {out}")
    bp, rs = f["best_parallel"], f["ref_series"]
    print(f"best parallel: C = {bp.C:g}, a_w = {bp.a_w:.3f} m/s^2; series C = {rs.C:g}: "
          f"a_w = {rs.a_w:.3f} m/s^2; best type II: {f['best_typeII'].label()}, "
          f"a_w = {f['best_typeII'].a_w:.3f} m/s^2")
    for k, path in files.items():
        print(f"  {path}")
    if study.cross_check.get("warning"):
        print(f"warning: {study.cross_check['warning']}", file=sys.stderr)
    return 0
