"""The result of one experiment: a transmissibility curve, its reference and how it was
obtained, with the CSV every verb writes."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

import numpy as np

from ..atomic import atomic_path
from .. import closedform as cf

CSV_COLUMNS = ("frequency_hz", "magnitude", "phase_deg", "coherence",
               "closed_form_magnitude", "closed_form_phase_deg", "validity", "warning")
#: validity: the method's own estimate of |T / T_true - 1| at that frequency, from the data
#: alone (methods.VALIDITY says from what; empty where the method has none); warning: a
#: short code where validity exceeds the method's stated tolerance (methods.TOLERANCE),
#: empty otherwise.


def _phase_deg(T):
    return cf.magnitude_phase(np.asarray(T, complex))[1]


@dataclass(eq=False)
class TransmissibilityResult:
    """One transmissibility curve T = X_body / Y_base and how it was obtained.

    frequency_hz: where T was estimated (multisine: the excited lines, see methods).
    closed_form: the reference at the same frequencies, the exact T(s) the exporter
    derived from the mount's equations (info["closed_form_source"] says which FMU's);
    None for a mount whose equations are not linear (info["no_closed_form"] says so, and
    the CSV's closed_form_* cells are empty). info: method details, timings ("seconds"),
    settling, warnings (info["warnings"]: sentences, one a problem).
    validity: per frequency, the method's estimate of its own relative error (NaN where
    it has none); warning: per frequency, "" or the code of the measure above the stated
    tolerance (see methods.judge).
    """
    mount: str
    params: dict
    method: str
    assembly: str
    frequency_hz: np.ndarray
    response: np.ndarray
    coherence: Optional[np.ndarray] = None
    closed_form: Optional[np.ndarray] = None
    info: dict = field(default_factory=dict)
    validity: Optional[np.ndarray] = None
    warning: Optional[list] = None

    @property
    def warnings(self) -> list:
        """The sentences of info["warnings"] (empty: nothing found wrong)."""
        return list(self.info.get("warnings", []))

    @property
    def magnitude(self) -> np.ndarray:
        return np.abs(self.response)

    @property
    def phase_deg(self) -> np.ndarray:
        """Phase in degrees, continuous along frequency from (-180, 180] at the first."""
        return _phase_deg(self.response)

    @property
    def closed_form_magnitude(self):
        return None if self.closed_form is None else np.abs(self.closed_form)

    @property
    def closed_form_phase_deg(self):
        return None if self.closed_form is None else _phase_deg(self.closed_form)

    @property
    def magnitude_error(self):
        """Relative magnitude error |T| / |T_ref| - 1 (signed), per frequency."""
        if self.closed_form is None:
            return None
        return np.abs(self.response) / np.abs(self.closed_form) - 1.0

    @property
    def phase_error_deg(self):
        """Phase error in degrees, angle(T / T_ref): free of unwrapping ambiguity."""
        if self.closed_form is None:
            return None
        return np.degrees(np.angle(self.response / self.closed_form))

    @property
    def max_magnitude_error(self):
        e = self.magnitude_error
        return None if e is None else float(np.max(np.abs(e)))

    @property
    def max_phase_error_deg(self):
        e = self.phase_error_deg
        return None if e is None else float(np.max(np.abs(e)))

    def rows(self) -> list:
        """One dict a frequency with the CSV_COLUMNS (None where not available)."""
        mag, ph = self.magnitude, self.phase_deg
        cm, cp = self.closed_form_magnitude, self.closed_form_phase_deg
        coh = self.coherence
        val, warn = self.validity, self.warning
        out = []
        for i, f in enumerate(self.frequency_hz):
            out.append({
                "frequency_hz": float(f),
                "magnitude": float(mag[i]),
                "phase_deg": float(ph[i]),
                "coherence": None if coh is None else float(coh[i]),
                "closed_form_magnitude": None if cm is None else float(cm[i]),
                "closed_form_phase_deg": None if cp is None else float(cp[i]),
                "validity": (None if val is None or not np.isfinite(val[i])
                             else float(val[i])),
                "warning": "" if warn is None else warn[i],
            })
        return out

    def write_csv(self, path) -> None:
        """Write rows() as CSV atomically (temporary file in the same folder, then
        os.replace): a reader never sees a half-written file."""
        path = Path(path)
        with atomic_path(path) as tmp:
            with open(tmp, "w", newline="") as fh:
                fh.write(",".join(CSV_COLUMNS) + "\n")
                for row in self.rows():
                    fh.write(",".join("" if row[c] is None else
                                      row[c] if isinstance(row[c], str) else repr(row[c])
                                      for c in CSV_COLUMNS) + "\n")
