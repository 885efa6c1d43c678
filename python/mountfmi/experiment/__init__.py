"""One experiment = assembly + base signal + estimator -> a transmissibility curve.

    transmissibility(mount, freq_hz, params=None, method="multisine",
                     assembly="monolithic", fmu_dir=None, **options)
        -> TransmissibilityResult

is the single entry point used by `python -m mountfmi run` and by the sweep. The mount
is one of the catalogue's (mountfmi.mounts.names()), the assembly one of ASSEMBLIES and
the method one of METHODS (linearize, stepped-sine, multisine, chirp, impulse, random,
record).

The package is split by what the parts are, each importing only those above it:

    request   what can be asked (assemblies, methods, FMU folders, parameters, frequency
              grids), checked before any FMU is opened; the mounts are the catalogue's
    options   the methods' options, their defaults and checks
    result    TransmissibilityResult and its CSV
    engines   the drivers: a direct single-FMU session, or a cosim.Master session
    methods   the methods, each engine + frequencies -> T, and how each judges its
              own result (TOLERANCE, VALIDITY, judge; Unsuitable: the method cannot work)
    run       transmissibility(): request -> engine -> method -> result
    cli       the `run` verb

The signals the methods drive (Faded, Tabulated, ...) live with the others in
mountfmi.excitation; the mount parameters are checked by mountfmi.parameters.
"""
from __future__ import annotations

from ..excitation import Faded
from .cli import register_cli
from .request import (ASSEMBLIES, FMI_VERSIONS, METHODS, RECORD_METHODS, check_fmi,
                      default_fmu_dir, fmu_folder, parse_freq, parse_set, validate_params)
from .methods import TOLERANCE, Unsuitable, tolerance_of
from .result import CSV_COLUMNS, TransmissibilityResult
from .run import transmissibility

__all__ = ["METHODS", "RECORD_METHODS", "ASSEMBLIES", "TransmissibilityResult",
           "transmissibility", "validate_params", "parse_freq", "parse_set",
           "default_fmu_dir", "register_cli", "Faded", "CSV_COLUMNS", "FMI_VERSIONS",
           "check_fmi", "fmu_folder", "TOLERANCE", "Unsuitable", "tolerance_of"]
