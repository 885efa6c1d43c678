"""codegen.pair_sincos: a sin and a cos of one angle in CasADi's C become one mf_sincos
call only where that cannot change what the function computes; compiled, the paired and
the unpaired code give the same bits."""
import ctypes
import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

from mountfmi.export.codegen import pair_sincos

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
    # every line's angle once: eval, dydt and eval_dydt share one generated body
    assert shipped.count("mf_sincos(") == 32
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
