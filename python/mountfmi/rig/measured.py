"""Measured transmissibilities in and out: CSV and Universal File Format dataset 58.

Both readers return an `estimate.FRF` (complex response, optional coherence, s_real),
the type every estimator of the project returns, so `mountfmi.rig.fit` takes a file and a
virtual test alike.

CSV (`read_csv`, `write_csv`)
    Lines starting with '#' are comments; '# key: value' lines before the header are
    metadata (write_csv puts s_real there; read_csv reads it back). Delimiter: comma,
    semicolon or tab (detected). Columns are found by name, case-insensitively:
        frequency  frequency_hz | frequency | freq | f | hz
        magnitude  magnitude | mag | abs | amplitude  (linear)   or  magnitude_db | db
        phase      phase_deg | phase | angle (degrees)           or  phase_rad
        coherence  coherence | coh | gamma2     (optional; an empty column = none)
    or real | re and imag | im instead of magnitude and phase. Without a header line the
    columns are frequency, magnitude, phase in degrees[, coherence]. Other columns are
    ignored (e.g. the model columns of `python -m mountfmi rig`, the validity and the
    text column warning of `python -m mountfmi run`, which `fit` reports).

UFF 58 (`read_uff`, `write_uff`, through pyuff)
    The format LMS/Siemens Test.Lab exports. The transmissibility is the first dataset
    of function type 4 (frequency response function) or 5 (transmissibility) with
    complex ordinates and a frequency abscissa (specific data type 18, or 0 unknown);
    select another with index= or by rsp_node / ref_node. Its coherence is the dataset
    of function type 6 with the same response/reference DOFs and frequencies, if any.
    Uneven abscissae are supported. Test.Lab writes acceleration/acceleration
    transmissibilities as type 4 with ordinate and denominator both acceleration
    (specific data type 12); write_uff does the same (pyuff cannot write type 5),
    ASCII by default, and stores s_real in ID line 5 ("s_real=...").
"""
from __future__ import annotations

import csv
import io
import os
import re
from pathlib import Path
from typing import Mapping, Optional

import numpy as np

from ..atomic import atomic_path
from ..closedform import magnitude_phase
from ..estimate import FRF

__all__ = ["MissingDependency", "read_csv", "write_csv", "read_uff", "write_uff", "read",
           "unwrapped_phase_deg"]


class MissingDependency(ImportError):
    """pyuff is needed for UFF files: pip install pyuff (in the project's test extra)."""


_FREQ = ("frequency_hz", "frequency", "freq", "f", "hz", "frequency [hz]", "frequency(hz)")
_MAG = ("magnitude", "mag", "abs", "amplitude", "transmissibility", "|t|")
_MAG_DB = ("magnitude_db", "db", "mag_db", "magnitude [db]")
_PH_DEG = ("phase_deg", "phase", "angle", "phase [deg]", "phase(deg)", "angle_deg")
_PH_RAD = ("phase_rad", "angle_rad", "phase [rad]")
_COH = ("coherence", "coh", "gamma2", "gamma^2", "coherence [-]")
_RE = ("real", "re", "real_part")
_IM = ("imag", "im", "imaginary", "imag_part")


def unwrapped_phase_deg(response) -> np.ndarray:
    """Phase in degrees, unwrapped along frequency (closedform.magnitude_phase)."""
    return magnitude_phase(np.asarray(response, complex))[1]


def _norm(name: str) -> str:
    return name.strip().strip('"').strip().lower()


def _find(header, names):
    for i, h in enumerate(header):
        if h in names:
            return i
    return None


def _check_frf(f, H, coh, where: str):
    if f.size < 1:
        raise ValueError(f"{where}: no data rows")
    if not np.all(np.isfinite(f)) or not np.all(np.isfinite(H)):
        raise ValueError(f"{where}: frequency or response is not finite in some rows")
    if np.any(f < 0):
        raise ValueError(f"{where}: negative frequencies")
    if np.any(np.diff(f) <= 0):
        raise ValueError(f"{where}: frequencies must be strictly increasing")
    if coh is not None:
        if not np.all(np.isfinite(coh)):
            raise ValueError(f"{where}: coherence is not finite in some rows")
        if np.any(coh < -1e-9) or np.any(coh > 1 + 1e-9):
            raise ValueError(f"{where}: coherence outside [0, 1]")
        coh = np.clip(coh, 0.0, 1.0)
    return coh


def read_csv(path, s_real: Optional[float] = None) -> FRF:
    """A measured transmissibility from a CSV file (see the module docstring).

    s_real: override the window shift stored in the file's '# s_real:' line (default 0).
    Raises ValueError naming the file and what is wrong.
    """
    path = Path(path)
    text = path.read_text(encoding="utf-8-sig")
    meta, lines = {}, []
    for ln in text.splitlines():
        st = ln.strip()
        if not st:
            continue
        if st.startswith("#"):
            m = re.match(r"#\s*([A-Za-z_][\w ]*?)\s*[:=]\s*(.*)$", st)
            if m and not lines:
                meta[m.group(1).strip().lower()] = m.group(2).strip()
            continue
        lines.append(st)
    if not lines:
        raise ValueError(f"{path.name}: no data")
    try:
        dialect = csv.Sniffer().sniff(lines[0], delimiters=",;\t")
        delim = dialect.delimiter
    except csv.Error:
        delim = "," if "," in lines[0] else (";" if ";" in lines[0] else None)
    rows = [r for r in csv.reader(lines, delimiter=delim)] if delim else [ln.split() for ln in lines]
    first = rows[0]

    def isnum(x):
        try:
            float(x)
            return True
        except ValueError:
            return False

    if all(isnum(x) for x in first if x.strip()):
        header = None
        data_rows = rows
    else:
        header = [_norm(h) for h in first]
        data_rows = rows[1:]
    text_cols = set() if header is None else {i for i, h in enumerate(header)
                                              if h == "warning"}   # run's codes: text
    try:
        data = np.array([[float(x) for x in r if x.strip() != ""] if header is None
                         else [float(x) if x.strip() and i not in text_cols else np.nan
                               for i, x in enumerate(r)]
                         for r in data_rows], dtype=float)
    except ValueError as exc:
        raise ValueError(f"{path.name}: a data row is not numeric ({exc})") from None
    if data.ndim != 2 or data.shape[0] == 0:
        raise ValueError(f"{path.name}: rows of unequal length or no data rows")
    if header is None:
        if data.shape[1] < 3:
            raise ValueError(f"{path.name}: need at least 3 columns (frequency, magnitude, "
                             "phase in degrees[, coherence])")
        f, mag, ph = data[:, 0], data[:, 1], np.radians(data[:, 2])
        H = mag * np.exp(1j * ph)
        coh = data[:, 3] if data.shape[1] > 3 else None
    else:
        if data.shape[1] != len(header):
            raise ValueError(f"{path.name}: {data.shape[1]} values a row for "
                             f"{len(header)} header columns")
        i_f = _find(header, _FREQ)
        if i_f is None:
            raise ValueError(f"{path.name}: no frequency column (header {first})")
        f = data[:, i_f]
        i_re, i_im = _find(header, _RE), _find(header, _IM)
        i_m, i_db = _find(header, _MAG), _find(header, _MAG_DB)
        i_pd, i_pr = _find(header, _PH_DEG), _find(header, _PH_RAD)
        if i_m is not None or i_db is not None:
            mag = data[:, i_m] if i_m is not None else 10 ** (data[:, i_db] / 20)
            if i_pd is not None:
                ph = np.radians(data[:, i_pd])
            elif i_pr is not None:
                ph = data[:, i_pr]
            else:
                raise ValueError(f"{path.name}: no phase column (phase_deg or phase_rad); "
                                 "the fit needs the complex transmissibility")
            H = mag * np.exp(1j * ph)
        elif i_re is not None and i_im is not None:
            H = data[:, i_re] + 1j * data[:, i_im]
        else:
            raise ValueError(f"{path.name}: no magnitude (or real/imag) column "
                             f"(header {first})")
        i_c = _find(header, _COH)
        coh = data[:, i_c] if i_c is not None else None
        if coh is not None and np.all(np.isnan(coh)):
            coh = None   # an empty column (`run --method linearize`): no coherence
    coh = _check_frf(f, H, coh, path.name)
    if s_real is None:
        try:
            s_real = float(meta.get("s_real", 0.0))
        except ValueError:
            raise ValueError(f"{path.name}: '# s_real:' is not a number") from None
    return FRF(f, H, coh, f"measured ({path.name})", None, float(s_real))


def _atomic_write(path: Path, write) -> None:
    with atomic_path(path, mkdir=True) as tmp:
        write(tmp)


def write_csv(path, frf: FRF, extra: Optional[Mapping[str, np.ndarray]] = None,
              meta: Optional[Mapping[str, object]] = None) -> None:
    """frequency_hz, magnitude, phase_deg[, coherence][, extra columns] with 12 digits;
    s_real and meta as '# key: value' lines first. Written atomically."""
    f = np.asarray(frf.frequency_hz, float)
    H = np.asarray(frf.response, complex)
    cols = {"frequency_hz": f, "magnitude": np.abs(H), "phase_deg": unwrapped_phase_deg(H)}
    if frf.coherence is not None:
        cols["coherence"] = np.asarray(frf.coherence, float)
    for k, v in (extra or {}).items():
        v = np.asarray(v, float)
        if v.shape != f.shape:
            raise ValueError(f"extra column {k!r} has {v.size} values for {f.size} frequencies")
        cols[k] = v
    lines = [f"# s_real: {frf.s_real!r}"]
    if frf.method:
        lines.append(f"# method: {frf.method}")
    for k, v in (meta or {}).items():
        lines.append(f"# {k}: {v}")
    buf = io.StringIO()
    buf.write("\n".join(lines) + "\n")
    buf.write(",".join(cols) + "\n")
    table = np.column_stack(list(cols.values()))
    for row in table:
        buf.write(",".join(f"{x:.12g}" for x in row) + "\n")

    def write(tmp):
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(buf.getvalue())
    _atomic_write(Path(path), write)


def _pyuff():
    try:
        import pyuff
    except ImportError:
        raise MissingDependency("reading and writing UFF files needs pyuff: "
                                "pip install pyuff") from None
    return pyuff


def _uff_abscissa(d) -> np.ndarray:
    x = np.asarray(d.get("x"), float)
    return x


def read_uff(path, index: Optional[int] = None, rsp_node: Optional[int] = None,
             ref_node: Optional[int] = None, s_real: Optional[float] = None) -> FRF:
    """A transmissibility (+ coherence) from a UFF file's dataset 58 (see module docstring).

    index: position of the dataset among the file's datasets (0-based); else the first
    type 4/5 dataset (matching rsp_node / ref_node when given).
    """
    pyuff = _pyuff()
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path} not found")
    try:
        uff = pyuff.UFF(str(path))
        types = list(uff.get_set_types())
        sets = uff.read_sets() if types else []
    except Exception as exc:
        raise ValueError(f"{path.name}: not a readable UFF file ({str(exc).splitlines()[0] if str(exc) else type(exc).__name__})") from None
    if isinstance(sets, dict):
        sets = [sets]
    if not sets:
        raise ValueError(f"{path.name}: no datasets")
    if index is not None:
        if not (0 <= index < len(sets)):
            raise ValueError(f"{path.name}: index {index} out of range (0..{len(sets) - 1})")
        cand = [(index, sets[index])]
        if cand[0][1].get("type") != 58:
            raise ValueError(f"{path.name}: dataset {index} is of type "
                             f"{cand[0][1].get('type')}, not 58")
    else:
        cand = [(i, d) for i, d in enumerate(sets)
                if d.get("type") == 58 and d.get("func_type") in (4, 5)
                and (rsp_node is None or d.get("rsp_node") == rsp_node)
                and (ref_node is None or d.get("ref_node") == ref_node)]
        if not cand:
            kinds = sorted({(d.get("type"), d.get("func_type")) for d in sets}, key=str)
            raise ValueError(f"{path.name}: no dataset 58 of function type 4 (FRF) or 5 "
                             f"(transmissibility){' for the given nodes' if rsp_node or ref_node else ''}; "
                             f"found (type, function type) {kinds}")
    i, d = cand[0]
    if d.get("func_type") not in (4, 5):
        raise ValueError(f"{path.name}: dataset {i} has function type {d.get('func_type')}, "
                         "expected 4 (FRF) or 5 (transmissibility)")
    if d.get("abscissa_spec_data_type", 18) not in (18, 0):
        raise ValueError(f"{path.name}: dataset {i} abscissa is not frequency (specific data "
                         f"type {d.get('abscissa_spec_data_type')}, expected 18)")
    H = np.asarray(d.get("data"))
    if not np.iscomplexobj(H):
        raise ValueError(f"{path.name}: dataset {i} holds real values (ordinate data type "
                         f"{d.get('ord_data_type')}); export the complex transmissibility")
    H = H.astype(complex)
    f = _uff_abscissa(d)
    coh = None
    for d2 in sets:
        if (d2.get("type") == 58 and d2.get("func_type") == 6
                and d2.get("rsp_node") == d.get("rsp_node") and d2.get("ref_node") == d.get("ref_node")
                and d2.get("rsp_dir") == d.get("rsp_dir") and d2.get("ref_dir") == d.get("ref_dir")):
            x2 = _uff_abscissa(d2)
            if x2.shape == f.shape and np.allclose(x2, f, rtol=1e-9, atol=1e-12):
                coh = np.asarray(d2["data"]).real.astype(float)
                break
    coh = _check_frf(f, H, coh, f"{path.name} dataset {i}")
    if s_real is None:
        s_real = 0.0
        for key in ("id5", "id4", "id3", "id2"):
            m = re.search(r"s_real\s*=\s*([-+0-9.eE]+)", str(d.get(key, "")))
            if m:
                s_real = float(m.group(1))
                break
    name = str(d.get("id1", "")).strip()
    return FRF(f, H, coh, f"measured ({path.name}{': ' + name if name and name != 'NONE' else ''})",
               None, float(s_real))


def write_uff(path, frf: FRF, rsp_node: int = 2, ref_node: int = 1, direction: int = 3,
              name: str = "transmissibility", binary: Optional[bool] = None) -> None:
    """The FRF (function type 4, acceleration / acceleration) and its coherence (type 6)
    as UFF datasets 58, response DOF rsp_node:+Z (plate), reference ref_node:+Z (base).
    binary None: ASCII for an even frequency grid, binary (58b, doubles) for an uneven
    one, whose abscissae pyuff's ASCII format would round to 6 digits. Replaces the file;
    written atomically."""
    pyuff = _pyuff()
    f = np.asarray(frf.frequency_hz, float)
    H = np.asarray(frf.response, complex)
    df = np.diff(f)
    even = f.size > 1 and np.allclose(df, df[0], rtol=1e-9, atol=0)
    if binary is None:
        binary = not even
    common = dict(binary=1 if binary else 0, rsp_node=int(rsp_node), rsp_dir=int(direction),
                  ref_node=int(ref_node), ref_dir=int(direction), x=f,
                  rsp_ent_name="plate", ref_ent_name="base",
                  abscissa_spacing=1 if even else 0, abscissa_spec_data_type=18,
                  abscissa_axis_units_lab="Hz")
    sets = [pyuff.prepare_58(func_type=4, data=H, id1=name[:80], id2=(frf.method or "NONE")[:80],
                             id5=f"s_real={frf.s_real!r}", ordinate_spec_data_type=12,
                             orddenom_spec_data_type=12, **common)]
    if frf.coherence is not None:
        sets.append(pyuff.prepare_58(func_type=6, data=np.asarray(frf.coherence, float),
                                     id1=f"{name} coherence"[:80], ordinate_spec_data_type=0,
                                     orddenom_spec_data_type=0, **common))

    def write(tmp):
        os.unlink(tmp)    # pyuff appends to an existing file
        pyuff.UFF(tmp).write_sets(sets, mode="add")
    _atomic_write(Path(path), write)


def read(path, **kw) -> FRF:
    """read_uff for .uff/.unv/.uf, else read_csv."""
    suffix = Path(path).suffix.lower()
    if suffix in (".uff", ".unv", ".uf", ".58"):
        return read_uff(path, **kw)
    return read_csv(path, **kw)
