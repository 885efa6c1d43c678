"""The exact transfer functions the exporter derives from the models (export/transfer.py)
against the article's hand-written closed forms, and the safe evaluator of the stored text.

The derived forms come from the flattened, index-reduced equations alone; closedform.py
was written by hand from MODELS.md: agreement to 1e-12 over 0.01-1000 Hz at random
parameters over several decades checks both.
"""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from mountfmi import closedform
from mountfmi.export import frontend, package, structure, transfer

MOUNTS = {"parallel": ("ParallelMount", "QuarterCarParallel"),
          "series": ("SeriesMount", "QuarterCarSeries"),
          "typeI": ("ExtendedSeriesTypeI", "QuarterCarTypeI"),
          "typeII": ("ExtendedSeriesTypeII", "QuarterCarTypeII"),
          "typeIII": ("ExtendedSeriesTypeIII", "QuarterCarTypeIII")}
FREQ = np.logspace(-2, 3, 400)     # 0.01 .. 1000 Hz
S = 2j * np.pi * FREQ
TOL = 1e-12


def k_typeIII(s, K, C, Cd, Kd):
    """body -(K || Cd)- node -(C || Kd)- base: the two parallel pairs in series."""
    a, b = K + Cd * s, Kd + C * s
    return a * b / (a + b)


def k_hand(mount, s, **p):
    if mount == "typeIII":
        return k_typeIII(s, p["K"], p["C"], p["Cd"], p["Kd"])
    return closedform.dynamic_stiffness(mount, s, **p)


def params_of(mount):
    return {"parallel": ("K", "C"), "series": ("K", "C"), "typeI": ("K", "C", "Cd"),
            "typeII": ("K", "C", "Kd"), "typeIII": ("K", "C", "Cd", "Kd")}[mount]


def draws(mount, n=6, seed=0):
    """Random parameters, log-uniform over two decades around the article's values
    (M 25..2500 kg, K 1.6e3..1.6e5 N/m, C, Cd 1e2..1e4 N s/m, Kd 8e2..8e4 N/m)."""
    rng = np.random.default_rng(seed + sum(map(ord, mount)))
    centre = {"M": 250.0, "K": 16000.0, "C": 1000.0, "Cd": 1000.0, "Kd": 8000.0}
    names = ("M",) + params_of(mount)
    return [{k: centre[k] * 10 ** rng.uniform(-1, 1) for k in names} for _ in range(n)]


def rel(a, b):
    return float(np.max(np.abs(a - b) / np.abs(b)))


@pytest.fixture(scope="module")
def derived():
    """{identifier: Derivation} for the force elements and quarter cars of the library."""
    tree = frontend.load_library(package.DEFAULT_LIBRARY)
    out = {}
    for fe, qc in MOUNTS.values():
        for ident, role in ((fe, "forceElement"), (qc, "quarterCar")):
            explicit = structure.reduce(frontend.flatten(tree, f"{package.DEFAULT_PACKAGE}.{ident}"))
            out[ident] = transfer.derive(explicit, role)
    return out


@pytest.mark.parametrize("mount", list(MOUNTS))
def test_derived_dynamic_stiffness_equals_the_closed_form(derived, mount):
    d = derived[MOUNTS[mount][0]]
    assert d.linear and d.transfer["of"] == "dynamicStiffness"
    assert d.transfer["parameters"] == list(params_of(mount))
    worst = 0.0
    for p in draws(mount):
        q = {k: v for k, v in p.items() if k != "M"}
        worst = max(worst, rel(transfer.evaluate(d.transfer, S, **q), k_hand(mount, S, **q)))
    assert worst < TOL, worst


@pytest.mark.parametrize("mount", list(MOUNTS))
def test_derived_transmissibility_equals_the_closed_form_and_k(derived, mount):
    fe, qc = MOUNTS[mount]
    T, k = derived[qc].transfer, derived[fe].transfer
    assert derived[qc].linear and T["of"] == "transmissibility"
    assert T["parameters"] == ["M", *params_of(mount)]
    worst = 0.0
    for p in draws(mount, seed=1):
        q = {n: v for n, v in p.items() if n != "M"}
        kk = transfer.evaluate(k, S, **p)              # extra parameter M is ignored
        through_k = kk / (p["M"] * S ** 2 + kk)
        hand = (through_k if mount == "typeIII"
                else closedform.transmissibility_s(mount, S, **p))
        t = transfer.evaluate(T, S, **p)
        worst = max(worst, rel(t, hand), rel(t, through_k))
        assert rel(kk, k_hand(mount, S, **q)) < TOL
    assert worst < TOL, worst


@pytest.mark.parametrize("mount", list(MOUNTS))
def test_quarter_car_T_is_k_over_M_s2_plus_k_exactly(derived, mount):
    sp = pytest.importorskip("sympy")
    fe, qc = MOUNTS[mount]

    def rational(stored):
        s = sp.Symbol("s")
        loc = {n: sp.Symbol(n) for n in stored["parameters"]}
        poly = lambda cs: sum(sp.sympify(c, locals=loc) * s ** (len(cs) - 1 - i)
                              for i, c in enumerate(cs))
        return poly(stored["numerator"]) / poly(stored["denominator"]), s

    k, s = rational(derived[fe].transfer)
    T, _ = rational(derived[qc].transfer)
    assert sp.cancel(T - k / (sp.Symbol("M") * s ** 2 + k)) == 0


def test_stored_forms_are_the_expected_text(derived):
    """The derived k(s) as stored (numerator / denominator, highest power of s first)."""
    got = {m: (derived[fe].transfer["numerator"], derived[fe].transfer["denominator"])
           for m, (fe, _) in MOUNTS.items()}
    assert got == {
        "parallel": (["C", "K"], ["1"]),
        "series": (["C*K", "0"], ["C", "K"]),
        "typeI": (["C*Cd", "C*K", "0"], ["C + Cd", "K"]),
        "typeII": (["C*K", "K*Kd"], ["C", "K + Kd"]),
        "typeIII": (["C*Cd", "C*K + Cd*Kd", "K*Kd"], ["C + Cd", "K + Kd"]),
    }


def test_checked_in_manifest_carries_the_derived_forms(derived):
    manifest = json.loads((package.DEFAULT_OUT / "manifest.json").read_text())
    for ident, d in derived.items():
        for key in ("models", "fmi3_models"):
            entry = manifest[key][ident]
            assert entry["linear"] is True and entry["transfer"] == d.transfer, (key, ident)


@pytest.mark.slow
def test_derived_text_does_not_depend_on_the_hash_seed():
    code = ("import json;from mountfmi.export import frontend, package, structure, transfer;"
            "t=frontend.load_library(package.DEFAULT_LIBRARY);"
            "print(json.dumps([transfer.derive(structure.reduce(frontend.flatten(t, "
            "'MountFMI.FMUs.'+n)), r).transfer for n, r in (('ExtendedSeriesTypeIII', "
            "'forceElement'), ('QuarterCarTypeIII', 'quarterCar'), ('QuarterCarTypeI', "
            "'quarterCar'))]))")
    outs = {subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           check=True, env={**os.environ, "PYTHONHASHSEED": seed}).stdout
            for seed in ("1", "2", "31337")}
    assert len(outs) == 1, outs
    assert json.loads(outs.pop())[0]["denominator"] == ["C + Cd", "K + Kd"]


# --------------------------------------------------------------------------- evaluator


STORED = {"of": "dynamicStiffness", "variable": "s", "definition": "", "parameters": ["K", "C"],
          "numerator": ["C*K", "0"], "denominator": ["C", "K"]}


def test_evaluate_broadcasts_over_s_and_parameters():
    C = np.array([400.0, 1000.0, 2000.0])[:, None]
    k = transfer.evaluate(STORED, S[None, :], K=16000.0, C=C)
    assert k.shape == (3, S.size)
    assert rel(k, closedform.dynamic_stiffness("series", S[None, :], K=16000.0, C=C)) < TOL


def test_evaluate_names_a_missing_parameter():
    with pytest.raises(ValueError, match="needs C"):
        transfer.evaluate(STORED, S, K=1.0)
    with pytest.raises(ValueError, match="not linear"):
        transfer.evaluate(None, S)


@pytest.mark.parametrize("text", ["__import__('os').system('true')", "K.__class__()", "K[0]",
                                  "(lambda: 1)()", "K if C else 2", "'a'", "K < C", "1j",
                                  "[K]", "K @ C", "K // C", "True"])
def test_evaluate_refuses_anything_outside_its_grammar(text):
    bad = dict(STORED, numerator=[text])
    with pytest.raises(ValueError):
        transfer.evaluate(bad, S, K=1.0, C=2.0)


def test_evaluate_dotted_names_and_rational_powers():
    stored = dict(STORED, parameters=["mount.K"], numerator=["mount.K**(1/2)", "-2/4"],
                  denominator=["1"])
    assert transfer.evaluate(stored, np.array([1j]), **{"mount.K": 4.0})[0] == 2j - 0.5
