"""Property: no silently wrong transmissibility (issue #16, item 1).

Mount parameters drawn log-uniform over six decades around the defaults (each of the
mount's own parameters, the body mass kept), every method on a small grid with the
direct engine: each result is within its method's stated tolerance of the closed form
(|T / T_exact - 1| <= methods.tolerance_of), or carries a warning, or the method refused
with a clear ValueError (e.g. methods.Unsuitable) -- never neither. The counts are
printed (pytest -s) and checked: every case tried is handled.
"""
from __future__ import annotations

import os

import numpy as np
import pytest

from mountfmi import experiment as E
from mountfmi import mounts
from mountfmi.experiment import methods

MOUNTS = ("parallel", "series", "typeI", "typeII")
METHODS = ("linearize", "stepped-sine", "multisine", "chirp", "impulse", "random", "record")
#: parameter sets, cycled over MOUNTS (x 7 methods), and the seed: more with
#: MOUNTFMI_VALIDITY_DRAWS / MOUNTFMI_VALIDITY_SEED (e.g. 48 draws: 336 cases)
DRAWS = int(os.environ.get("MOUNTFMI_VALIDITY_DRAWS", "12"))
SEED = int(os.environ.get("MOUNTFMI_VALIDITY_SEED", "2"))
FREQ = np.geomspace(0.5, 20.0, 7)
#: Stiff, lightly damped draws are slow, not wrong: a small damper in series with a stiff
#: spring puts a pole at 1e5-1e6 rad/s before the FMU's explicit integrator. Seed 1 draws
#: a type II at K = 734, C = 9.2, Kd = 5.3e6 (4.7 minutes), seed 16 one at K = 2.1e6,
#: C = 1.8, Kd = 5.2e5 (6 minutes), every method of both handled (warned, chirp
#: refused); seed 2 (the default) runs in about 2 minutes. Shorter runs than the
#: defaults where a draw never settles: max_time 40 s (not 400) a stepped-sine
#: frequency, max_periods 6 (not 12) multisine periods; the judgement is the same (not
#: settled, not periodic -> the measures say so).
OPTIONS = {"stepped-sine": {"max_time": 40.0}, "multisine": {"max_periods": 6}}


def _road_record():
    """The record of method record: 200 s of band-limited random base motion at 250 Hz."""
    from mountfmi import excitation as ex
    sig = ex.BandLimitedRandom(1e-3, 0.2, 40.0, df=0.01, seed=3)
    t = np.arange(0.0, 200.0, 0.004)
    return ex.Table(t, sig.s(t))


OPTIONS["record"] = {"base_record": _road_record()}


def _draws():
    rng = np.random.default_rng(SEED)
    out = []
    for k in range(DRAWS):
        mount = MOUNTS[k % len(MOUNTS)]
        body = {p.name for p in mounts.get(mount).body_parameters}
        out.append((mount, {p.name: p.start * 10.0 ** rng.uniform(-3.0, 3.0)
                            for p in mounts.get(mount).parameters if p.name not in body}))
    return out


def _outcome(mount, params, method):
    """'within', 'warned' or 'refused' -- or 'SILENT' (the failure this test forbids),
    with the largest true error."""
    try:
        res = E.transmissibility(mount, FREQ, params, method=method,
                                 **OPTIONS.get(method, {}))
    except ValueError as exc:
        assert str(exc) and "\n" not in str(exc)   # one clear line
        return "refused", None
    err = float(np.max(np.abs(res.response / res.closed_form - 1.0)))
    assert res.validity is not None and res.validity.shape == FREQ.shape
    assert len(res.warning) == FREQ.size
    if err <= methods.tolerance_of(method):
        return "within", err
    if res.warnings:
        assert any(res.warning), "a warning sentence but no frequency flagged"
        return "warned", err
    return "SILENT", err


@pytest.mark.slow
def test_every_result_is_right_or_says_so(capsys):
    tally, silent = {}, []
    for mount, params in _draws():
        for method in METHODS:
            what, err = _outcome(mount, params, method)
            tally[what] = tally.get(what, 0) + 1
            if what == "SILENT":
                silent.append((mount, params, method, err))
    n = sum(tally.values())
    with capsys.disabled():
        print(f"\nvalidity property: {n} cases, " + ", ".join(
            f"{k} {v}" for k, v in sorted(tally.items())))
    assert n == DRAWS * len(METHODS)
    assert not silent, f"results off by more than the tolerance with no warning: {silent}"
    assert tally.get("within", 0) > 0 and tally.get("warned", 0) > 0
