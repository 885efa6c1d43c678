"""The methods' options: defaults and what each numeric option must be.

Checked once, up front, so a wrong option is a clear ValueError naming it rather than a
crash in the middle of a run. None means "depends on the engine": resolved in
run.transmissibility, where the engine is known.
"""
from __future__ import annotations

import math

import numpy as np

DEFAULTS = {
    # shared
    "tolerance": None,           # FMU integrator rtol, atol = 1e-6 rtol [m] (None:
                                 # 1e-10 direct; 1e-6 master, whose coupling error
                                 # is ~1e-4: a tighter FMU tolerance buys nothing --
                                 # 1e-8 gave the same curves to 3 digits, with the
                                 # mount taking 17 instead of 10 evaluations a step)
    "amplitude": 1e-3,           # base displacement amplitude [m] (per line: total rms)
    "spp": None,                 # samples per period of the highest frequency of a run
                                 # (None: 10 direct; 32 master, whose default
                                 # extrapolation "max" is third order: ~(w h)^3/24;
                                 # 64 master with FMI 3, whose inputs are held)
    "h_limit": None,             # master: absolute cap on the step [s] whatever the
                                 # relaxation of h_max below 1 Hz (None: 0.05 s, the
                                 # coupling's stability: omega_n h = 0.4 at the
                                 # quarter car's 8 rad/s; 0.2 s diverges)
    "h_max": None,               # largest communication step [s] (None: 0.05 direct
                                 # for stepped sine only; 0.016 master, every method,
                                 # relaxed to h_max / f_top below 1 Hz up to h_limit;
                                 # 0.004 master with FMI 3)
    # stepped sine
    "fade_periods": 10.0, "fade_max": 5.0, "check_periods": 3,
    "settle_tol": None,          # None: 1e-6 direct, 1e-5 master
    "fit_periods": 4, "max_time": 400.0, "trend_degree": 3,
    "settle_guess": 0.0,         # master: optional minimum first piece [s] (or 40
                                 # periods); 0: settling judged from the data alone
    # multisine
    "band_ratio": 2.0, "max_periods": 12,
    "conv_tol": None,            # period-to-period change accepted (None: 1e-5 direct,
                                 # 1e-4 master, whose coupling error is ~1e-3 anyway)
    "max_offset": None,          # largest line offset from a requested frequency
                                 # (None: 0.005 direct, 0.01 master)
    "at": "lines",
    # chirp / random (Welch) / impulse
    "bursts": 2, "segments": 4, "record": 30.0, "window": "force", "signal": "blr",
    "road_class": "A", "seed": 0, "decade_bands": 10.0,
    # record: the base motion, a CSV file (time [s], displacement [m]: the BaseTable
    # FMU's format) or an excitation.Table; only for method "record", which needs it
    "base_record": None,
    "chirp_left_max": 0.1,       # chirp: largest response left at the end of a burst's
                                 # quiet tail (relative to its peak) before the method
                                 # refuses (methods.Unsuitable): beyond, the carry-over
                                 # into the next burst dominates the estimate
    # FMI 3 direct driver: FMU steps (inputs held at their means) per communication step
    "substeps": None,            # None: 3
}


#: numeric options and what they must be: "pos" a finite number > 0, "nonneg" >= 0,
#: "int1" an integer >= 1, "int0" an integer >= 0, ">1" a finite number > 1, "rtol" a
#: relative tolerance in (0, MAX_RTOL] (a larger one is no error control: tolerance 10
#: gave 17 % error, 1e300 the body at 2.4e9 m, both "OK")
OPTION_KINDS = {
    "tolerance": "rtol", "amplitude": "pos", "spp": "int1", "h_limit": "pos", "h_max": "pos",
    "fade_periods": "nonneg", "fade_max": "nonneg", "check_periods": "int1",
    "settle_tol": "pos", "fit_periods": "int1", "max_time": "pos", "trend_degree": "int0",
    "settle_guess": "nonneg", "band_ratio": ">1", "max_periods": "int1", "conv_tol": "pos",
    "max_offset": "pos", "bursts": "int1", "segments": "int1", "record": "pos",
    "decade_bands": ">1", "seed": "int0", "chirp_left_max": "pos",
}


MAX_RTOL = 0.1


def check_options(o: dict) -> None:
    """A clear ValueError for a numeric option of the wrong kind (not a crash later)."""
    for key, kind in OPTION_KINDS.items():
        v = o.get(key)
        if v is None:
            continue
        if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
            raise ValueError(f"option {key} must be a number, not {v!r}")
        if not math.isfinite(float(v)):
            raise ValueError(f"option {key} must be finite, not {v!r}")
        if kind.startswith("int") and float(v) != int(v):
            raise ValueError(f"option {key} must be an integer, not {v!r}")
        low_ok = {"pos": v > 0, "nonneg": v >= 0, "int1": v >= 1, "int0": v >= 0,
                  ">1": v > 1, "rtol": 0 < v <= MAX_RTOL}[kind]
        if not low_ok:
            need = {"pos": "> 0", "nonneg": ">= 0", "int1": ">= 1", "int0": ">= 0",
                    ">1": "> 1", "rtol": f"> 0 and <= {MAX_RTOL:g}"}[kind]
            raise ValueError(f"option {key} must be {need}, not {v!r}")
