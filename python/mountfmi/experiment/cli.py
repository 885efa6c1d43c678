"""The `run` verb: one experiment from the command line, CSV (and a Bode figure) out.

Usage errors (a bad mount, option, grid or file name, an output path that cannot be
written, a damaged FMU) exit 2 with one line; a failure of the co-simulation or of an FMI
call while simulating exits 1 (the convention of mountfmi.cli, which maps the errors).
"""
from __future__ import annotations

import sys
from pathlib import Path

from .. import mounts
from .request import (ASSEMBLIES, METHODS, RECORD_METHODS, check_fmi, default_fmu_dir,
                      fmu_folder, parse_freq, parse_set, validate_params)
from .run import transmissibility


def register_cli(subparsers) -> None:
    """The `run` verb: one experiment, CSV out (called by mountfmi.cli)."""
    from ..cli import VERBS
    p = subparsers.add_parser(
        "run", help=VERBS["run"].help,
        description="Run one experiment (assembly + base signal + estimator) and write "
                    "the transmissibility as CSV, with the exact closed form the exporter "
                    "derived from the mount's equations (empty columns for a mount that is "
                    "not linear). Mounts (the catalogue, fmus/manifest.json): "
                    f"{mounts.help_list()}. Example: python -m mountfmi run --mount "
                    "series --assembly monolithic --method multisine --set C=1000 "
                    "--freq 0.1:100:200:log --out series.csv --plot series.png")
    p.add_argument("--mount", required=True, metavar="MOUNT",
                   help=f"the mount, one of the catalogue's: {mounts.help_list()} "
                        "(the FMUs' __MountFMI declarations). Example: --mount typeII")
    p.add_argument("--assembly", default="monolithic", choices=ASSEMBLIES,
                   metavar="|".join(ASSEMBLIES),
                   help="which FMUs make the quarter car: monolithic (the mount's QuarterCar "
                        "FMU, default), stitched (a base-motion source FMU -> force element -> "
                        "Body, every method: the catalogue's source of each method's "
                        "signal) or stitched-external (force "
                        "element + Body, the base motion from the harness). "
                        "Example: --assembly stitched")
    p.add_argument("--method", default="multisine", choices=METHODS, metavar="|".join(METHODS),
                   help="how T is estimated: linearize (exact, from the FMUs' directional "
                        "derivatives), stepped-sine, multisine (default), chirp, impulse, "
                        "random, or record (Welch H1 under the base motion of --record). "
                        "Example: --method stepped-sine")
    p.add_argument("--record", default=None, metavar="CSV",
                   help="the base-motion record of --method record: a CSV file of time "
                        "[s], displacement [m] (one optional header line, # comments; the "
                        "BaseTable FMU's format), e.g. a measured road or shaker "
                        "displacement. Example: --method record --record road.csv")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="a parameter of the mount's quarter car, repeatable; the mounts "
                        f"take: {mounts.help_list(detail='parameters')}. Example: --set C=400")
    p.add_argument("--freq", default="0.1:100:200:log", metavar="START:STOP:N:log|lin",
                   help="frequency grid in Hz (default 0.1:100:200:log)")
    p.add_argument("--out", required=True, help="CSV file to write")
    p.add_argument("--plot", default=None, help="also draw a Bode figure (PNG, PDF, SVG)")
    p.add_argument("--fmu-dir", default=None, help="folder with the FMUs (default fmus/)")
    p.add_argument("--tolerance", type=float, default=None,
                   help="FMU integrator relative tolerance (default 1e-10; 1e-6 with the "
                        "co-simulation master, whose coupling error is ~1e-4)")
    p.add_argument("--fmi", default="2", metavar="2|3",
                   help="FMI version of the FMUs: 2 (default, fmus/) or 3 (fmus/fmi3/)")
    p.set_defaults(func=_cmd_run)


def _cmd_run(args) -> int:
    from ..cli import UsageError
    try:
        fmi = check_fmi(args.fmi)
    except ValueError:
        raise UsageError(f"run: --fmi {args.fmi!r}: expected 2 or 3") from None
    fmu_dir = Path(args.fmu_dir) if args.fmu_dir else default_fmu_dir()
    if not fmu_dir.is_dir():
        raise UsageError(f"run: --fmu-dir {fmu_dir} is not a folder")
    try:
        mounts.get(args.mount, fmu_folder(fmu_dir, fmi))
    except mounts.CatalogueError as exc:
        raise UsageError(f"run: --mount {args.mount}: {exc}") from None
    try:
        freqs = parse_freq(args.freq)
        params = validate_params(args.mount, parse_set(args.set), fmu_folder(fmu_dir, fmi))
    except ValueError as exc:
        raise UsageError(f"run: {exc}") from None
    from ..cli import check_out_file
    out = check_out_file(args.out, "run")
    if args.plot is not None:
        pp = Path(args.plot)
        if pp.suffix.lower() not in (".png", ".pdf", ".svg"):
            raise UsageError(f"run: --plot {pp}: use a .png, .pdf or .svg file name")
        check_out_file(pp, "run", "--plot")
    options = {}
    if (args.method in RECORD_METHODS) != (args.record is not None):
        raise UsageError("run: --record FILE goes with --method record, and --method record "
                         "needs it")
    if args.record is not None:
        options["base_record"] = args.record
    if fmi == 3 and not fmu_folder(fmu_dir, 3).is_dir():
        raise UsageError(f"run: --fmi 3: {fmu_folder(fmu_dir, 3)} (the FMI 3 FMUs) is not a folder")
    if fmi == 3:
        options["fmi"] = 3
    if args.tolerance is not None:
        if not args.tolerance > 0:
            raise UsageError("run: --tolerance must be > 0")
        options["tolerance"] = args.tolerance
    # a damaged FMU (fmu.FMUError: exit 2) or a failed simulation (CosimError,
    # fmu.FMICallError: exit 1) goes to mountfmi.cli, the same for every assembly
    try:
        res = transmissibility(args.mount, freqs, params, method=args.method,
                               assembly=args.assembly, fmu_dir=fmu_dir, **options)
    except ValueError as exc:
        raise UsageError(f"run: {exc}") from None
    # the writers are atomic and name the user's path (an OSError: exit 2)
    res.write_csv(out)
    if args.plot:
        from ..plots import bode_figure
        bode_figure([res], args.plot, f"{args.mount} mount, {args.method} on "
                                      f"{args.assembly} ({_param_text(params)})")
    print(f"{args.mount} {args.method} {args.assembly}: {res.frequency_hz.size} points "
          f"{res.frequency_hz[0]:g}-{res.frequency_hz[-1]:g} Hz in "
          f"{res.info['seconds']:.2f} s -> {out}")
    if res.closed_form is not None:
        print(f"largest error against {res.info.get('closed_form_source', 'the reference')}: "
              f"|T| {100 * res.max_magnitude_error:.4f} %, phase "
              f"{res.max_phase_error_deg:.4f} deg")
    elif res.info.get("no_closed_form"):
        print(f"{res.info['no_closed_form']} (the CSV's closed_form_* columns are empty)")
    for n in res.info.get("notes", []):
        print(f"note: {n}", file=sys.stderr)
    for w in res.info.get("warnings", []):
        print(f"warning: {w}", file=sys.stderr)
    return 0


def _param_text(params):
    return ", ".join(f"{k}={v:g}" for k, v in params.items())
