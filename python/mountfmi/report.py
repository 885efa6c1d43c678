"""Tables, figures and summaries of transmissibility sweeps.

Everything here works on plain rows (dicts with the columns of `columns()`) or on `Curve`
objects grouped from them, so a report can be rebuilt from a written table alone:

    rows = read_table("results/sweep-.../transmissibility.csv")
    curves = curves_from_rows(rows)
    figures = write_figures(curves, out_dir)      # {name: Figure(path, title, lines)}
    summary = summarize(curves)                   # per-curve features + article checks
    write_summary(summary, out_dir)               # summary.json + summary.md

The plotting functions return the data of every line they drew, read back from the
matplotlib artists (`Line.x`, `Line.y`), so a test can compare a PNG's curves with the
table it claims to show. Magnitudes are drawn on a log |T| axis against a log frequency
axis, as in the article's figures; the closed form is a dashed black line over the FMU
result (solid coloured line with sparse markers).

Files are written atomically (temporary file in the same folder, fsync, os.replace): a
reader never sees a half-written table, summary or figure.
"""
from __future__ import annotations

import csv
import io
import json
import math
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Mapping, Optional, Sequence

import numpy as np

from . import closedform as cf
from . import mounts
from .cache import fsync_dir

__all__ = ["columns", "param_columns", "unit_text", "Curve", "Line", "Figure",
           "format_value", "write_table", "read_table", "table_bytes", "parquet_engine",
           "curves_from_rows", "curve_summary", "article_checks", "summarize",
           "summary_markdown", "write_summary", "magnitude_at", "plot_curves", "article_figures",
           "mount_figures", "write_figures", "figure_plan", "draw_figures", "import_ahead",
           "ARTICLE_FIGURES", "atomic_write_bytes"]

#: The columns after the parameters: one row per mount, parameter set and frequency.
_DATA_COLUMNS = ("frequency_hz", "magnitude", "phase_deg", "closed_form_magnitude",
                 "closed_form_phase_deg", "validity")
#: validity: the method's estimate of its own relative error; warning: "" or the code of
#: the measure above its tolerance (experiment.methods.judge).
_STR_COLUMNS = ("mount", "method", "assembly", "warning")


def param_columns(rows: Optional[Iterable[Mapping]] = None, fmu_dir=None) -> tuple:
    """The parameter columns of the tidy table: every parameter name of the catalogue's
    mounts (M, K, C, Cd, Kd for the shipped ones), in catalogue order, then any other
    parameter the rows carry (a table of mounts from another catalogue)."""
    try:
        cols = list(mounts.catalogue(fmu_dir).all_parameters())
    except mounts.CatalogueError:
        cols = []
    if rows is not None:
        known = set(_STR_COLUMNS) | set(_DATA_COLUMNS)
        for r in rows:
            for k in r:
                if k not in known and k not in cols:
                    cols.append(k)
    return tuple(cols)


def columns(rows: Optional[Iterable[Mapping]] = None, fmu_dir=None) -> tuple:
    """Column order of the tidy table: mount, the parameters, the data, method, assembly."""
    return ("mount",) + param_columns(rows, fmu_dir) + _DATA_COLUMNS + ("method", "assembly",
                                                                      "warning")


def unit_text(name: str, fmu_dir=None) -> str:
    """The unit of a mount parameter as a summary prints it (N·s/m): the catalogue's
    (the modelDescription's, N.s/m), '' for a name no mount takes."""
    try:
        p = mounts.catalogue(fmu_dir).all_parameters().get(name)
    except mounts.CatalogueError:
        p = None
    return "" if p is None else p.unit.replace(".", "·")


# ------------------------------------------------------------------------ atomic files

_UMASK = os.umask(0o022)
os.umask(_UMASK)
_FILE_MODE = 0o666 & ~_UMASK  # what open() would give; mkstemp's files are 0600


def atomic_write_bytes(path, data: bytes) -> Path:
    """Write `data` to `path` through a temporary file in the same folder + os.replace."""
    from .atomic import oserror_about
    path = Path(path)
    try:
        fd, tmp = tempfile.mkstemp(prefix="." + path.name + ".", suffix=".tmp", dir=path.parent)
    except OSError as exc:
        raise oserror_about(exc, path) from None
    try:
        os.chmod(tmp, _FILE_MODE)
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        if isinstance(exc, OSError):   # the user's path, not the temporary file
            raise oserror_about(exc, path) from None
        raise
    fsync_dir(path.parent)
    return path


# ------------------------------------------------------------------------------ tables

def format_value(v) -> str:
    """Table text of one cell: floats by repr (shortest exact round trip), None empty."""
    if v is None:
        return ""
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
        return repr(float(v))
    return str(v)


def table_bytes(rows: Iterable[Mapping]) -> bytes:
    """The CSV text of `rows` (header + one line per row, '\\n' line ends), as bytes."""
    rows = list(rows)
    cols = columns(rows)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    for r in rows:
        w.writerow([format_value(r.get(c)) for c in cols])
    return buf.getvalue().encode("utf-8")


def parquet_engine() -> Optional[str]:
    """"pyarrow" or "fastparquet" (with pandas) if importable, else None."""
    try:
        import pyarrow  # noqa: F401
        import pyarrow.parquet  # noqa: F401
        return "pyarrow"
    except ImportError:
        pass
    try:
        import fastparquet  # noqa: F401
        import pandas  # noqa: F401
        return "fastparquet"
    except ImportError:
        return None


def write_table(rows: Sequence[Mapping], path, fmt: str = "csv") -> Path:
    """Write the tidy table atomically as CSV or parquet (pyarrow, else fastparquet)."""
    path = Path(path)
    if fmt == "csv":
        return atomic_write_bytes(path, table_bytes(rows))
    if fmt != "parquet":
        raise ValueError(f"unknown table format {fmt!r} (csv or parquet)")
    engine = parquet_engine()
    if engine is None:
        raise RuntimeError("writing parquet needs pyarrow (pip install pyarrow) "
                           "or fastparquet with pandas")
    COLUMNS = columns(rows)
    cols = {c: [r.get(c) if c != "warning" else (r.get(c) or "") for r in rows]
            for c in COLUMNS}
    fd, tmp = tempfile.mkstemp(prefix="." + path.name + ".", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        os.chmod(tmp, _FILE_MODE)
        if engine == "pyarrow":
            import pyarrow as pa
            import pyarrow.parquet as pq
            fields = [pa.field(c, pa.string() if c in _STR_COLUMNS else pa.float64())
                      for c in COLUMNS]
            table = pa.table({c: cols[c] for c in COLUMNS}, schema=pa.schema(fields))
            pq.write_table(table, tmp)
        else:
            import fastparquet
            import pandas as pd
            df = pd.DataFrame({c: (cols[c] if c in _STR_COLUMNS else
                                   np.array([np.nan if v is None else v for v in cols[c]],
                                            float)) for c in COLUMNS})
            fastparquet.write(tmp, df)
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    fsync_dir(path.parent)
    return path


def read_table(path) -> list[dict]:
    """Rows of a table written by `write_table` (CSV or parquet by extension), typed:
    floats for numeric columns, None for empty parameter cells."""
    path = Path(path)
    if path.suffix == ".parquet":
        engine = parquet_engine()
        if engine == "pyarrow":
            import pyarrow.parquet as pq
            data = pq.read_table(path).to_pydict()
        elif engine == "fastparquet":
            import fastparquet
            df = fastparquet.ParquetFile(str(path)).to_pandas()
            data = {c: [None if (isinstance(v, float) and math.isnan(v)) else v
                        for v in df[c].tolist()] for c in df.columns}
        else:
            raise RuntimeError("reading parquet needs pyarrow or fastparquet")
        n = len(data["mount"])
        return [{c: data[c][i] for c in data} for i in range(n)]
    rows = []
    with open(path, newline="", encoding="utf-8") as fh:
        reader = csv.DictReader(fh)
        for r in reader:
            out = {}
            for c in reader.fieldnames:
                v = r.get(c, "")
                if c in _STR_COLUMNS:
                    out[c] = v
                else:
                    out[c] = float(v) if v != "" else None
            rows.append(out)
    return rows


# ------------------------------------------------------------------------------ curves

@dataclass
class Curve:
    """One transmissibility curve: a mount at one parameter set, through one method."""

    mount: str
    params: dict
    method: str
    assembly: str
    frequency_hz: np.ndarray
    magnitude: np.ndarray
    phase_deg: np.ndarray
    closed_form_magnitude: np.ndarray
    closed_form_phase_deg: np.ndarray
    validity: Optional[np.ndarray] = None
    warning: Optional[list] = None

    @property
    def label(self) -> str:
        return param_text(self.params)

    def matches(self, mount: str, rtol: float = 1e-9, **params) -> bool:
        """Same mount and these parameter values (others free)."""
        if mount != self.mount:
            return False
        for k, v in params.items():
            have = self.params.get(k)
            if have is None or abs(have - v) > rtol * abs(v):
                return False
        return True


def param_text(params: Mapping, names: Optional[Iterable[str]] = None) -> str:
    names = list(names) if names is not None else list(params)
    return ", ".join(f"{n} = {params[n]:g} {unit_text(n)}".rstrip() for n in names)


def curves_from_rows(rows: Iterable[Mapping]) -> list[Curve]:
    """Group consecutive rows with the same mount, parameters, method and assembly."""
    rows = list(rows)
    pcols = param_columns(rows)
    curves: list[Curve] = []
    cur_key, buf = None, []

    def flush():
        if not buf:
            return
        r0 = buf[0]
        params = {p: float(r0[p]) for p in _parameter_order(r0["mount"], pcols)
                  if r0.get(p) is not None}
        arr = {c: np.array([np.nan if r.get(c) is None else float(r[c]) for r in buf])
               for c in _DATA_COLUMNS}
        curves.append(Curve(r0["mount"], params, r0["method"], r0["assembly"],
                            arr["frequency_hz"], arr["magnitude"], arr["phase_deg"],
                            arr["closed_form_magnitude"], arr["closed_form_phase_deg"],
                            arr["validity"], [str(r.get("warning") or "") for r in buf]))

    for r in rows:
        key = (r["mount"],) + tuple(r.get(p) for p in pcols) + (r["method"], r["assembly"])
        if key != cur_key:
            flush()
            cur_key, buf = key, []
        buf.append(r)
    flush()
    return curves


def _parameter_order(mount: str, pcols) -> tuple:
    """The mount's own parameter order (the catalogue's), else the table's."""
    try:
        own = mounts.get(mount).names
    except (mounts.CatalogueError, ValueError):
        return tuple(pcols)
    return own + tuple(p for p in pcols if p not in own)


# ---------------------------------------------------------------------------- summary

def _wrap_deg(d):
    return (np.asarray(d) + 180.0) % 360.0 - 180.0


def _opt(x):
    return None if x is None else float(x)


def magnitude_at(freq_hz, magnitude, f: float, reach: float = 0.01) -> Optional[float]:
    """|T| at f: log-log interpolation inside the data; log-log extrapolation from the
    two edge samples when f lies outside by at most `reach` (relative) -- a multisine's
    excited lines may sit a fraction of a percent inside the requested range; else None."""
    fr = np.asarray(freq_hz, float)
    m = np.asarray(magnitude, float)
    if fr[0] <= f <= fr[-1]:
        return cf.interp_loglog(fr, m, f)
    if f < fr[0] and f >= fr[0] * (1 - reach):
        i, j = 0, 1
    elif f > fr[-1] and f <= fr[-1] * (1 + reach):
        i, j = -1, -2
    else:
        return None
    slope = math.log(m[j] / m[i]) / math.log(fr[j] / fr[i])
    return float(m[i] * math.exp(slope * math.log(f / fr[i])))


def _features_on_model(f, m, cfm, T):
    """curve_features of the measured |T| located on the model: between the samples the
    measured curve is the exact |T(f)| times the measured-to-exact ratio interpolated in
    log f (smooth: the method's error), so a peak is the maximum of that product
    (minimize_scalar, bounded by the samples around the grid maximum) and the crossing
    its root of |T| = 1 (brentq); both are the exact T's where the data match it."""
    from scipy import optimize
    x, ratio = np.log(f), np.log(m / cfm)

    def meas(xx):
        return float(np.abs(T(np.array([math.exp(xx)]))[0])) * math.exp(np.interp(xx, x, ratio))

    def peak_near(i):
        r = optimize.minimize_scalar(lambda xx: -meas(xx), bounds=(x[i - 1], x[i + 1]),
                                     method="bounded", options={"xatol": 1e-12})
        return float(math.exp(r.x)), -float(r.fun)

    peaks = tuple(peak_near(i) for i in cf._local_maxima(m))
    ig = int(np.argmax(m))
    if 0 < ig < len(m) - 1:
        (peak_hz, peak_mag), edge = peak_near(ig), False
    else:
        peak_hz, peak_mag, edge = float(f[ig]), float(m[ig]), True
    crossing = None
    for i in range(ig, len(m) - 1):
        if m[i] >= 1.0 > m[i + 1]:
            crossing = float(math.exp(optimize.brentq(lambda xx: meas(xx) - 1.0, x[i], x[i + 1],
                                                      xtol=1e-14)))
            break
    return cf.CurveFeatures(peak_hz, peak_mag, edge, crossing, cf.interp_loglog(f, m, 10.0),
                            cf.interp_loglog(f, m, 100.0), peaks)


def curve_summary(curve: Curve, fmu_dir=None, warnings=(), notes=()) -> dict:
    """Features of one curve from the FMU data, the closed form's exact features over the
    same range, the static stiffness and the largest deviation from the closed form (the
    exact transfer function of the catalogue of `fmu_dir`, default fmus/). A curve without
    closed_form_* values (a mount that is not linear) gets its FMU features only and
    "no_closed_form", the sentence that says so. Peaks and the crossing are located
    between the samples on the exact T(s) where there is one (`_features_on_model`),
    else by a parabola in log-log ("feature_location" says which). warnings/notes: the
    experiment's sentences; "flagged_points" counts the rows with a warning code."""
    f, m = curve.frequency_hz, curve.magnitude
    feat = cf.curve_features(f, m)
    where = "parabola through the three samples around each maximum (log-log)"
    m10, m100 = magnitude_at(f, m, 10.0), magnitude_at(f, m, 100.0)
    slope = None
    if m10 is not None and m100 is not None:
        slope = 20.0 * math.log10(m100 / m10)
    if not np.all(np.isfinite(curve.closed_form_magnitude)):
        try:
            none = mounts.get(curve.mount, fmu_dir).no_closed_form
        except ValueError:
            none = None
        none = none or f"no closed form: {curve.mount} is not linear"
        mount = p = None
    else:
        mount = mounts.get(curve.mount, fmu_dir)
        p = mount_parameters(curve.mount, curve.params, fmu_dir)
        none = None
    if none:
        ex = exact_at = None
        rel = dph = None
    else:
        T = lambda fq: mount.transmissibility(fq, **p)  # noqa: E731
        ex = cf.exact_features_of(T, float(f[0]), float(f[-1]))
        feat = _features_on_model(f, m, curve.closed_form_magnitude, T)
        where = ("on the exact T(s) times the measured/exact ratio, refined between the "
                 "samples (minimize_scalar, brentq)")
        exact_at = {fq: float(np.abs(T(fq))) for fq in (10.0, 100.0)}
        rel = np.abs(m - curve.closed_form_magnitude) / curve.closed_form_magnitude
        dph = np.abs(_wrap_deg(curve.phase_deg - curve.closed_form_phase_deg))
    out = {
        "mount": curve.mount,
        "params": dict(curve.params),
        "method": curve.method,
        "assembly": curve.assembly,
        "n_points": int(f.size),
        "frequency_range_hz": [float(f[0]), float(f[-1])],
        "peak_hz": feat.peak_hz,
        "peak_magnitude": feat.peak_magnitude,
        "peak_at_edge": feat.peak_at_edge,
        "peaks": [list(pk) for pk in feat.peaks],
        "crossing_hz": _opt(feat.crossing_hz),
        "feature_location": where,
        "magnitude_10hz": _opt(m10),
        "magnitude_100hz": _opt(m100),
        "slope_10_100hz_db_per_decade": slope,
        "static_stiffness_N_per_m": None if none else float(mount.static_stiffness(**p)),
        "max_magnitude_rel_error": None if none else float(rel.max()),
        "max_phase_error_deg": None if none else float(dph.max()),
        "closed_form": None if none else {
            "peak_hz": ex.peak_hz, "peak_magnitude": ex.peak_magnitude,
            "peak_at_edge": ex.peak_at_edge, "crossing_hz": _opt(ex.crossing_hz),
            "magnitude_10hz": exact_at[10.0], "magnitude_100hz": exact_at[100.0],
        },
    }
    flagged = sum(1 for c in (curve.warning or []) if c)
    out["warnings"] = list(warnings) or ([f"{flagged} of {f.size} points carry a warning "
                                          "code (the table's warning column)"]
                                         if flagged else [])
    out["flagged_points"] = flagged
    out["max_validity"] = (None if curve.validity is None or not np.any(np.isfinite(
        curve.validity)) else float(np.nanmax(curve.validity)))
    if notes:
        out["notes"] = list(notes)
    if none:
        out["no_closed_form"] = none
    return out


def mount_parameters(mount: str, params: Mapping, fmu_dir=None) -> dict:
    """A curve's parameters checked against the catalogue's table of its mount."""
    from . import parameters
    return parameters.check(mount, params, arrays=True, fmu_dir=fmu_dir)


#: Parameter sets of the article's curves (Tables 1 and 2).
_T1 = {"M": 250.0, "K": 16000.0}
_T2 = {"M": 250.0, "K": 16000.0, "C": 1000.0}


def _find(summaries, mount, **params):
    for s in summaries:
        if s["mount"] != mount:
            continue
        if all(k in s["params"] and abs(s["params"][k] - v) <= 1e-9 * abs(v)
               for k, v in params.items()):
            return s
    return None


def _fmt(x, digits=4):
    return "none" if x is None else f"{x:.{digits}g}"


def article_checks(summaries: Sequence[Mapping],
                   curves: Optional[Sequence[Curve]] = None) -> list[dict]:
    """The article's statements, checked on the swept curves that the statement is about.

    `summaries` are `curve_summary` dicts; `curves` (optional) adds the type I check's
    band-wise comparison of the three curves. Each check: {"id", "statement", "holds"
    (bool), "detail" (words with numbers)}. A statement whose curves were not swept is
    left out.
    """
    checks = []

    def add(cid, statement, holds, detail):
        checks.append({"id": cid, "statement": statement, "holds": bool(holds),
                       "detail": detail})

    fn = float(cf.natural_frequency_hz(250.0, 16000.0))
    par = [_find(summaries, "parallel", C=c, **_T1) for c in (400.0, 1000.0, 2000.0)]
    ser = [_find(summaries, "series", C=c, **_T1) for c in (400.0, 1000.0, 2000.0)]
    t1 = [_find(summaries, "typeI", Cd=c, **_T2) for c in (200.0, 1000.0, 2000.0)]
    t2 = [_find(summaries, "typeII", Kd=k, **_T2) for k in (1600.0, 8000.0, 16000.0)]

    if all(par):
        dev = [(s["peak_hz"] / fn - 1.0) * 100 for s in par]
        add("natural_frequency",
            "The undamped natural frequency is 1.27 Hz and the parallel mount resonates near it.",
            abs(fn - 1.27) < 0.005 and abs(dev[0]) < 3.0,
            f"sqrt(K/M)/(2 pi) = {fn:.4f} Hz; parallel peaks at "
            + ", ".join(f"{s['peak_hz']:.3f} Hz ({d:+.1f} %) for C = {s['params']['C']:g}"
                        for s, d in zip(par, dev))
            + " (damping lowers the peak frequency; the lightest, C = 400, is within 3 %).")
        pk = [s["peak_magnitude"] for s in par]
        add("parallel_peak_grows_as_C_falls",
            "Parallel mount: the resonance peak grows as C falls.",
            pk[0] > pk[1] > pk[2],
            "peak |T| = " + ", ".join(f"{p:.3f} at C = {s['params']['C']:g}"
                                     for p, s in zip(pk, par)) + ".")
        fx = math.sqrt(2.0) * fn
        cr = [s["crossing_hz"] for s in par]
        ok = all(c is not None and abs(c / fx - 1) < 0.01 for c in cr)
        add("parallel_crossover",
            "Parallel mount: |T| = 1 at sqrt(2) times the natural frequency, whatever C.",
            ok,
            f"sqrt(2) f_n = {fx:.4f} Hz; crossings at "
            + ", ".join(f"{_fmt(c)} Hz" for c in cr) + " for C = 400, 1000, 2000 (within 1 %).")
        m10 = [s["magnitude_10hz"] for s in par]
        if all(v is not None for v in m10):
            add("parallel_larger_C_transmits_more",
                "Parallel mount: above the crossover a larger C transmits more.",
                m10[0] < m10[1] < m10[2],
                "|T(10 Hz)| = " + ", ".join(f"{v:.4f}" for v in m10)
                + " for C = 400, 1000, 2000.")
    if all(ser):
        lim = float(cf.series_peak_free_limit(250.0, 16000.0))
        mx = [s["peak_magnitude"] for s in ser]
        add("series_peak",
            "Series mount: |T| < 1 everywhere for C = 400 and 1000; a peak above 1 near "
            "resonance for C = 2000 (|T| <= 1 everywhere exactly when C <= sqrt(M K / 2)).",
            mx[0] < 1.0 and mx[1] < 1.0 and mx[2] > 1.0 and not ser[2]["peak_at_edge"],
            f"sqrt(M K / 2) = {lim:.1f} N·s/m; max |T| = {mx[0]:.4f} (C = 400), "
            f"{mx[1]:.4f} (C = 1000), both at the low-frequency edge, no crossing of 1; "
            f"C = 2000 peaks at {mx[2]:.4f} at {ser[2]['peak_hz']:.3f} Hz.")
    p1, s1 = (par[1] if par else None), (ser[1] if ser else None)
    if p1 and s1 and p1["slope_10_100hz_db_per_decade"] is not None \
            and s1["slope_10_100hz_db_per_decade"] is not None:
        sp, ss = p1["slope_10_100hz_db_per_decade"], s1["slope_10_100hz_db_per_decade"]
        add("high_frequency_slopes",
            "At high frequency the series mount's |T| falls at 40 dB/decade, the parallel "
            "mount's at 20 dB/decade (Figure 3, C = 1000).",
            abs(sp + 20) < 3 and abs(ss + 40) < 3,
            f"slope 10-100 Hz: parallel {sp:.1f} dB/decade, series {ss:.1f} dB/decade; "
            f"|T(100 Hz)| = {p1['magnitude_100hz']:.3g} against {s1['magnitude_100hz']:.3g}.")
    if all(t1):
        pk = [s["peak_magnitude"] for s in t1]
        spread_pk = (max(pk) - min(pk)) / max(pk) * 100
        m10 = [s["magnitude_10hz"] for s in t1]
        low = _typeI_low_band_spread(curves) if curves else None
        ok = spread_pk < 1.0 and (low is None or low < 2.0)
        add("typeI_Cd_changes_little",
            "Type I: Cd changes the curve little.",
            ok,
            f"max |T| = {', '.join(f'{p:.4f}' for p in pk)} for Cd = 200, 1000, 2000 "
            f"(spread {spread_pk:.2f} %)"
            + (f"; the three curves agree within {low:.2f} dB up to 3 Hz" if low is not None
               else "")
            + "; holds around and below resonance only: at 10 Hz |T| = "
            + ", ".join(_fmt(v, 3) for v in m10)
            + " (a larger Cd stiffens the high-frequency path).")
    if all(t2):
        first = []
        for s in t2:
            pks = s["peaks"] or [[s["peak_hz"], s["peak_magnitude"]]]
            first.append(pks[0])
        f0 = first[0][0]
        rising = first[0][0] < first[1][0] < first[2][0] and first[0][1] < first[1][1] < first[2][1]
        add("typeII_secondary_peak",
            "Type II: a secondary peak near 0.3 Hz at Kd = 1600 N/m; its height and "
            "frequency rise with Kd.",
            0.2 <= f0 <= 0.45 and rising,
            "peak at " + ", ".join(f"{f:.3f} Hz (|T| = {m:.3f}) for Kd = {s['params']['Kd']:g}"
                                   for (f, m), s in zip(first, t2))
            + f"; the article's 'near 0.3 Hz' is {f0:.2f} Hz here (Table 2's C = 1000).")
    return checks


def _typeI_low_band_spread(curves: Sequence[Curve]) -> Optional[float]:
    sel = [c for c in curves if c.mount == "typeI"]
    want = []
    for cd in (200.0, 1000.0, 2000.0):
        hit = [c for c in sel if c.matches("typeI", Cd=cd, **_T2)]
        if not hit:
            return None
        want.append(hit[0])
    f = want[0].frequency_hz
    if any(c.frequency_hz.shape != f.shape or np.any(c.frequency_hz != f) for c in want):
        return None
    band = f <= 3.0
    if not band.any():
        return None
    db = 20 * np.log10(np.array([c.magnitude[band] for c in want]))
    return float((db.max(0) - db.min(0)).max())


def _messages_of(curve: Curve, messages) -> tuple:
    """(warnings, notes) of `curve` from messages [(mount, params, method, assembly,
    warnings, notes)] (the experiments' info, which the table does not hold)."""
    for mount, params, method, assembly, w, n in messages or ():
        if (method, assembly) == (curve.method, curve.assembly) and curve.matches(mount, **{
                k: float(v) for k, v in params.items()}) and set(params) <= set(curve.params):
            return list(w), list(n)
    return [], []


def import_ahead(figures: bool = True) -> None:
    """Import now what `summarize` (scipy.optimize, for the exact features) and, with
    `figures`, `write_figures` (matplotlib) will: 0.5-1 s of import that a sweep's
    parent spends while its workers compute rather than after them."""
    import scipy.optimize  # noqa: F401
    if figures:
        import matplotlib.figure  # noqa: F401


def summarize(curves: Sequence[Curve], fmu_dir=None, messages=None) -> dict:
    """{"curves": [curve_summary...], "checks": article_checks(...)} as JSON-ready data
    (the closed forms from the catalogue of `fmu_dir`, default fmus/); "no_closed_form":
    the sentences of the mounts without one, when there are such. messages: the
    experiments' warnings and notes, [(mount, params, method, assembly, warnings,
    notes)]; "curves_with_warnings" counts the curves that carry any."""
    summaries = []
    for c in curves:
        w, n = _messages_of(c, messages)
        try:
            summaries.append(curve_summary(c, fmu_dir, w, n))
        except ValueError as exc:  # e.g. a failed estimate (NaN, |T| <= 0): say so, go on
            summaries.append({"mount": c.mount, "params": dict(c.params), "method": c.method,
                              "assembly": c.assembly, "error": str(exc),
                              "warnings": w + [f"no features: {exc}"]})
    checks = article_checks([s for s in summaries if "error" not in s], curves)
    out = {"curves": summaries, "checks": checks,
           "curves_with_warnings": sum(1 for s in summaries if s.get("warnings")),
           "natural_frequency_hz": float(cf.natural_frequency_hz(250.0, 16000.0))}
    none = list(dict.fromkeys(s["no_closed_form"] for s in summaries if s.get("no_closed_form")))
    if none:   # a mount whose equations are not linear: no reference, said plainly
        out["no_closed_form"] = none
    return out


def summary_markdown(summary: Mapping, extra: Optional[Mapping] = None) -> str:
    """summary.md: a table per curve and the article's statements checked in words."""
    lines = ["# Transmissibility sweep summary", ""]
    for text in summary.get("no_closed_form", []):
        lines += [f"**{text}**: its curves have no closed_form_* values and no error "
                  "against one.", ""]
    if extra:
        for k, v in extra.items():
            lines.append(f"- {k}: {v}")
        lines.append("")
    lines += ["## Curves", "",
              "| mount | parameters | peak \\|T\\| | peak f (Hz) | \\|T\\|=1 crossing (Hz) "
              "| \\|T(10 Hz)\\| | \\|T(100 Hz)\\| | static stiffness (N/m) "
              "| max rel. \\|T\\| error | max phase error (deg) |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for s in summary["curves"]:
        if "error" in s:
            lines.append(f"| {s['mount']} | {param_text(s['params'])} | no features: "
                         f"{s['error']} |||||||| ")
            continue
        peak_f = f"{s['peak_hz']:.4g}" + (" (edge)" if s["peak_at_edge"] else "")
        if s.get("no_closed_form"):
            lines.append(
                f"| {s['mount']} | {param_text(s['params'])} | {s['peak_magnitude']:.5g} "
                f"| {peak_f} | {_fmt(s['crossing_hz'], 5)} | {_fmt(s['magnitude_10hz'], 5)} "
                f"| {_fmt(s['magnitude_100hz'], 5)} | {s['no_closed_form']} | - | - |")
            continue
        lines.append(
            f"| {s['mount']} | {param_text(s['params'])} | {s['peak_magnitude']:.5g} | {peak_f} "
            f"| {_fmt(s['crossing_hz'], 5)} | {_fmt(s['magnitude_10hz'], 5)} "
            f"| {_fmt(s['magnitude_100hz'], 5)} | {s['static_stiffness_N_per_m']:.6g} "
            f"| {s['max_magnitude_rel_error']:.2e} | {s['max_phase_error_deg']:.2e} |")
    warned = [s for s in summary["curves"] if s.get("warnings")]
    lines += ["", f"Curves with warnings: {len(warned)} of {len(summary['curves'])}."]
    for s in warned:
        lines.append(f"- **warning** {s['mount']} ({param_text(s['params'])}): "
                     + "; ".join(s["warnings"]))
    notes = list(dict.fromkeys(n for s in summary["curves"] for n in s.get("notes", [])))
    for n in notes:
        lines.append(f"- note: {n}")
    lines += ["", "Peak and crossing located between the FMU samples on the exact T(s) "
              "times the measured/exact ratio (parabolic refinement in log-log where there "
              "is no closed form); "
              "'edge': the maximum sits on the lowest frequency (no resonance peak); "
              "crossing 'none': |T| never falls from >= 1 below 1 in the range. Static "
              "stiffness k(0) from the closed form. Errors: largest deviation of the FMU "
              "result from the closed form over the curve.", ""]
    checks = summary.get("checks", [])
    if checks:
        lines += ["## The article's statements", ""]
        for c in checks:
            mark = "holds" if c["holds"] else "DOES NOT HOLD"
            lines.append(f"- **{mark}**: {c['statement']} {c['detail']}")
        lines.append("")
    return "\n".join(lines)


def _json_default(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def write_summary(summary: Mapping, out_dir, extra: Optional[Mapping] = None) -> tuple:
    """Write summary.json and summary.md into out_dir (atomically); returns both paths."""
    out_dir = Path(out_dir)
    data = dict(summary)
    if extra:
        data["run"] = dict(extra)
    pj = atomic_write_bytes(out_dir / "summary.json",
                            (json.dumps(data, indent=2, default=_json_default) + "\n").encode())
    pm = atomic_write_bytes(out_dir / "summary.md",
                            (summary_markdown(summary, extra) + "\n").encode())
    return pj, pm


# ---------------------------------------------------------------------------- figures

@dataclass
class Line:
    """One line as drawn: read back from the matplotlib artist after plotting."""

    label: str
    kind: str  # "fmu", "closed_form" or "reference"
    mount: Optional[str]
    params: dict
    x: np.ndarray
    y: np.ndarray


@dataclass
class Figure:
    name: str
    path: Optional[Path]
    title: str
    lines: list = field(default_factory=list)

    def data(self, kind: str) -> list:
        return [ln for ln in self.lines if ln.kind == kind]


def _colors(n):
    from matplotlib import colormaps
    if n <= 10:
        cmap = colormaps["tab10"]
        return [cmap(i) for i in range(n)]
    cmap = colormaps["viridis"]
    return [cmap(i / max(n - 1, 1)) for i in range(n)]


def _varying(curves: Sequence[Curve]) -> list:
    names = []
    for n in dict.fromkeys(n for c in curves for n in c.params):
        vals = {c.params.get(n) for c in curves}
        if len(vals) > 1:
            names.append(n)
    return names


def plot_curves(curves: Sequence[Curve], path, title: str, labels: Optional[Sequence[str]] = None,
                subtitle: Optional[str] = None) -> Figure:
    """Draw |T| of `curves` (FMU solid with markers, closed form dashed) on log-log axes
    and save a PNG at `path` (None: draw only). Returns the Figure with every line's data
    as plotted."""
    from matplotlib.figure import Figure as MplFigure

    if not curves:
        raise ValueError("nothing to plot")
    if labels is None:
        vary = _varying(curves)
        mounts = {c.mount for c in curves}
        labels = []
        for c in curves:
            parts = ([c.mount] if len(mounts) > 1 else []) + (
                [param_text(c.params, vary)] if vary else [])
            labels.append(", ".join(parts) or c.mount)
    fig = MplFigure(figsize=(7.5, 5.0), dpi=120)
    ax = fig.add_subplot(1, 1, 1)
    out = Figure(name=Path(path).stem if path else title, path=Path(path) if path else None,
                 title=title)
    drawn = []
    for i, (c, lab, col) in enumerate(zip(curves, labels, _colors(len(curves)))):
        every = max(1, c.frequency_hz.size // 25)
        (ln,) = ax.plot(c.frequency_hz, c.magnitude, "-", color=col, lw=2.4, marker="o",
                        ms=3.5, markevery=(i % every, every),
                        label=lab)
        drawn.append((ln, "fmu", c, ln.get_label()))
    with_cf = [c for c in curves if np.all(np.isfinite(c.closed_form_magnitude))]
    for i, c in enumerate(with_cf):
        (ln,) = ax.plot(c.frequency_hz, c.closed_form_magnitude, "--", color="black", lw=1.0,
                        label="closed form" if i == 0 else "_closed form")
        drawn.append((ln, "closed_form", c, "closed form"))
    fmin = min(float(c.frequency_hz[0]) for c in curves)
    fmax = max(float(c.frequency_hz[-1]) for c in curves)
    (ref,) = ax.plot([fmin, fmax], [1.0, 1.0], ":", color="0.5", lw=1.0, label="|T| = 1")
    drawn.append((ref, "reference", None, "|T| = 1"))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(fmin, fmax)
    ax.set_xlabel("Frequency f (Hz)")
    ax.set_ylabel("Transmissibility |T| = |X/Y| (–, log scale)")
    how = sorted({f"{c.method}, {c.assembly}" for c in curves})
    no_cf = sorted({c.mount for c in curves} - {c.mount for c in with_cf})
    lines = [title] + ([subtitle] if subtitle else []) + [
        f"FMU result ({'; '.join(how)}): solid with markers; "
        + ("closed form: dashed" if with_cf else "")
        + ("; " if with_cf and no_cf else "")
        + (f"no closed form: {', '.join(no_cf)} {'is' if len(no_cf) == 1 else 'are'} not "
           "linear" if no_cf else "")]
    ax.set_title("\n".join(lines), fontsize=9.5)
    ax.grid(True, which="major", alpha=0.4)
    ax.grid(True, which="minor", alpha=0.15)
    ax.legend(fontsize=7 if len(curves) <= 8 else 6, loc="lower left",
              ncol=1 if len(curves) <= 8 else 2)
    fig.subplots_adjust(left=0.11, right=0.975, bottom=0.1, top=0.86)  # tight_layout: 2x slower
    for ln, kind, c, lab in drawn:
        out.lines.append(Line(lab, kind, c.mount if c else None, dict(c.params) if c else {},
                              np.asarray(ln.get_xdata(), float), np.asarray(ln.get_ydata(), float)))
    if path is not None:
        buf = io.BytesIO()
        fig.savefig(buf, format="png")
        atomic_write_bytes(path, buf.getvalue())
    return out


#: The article's figures: name -> (title, [(mount, params)], label per curve).
ARTICLE_FIGURES = {
    "fig2a_parallel": ("Figure 2(a): parallel mount, T1 for C = 400, 1000, 2000 N·s/m",
                       [("parallel", dict(C=c, **_T1)) for c in (400.0, 1000.0, 2000.0)],
                       [f"C = {c} N·s/m" for c in (400, 1000, 2000)]),
    "fig2b_series": ("Figure 2(b): series mount, T2 for C = 400, 1000, 2000 N·s/m",
                     [("series", dict(C=c, **_T1)) for c in (400.0, 1000.0, 2000.0)],
                     [f"C = {c} N·s/m" for c in (400, 1000, 2000)]),
    "fig3_parallel_vs_series": ("Figure 3: parallel against series mount, C = 1000 N·s/m",
                                [("parallel", dict(C=1000.0, **_T1)),
                                 ("series", dict(C=1000.0, **_T1))],
                                ["parallel (T1)", "series (T2)"]),
    "fig5a_typeI": ("Figure 5(a): extended series type I, Cd = 200, 1000, 2000 N·s/m",
                    [("typeI", dict(Cd=c, **_T2)) for c in (200.0, 1000.0, 2000.0)],
                    [f"Cd = {c} N·s/m" for c in (200, 1000, 2000)]),
    "fig5b_typeII": ("Figure 5(b): extended series type II, Kd = 1600, 8000, 16000 N/m",
                     [("typeII", dict(Kd=k, **_T2)) for k in (1600.0, 8000.0, 16000.0)],
                     [f"Kd = {k} N/m" for k in (1600, 8000, 16000)]),
}


def _pick(curves, mount, params):
    for c in curves:
        if c.matches(mount, **params):
            return c
    return None


def _article_plan(curves: Sequence[Curve], out_dir) -> dict:
    """name -> the `plot_curves` arguments of each article figure whose curves were all
    swept."""
    out = {}
    for name, (title, want, labels) in ARTICLE_FIGURES.items():
        picked = [_pick(curves, m, p) for m, p in want]
        if not all(picked):
            continue
        fixed = "M = 250 kg, K = 16000 N/m" + (", C = 1000 N·s/m" if name.startswith("fig5") else "")
        out[name] = (picked, Path(out_dir) / f"{name}.png" if out_dir else None, title,
                     labels, fixed)
    return out


def _mount_plan(curves: Sequence[Curve], out_dir, mounts: Optional[Iterable[str]] = None) -> dict:
    """name -> the `plot_curves` arguments of one figure per mount with all its curves."""
    out = {}
    order = []
    for c in curves:
        if c.mount not in order:
            order.append(c.mount)
    for m in order:
        if mounts is not None and m not in mounts:
            continue
        sel = [c for c in curves if c.mount == m]
        vary = _varying(sel)
        fixed = [n for n in sel[0].params if n not in vary]
        eq = cf.ARTICLE_EQUATION_NUMBERS.get(m)
        title = f"Transmissibility of the {m} mount" + (f" (article {eq})" if eq else "")
        sub = param_text(sel[0].params, fixed)
        name = f"transmissibility_{m}"
        out[name] = (sel, Path(out_dir) / f"{name}.png" if out_dir else None, title, None, sub)
    return out


def figure_plan(curves: Sequence[Curve], out_dir) -> dict:
    """name -> the `plot_curves` arguments of every figure `write_figures` draws: the
    article's figures where their curves are present; a per-mount figure for every mount
    whose curves are not exactly one article figure's set."""
    plan = _article_plan(curves, out_dir)
    covered = set()
    for picked, *_ in plan.values():
        ms = {c.mount for c in picked}
        if len(ms) == 1:
            covered |= {id(c) for c in curves if c.mount in ms
                        and any(c.matches(c.mount, **p.params) for p in picked)}
    rest = []
    for m in dict.fromkeys(c.mount for c in curves):
        sel = [c for c in curves if c.mount == m]
        if not all(id(c) in covered for c in sel):
            rest.append(m)
    plan.update(_mount_plan(curves, out_dir, rest))
    return plan


def draw_figures(plan: Mapping, executor=None) -> dict:
    """The figures of a `figure_plan`, drawn and (with a path) written as PNG: name ->
    Figure.  `executor`: a concurrent.futures executor to draw them on side by side (a
    figure takes 0.2 s, most of it matplotlib laying out the log axes' ticks); None
    draws them here one after the other."""
    if executor is None:
        return {name: plot_curves(*args) for name, args in plan.items()}
    futures = {name: executor.submit(plot_curves, *args) for name, args in plan.items()}
    return {name: f.result() for name, f in futures.items()}


def article_figures(curves: Sequence[Curve], out_dir) -> dict:
    """The article's Figures 2a, 2b, 3, 5a, 5b, each drawn when all its curves were swept."""
    return draw_figures(_article_plan(curves, out_dir))


def mount_figures(curves: Sequence[Curve], out_dir, mounts: Optional[Iterable[str]] = None) -> dict:
    """One figure per mount with all of its curves."""
    return draw_figures(_mount_plan(curves, out_dir, mounts))


def write_figures(curves: Sequence[Curve], out_dir) -> dict:
    """The figures of `figure_plan`, drawn and (with `out_dir`) written as PNG."""
    return draw_figures(figure_plan(curves, out_dir))
