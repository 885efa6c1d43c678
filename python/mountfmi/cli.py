"""`python -m mountfmi <verb>`: the command line mirrors the Python API, one verb a module.

Exit codes, the same in every verb (scripts can rely on them):

    0  done
    1  the computation failed: a failed sweep task, a co-simulation or FMI call that
       failed while simulating, a stale build (`build --check`), a regression outside
       its tolerance
    2  the input is wrong: an argument, a file or FMU that cannot be used (damaged,
       refused by the checks of `mountfmi.fmu`), an output path that cannot be written
       (under /proc, inside a file, read-only, a full disk), an unreachable or lost Dask
       cluster, a sweep folder in use

Either way stderr gets one line saying what to change, naming the user's path or FMU;
no traceback.  `main` is the one place that maps exceptions to these codes
(`exit_code`): verbs raise typed errors (UsageError, fmu.FMUError, OSError, SweepError
...) rather than printing and returning codes.  Anything unexpected is a bug: one line
naming the exception and "(a bug: please report)", exit 1, and the traceback only with
MOUNTFMI_DEBUG=1.

Output paths are checked before any work (`check_out_dir`, `check_out_file`): the
parent exists or can be created, no part of the path is a file, the folder is writable.
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Optional

__all__ = ["main", "build_parser", "VERBS", "Verb", "UsageError", "ComputationError",
           "exit_code", "check_out_dir", "check_out_file", "DEBUG_ENV", "version_text"]

#: Set to 1 to get the traceback of an unexpected error (a bug) besides its one line.
DEBUG_ENV = "MOUNTFMI_DEBUG"


class UsageError(Exception):
    """Bad command-line input: printed as one line, exit code 2."""


class ComputationError(Exception):
    """The input was fine but the computation failed: one line, exit code 1."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2, as argparse does but without the usage dump
        raise UsageError(f"{self.prog}: {message}")


def version_text() -> str:
    """What `--version` prints: the package's version, where its FMUs and Modelica library
    are, the FMU set's SHA-256 and the platforms it has binaries for."""
    from . import __version__, data
    lines = [f"MountFMI {__version__}"]
    try:
        fs = data.fmu_set(data.default_fmu_dir())
        lines.append(f"FMUs: {fs['fmi2']} FMI 2 + {fs['fmi3']} FMI 3 in {fs['folder']}, "
                     f"sha256 {fs['sha256']}")
        lines += [f"platforms ({fmi}): {', '.join(p)}" for fmi, p in fs["platforms"].items()]
        lines.append(f"Modelica library: {data.modelica_library()}")
    except OSError as exc:              # a package without its data still says its version
        lines.append(f"data: {_first_line(exc)}")
    return "\n".join(lines)


class _Version(argparse.Action):
    def __call__(self, parser, namespace, values, option_string=None):
        print(version_text())
        parser.exit()


@dataclass(frozen=True)
class Verb:
    """A verb of the command line: the module whose `register_cli(sub)` adds its full
    subparser, and the one line `python -m mountfmi --help` lists it by."""
    module: str
    help: str

    def register(self, sub) -> None:
        importlib.import_module(self.module).register_cli(sub)


#: Every verb, in the order `--help` lists them.  The one place a verb's one-line help
#: lives (its module's `register_cli` reads it here): `main` lists the verbs not chosen by
#: it alone, so that `--help` imports no verb module and `<verb>` imports only its own.
VERBS = {
    "build": Verb("mountfmi.tools.build", "regenerate the FMUs (FMI 2 and 3) and the "
                                          "catalogue from the Modelica library"),
    "run": Verb("mountfmi.experiment.cli", "run one transmissibility experiment and write "
                                           "a CSV"),
    "sweep": Verb("mountfmi.sweep", "parameter studies through the FMUs (the article's "
                                    "figures by default)"),
    "bench": Verb("mountfmi.tools.bench", "measure the project's performance (curve, "
                                          "master, FMU, sweep, exporter, start-up) and "
                                          "write JSON"),
    "references": Verb("mountfmi.tools.regression", "regenerate the regression references"),
    "rig": Verb("mountfmi.rig.hammer", "virtual impact-hammer test of the article's rig "
                                       "(Figures 6-8)"),
    "fit": Verb("mountfmi.rig.fit", "fit mount parameters to a measured transmissibility "
                                    "(CSV or UFF 58)"),
    "design": Verb("mountfmi.vehicle.design", "ride-comfort design study: type II against "
                                              "the parallel mount"),
    "export-crosscheck": Verb("mountfmi.tools.crosscheck", "write the FMUs with references "
                                                           "in the FMI cross-check layout"),
    "regress": Verb("mountfmi.tools.regress", "check FMUs (imported or rebuilt) against the "
                                              "cross-check references; JUnit report for any "
                                              "CI"),
    "release": Verb("mountfmi.tools.release", "write the release: wheel, sdist, FMU zip, "
                                              "Modelica library zip, SHA256SUMS "
                                              "(byte-reproducible)"),
}


def build_parser(verbs: Optional[Iterable[str]] = None) -> argparse.ArgumentParser:
    """The parser with every verb's full subparser (each module imported: what the CLI
    reference and the tests read), or with only those of `verbs` and the others listed by
    their help line (`main`: importing every verb's module and its dependencies takes
    seconds)."""
    full = VERBS if verbs is None else set(verbs)
    parser = _Parser(prog="python -m mountfmi",
                     description="Modelica/FMI co-simulation of series and parallel suspension mounts")
    parser.add_argument("--version", action=_Version, nargs=0,
                        help="print the version, the FMU set's hash and platforms, and exit")
    sub = parser.add_subparsers(dest="verb", required=True, parser_class=_Parser)
    for name, verb in VERBS.items():
        if name in full:
            verb.register(sub)
        else:
            sub.add_parser(name, help=verb.help, add_help=False)
    return parser


def _parse(argv) -> argparse.Namespace:
    """argv parsed by a parser holding the chosen verb alone: a first pass with every
    verb listed (no module imported) finds which one it is, or answers `--help`, a
    missing or an unknown verb."""
    chosen, _ = build_parser(verbs=()).parse_known_args(argv)
    return build_parser(verbs=[chosen.verb]).parse_args(argv)


# ----------------------------------------------------------------- output paths

def _first_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return text.splitlines()[0] if text else type(exc).__name__


def _why(exc: OSError) -> str:
    return exc.strerror or _first_line(exc)


def check_out_dir(path, verb: str, option: str = "--out") -> Path:
    """`path` as an output folder, checked before any work: UsageError (one line, the
    user's path) when a part of it is a file, it is a file itself, or the folder (or its
    nearest existing ancestor, where it would be created) is not writable.  Creates
    nothing: the writability is probed with a temporary folder, removed at once."""
    path = Path(path)
    where = f"{verb}: {option} {path}"
    ancestor = path
    while not ancestor.exists():
        if ancestor.is_symlink():
            raise UsageError(f"{where}: {ancestor} is a dangling link")
        if ancestor.parent == ancestor:
            break
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        if ancestor == path:
            raise UsageError(f"{where}: it is a file, not a folder")
        raise UsageError(f"{where}: {ancestor} is a file, not a folder")
    try:
        probe = tempfile.mkdtemp(prefix=".mountfmi-probe-", dir=ancestor)
        os.rmdir(probe)
    except OSError as exc:
        raise UsageError(f"{where}: cannot write in {ancestor}: {_why(exc)}") from None
    return path


def check_out_file(path, verb: str, option: str = "--out") -> Path:
    """`path` as an output file whose folder must exist, checked before any work (see
    `check_out_dir`): UsageError naming the user's path."""
    path = Path(path)
    where = f"{verb}: {option} {path}"
    if path.is_dir():
        raise UsageError(f"{where}: it is a folder, not a file")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        anc = parent
        while not anc.exists() and anc.parent != anc:
            anc = anc.parent
        if anc.exists() and not anc.is_dir():
            raise UsageError(f"{where}: {anc} is a file, not a folder")
        raise UsageError(f"{where}: folder {parent} does not exist")
    try:
        fd, probe = tempfile.mkstemp(prefix=".mountfmi-probe-", dir=parent)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise UsageError(f"{where}: cannot write in {parent}: {_why(exc)}") from None
    return path


# ------------------------------------------------------------ exceptions -> exit codes

def exit_code(exc: BaseException, verb: str = "mountfmi") -> tuple[int, str]:
    """(exit code, the one line for stderr) of an exception that ended verb `verb`: the
    module docstring's convention, in one place."""
    from . import fmu
    line = _first_line(exc)
    if isinstance(exc, UsageError):
        return 2, line
    if isinstance(exc, ComputationError):
        return 1, f"{verb} failed: {line}"
    sweep = sys.modules.get("mountfmi.sweep")
    if sweep is not None and isinstance(exc, sweep.SweepError):
        if isinstance(exc, (sweep.SweepBusyError, sweep.SweepOutputError,
                            sweep.SweepClusterError, sweep.SweepInputError)):
            return 2, f"{verb}: {line}"
        return 1, f"{verb} failed: {line}"
    if isinstance(exc, fmu.FMICallError):
        return 1, f"{verb} failed: {line}"
    if isinstance(exc, fmu.FMUError):
        return 2, f"{verb}: {line}"
    if isinstance(exc, OSError):
        name = exc.filename if exc.filename is not None else None
        what = f"cannot use {name}: {_why(exc)}" if name else f"{_why(exc)}"
        return 2, f"{verb}: {what}"
    if isinstance(exc, ValueError):          # input errors of the Python API
        return 2, f"{verb}: {line}"
    if _is_computation(exc):
        return 1, f"{verb} failed: {type(exc).__name__}: {line}"
    return 1, f"{verb}: unexpected {type(exc).__name__}: {line} (a bug: please report)"


def _is_computation(exc: BaseException) -> bool:
    """A failure of the numbers (a solver, a co-simulation), not of the code."""
    cosim = sys.modules.get("mountfmi.cosim.master")
    if cosim is not None and isinstance(exc, cosim.CosimError):
        return True
    try:
        import numpy as np
        if isinstance(exc, np.linalg.LinAlgError):
            return True
    except ImportError:
        pass
    return isinstance(exc, (ArithmeticError, RuntimeError)) and not isinstance(
        exc, (NotImplementedError, RecursionError))


def main(argv=None) -> int:
    verb = "python -m mountfmi"
    try:
        args = _parse(sys.argv[1:] if argv is None else list(argv))
        verb = args.verb
        return int(args.func(args) or 0)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # noqa: BLE001 - the one place exceptions become exit codes
        code, line = exit_code(exc, verb)
        if os.environ.get(DEBUG_ENV) == "1" and not isinstance(exc, UsageError):
            import traceback
            traceback.print_exc()
        print(line, file=sys.stderr)
        return code


if __name__ == "__main__":
    sys.exit(main())
