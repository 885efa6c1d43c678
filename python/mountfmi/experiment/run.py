"""transmissibility(): one experiment end to end.

Check the request, resolve the options that depend on the engine, build the engine, run
the method, attach the reference (the exact transfer function the catalogue holds for
the mount; none for a mount whose equations are not linear, and info says so).
"""
from __future__ import annotations

import time
from typing import Optional

import numpy as np

from .engines import make_engine
from .methods import (RUNNERS, judge, linearize_monolithic, linearize_stitched, reference,
                      tolerance_of)
from .options import DEFAULTS, check_options
from .. import mounts
from .request import (ASSEMBLIES, METHODS, RECORD_METHODS, check_fmi, fmu_folder,
                      validate_params)
from .result import TransmissibilityResult

#: decade_bands of the random method on the stitched assembly (see below)
STITCHED_RANDOM_BANDS = 1.5


def transmissibility(mount: str, freq_hz, params: Optional[dict] = None,
                     method: str = "multisine", assembly: str = "monolithic",
                     fmu_dir=None, fmi=2, **options) -> TransmissibilityResult:
    """T = X_body / Y_base of one mount over freq_hz by one method on one assembly.

    mount: one of the catalogue's (mountfmi.mounts.names(fmu_dir)). params: its
    parameters (defaults: the FMUs' start values; names and ranges checked against the
    catalogue's table of the mount). options (all optional): tolerance (FMU rtol; 1e-10 direct,
    1e-6 master), spp (samples per period of the highest frequency of a run; 10 direct,
    32 master), h_max, h_limit, amplitude [m]; engine ("direct" for monolithic,
    "master"); master={...} passed to cosim.Master (e.g. algorithm, extrapolation --
    "max" by default here --, kernel); stepped sine: settle_tol, check_periods,
    fit_periods, fade_periods, fade_max, settle_guess, max_time; multisine: band_ratio, max_offset,
    conv_tol, max_periods, at ("lines" | "requested"); chirp: bursts; random: segments,
    signal ("blr" | "iso8608"), road_class, seed; impulse: record [s], window; record:
    base_record (a CSV file of time [s], displacement [m], or an excitation.Table: T
    under that base motion by Welch H1), segments.

    fmi: 2 (default) or 3: the FMI version of the FMUs; FMI 3 FMUs are taken from the
    fmi3/ subfolder of fmu_dir (default fmus/fmi3). FMI 3 Co-Simulation holds inputs
    over a step (no input derivatives): the direct driver then makes `substeps` (3)
    held-input FMU steps a communication step, inputs at their exact step means; the
    master passes no signal or coupling derivatives to FMI 3 FMUs but holds their inputs
    at step means (second-order coupling; 64 samples a period, h_max 4 ms by default).
    info["fmi"] says which.
    """
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; expected one of {', '.join(METHODS)}")
    if assembly not in ASSEMBLIES:
        raise ValueError(f"unknown assembly {assembly!r}; expected one of {', '.join(ASSEMBLIES)}")
    fmi = check_fmi(fmi)
    fmu_dir = fmu_folder(fmu_dir, fmi)
    p = validate_params(mount, params, fmu_dir if fmu_dir.is_dir() else None)
    freqs = np.atleast_1d(np.asarray(freq_hz, dtype=float))
    if freqs.ndim != 1 or freqs.size == 0:
        raise ValueError("freq_hz must be a non-empty 1-D sequence of frequencies")
    if not np.all(np.isfinite(freqs)) or np.any(freqs <= 0):
        raise ValueError("frequencies must be finite and > 0 Hz")
    if np.any(np.diff(freqs) <= 0):
        raise ValueError("frequencies must be strictly increasing")
    if not fmu_dir.is_dir():
        raise ValueError(f"FMU folder {fmu_dir} does not exist")
    engine = options.pop("engine", None)
    master_options = dict(options.pop("master", {}) or {})
    unknown = [k for k in options if k not in DEFAULTS]
    if unknown:
        raise ValueError(f"unknown option {unknown[0]!r} for transmissibility; known: "
                         + ", ".join(sorted(DEFAULTS)))
    o = dict(DEFAULTS)
    o.update(options)
    direct = (engine or ("direct" if assembly == "monolithic" else "master")) == "direct"
    # FMI 3 through the master: no input derivatives; the inputs are held at step means
    # (second order, not the third of extrapolation "max"), so smaller steps
    held = fmi == 3 and not direct
    if o["spp"] is None:
        o["spp"] = 10 if direct else (64 if held else 32)
    if o["h_max"] is None:
        o["h_max"] = 0.05 if direct else (0.004 if held else 0.016)
    if o["h_limit"] is None:
        o["h_limit"] = 0.05
    if o["tolerance"] is None:
        o["tolerance"] = 1e-10 if direct else 1e-6
    if o["max_offset"] is None:
        o["max_offset"] = 0.005 if direct else 0.01
    if o["settle_tol"] is None:
        o["settle_tol"] = 1e-6 if direct else 1e-5
    if o["conv_tol"] is None:
        o["conv_tol"] = 1e-5 if direct else 1e-4
    check_options(o)
    if o["at"] not in ("lines", "requested"):
        raise ValueError(f"option at must be 'lines' or 'requested', not {o['at']!r}")
    if o["signal"] not in ("blr", "iso8608"):
        raise ValueError(f"option signal must be 'blr' or 'iso8608', not {o['signal']!r}")
    if method in RECORD_METHODS:   # the file read (its errors) before any FMU is loaded
        from .methods import record_table
        o["base_record"] = record_table(o["base_record"])
    elif o["base_record"] is not None:
        raise ValueError(f"option base_record is the base motion of method record, not of "
                         f"{method}")
    if o["window"] not in ("none", "force", "exponential", "force+exponential"):
        raise ValueError(f"option window {o['window']!r}: use none, force, exponential or "
                         "force+exponential")
    if assembly == "stitched" and method == "random" and "decade_bands" not in options:
        # the random source FMU takes 128 lines: narrower Welch bands (1.5:1, ~110 lines
        # each at the default resolution) instead of decades
        o["decade_bands"] = STITCHED_RANDOM_BANDS
    if o["substeps"] is not None and (not isinstance(o["substeps"], (int, np.integer))
                                      or isinstance(o["substeps"], bool)
                                      or o["substeps"] < 1):
        raise ValueError(f"option substeps must be an integer >= 1, not {o['substeps']!r}")
    info: dict = {"fmi": fmi}
    t0 = time.perf_counter()
    coherence = None
    cat_mount = mounts.get(mount, fmu_dir)
    # the FMUs of the run (CatalogueError now if the library declares no class of a role
    # it needs); linearising the stitched assembly needs no base excitation
    cat_mount.fmus("stitched-external" if method == "linearize" and assembly != "monolithic"
                   else assembly)
    if method == "linearize":
        if assembly == "monolithic":
            H = linearize_monolithic(mount, p, fmu_dir, freqs, info)
            info["linearized"] = f"{cat_mount.quarter_car}.fmu directional derivatives"
        else:
            H = linearize_stitched(mount, p, fmu_dir, freqs, info)
            info["linearized"] = (f"{cat_mount.force_element}.fmu and "
                                  f"{cat_mount.fmu('body')}.fmu linearised "
                                  "separately, coupled in the frequency domain (the base "
                                  "is a source and needs no linearisation)")
        f_out = freqs
    else:
        eng = make_engine(mount, assembly, p, fmu_dir, o["tolerance"], engine, master_options,
                          o["substeps"])
        try:
            f_out, H, coherence = RUNNERS[method](eng, freqs, o, info)
        finally:
            eng.close()
        info["engine"] = eng.describe()
        info["communication_steps"] = int(eng.steps)
    info["seconds"] = time.perf_counter() - t0
    f_out, H = np.asarray(f_out, float), np.asarray(H, complex)
    validity, codes = judge(method, f_out, H, info.pop("validity_parts", {}),
                            tolerance_of(method, "direct" if direct else "master"), info)
    ref = reference(mount, p, fmu_dir, f_out, info)
    return TransmissibilityResult(mount, p, method, assembly, f_out, H, coherence, ref, info,
                                  validity, codes)
