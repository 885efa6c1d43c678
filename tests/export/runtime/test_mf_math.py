"""The runtime's deterministic math (python/mountfmi/export/runtime/mf_math.c).

* accuracy: mf_math.c (gcc, -O2 -std=c99 -ffp-contract=off, warnings as errors) is called
  through ctypes on ~20,000 arguments per function and compared with mpmath (128 bits):
  every function within 1 ulp (the contract) and within MEASURED ulp (what the code
  achieves today, so that a regression shows);
* the C99 Annex F special values, bit for bit (signed zeros, NaNs);
* the constants and tables of mf_math.c, recomputed here with mpmath;
* visibility (nothing exported from a shared library) and the headers;
* bit identity: mathcheck.c built with gcc for this machine and with zig cc for
  x86_64-linux-gnu.2.17 (run natively), aarch64-linux-gnu.2.17 (qemu-aarch64) and
  x86_64-windows-gnu (wine) prints the same bits for ~15,000 arguments of every function;
  the macOS targets are compiled and linked (nothing here runs them).
"""

import ctypes
import math
import os
import platform
import re
import shutil
import struct
import subprocess
import zlib
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
RUNTIME = HERE.parents[2] / "python" / "mountfmi" / "export" / "runtime"
MATH_C = RUNTIME / "mf_math.c"
CHECK_C = HERE / "mathcheck.c"
FLAGS = ["-O2", "-std=c99", "-ffp-contract=off"]
STRICT = ["-Wall", "-Wextra", "-pedantic", "-Werror"]

# name in mathcheck.c (= the C function without mf_, but mf_ln for log), arity
FUNCS = {"sin": 1, "cos": 1, "tan": 1, "asin": 1, "acos": 1, "atan": 1, "atan2": 2,
         "sinh": 1, "cosh": 1, "tanh": 1, "exp": 1, "expm1": 1, "log": 1, "log1p": 1,
         "log10": 1, "pow": 2, "cbrt": 1}
# mf_sincos's two and mf_sincos2's four results (mathcheck.c), which must be the bits of
# these functions
PAIRED = {"sincos.sin": "sin", "sincos.cos": "cos", "sincos2.sin0": "sin",
          "sincos2.cos0": "cos", "sincos2.sin1": "sin", "sincos2.cos1": "cos"}
# the contract (README): within 1 ulp everywhere; what the code measures today:
CONTRACT_ULP = 1.0
MEASURED_ULP = 0.52

INF = math.inf
NAN_BITS = 0x7FF8000000000000  # the NaN of an invalid operation
DBL_MAX = np.finfo(float).max


def bits(x):
    return struct.unpack("<Q", struct.pack("<d", float(x)))[0]


def from_bits(u):
    return struct.unpack("<d", struct.pack("<Q", int(u)))[0]


def _zig():
    try:
        import ziglang
    except ImportError:
        return None
    exe = Path(ziglang.__file__).parent / ("zig.exe" if os.name == "nt" else "zig")
    return exe if exe.is_file() else None


def _run(cmd, **kw):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, **kw)
    if r.returncode != 0:
        raise AssertionError(f"{' '.join(map(str, cmd))} failed ({r.returncode}):\n"
                             f"{r.stderr[-3000:]}")
    return r


def _need_gcc():
    if shutil.which("gcc") is None:
        pytest.skip("gcc not available")


@pytest.fixture(scope="module")
def build(tmp_path_factory):
    return tmp_path_factory.mktemp("mf_math")


@pytest.fixture(scope="module")
def lib(build):
    """mf_math.c + mathcheck.c (-DMATHCHECK_LIB) as a shared library for ctypes."""
    _need_gcc()
    so = build / "libmathcheck.so"
    _run(["gcc", *FLAGS, *STRICT, "-fPIC", "-shared", "-DMATHCHECK_LIB", f"-I{RUNTIME}",
          CHECK_C, MATH_C, "-o", so, "-lm"])
    dll = ctypes.CDLL(str(so))
    dll.mc_eval.argtypes = [ctypes.c_char_p, ctypes.c_long, ctypes.c_void_p, ctypes.c_void_p,
                            ctypes.c_void_p]
    dll.mc_eval.restype = ctypes.c_int

    def ev(name, x, y=None):
        x = np.ascontiguousarray(x, dtype=np.float64)
        y = x if y is None else np.ascontiguousarray(y, dtype=np.float64)
        assert x.shape == y.shape
        out = np.empty_like(x)
        assert dll.mc_eval(name.encode(), len(x), x.ctypes.data, y.ctypes.data,
                           out.ctypes.data) == 0, name
        return out
    return ev


@pytest.fixture(scope="module")
def mp():
    mpmath = pytest.importorskip("mpmath", reason="mpmath is the accuracy reference")
    mpmath.mp.prec = 128
    return mpmath.mp


# ---- arguments -------------------------------------------------------------------------

def _logu(rng, lo, hi, n, signed=True):
    """n values log-uniform in [lo, hi], random signs if signed"""
    v = np.exp(rng.uniform(np.log(lo), np.log(hi), n))
    return v * rng.choice([-1.0, 1.0], n) if signed else v


def _subnormals(rng, n, signed=True):
    v = np.array([from_bits(b) for b in rng.integers(1, 1 << 52, n, dtype=np.int64)])
    return v * rng.choice([-1.0, 1.0], n) if signed else v


def _near(values):
    """each value with its two neighbours"""
    v = np.asarray(values, dtype=np.float64)
    with np.errstate(over="ignore"):
        return np.concatenate([v, np.nextafter(v, -INF), np.nextafter(v, INF)])


def _pio2_multiples(mp, ks):
    return _near([float(mp.mpf(int(k)) * mp.pi / 2) for k in ks])


def unary_args(name, mp):
    """~20,000 arguments for a one-argument function (seeded: the same every run)"""
    rng = np.random.default_rng(zlib.crc32(name.encode()))
    tiny = np.array([2.0**-27, 2.0**-26, 2.0**-54, 2.0**-60, 2.0**-1022, 5e-324])
    tiny = _near(np.concatenate([tiny, -tiny]))
    if name in ("sin", "cos", "tan"):
        ks = np.concatenate([np.arange(1, 400), rng.integers(400, 683565275, 2200)])
        big_ks = rng.integers(683565276, 2**52, 400, dtype=np.int64)
        return np.concatenate([
            rng.uniform(-4, 4, 4000), _logu(rng, 2.0**-30, 2.0**30, 4000),
            _pio2_multiples(mp, ks),                       # hard cases of the reduction
            _pio2_multiples(mp, big_ks),                   # the same above 2^30
            _logu(rng, 2.0**30, 1.7e308, 3000),            # Payne-Hanek
            _near([float(mp.pi / 4), 2.0**30, 6381956970095103.0 * 2.0**797]), tiny])
    if name == "exp":
        return np.concatenate([
            rng.uniform(-745.2, 709.8, 10000), _logu(rng, 2.0**-60, 1.0, 5000),
            rng.uniform(700, 709.8, 2000), rng.uniform(-745.2, -700, 3000),
            _near([709.782712893384, -745.1332191019411, -708.3964185322641, 0.0027]), tiny])
    if name == "expm1":
        return np.concatenate([
            _logu(rng, 2.0**-60, 709.7, 12000), rng.uniform(-1, 1, 4000),
            rng.uniform(-45, 45, 3000), _near([0.00268, -0.00268, 0.0027, -0.0027]), tiny])
    if name in ("log", "log10"):
        return np.concatenate([
            _logu(rng, 2.0**-1022, 1.7e308, 9700, False), rng.uniform(0.5, 2.0, 4000),
            1.0 + _logu(rng, 2.0**-52, 2.0**-5, 4000),     # near 1
            _subnormals(rng, 1500, False), _near(2.0 ** np.arange(-1074, 1024, 7.0)),
            _near([0.7057291666666666, 1.4114583333333333, DBL_MAX])])
    if name == "log1p":
        return np.concatenate([
            _logu(rng, 2.0**-60, 1e300, 9000, False), -_logu(rng, 2.0**-60, 1.0, 7000, False),
            -1.0 + _logu(rng, 2.0**-53, 2.0**-10, 3500, False),  # near -1
            _near([0.00537, -0.00537, 0.0054, 1.0]), tiny, _subnormals(rng, 500)])
    if name in ("asin", "acos"):
        return np.concatenate([
            rng.uniform(-1, 1, 10000), 1.0 - _logu(rng, 2.0**-53, 2.0**-3, 4000, False),
            -1.0 + _logu(rng, 2.0**-53, 2.0**-3, 3000, False), _logu(rng, 2.0**-60, 0.1, 2500),
            _near([0.5, -0.5, 2.0**-0.5, -(2.0**-0.5)]), tiny])
    if name == "atan":
        return np.concatenate([
            _logu(rng, 2.0**-40, 2.0**80, 15000), rng.uniform(-1.5, 1.5, 5000),
            _near([1.0, -1.0, 1 / 64, 2.0**60, 1e300]), tiny])
    if name in ("sinh", "cosh"):
        return np.concatenate([
            _logu(rng, 2.0**-40, 711, 14000), rng.uniform(-25, 25, 5000),
            _near([0.125, -0.125, 22.0, -22.0, 710.4758600739439, 711.0]), tiny])
    if name == "tanh":
        return np.concatenate([
            _logu(rng, 2.0**-40, 30, 14000), rng.uniform(-3, 3, 5000),
            _near([22.0, -22.0, 19.06, 0.00134]), tiny])
    if name == "cbrt":
        return np.concatenate([
            _logu(rng, 2.0**-1022, 1.7e308, 14000), rng.uniform(-10, 10, 3000),
            _subnormals(rng, 2000), _near([27.0, -8.0, 2.0**-1022]), tiny])
    raise KeyError(name)


def pow_args(mp):
    rng = np.random.default_rng(1234)
    # results spread over the whole range (subnormal ones too): y = z / log(x)
    x = np.exp(rng.uniform(-744, 709, 10000))
    z = rng.uniform(-745.1, 709.7, 10000)
    y = z / np.log(x)
    xs = [x, rng.uniform(0.5, 2.0, 3000), 1.0 + _logu(rng, 2.0**-52, 2.0**-10, 3000),
          -rng.uniform(0.1, 10, 2500), _subnormals(rng, 1500, False),
          np.array([1.0000001, 1.0000001, 0.9999999, 1 + 2.0**-52, 1 - 2.0**-53, 2.0, 10.0])]
    ys = [y, rng.uniform(-100, 100, 3000), rng.uniform(-2.0**40, 2.0**40, 3000),
          rng.integers(-300, 300, 2500).astype(float), rng.uniform(-1.0, 0.02, 1500),
          np.array([1e9, -1e9, 7e9, 2.0**62, 2.0**63, 1023.99, -1074.0])]
    x, y = np.concatenate(xs), np.concatenate(ys)
    return x, y


def atan2_args():
    rng = np.random.default_rng(99)
    n = 20000
    y = np.concatenate([_logu(rng, 2.0**-1000, 2.0**1000, n // 2), rng.uniform(-10, 10, n // 2)])
    x = np.concatenate([_logu(rng, 2.0**-1000, 2.0**1000, n // 2), rng.uniform(-10, 10, n // 2)])
    return y, x


def reference(mp, name, x, y=None):
    mpf = mp.mpf
    if name == "log":
        return mp.log(mpf(x))
    if name == "cbrt":
        return mp.cbrt(mpf(x)) if x >= 0 else -mp.cbrt(mpf(-x))
    if name == "pow":
        return mp.power(mpf(x), mpf(y))
    if name == "atan2":
        return mp.atan2(mpf(x), mpf(y))
    return getattr(mp, name)(mpf(x))


def ulp_errors(mp, got, refs):
    """|got - ref| in units of the last place of ref (2^-1074 below 2^-1022); 0 for an
    overflow to the right infinity; inf for NaN or a wrong infinity"""
    from mpmath.libmp import to_float
    err = np.empty(len(got))
    for i, (g, r) in enumerate(zip(got, refs)):
        if isinstance(r, type(mp.mpc(0))):
            raise AssertionError(f"complex reference {r}")
        if math.isnan(g):
            err[i] = INF
            continue
        h = to_float(r._mpf_, rnd="d")  # truncated: its binade is ref's
        if math.isinf(h) or math.isinf(g):
            if math.isinf(g):
                err[i] = 0.0 if (abs(r) > DBL_MAX and (g > 0) == (r > 0)) else INF
            else:  # a finite result for an overflowing reference
                err[i] = float(abs(abs(r) - abs(mp.mpf(g))) / 2.0**971)
            continue
        if abs(h) < 2.0**-1000:  # near and in the subnormal range: exactly
            ulp = mp.mpf(2) ** max(int(mp.floor(mp.log(abs(r), 2))) - 52, -1074) if r else 0
            err[i] = float(abs(mp.mpf(g) - r) / ulp) if r else (0.0 if g == 0 else INF)
            continue
        lo = float(r - h)
        ulp = 2.0 ** (math.frexp(abs(h))[1] - 53)
        err[i] = abs((g - h) - lo) / ulp
    return err


# ---- accuracy ---------------------------------------------------------------------------

def _report(name, args, err, got):
    k = int(np.argmax(err))
    where = ", ".join(f"{a[k]!r} ({bits(a[k]):016x})" for a in args)
    return f"{name}: max {err[k]:.4f} ulp at {where} -> {got[k]!r}"


@pytest.mark.parametrize("name", [n for n, a in FUNCS.items() if a == 1])
def test_accuracy_unary(lib, mp, name):
    x = unary_args(name, mp)
    x = x[np.isfinite(x)]
    if name in ("asin", "acos"):
        x = x[np.abs(x) <= 1]
    if name == "log1p":
        x = x[x > -1]
    if name in ("log", "log10"):
        x = x[x > 0]
    assert len(x) >= 19000
    got = lib(name, x)
    err = ulp_errors(mp, got, [reference(mp, name, v) for v in x])
    msg = _report(name, (x,), err, got)
    print(msg)
    assert err.max() <= CONTRACT_ULP, msg
    assert err.max() <= MEASURED_ULP, "accuracy regression: " + msg


def test_accuracy_pow(lib, mp):
    x, y = pow_args(mp)
    got = lib("pow", x, y)
    refs = [reference(mp, "pow", a, b) for a, b in zip(x, y)]
    err = ulp_errors(mp, got, refs)
    msg = _report("pow", (x, y), err, got)
    print(msg)
    assert len(x) >= 19000
    assert err.max() <= CONTRACT_ULP, msg
    assert err.max() <= MEASURED_ULP, "accuracy regression: " + msg
    # pow(1.0000001, 1e9) = e^99.99999995... needs log in double-double
    assert got[np.flatnonzero((x == 1.0000001) & (y == 1e9))[0]] == \
        float(mp.power(mp.mpf(1.0000001), 10**9))


def test_accuracy_atan2(lib, mp):
    y, x = atan2_args()
    got = lib("atan2", y, x)
    err = ulp_errors(mp, got, [reference(mp, "atan2", a, b) for a, b in zip(y, x)])
    msg = _report("atan2", (y, x), err, got)
    print(msg)
    assert err.max() <= CONTRACT_ULP, msg
    assert err.max() <= MEASURED_ULP, "accuracy regression: " + msg


def test_exact_results(lib):
    k = np.arange(-1074, 1024, dtype=float)
    assert np.array_equal(lib("pow", np.full_like(k, 2.0), k), 2.0 ** k)
    k = np.arange(0, 23, dtype=float)
    assert np.array_equal(lib("pow", np.full_like(k, 10.0), k), 10.0 ** k)
    assert np.array_equal(lib("log10", 10.0 ** k), k)
    x = np.random.default_rng(3).uniform(-100, 100, 2000)
    assert np.array_equal(lib("pow", x, np.ones_like(x)), x)
    n = np.arange(-1000, 1001, dtype=float)
    assert np.array_equal(lib("cbrt", n ** 3), n)
    assert np.array_equal(lib("cbrt", 2.0 ** (3 * np.arange(-358, 342.0))), 2.0 ** np.arange(-358, 342.0))
    odd = np.array([1.0, 3.0, 2.0**53 - 1, -5.0])
    assert np.array_equal(lib("pow", -np.ones(4), odd), -np.ones(4))
    assert np.array_equal(lib("pow", -np.ones(3), np.array([2.0, 2.0**53, 1e300])), np.ones(3))
    assert lib("pow", np.array([-2.0]), np.array([3.0]))[0] == -8.0
    assert lib("pow", np.array([-2.0]), np.array([-3.0]))[0] == -0.125


# ---- special values (C99 Annex F) --------------------------------------------------------

NAN = float("nan")
PAYLOAD_NAN = from_bits(0x7FF0000000012345)  # signalling, payload 0x12345
Z, NZ = 0.0, -0.0
PI, PIO2, PIO4 = math.pi, math.pi / 2, math.pi / 4

SPECIAL = [  # (function, args, expected); "nan" = the invalid-operation NaN
    ("exp", (Z,), 1.0), ("exp", (NZ,), 1.0), ("exp", (-INF,), Z), ("exp", (INF,), INF),
    ("exp", (709.78,), "finite"), ("exp", (709.79,), INF), ("exp", (-745.13,), 5e-324),
    ("exp", (-745.14,), Z), ("exp", (-1000.0,), Z), ("exp", (1000.0,), INF),
    ("expm1", (Z,), Z), ("expm1", (NZ,), NZ), ("expm1", (-INF,), -1.0), ("expm1", (INF,), INF),
    ("expm1", (-50.0,), -1.0), ("expm1", (710.0,), INF), ("expm1", (5e-324,), 5e-324),
    ("log", (Z,), -INF), ("log", (NZ,), -INF), ("log", (1.0,), Z), ("log", (-1.0,), "nan"),
    ("log", (-INF,), "nan"), ("log", (INF,), INF), ("log", (-5e-324,), "nan"),
    ("log10", (Z,), -INF), ("log10", (NZ,), -INF), ("log10", (1.0,), Z), ("log10", (-1.0,), "nan"),
    ("log10", (INF,), INF),
    ("log1p", (Z,), Z), ("log1p", (NZ,), NZ), ("log1p", (-1.0,), -INF), ("log1p", (-2.0,), "nan"),
    ("log1p", (-INF,), "nan"), ("log1p", (INF,), INF), ("log1p", (-5e-324,), -5e-324),
    ("sin", (Z,), Z), ("sin", (NZ,), NZ), ("sin", (INF,), "nan"), ("sin", (-INF,), "nan"),
    ("sin", (5e-324,), 5e-324), ("sin", (-1e-300,), -1e-300),
    ("cos", (Z,), 1.0), ("cos", (NZ,), 1.0), ("cos", (INF,), "nan"), ("cos", (-INF,), "nan"),
    ("tan", (Z,), Z), ("tan", (NZ,), NZ), ("tan", (INF,), "nan"), ("tan", (-INF,), "nan"),
    ("asin", (Z,), Z), ("asin", (NZ,), NZ), ("asin", (1.0,), PIO2), ("asin", (-1.0,), -PIO2),
    ("asin", (1.0000000000000002,), "nan"), ("asin", (INF,), "nan"),
    ("acos", (1.0,), Z), ("acos", (-1.0,), PI), ("acos", (Z,), PIO2), ("acos", (NZ,), PIO2),
    ("acos", (-1.0000000000000002,), "nan"), ("acos", (-INF,), "nan"),
    ("atan", (Z,), Z), ("atan", (NZ,), NZ), ("atan", (INF,), PIO2), ("atan", (-INF,), -PIO2),
    ("atan", (1e300,), PIO2), ("atan", (1.0,), PIO4),
    ("sinh", (Z,), Z), ("sinh", (NZ,), NZ), ("sinh", (INF,), INF), ("sinh", (-INF,), -INF),
    ("sinh", (711.0,), INF), ("sinh", (-710.0,), "finite"),
    ("cosh", (Z,), 1.0), ("cosh", (NZ,), 1.0), ("cosh", (INF,), INF), ("cosh", (-INF,), INF),
    ("cosh", (-711.0,), INF),
    ("tanh", (Z,), Z), ("tanh", (NZ,), NZ), ("tanh", (INF,), 1.0), ("tanh", (-INF,), -1.0),
    ("tanh", (25.0,), 1.0),
    ("cbrt", (Z,), Z), ("cbrt", (NZ,), NZ), ("cbrt", (INF,), INF), ("cbrt", (-INF,), -INF),
    ("cbrt", (-27.0,), -3.0), ("cbrt", (5e-324,), 2.0**-358),
    # atan2
    ("atan2", (Z, Z), Z), ("atan2", (NZ, Z), NZ), ("atan2", (Z, NZ), PI), ("atan2", (NZ, NZ), -PI),
    ("atan2", (Z, -1.0), PI), ("atan2", (NZ, -1.0), -PI), ("atan2", (Z, 1.0), Z),
    ("atan2", (NZ, 1.0), NZ), ("atan2", (1.0, Z), PIO2), ("atan2", (-1.0, NZ), -PIO2),
    ("atan2", (1.0, -INF), PI), ("atan2", (-1.0, -INF), -PI), ("atan2", (1.0, INF), Z),
    ("atan2", (-1.0, INF), NZ), ("atan2", (INF, 1.0), PIO2), ("atan2", (-INF, -1.0), -PIO2),
    ("atan2", (INF, -INF), 3 * PI / 4), ("atan2", (-INF, -INF), -3 * PI / 4),
    ("atan2", (INF, INF), PIO4), ("atan2", (-INF, INF), -PIO4),
    ("atan2", (Z, -INF), PI), ("atan2", (NZ, INF), NZ), ("atan2", (1e-300, 1e300), Z),
    ("atan2", (-1e-300, -1e300), -PI), ("atan2", (5e-324, 1.0), 5e-324),
    # pow
    *[("pow", (x, y), 1.0) for x in (Z, NZ, 1.0, -1.0, INF, -INF, NAN, 2.5) for y in (Z, NZ)],
    *[("pow", (1.0, y), 1.0) for y in (NAN, INF, -INF, 0.5, -1e300)],
    ("pow", (-1.0, INF), 1.0), ("pow", (-1.0, -INF), 1.0),
    ("pow", (Z, -3.0), INF), ("pow", (NZ, -3.0), -INF), ("pow", (Z, -2.0), INF),
    ("pow", (NZ, -2.0), INF), ("pow", (NZ, -2.5), INF), ("pow", (NZ, -INF), INF),
    ("pow", (Z, -INF), INF), ("pow", (Z, 3.0), Z), ("pow", (NZ, 3.0), NZ),
    ("pow", (NZ, 2.0), Z), ("pow", (NZ, 0.5), Z), ("pow", (NZ, INF), Z), ("pow", (Z, 1e300), Z),
    ("pow", (0.5, -INF), INF), ("pow", (-0.5, -INF), INF), ("pow", (2.0, -INF), Z),
    ("pow", (-2.0, -INF), Z), ("pow", (0.5, INF), Z), ("pow", (-0.5, INF), Z),
    ("pow", (2.0, INF), INF), ("pow", (-2.0, INF), INF),
    ("pow", (-INF, -3.0), NZ), ("pow", (-INF, -2.0), Z), ("pow", (-INF, -0.5), Z),
    ("pow", (-INF, 3.0), -INF), ("pow", (-INF, 2.0), INF), ("pow", (-INF, 0.5), INF),
    ("pow", (INF, -1.0), Z), ("pow", (INF, 1e-300), INF),
    ("pow", (-2.0, 0.5), "nan"), ("pow", (-2.0, -1e-300), "nan"), ("pow", (-INF, NAN), NAN),
    ("pow", (NAN, 1.0), NAN), ("pow", (2.0, NAN), NAN),
    ("pow", (10.0, 309.0), INF), ("pow", (-10.0, 309.0), -INF), ("pow", (10.0, -400.0), Z),
    ("pow", (-10.0, -401.0), NZ), ("pow", (2.0, -1074.0), 5e-324), ("pow", (2.0, 1024.0), INF),
    ("pow", (1.0000000000000002, 2.0**70), INF), ("pow", (0.9999999999999999, 2.0**70), Z),
    ("pow", (-0.9999999999999999, 2.0**70), Z),
]


def _same(got, expected):
    if expected == "nan":
        return bits(got) == NAN_BITS
    if expected == "finite":
        return math.isfinite(got)
    if isinstance(expected, float) and math.isnan(expected):
        return math.isnan(got)
    return bits(got) == bits(expected)


def test_special_values(lib):
    bad = []
    for name, args, expected in SPECIAL:
        got = lib(name, *(np.array([a]) for a in args))[0]
        if not _same(got, expected):
            bad.append(f"{name}{args} = {got!r} ({bits(got):016x}), expected {expected!r}")
    assert not bad, "\n".join(bad)


def test_nan_propagation(lib):
    """A NaN argument comes back quieted with its payload: the same bits on x86 and ARM."""
    quiet = bits(PAYLOAD_NAN) | 0x0008000000000000
    for name, arity in FUNCS.items():
        cases = [(PAYLOAD_NAN,)] if arity == 1 else [(PAYLOAD_NAN, 0.5), (0.5, PAYLOAD_NAN)]
        for args in cases:
            got = lib(name, *(np.array([a]) for a in args))[0]
            assert bits(got) == quiet, (name, args, hex(bits(got)))
        got = lib(name, *(np.array([-NAN]) for _ in range(arity)))[0]
        assert bits(got) == bits(-NAN), name  # sign kept too


def test_sincos_is_sin_and_cos(lib, mp):
    """mf_sincos (the generated code's sin/cos pairs of one angle, codegen.pair_sincos)
    and mf_sincos2 (two such pairs at once, codegen.pair_sincos2) give exactly mf_sin's
    and mf_cos's bits: pairing never changes a result."""
    rng = np.random.default_rng(11)
    x = np.concatenate([unary_args("sin", mp), unary_args("cos", mp),
                        rng.uniform(-1e6, 1e6, 20000), _logu(rng, 1e-310, 1e308, 20000),
                        np.array([0.0, -0.0, INF, -INF, math.nan, PAYLOAD_NAN, 2.0**-26,
                                  -(2.0**-26), 2.0**-27, np.nextafter(2.0**-26, 0)])])
    for paired, name in PAIRED.items():
        got, want = lib(paired, x), lib(name, x)
        assert np.array_equal(got.view(np.uint64), want.view(np.uint64)), paired


def test_odd_symmetry(lib):
    rng = np.random.default_rng(8)
    x = np.concatenate([rng.uniform(-50, 50, 3000), _logu(rng, 1e-300, 1e300, 3000)])
    for name in ("sin", "tan", "atan", "sinh", "tanh", "cbrt", "asin"):
        v = x / np.abs(x).max() if name == "asin" else x
        assert np.array_equal(lib(name, -v), -lib(name, v), equal_nan=True), name
    for name in ("cos", "cosh"):
        assert np.array_equal(lib(name, -x), lib(name, x), equal_nan=True), name


# ---- constants --------------------------------------------------------------------------

def _c_arrays(text):
    """name -> list of numbers of every `static const double|uint32_t NAME... = ...;`"""
    out = {}
    for m in re.finditer(r"static const (double|uint32_t) (\w+)(?:\[[^=]*\])? = (.*?);", text,
                         re.S):
        kind, name, body = m.groups()
        if kind == "double":
            toks = re.findall(r"-?0x[0-9a-f.]+p[+-]?\d+|-?\d+\.\d+", body)
            out[name] = [float.fromhex(t) if "x" in t else float(t) for t in toks]
        else:
            out[name] = [int(t, 16) for t in re.findall(r"0x([0-9a-f]+)u", body)]
    return out


def test_constants_are_mpmath_values(mp):
    """Every table and constant of mf_math.c, recomputed (the code's header says how)."""
    with mp.workprec(400):
        def rn(x, prec=53):
            with mp.workprec(prec):
                return float(+mp.mpf(x))

        def dd(x):
            hi = rn(x)
            return [hi, rn(mp.mpf(x) - hi)]
        c = _c_arrays(MATH_C.read_text())
        ln2 = mp.log(2)
        fac = mp.factorial
        want = {
            "SHIFT": [1.5 * 2.0**52], "PIO4": [rn(mp.pi / 4)],
            "EXP_INV_LN2_128": [rn(128 / ln2)],
            "EXP_L1": [rn(ln2 / 128, 32)],
            "LN2_HI42": [rn(ln2, 42)], "LN2_LO42": [rn(ln2 - rn(ln2, 42))],
            "LN2_HI": dd(ln2)[:1], "LN2_LO": dd(ln2)[1:],
            "INV_LN10_HI": dd(1 / mp.log(10))[:1], "INV_LN10_LO": dd(1 / mp.log(10))[1:],
            "TWO_OVER_PI": [rn(2 / mp.pi)],
            "PI_HI": dd(mp.pi)[:1], "PI_LO": dd(mp.pi)[1:], "PI3O4_HI": [rn(3 * mp.pi / 4)],
            "CBRT2": [rn(mp.cbrt(2))], "CBRT4": [rn(mp.cbrt(4))],
            "EXP_C": [rn(1 / fac(i)) for i in range(2, 8)],
            "LOG1P_C": [rn(mp.mpf((-1) ** i) / (i + 3)) for i in range(7)],
            "SINCOS_S": [rn(mp.mpf(-1) ** (i + 1) / fac(2 * i + 3)) for i in range(3)],
            "SINCOS_C": [rn(mp.mpf(-1) ** i / fac(2 * i + 2)) for i in range(4)],
            "SINCOS_T": sum((dd(mp.sin(mp.mpf(j) / 64)) + dd(mp.cos(mp.mpf(j) / 64))
                             for j in range(51)), []),
            "SINH_C": [rn(1 / fac(2 * i + 3)) for i in range(6)],
            "EXP_T": sum((dd(mp.mpf(2) ** (mp.mpf(j) / 128)) for j in range(128)), []),
        }
        l1 = want["EXP_L1"][0]
        want["EXP_L2"] = [rn(ln2 / 128 - l1)]
        want["EXP_L3"] = [rn(ln2 / 128 - l1 - want["EXP_L2"][0])]
        p1 = rn(mp.pi / 2)
        p2 = rn(mp.pi / 2 - p1)
        want.update(PIO2_1=[p1], PIO2_2=[p2], PIO2_3=[rn(mp.pi / 2 - p1 - p2)])
        # 2/pi: 64 zero bits, then 1216 fraction bits
        with mp.workprec(1400):
            big = int(mp.floor(2 / mp.pi * mp.mpf(2) ** 1216))
        want["TWO_OVER_PI_BITS"] = [0, 0] + [(big >> (32 * (37 - i))) & 0xFFFFFFFF
                                             for i in range(38)]
        # atan at j/32: a0 = atan(c) dd, then the exact Taylor coefficients
        atan_t = []
        for j in range(33):
            cc = Fraction(j, 32)
            D = 1 + cc * cc
            g = [1 / D, -(2 * cc) / D**2]
            for k in range(2, 11):
                g.append(-(2 * cc * g[k - 1] + g[k - 2]) / D)
            a = [g[k - 1] / k for k in range(1, 12)]
            a1h = rn(mp.mpf(a[0].numerator) / a[0].denominator)
            a1l = a[0] - Fraction(a1h)
            atan_t += dd(mp.atan(mp.mpf(j) / 32)) + [a1h, rn(mp.mpf(a1l.numerator) / a1l.denominator)]
            atan_t += [rn(mp.mpf(v.numerator) / v.denominator) for v in a[1:]]
        want["ATAN_T"] = atan_t
        # asin at j/32: g = (1 - (c+h)^2)^(-1/2) = sum g_k h^k, D g_(k+1) (k+1) =
        # (2k+1) c g_k + k g_(k-1), D = 1 - c^2; a_k = g_(k-1)/k
        asin_t = []
        for j in range(17):
            cc = mp.mpf(j) / 32
            D = 1 - cc * cc
            g = [1 / mp.sqrt(D), cc / D**1.5]
            for k in range(1, 11):
                g.append(((2 * k + 1) * cc * g[k] + k * g[k - 1]) / (D * (k + 1)))
            a = [g[k - 1] / k for k in range(1, 13)]
            asin_t += dd(mp.asin(cc)) + dd(a[0]) + [rn(v) for v in a[1:]]
        want["ASIN_T"] = asin_t
        # log: 256 intervals of the bits from LOG_OFF, ih = 1/middle to 9 bits, c = 1/ih
        off = 0x3FF0000000000000 - round(2**44 * 2 / 3) - 150 * 2**44
        assert f"#define LOG_OFF 0x{off:016x}u" in MATH_C.read_text()
        log_t = []
        for i in range(256):
            lo, hi = from_bits(off + i * 2**44), from_bits(off + (i + 1) * 2**44 - 1)
            mid = (Fraction(lo) + Fraction(hi)) / 2
            if i == 150:
                cc, ih, eps = 1.0, 1.0, 0.0
            else:
                ih = rn(mp.mpf(mid.denominator) / mid.numerator, 9)
                cc = rn(1 / mp.mpf(ih))
                eps = Fraction(cc) * Fraction(ih) - 1
                assert Fraction(float(eps)) == eps  # c ih - 1 is a double
                eps = float(eps)
                assert (cc < 1) == (hi < 1)         # Sterbenz for m - c
            rmax = max(abs(Fraction(m) * Fraction(ih) - 1) for m in (lo, hi))
            assert rmax < Fraction(54, 10000)       # the range of log1p_kernel
            lg = dd(-mp.log(mp.mpf(ih)))
            assert i == 150 or abs(lg[0]) >= rmax   # fast_two_sum in log_kernel
            log_t += [cc, ih, eps] + lg
        want["LOG_T"] = log_t
    missing = sorted(set(c) - set(want))
    assert not missing, f"constants without a check here: {missing}"
    for name, values in want.items():
        assert name in c, name
        assert c[name] == values, name


# ---- visibility and headers -----------------------------------------------------------------

def test_hidden_and_includable(build):
    """mf_math.h works after mountfmi_model.h + <math.h> alone and next to mf_runtime.h;
    a shared library exports none of the mf_ functions."""
    _need_gcc()
    model = build / "model_like.c"
    model.write_text('#include "mountfmi_model.h"\n#include <math.h>\n#include "mf_math.h"\n'
                     "double mf_probe(double x) { return mf_sin(x) + mf_ln(x) + sin(x); }\n")
    both = build / "runtime_like.c"
    both.write_text('#include "mf_runtime.h"\n#include "mf_math.h"\n#include "mf_runtime.h"\n'
                    '#include "mf_math.h"\n'
                    "double mf_probe2(double x) { return mf_pow(x, 0.2); }\n")
    so = build / "probe.so"
    _run(["gcc", *FLAGS, *STRICT, "-fPIC", "-shared", f"-I{RUNTIME}", model, both, MATH_C,
          "-o", so, "-lm"])
    if shutil.which("nm") is None:
        pytest.skip("nm not available")
    dyn = _run(["nm", "-D", "--defined-only", so]).stdout.split()
    assert "mf_probe" in dyn and "mf_probe2" in dyn
    assert not [s for s in dyn if s.startswith(("mf_sin", "mf_ln", "mf_pow", "mf_exp"))]
    assert "main(" not in MATH_C.read_text()  # the runtime folder holds no test code


# ---- bit identity across platforms ---------------------------------------------------------

def identity_args():
    """Arguments for mathcheck: consecutive pairs are the pow and atan2 arguments."""
    rng = np.random.default_rng(2024)
    spec = np.array([0.0, -0.0, INF, -INF, NAN, PAYLOAD_NAN, 5e-324, -5e-324, 1e-310, 2.0**-1022,
                     1.0, -1.0, 0.5, -0.5, 2.0, -2.0, 3.0, -3.0, 0.1, 709.79, -745.14, DBL_MAX,
                     -DBL_MAX, 1.0000000000000002, 0.9999999999999999, 2.0**30, 2.0**53 + 2])
    pairs = [np.stack(np.meshgrid(spec, spec), -1).reshape(-1, 2)]
    px = np.concatenate([np.exp(rng.uniform(-744, 709, 2000)), rng.uniform(-3, 3, 1000)])
    pz = rng.uniform(-745.1, 709.7, 3000)
    with np.errstate(divide="ignore"):
        py = np.where(rng.random(3000) < 0.7, pz / np.log(np.abs(px)), np.round(pz / 10))
    pairs.append(np.stack([px, py], -1))
    pairs.append(np.stack([_logu(rng, 1e-300, 1e300, 1500), _logu(rng, 1e-300, 1e300, 1500)], -1))
    unary = [rng.uniform(-10, 10, 2000), _logu(rng, 1e-300, 1e300, 2000), rng.uniform(-1, 1, 1000),
             _logu(rng, 2.0**29, 2.0**31, 500), _subnormals(rng, 300),
             np.array([from_bits(b) for b in rng.integers(0, 2**63, 1500, dtype=np.int64)]),
             np.array([from_bits(int(b) | (1 << 63)) for b in rng.integers(0, 2**63, 500, dtype=np.int64)])]
    u = np.concatenate(unary)
    u = u[: len(u) // 2 * 2]
    vals = np.concatenate([np.concatenate(pairs).ravel(), u])
    return [bits(v) for v in vals]


PLATFORMS = ["x86_64-linux-gnu.2.17", "aarch64-linux-gnu.2.17", "x86_64-windows-gnu"]
MACOS = ["x86_64-macos.10.15", "aarch64-macos.11.0"]


@pytest.fixture(scope="module")
def argfile(build):
    path = build / "args.txt"
    path.write_text("".join(f"{b:016x}\n" for b in identity_args()))
    return path


@pytest.fixture(scope="module")
def host_output(build, argfile):
    _need_gcc()
    exe = build / "mathcheck-gcc"
    _run(["gcc", *FLAGS, *STRICT, f"-I{RUNTIME}", CHECK_C, MATH_C, "-o", exe, "-lm"])
    out = _run([exe, argfile.name], cwd=build).stdout.splitlines()
    n = len(identity_args())
    assert len(out) == sum(n if a == 1 else n // 2 for a in FUNCS.values()) + n * len(PAIRED)
    return out


def _zig_build(target, build, ext=""):
    zig = _zig()
    if zig is None:
        _missing("ziglang is not installed (pip install ziglang==0.17.1)")
    exe = build / f"mathcheck-{target}{ext}"
    _run([zig, "cc", "-target", target, *FLAGS, *STRICT, f"-I{RUNTIME}", CHECK_C, MATH_C,
          "-o", exe, "-lm"])
    return exe


def _compare(host, out, what):
    out = [line.rstrip("\r") for line in out.splitlines()]
    assert len(out) == len(host), f"{what}: {len(out)} lines, {len(host)} expected"
    diff = [(h, o) for h, o in zip(host, out) if h != o]
    assert not diff, f"{what}: {len(diff)} results differ, first: {diff[:5]}"


def _missing(why: str):
    """CI installs every tool (ci/test.sh): there a missing one is a failure, not a skip."""
    if os.environ.get("CI"):
        pytest.fail(why)
    pytest.skip(why)


@pytest.mark.parametrize("target", PLATFORMS)
def test_bit_identical(build, argfile, host_output, target, tmp_path):
    if target.startswith("x86_64-linux"):
        if platform.machine() not in ("x86_64", "AMD64"):
            pytest.skip("the x86_64 Linux binary needs an x86_64 host")
        cmd = []
    elif target.startswith("aarch64-linux"):
        sysroot = Path("/usr/aarch64-linux-gnu")
        if shutil.which("qemu-aarch64") is None or not sysroot.is_dir():
            _missing("qemu-aarch64 and /usr/aarch64-linux-gnu are needed "
                     "(apt-get install qemu-user libc6-arm64-cross)")
        cmd = ["qemu-aarch64", "-L", str(sysroot)]
    else:
        if shutil.which("wine") is None:
            _missing("wine is needed (apt-get install wine)")
        cmd = ["wine"]
    exe = _zig_build(target, build, ".exe" if "windows" in target else "")
    env = dict(os.environ, WINEPREFIX=str(tmp_path / "wine"), WINEDEBUG="-all")
    r = subprocess.run([*cmd, str(exe), argfile.name], cwd=build, env=env,
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, f"{target}: exit {r.returncode}\n{r.stderr[-2000:]}"
    _compare(host_output, r.stdout, target)  # stdout only: wine talks on stderr


def test_bit_identical_under_other_flags(build, argfile, host_output):
    """The pragmas in mf_math.c keep gcc from contracting to fused multiply-adds even
    with -ffp-contract=fast on an FMA machine (clang honours its pragma unless
    -ffp-contract=fast is given, which the exporter never does); -O0/-O3 change nothing."""
    _need_gcc()
    variants = [["-O0", "-std=c99"], ["-O3", "-std=gnu11"]]
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.exists() and " fma " in cpuinfo.read_text():
        variants.append(["-O2", "-std=gnu11", "-march=native", "-ffp-contract=fast"])
    for i, flags in enumerate(variants):
        exe = build / f"mathcheck-variant{i}"
        _run(["gcc", *flags, f"-I{RUNTIME}", CHECK_C, MATH_C, "-o", exe, "-lm"])
        _compare(host_output, _run([exe, argfile.name], cwd=build).stdout, " ".join(flags))


@pytest.mark.parametrize("target", MACOS)
def test_macos_builds(build, target):
    exe = _zig_build(target, build)
    assert exe.stat().st_size > 0


def test_speed_against_libm(build, host_output):
    """mf_ functions against glibc's (which uses FMA where the CPU has it): printed, and
    a loose bound so that a pathological slowdown shows (README: within ~3x)."""
    exe = build / "mathcheck-gcc"
    out = _run([exe, "--bench", "100000"]).stdout.split("\n")
    ratios = {}
    for line in filter(None, out):
        name, mine, libm = line.split()
        ratios[name] = float(mine) / max(float(libm), 1e-3)
        print(f"{name:6s} {float(mine):7.1f} ns  libm {float(libm):6.1f} ns  x{ratios[name]:.1f}")
    assert set(ratios) == set(FUNCS) | set(PAIRED)
    assert max(ratios.values()) < 10, ratios
