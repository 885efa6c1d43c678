"""What an experiment can be asked for, checked before any FMU is opened.

The assemblies and methods, the FMU folders (FMI 2 and 3), the mount parameters
(mountfmi.parameters, the one check, over the catalogue's tables) and the frequency grid
and NAME=VALUE syntax of the command line: a bad request fails here with a message naming
what is wrong, not deep inside a driver. The mounts, and which FMU files each one uses,
are the catalogue's (mountfmi.mounts): nothing here lists them.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

import numpy as np

from .. import mounts, parameters

METHODS = ("linearize", "stepped-sine", "multisine", "chirp", "impulse", "random", "record")
#: methods whose base motion is the user's record (option base_record), not a signal
#: the method makes: a sweep's tasks, which carry none, cannot run them
RECORD_METHODS = ("record",)
ASSEMBLIES = tuple(mounts.ASSEMBLY_ROLES)   # monolithic, stitched, stitched-external


def default_fmu_dir() -> Path:
    """The project's FMUs (MOUNTFMI_FMU_DIR overrides): mounts.default_fmu_dir()."""
    return mounts.default_fmu_dir()


def validate_params(mount: str, params: Optional[dict] = None, fmu_dir=None) -> dict:
    """Defaults (the FMUs' start values) filled in; names and values checked against the
    catalogue's table of the mount (mountfmi.parameters.check).

    ValueError naming the mount or the offending parameter: unknown mount (with the
    known ones), a name the mount does not use, a value that is not a finite number
    inside the FMU's declared range (> 0 for the elements the FMUs declare min = 0).
    """
    return parameters.check(mount, params, fmu_dir=fmu_dir)


def parse_freq(text: str) -> np.ndarray:
    """'START:STOP:N:log|lin' -> N frequencies in Hz (log: geometric, lin: uniform).

    '10' alone is one frequency. ValueError with a message saying what is wrong.
    """
    if not isinstance(text, str) or not text.strip():
        raise ValueError("--freq must look like START:STOP:N:log (e.g. 0.1:100:200:log)")
    parts = text.strip().split(":")
    if len(parts) == 1:
        parts = [parts[0], parts[0], "1", "lin"]
    if len(parts) == 3:
        parts.append("log")
    if len(parts) != 4:
        raise ValueError(f"--freq {text!r}: expected START:STOP:N:log|lin, e.g. 0.1:100:200:log")
    try:
        start, stop = float(parts[0]), float(parts[1])
    except ValueError:
        raise ValueError(f"--freq {text!r}: START and STOP must be numbers in Hz") from None
    try:
        n = int(parts[2])
    except ValueError:
        raise ValueError(f"--freq {text!r}: N must be a whole number of points") from None
    spacing = parts[3].strip().lower()
    if spacing not in ("log", "lin"):
        raise ValueError(f"--freq {text!r}: spacing must be 'log' or 'lin', not {parts[3]!r}")
    if not (math.isfinite(start) and math.isfinite(stop)) or start <= 0:
        raise ValueError(f"--freq {text!r}: START must be a finite frequency > 0 Hz")
    if n < 1:
        raise ValueError(f"--freq {text!r}: N must be >= 1")
    if n == 1:
        if stop != start:
            raise ValueError(f"--freq {text!r}: one point needs START = STOP")
        return np.array([start])
    if not stop > start:
        raise ValueError(f"--freq {text!r}: STOP must be greater than START")
    return np.geomspace(start, stop, n) if spacing == "log" else np.linspace(start, stop, n)


def parse_set(items) -> dict:
    """['K=16000', 'C=1e3'] -> {'K': 16000.0, 'C': 1000.0}; ValueError if malformed."""
    out = {}
    for item in items or []:
        if not isinstance(item, str) or "=" not in item:
            raise ValueError(f"--set {item!r}: expected NAME=VALUE, e.g. --set K=16000")
        name, _, value = item.partition("=")
        name, value = name.strip(), value.strip()
        if not name or not name.isidentifier():
            raise ValueError(f"--set {item!r}: {name!r} is not a parameter name")
        try:
            v = float(value)
        except ValueError:
            raise ValueError(f"--set {item!r}: value {value!r} of {name} is not a number") from None
        if name in out:
            raise ValueError(f"--set {item!r}: parameter {name} is set twice")
        out[name] = v
    return out


FMI_VERSIONS = (2, 3)


def check_fmi(fmi) -> int:
    """2 or 3 (ints, or the strings '2', '3'); ValueError otherwise."""
    if isinstance(fmi, str) and fmi.strip() in ("2", "3"):
        return int(fmi.strip())
    if isinstance(fmi, (int, np.integer)) and not isinstance(fmi, bool) and int(fmi) in FMI_VERSIONS:
        return int(fmi)
    raise ValueError(f"fmi must be 2 or 3 (the FMI version of the FMUs), not {fmi!r}")


def fmu_folder(fmu_dir=None, fmi=2) -> Path:
    """Where the FMUs of FMI version `fmi` are: fmu_dir (default fmus/) for FMI 2, its
    fmi3/ subfolder for FMI 3."""
    root = Path(fmu_dir) if fmu_dir is not None else default_fmu_dir()
    return root / "fmi3" if check_fmi(fmi) == 3 else root
