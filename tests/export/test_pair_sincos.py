"""codegen.pair_sincos: a sin and a cos of one angle in CasADi's C become one mf_sincos
call, and codegen.pair_sincos2: two such calls one mf_sincos2, only where that cannot
change what the function computes; compiled, the paired and the unpaired code give the
same bits (the shipped source, and random straight-line programs with reused scalars)."""
import ctypes
import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

from mountfmi.export.codegen import pair_sincos, pair_sincos2

ROOT = Path(__file__).resolve().parents[2]
RUNTIME = ROOT / "python" / "mountfmi" / "export" / "runtime"


def _body(*lines):
    return "\n".join(["static int casadi_f0(const casadi_real** arg, casadi_real** res) {",
                      *("  " + s for s in lines), "  return 0;", "}"])


def test_pairs_either_order():
    code = _body("a1=arg[0][0];", "a2=mf_sin(a1);", "a3=(a2*a2);", "a4=mf_cos(a1);",
                 "a5=mf_cos(a3);", "a6=(a3+a5);", "a7=mf_sin(a3);", "res[0][0]=(a4+a7);")
    out = pair_sincos(code)
    assert "  mf_sincos(a1,&a2,&a4);" in out and "a4=mf_cos(a1);" not in out
    assert "  mf_sincos(a3,&a7,&a5);" in out and "a7=mf_sin(a3);" not in out
    assert out.count("\n") == code.count("\n") - 2


@pytest.mark.parametrize("between, why", [
    ("a1=(a1+a9);", "the angle changes in between"),
    ("a9=(a4*a2);", "the cosine's variable is read in between"),
    ("a4=(a2+a9);", "the cosine's variable is assigned in between"),
    ("if (res[1]!=0) res[1][0]=a4;", "the cosine's variable is written out in between"),
])
def test_no_pair_when_it_could_change_a_result(between, why):
    code = _body("a1=arg[0][0];", "a2=mf_sin(a1);", between, "a4=mf_cos(a1);",
                 "res[0][0]=(a2+a4);")
    assert pair_sincos(code) == code, why


def test_no_pair_across_functions():
    code = _body("a1=arg[0][0];", "a2=mf_sin(a1);") + "\n" + _body("a1=arg[0][0];",
                                                                      "a4=mf_cos(a1);")
    assert pair_sincos(code) == code


def test_no_pair_of_two_sines_or_into_the_angle():
    code = _body("a1=arg[0][0];", "a2=mf_sin(a1);", "a3=mf_sin(a1);", "a1=mf_cos(a1);")
    assert pair_sincos(code) == code


def _compile(source: str, out: Path) -> ctypes.CDLL:
    subprocess.run(["gcc", "-O2", "-std=c99", "-ffp-contract=off", "-fPIC", "-shared",
                    f"-I{RUNTIME}", "-x", "c", "-", str(RUNTIME / "mf_math.c"), "-o", str(out),
                    "-lm"], input=source, text=True, check=True, capture_output=True)
    return ctypes.CDLL(str(out))


@pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")
def test_paired_model_gives_the_same_bits(tmp_path, monkeypatch):
    """The multisine source's generated equations as shipped (paired) and generated with
    the pass switched off, compiled: the same outputs to the bit at random parameters
    and times, so no pair moved a computation past a use; and the source's eval and dydt
    are its combined pass (one generated body) with the same bits."""
    from mountfmi.export import codegen, frontend, package
    with zipfile.ZipFile(ROOT / "fmus" / "BaseMultisine.fmu") as z:
        shipped = z.read("sources/model.c").decode()
    # every line's angle once, two by two: eval, dydt and eval_dydt share one body
    assert shipped.count("mf_sincos2(") == 16 and shipped.count("mf_sincos(") == 0
    assert "mf_cas_evald(" in shipped and "mf_cas_eval(" not in shipped
    assert "mf_cas_dydt(" not in shipped
    monkeypatch.setattr(codegen, "pair_sincos", lambda code: code)
    tree = frontend.load_library(package.DEFAULT_LIBRARY)
    unpaired = package.fmu_sources("MountFMI.FMUs.BaseMultisine", tree)[0].model_c
    assert "mf_sincos(" not in unpaired and unpaired.count("mf_sin(") == 32
    probe = ("\nint probe(const double *p, double t, double *out) {\n"
             "    return MF_MODEL.eval_dydt(p, t, 0, 0, 0, out, out + 3, out + 3 + MF_MODEL.nw);\n"
             "}\nint probe_apart(const double *p, double t, double *out) {\n"
             "    return MF_MODEL.eval(p, t, 0, 0, 0, out, out + 3) |\n"
             "           MF_MODEL.dydt(p, t, 0, 0, out + 3 + MF_MODEL.nw);\n"
             "}\nint nw(void) { return MF_MODEL.nw; }\nint np_(void) { return MF_MODEL.np; }\n")
    libs = [_compile(src + probe, tmp_path / f"m{k}.so")
            for k, src in enumerate((shipped, unpaired))]
    nw, npar = libs[0].nw(), libs[0].np_()
    rng = np.random.default_rng(5)
    p = rng.uniform(0.1, 40.0, npar)
    times = rng.uniform(-50.0, 5000.0, 200)
    dp = ctypes.POINTER(ctypes.c_double)
    outs = []
    for lib, fn in ((libs[0], "probe"), (libs[1], "probe"), (libs[0], "probe_apart")):
        getattr(lib, fn).argtypes = [dp, ctypes.c_double, dp]
        res = np.zeros((times.size, 3 + nw + 3))
        for row, t in zip(res, times):
            assert getattr(lib, fn)(p.ctypes.data_as(dp), t, row.ctypes.data_as(dp)) == 0
        outs.append(res)
    assert np.all(np.isfinite(outs[0]))
    assert np.array_equal(outs[0].view(np.uint64), outs[1].view(np.uint64))
    assert np.array_equal(outs[0].view(np.uint64), outs[2].view(np.uint64))


def test_two_pairs_become_one_call_with_the_second_angle_moved_up():
    code = _body("a1=arg[0][0];", "mf_sincos(a1,&a2,&a3);", "a4=(a2*a3);", "a5=arg[0][1];",
                 "a5=(a5+a1);", "mf_sincos(a5,&a6,&a7);", "res[0][0]=(a4+a6+a7);")
    out = pair_sincos2(code)
    assert out == _body("a1=arg[0][0];", "a5=arg[0][1];", "a5=(a5+a1);",
                        "mf_sincos2(a1,a5,&a2,&a3,&a6,&a7);", "a4=(a2*a3);",
                        "res[0][0]=(a4+a6+a7);")


@pytest.mark.parametrize("lines, why", [
    (["a4=(a2+a1);", "mf_sincos(a4,&a5,&a6);"], "the second angle needs the first's sine"),
    (["a4=arg[0][1];", "if (res[1]!=0) res[1][0]=a2;", "mf_sincos(a4,&a5,&a6);"],
     "not straight-line scalar code in between"),
])
def test_no_double_pair_when_it_would_change_a_result(lines, why):
    code = _body("a1=arg[0][0];", "a8=arg[0][2];", "mf_sincos(a1,&a2,&a3);", *lines,
                 "res[0][0]=(a2+a3+a5+a6+a1);")
    assert pair_sincos2(code) == code, why


@pytest.mark.parametrize("lines, renamed, why", [
    (["a9=(a8*a1);", "a8=arg[0][1];", "mf_sincos(a8,&a5,&a6);"], "a8",
     "a statement that stays reads what a moved one writes"),
    (["a9=(a1*a1);", "a9=arg[0][1];", "mf_sincos(a9,&a5,&a6);"], "a9",
     "a statement that stays writes what a moved one writes"),
    (["a2=arg[0][1];", "mf_sincos(a2,&a5,&a6);"], "a2",
     "a moved statement writes the first call's result"),
    (["a5=(a1*a1);", "a4=arg[0][1];", "mf_sincos(a4,&a5,&a6);"], "a5",
     "a statement that stays writes the second call's result"),
    (["a9=(a6*a1);", "a4=arg[0][1];", "mf_sincos(a4,&a5,&a6);"], "a6",
     "a statement that stays reads the second call's result"),
])
def test_a_conflict_is_merged_through_a_fresh_scalar(lines, renamed, why):
    """CasADi's reused scalars: the moved statement (or the second call) writes a fresh
    scalar a10 and a copy to the old name stands where it stood."""
    code = _body("a1=arg[0][0];", "a8=arg[0][2];", "mf_sincos(a1,&a2,&a3);", *lines,
                 "res[0][0]=(a2+a3+a5+a6+a1+a9);")
    out = pair_sincos2(code)
    assert "mf_sincos2(" in out and "  casadi_real a10" in out, why
    assert f"  {renamed}=a10;" in out, why


def test_the_first_angle_may_change_in_between():
    """The merged call reads both angles before anything in between runs."""
    code = _body("a1=arg[0][0];", "mf_sincos(a1,&a2,&a3);", "a4=arg[0][1];", "a1=(a4*a4);",
                 "mf_sincos(a4,&a5,&a6);", "res[0][0]=(a1+a2+a3+a5+a6);")
    assert _body("a1=arg[0][0];", "a4=arg[0][1];", "mf_sincos2(a1,a4,&a2,&a3,&a5,&a6);",
                 "a1=(a4*a4);", "res[0][0]=(a1+a2+a3+a5+a6);") == pair_sincos2(code)


def _random_program(rng, k: int, nvar: int = 8, nstmt: int = 40) -> str:
    """A CasADi-like straight-line function over reused scalars a0..a7 with sin/cos pairs
    (mf_sincos) among the statements: the kind of code pair_sincos2 rewrites."""
    out = [f"static int prog{k}(const double** arg, double** res) {{",
           "  double " + ",".join(f"a{i}" for i in range(nvar)) + ";"]
    out += [f"  a{i}=arg[0][{i}];" for i in range(nvar)]
    for _ in range(nstmt):
        r = rng.random()
        v = [f"a{i}" for i in rng.choice(nvar, 3, replace=False)]
        if r < 0.35:
            out.append(f"  mf_sincos({v[0]},&{v[1]},&{v[2]});")
        elif r < 0.5:
            out.append(f"  {v[0]}=arg[0][{int(rng.integers(nvar))}];")
        else:
            op = "+-*"[int(rng.integers(3))]
            out.append(f"  {v[0]}=({v[1]}{op}{v[2]});")
        if rng.random() < 0.1:   # keep the values moderate
            out.append(f"  {v[0]}=({v[0]}*1e-3);")
    out += [f"  res[0][{i}]=a{i};" for i in range(nvar)] + ["  return 0;", "}"]
    return "\n".join(out)


@pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")
def test_random_programs_give_the_same_bits(tmp_path):
    """300 random straight-line programs with reused scalars, compiled as generated and as
    pair_sincos2 rewrites them: the same outputs to the bit on random inputs (and most of
    them have calls merged, so the rewriting is exercised)."""
    rng = np.random.default_rng(2)
    progs = [_random_program(rng, k) for k in range(300)]
    merged = [pair_sincos2(p).replace(f"prog{k}(", f"merged{k}(") for k, p in enumerate(progs)]
    assert sum("mf_sincos2(" in m for m in merged) > 150
    assert sum("casadi_real a" in m for m in merged) > 50    # merged through fresh scalars
    src = ("#include \"mf_math.h\"\ntypedef double casadi_real;\n"
           + "\n".join(progs + merged) + "\n")
    src += "int run(int k, int which, const double *x, double *y) {\n  const double *a[1] = {x};\n"
    src += "  double *r[1] = {y};\n  switch (which * 1000 + k) {\n"
    src += "".join(f"  case {k}: return prog{k}(a, r);\n  case {1000 + k}: return merged{k}(a, r);\n"
                   for k in range(300))
    src += "  }\n  return 1;\n}\n"
    lib = _compile(src, tmp_path / "progs.so")
    dp = ctypes.POINTER(ctypes.c_double)
    lib.run.argtypes = [ctypes.c_int, ctypes.c_int, dp, dp]
    for k in range(300):
        for _ in range(3):
            x = rng.uniform(-30.0, 30.0, 8)
            y0, y1 = np.zeros(8), np.zeros(8)
            assert lib.run(k, 0, x.ctypes.data_as(dp), y0.ctypes.data_as(dp)) == 0
            assert lib.run(k, 1, x.ctypes.data_as(dp), y1.ctypes.data_as(dp)) == 0
            assert np.array_equal(y0.view(np.uint64), y1.view(np.uint64)), (k, merged[k])
