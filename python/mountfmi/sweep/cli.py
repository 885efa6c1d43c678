"""The `sweep` verb: its options, the SweepSpec they make, one line for bad input."""
from __future__ import annotations

import argparse
import os

from .. import closedform as cf
from .. import mounts as _catalogue
from .. import parameters
from .plan import prepare
from .run import execute
from .tasks import (DEFAULT_ASSEMBLY, DEFAULT_FREQ, DEFAULT_METHOD, SweepSpec, _check_fmi,
                    _choices, _parse_freq, parse_assignment, parse_values)

__all__ = ["register_cli", "spec_from_args"]


_EPILOG = """\
examples:
  python -m mountfmi sweep
      the article's study (Figures 2a, 2b, 3, 5a, 5b) into results/sweep-YYYYmmdd-HHMMSS/
  python -m mountfmi sweep --mount typeII --vary Kd=log:1e3:1e5:9
  python -m mountfmi sweep --mount parallel series --vary C=lin:400:2000:5 --set M=300
  python -m mountfmi sweep --mount typeI --vary C=500,1000 --vary Cd=200,2000   (2x2 grid)
  python -m mountfmi sweep --out results/big --jobs 2        ... interrupted? then:
  python -m mountfmi sweep --out results/big --jobs 2 --resume
  python -m mountfmi sweep --executor dask --scheduler tcp://127.0.0.1:8786

Without --set and --vary every chosen mount of the article gets the article's own
sweep (Tables 1, 2), any other mount one curve at its defaults.
{mounts}
Output: transmissibility.csv (one row per mount, parameter set and frequency),
summary.json, summary.md, PNG figures, and sweep.json + journal/ for --resume.
A mount that is not linear has no closed form: its closed_form_* cells are empty and
the summary says so.
Bad input exits with code 2 and one line on stderr before anything is written.
"""


def register_cli(subparsers) -> None:
    from ..cli import VERBS
    p = subparsers.add_parser(
        "sweep", help=VERBS["sweep"].help,
        description="Transmissibility of the mounts over parameter grids, computed through\n"
                    "the FMUs and checked against the closed form: a tidy table, the\n"
                    "article's figures, a summary; parallel, distributed and resumable.",
        epilog=_EPILOG.replace("{mounts}", _catalogue.help_list(detail="paragraph")),
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--mount", nargs="+", action="extend", metavar="MOUNT",
                   help=f"mounts to sweep, one or several of the catalogue's: "
                        f"{_catalogue.help_list()} (default: the article's study, "
                        f"{' '.join(cf.ARTICLE_SWEEPS)}). Example: --mount parallel series")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="fix a parameter for every curve; repeatable. Example: --set M=300")
    p.add_argument("--vary", action="append", default=[], metavar="NAME=VALUES",
                   help="vary a parameter: a list v1,v2,... or lin:START:STOP:N or "
                        "log:START:STOP:N; several --vary make the full grid. "
                        "Example: --vary Kd=log:1e3:1e5:9")
    p.add_argument("--freq", default=DEFAULT_FREQ, metavar="SPEC",
                   help=f"frequency grid in Hz, FMIN:FMAX:N:log|lin (default {DEFAULT_FREQ}). "
                        "Example: --freq 1:50:100:lin")
    try:
        methods = ", ".join(_choices("METHODS", [DEFAULT_METHOD]))
        assemblies = ", ".join(_choices("ASSEMBLIES", [DEFAULT_ASSEMBLY]))
    except ImportError:
        methods, assemblies = DEFAULT_METHOD, DEFAULT_ASSEMBLY
    p.add_argument("--method", default=DEFAULT_METHOD,
                   help=f"how the FMU result is obtained: {methods} (default "
                        f"{DEFAULT_METHOD}; see mountfmi.experiment). Example: --method linearize")
    p.add_argument("--assembly", default=DEFAULT_ASSEMBLY,
                   help=f"which FMUs make the quarter car: {assemblies} (default "
                        f"{DEFAULT_ASSEMBLY}). Example: --assembly stitched-external")
    p.add_argument("--fmi", default="2", metavar="2|3",
                   help="FMI version of the FMUs: 2 (default, the FMU folder) or 3 (its "
                        "fmi3/ subfolder); recorded in sweep.json, --resume keeps it. "
                        "Example: --fmi 3")
    p.add_argument("--jobs", type=int, default=None, metavar="N",
                   help="worker processes of the local executor (default: all cores; 1 runs "
                        "in this process; a Dask cluster uses its own workers). "
                        "Example: --jobs 2")
    p.add_argument("--executor", default="local", metavar="local|dask",
                   help="local process pool (default) or a Dask distributed cluster. "
                        "Example: --executor dask --scheduler tcp://127.0.0.1:8786")
    p.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                   help="address of the Dask scheduler for --executor dask")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="output folder, must be new or empty unless --resume "
                        "(default results/sweep-YYYYmmdd-HHMMSS). Example: --out results/kd")
    p.add_argument("--resume", action="store_true",
                   help="continue the interrupted sweep in --out DIR (same mounts, parameters, "
                        "frequencies, method and assembly); completed curves are kept, not rerun")
    p.add_argument("--format", dest="fmt", default="csv", metavar="csv|parquet",
                   help="table format (parquet needs pyarrow or fastparquet). "
                        "Example: --format parquet")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG figures")
    p.add_argument("--fmu-dir", default=None, metavar="DIR",
                   help="folder with the FMUs (default: the checked-in fmus/). "
                        "Example: --fmu-dir /tmp/fmus")
    p.add_argument("--progress", dest="progress", action="store_const", const=True,
                   default=None, help="force the progress bar even when stderr is not a terminal")
    p.set_defaults(func=_cmd_sweep)


def spec_from_args(args) -> SweepSpec:
    """The SweepSpec of parsed command-line arguments (ValueError on bad input)."""
    mounts = list(args.mount) if args.mount else list(cf.ARTICLE_SWEEPS)
    fixed = {}
    for item in args.set:
        name, value = parse_assignment(item)
        if name in fixed:
            raise ValueError(f"--set {name} given twice")
        try:
            fixed[name] = float(value)
        except ValueError:
            raise ValueError(f"--set {item}: {value!r} is not a number") from None
    varied = {}
    for item in args.vary:
        name, value = parse_assignment(item)
        if name in varied:
            raise ValueError(f"--vary {name} given twice")
        try:
            varied[name] = parse_values(value)
        except ValueError as exc:
            raise ValueError(f"--vary {name}: {exc}") from None
    known = parameters.any_mount(args.fmu_dir)
    for name in list(fixed) + list(varied):
        if name not in known:
            raise ValueError(f"unknown parameter {name!r}; the mounts take "
                             f"{', '.join(known)}")
    try:
        _parse_freq(args.freq)
    except ValueError as exc:
        raise ValueError(f"--freq {args.freq}: {exc}") from None
    fmi = _check_fmi(getattr(args, "fmi", "2"))
    return SweepSpec(mounts, fixed, varied, args.freq, args.method, args.assembly,
                     {"fmi": 3} if fmi == 3 else {}, args.fmu_dir)


def _quiet_distributed() -> None:
    """distributed logs a lost scheduler as a multi-line traceback of its own; the sweep
    says it in one line (SweepClusterError).  MOUNTFMI_DEBUG=1 keeps the logs."""
    import logging
    if os.environ.get("MOUNTFMI_DEBUG") != "1":
        for name in ("distributed", "distributed.client", "distributed.batched",
                     "distributed.comm", "distributed.core", "tornado"):
            logging.getLogger(name).setLevel(logging.CRITICAL)


def _cmd_sweep(args) -> int:
    from ..cli import UsageError
    if args.executor not in ("local", "dask"):
        raise UsageError(f"sweep: unknown executor {args.executor!r}; expected local or dask")
    if args.scheduler and args.executor != "dask":
        raise UsageError("sweep: --scheduler needs --executor dask")
    if args.out:
        from ..cli import check_out_dir
        check_out_dir(args.out, "sweep")
    try:
        spec = spec_from_args(args)
        plan = prepare(spec, args.out, args.jobs, args.executor, args.resume, args.fmt,
                       not args.no_plots, args.fmu_dir, args.scheduler, args.progress)
    except ValueError as exc:
        raise UsageError(f"sweep: {exc}") from None
    if args.executor == "dask":
        _quiet_distributed()
    # SweepBusyError, SweepOutputError, SweepClusterError: exit 2 (the folder or the
    # cluster); another SweepError: exit 1 -- mapped by mountfmi.cli
    res = execute(plan)
    print(res.summary_line)
    for text in (res.summary or {}).get("no_closed_form", []):
        print(f"{text}: its closed_form_* cells are empty")
    return 0
