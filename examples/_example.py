"""What every example shares: where it writes its figure, and failing loudly.

An example is run as ``python examples/<name>.py [--out DIR]``; it writes
``<DIR>/<name>.png`` (default ``examples/output/``, where the handbook's build picks the
figures up) and exits non-zero with one line naming what is wrong when its result
disagrees with what it checks against.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parent


class ExampleFailed(AssertionError):
    """The example's result is wrong."""


def setup(script: str, description: str, flags=()) -> tuple[Path, argparse.Namespace]:
    """(the figure's path, the parsed arguments) of the example `script` (its __file__);
    `flags`: {option: help} of the example's own on/off switches."""
    parser = argparse.ArgumentParser(description=description.strip().splitlines()[0])
    parser.add_argument("--out", type=Path, default=HERE / "output",
                        help="folder of the figure (default: examples/output)")
    for flag, help_text in dict(flags).items():
        parser.add_argument(flag, action="store_true", help=help_text)
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    return args.out / f"{Path(script).stem}.png", args


def require(ok: bool, what: str) -> None:
    """Stop the example with `what` when `ok` is false (and say it held otherwise)."""
    if not ok:
        raise ExampleFailed(what)
    print(f"ok: {what}")


def main(run) -> None:
    """Run `run()`; a failed check is one line on stderr and exit 1."""
    try:
        run()
    except ExampleFailed as exc:
        print(f"{Path(sys.argv[0]).name}: FAILED: {exc}", file=sys.stderr)
        sys.exit(1)


def phasor(t, y, f_hz: float, periods: int = 4) -> complex:
    """Complex amplitude of the f_hz component of y over its last whole periods, by least
    squares with an offset: y ~ a sin(w t) + b cos(w t) + c gives a + j b, so that the
    steady state is Im((a + j b) e^{j w t}) and a sine input of amplitude A has A."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    keep = t >= t[-1] - periods / f_hz
    w = 2 * np.pi * f_hz * t[keep]
    basis = np.column_stack([np.sin(w), np.cos(w), np.ones_like(w)])
    a, b, _ = np.linalg.lstsq(basis, y[keep], rcond=None)[0]
    return complex(a, b)
