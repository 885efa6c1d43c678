"""`python -m mountfmi <verb>`: the command line mirrors the Python API, one verb a module.

Argument errors exit with code 2 and one line on stderr saying what to change; that
holds for every verb (argparse's own errors included), so scripts can rely on it.
"""
from __future__ import annotations

import argparse
import sys

__all__ = ["main", "UsageError"]


class UsageError(Exception):
    """Bad command-line input: printed as one line, exit code 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2, as argparse does but without the usage dump
        raise UsageError(f"{self.prog}: {message}")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="python -m mountfmi",
                     description="Modelica/FMI co-simulation of series and parallel suspension mounts")
    sub = parser.add_subparsers(dest="verb", required=True, parser_class=_Parser)
    for register in _verbs():
        register(sub)
    return parser


def _verbs():
    """Verbs living in their own modules register themselves here (run, sweep, bench...)."""
    found = []
    import importlib
    for mod in ("build", "experiment", "sweep", "bench", "regression", "rig", "fit", "design",
                "crosscheck", "regress"):
        try:
            m = importlib.import_module(f"mountfmi.{mod}")
        except ImportError:
            continue
        if hasattr(m, "register_cli"):
            found.append(m.register_cli)
    return found


def main(argv=None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        return int(args.func(args) or 0)
    except UsageError as exc:
        print(str(exc).splitlines()[0], file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
