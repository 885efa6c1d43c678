"""Explicit model -> C source (`model.c`, defining MF_MODEL) and modelDescription.xml.

CasADi writes dependency-free C for the right-hand side, outputs, Jacobian, guards and
start values; we add a thin wrapper with fixed-size work arrays on the stack (so the
code has no global mutable state) and the variable table the runtime reads.  The
ModelStructure dependencies are the structural sparsity of the same expressions
(`dependencies`: also those of the initial unknowns on parameters and start values).
Everything here is deterministic: no timestamps, and the GUID is a content hash.
"""
from __future__ import annotations

import dataclasses
import hashlib
import math
import re
import xml.etree.ElementTree as ET

import casadi as ca
import numpy as np

from .frontend import ModelicaError
from .structure import ExplicitModel

__all__ = ["GeneratedModel", "generate", "generate3", "build_description", "VariableEntry"]

MAX_INPUT_DERIVATIVE_ORDER = 3  # what the runtime supports (Taylor polynomial of inputs)

_KIND = {"parameter": "MF_PARAMETER", "input": "MF_INPUT", "output": "MF_OUTPUT",
         "state": "MF_STATE", "derivative": "MF_DERIVATIVE", "local": "MF_LOCAL",
         "calculatedParameter": "MF_LOCAL"}

_UNITS = {  # SI base-unit exponents for UnitDefinitions
    "m": dict(m=1), "m/s": dict(m=1, s=-1), "m/s2": dict(m=1, s=-2), "s": dict(s=1),
    "kg": dict(kg=1), "N": dict(kg=1, m=1, s=-2), "N/m": dict(kg=1, s=-2),
    "N.s/m": dict(kg=1, s=-1), "Hz": dict(s=-1), "rad": dict(rad=1), "1": {},
    "m/s3": dict(m=1, s=-3), "N/s": dict(kg=1, m=1, s=-3), "W": dict(kg=1, m=2, s=-3),
}


@dataclasses.dataclass
class VariableEntry:
    """One row of the value-reference table (vr = position)."""

    name: str
    kind: str  # parameter, calculatedParameter, input, output, state, derivative, local
    index: int
    description: str = ""
    unit: str | None = None
    start: float | None = None
    min: float = -math.inf
    max: float = math.inf
    derivative_of: int | None = None  # vr of the state, for derivatives


@dataclasses.dataclass
class GeneratedModel:
    model_identifier: str
    model_c: str
    model_description: str
    guid: str  # FMI 2 guid, or FMI 3 instantiationToken
    variables: list[VariableEntry]
    fmi_version: int = 2
    build_description: str | None = None  # FMI 3 sources/buildDescription.xml


def _fmt(v: float) -> str:
    if v == math.inf:
        return "INFINITY"
    if v == -math.inf:
        return "-INFINITY"
    return format(float(v), ".17g")


def _xml_num(v: float) -> str:
    return format(float(v), ".17g")


def _c_string(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _functions(m: ExplicitModel):
    p, x, u, t = m.p, m.x, m.u, m.t
    xdot = ca.vertcat(*m.derivatives) if m.derivatives else ca.SX(0, 1)
    y = ca.vertcat(*[e for _, e in m.outputs]) if m.outputs else ca.SX(0, 1)
    w = ca.vertcat(*[e for _, e in m.locals]) if m.locals else ca.SX(0, 1)
    f_eval = ca.Function("mf_cas_eval", [p, t, x, u], [xdot, y, w])
    xu = ca.vertcat(x, u)
    jac_sx = ca.jacobian(ca.vertcat(xdot, y), xu)
    f_jac = ca.Function("mf_cas_jac", [p, t, x, u], [ca.densify(jac_sx)])
    g = ca.vertcat(*[c for c, _ in m.checks]) if m.checks else ca.SX(0, 1)
    f_check = ca.Function("mf_cas_check", [p], [g])
    x0 = ca.vertcat(*m.state_start) if m.state_start else ca.SX(0, 1)
    f_start = ca.Function("mf_cas_start", [p], [x0])
    # the explicit time dependence of the outputs (sources: s, v, a formulas of time), for
    # exact output derivatives; structurally zero for models without `time` in y
    dydt = ca.jacobian(y, t)
    f_dydt = ca.Function("mf_cas_dydt", [p, t, x, u], [ca.densify(dydt)])
    funcs = [f_eval, f_jac, f_check, f_start, f_dydt]
    if dydt.nnz():
        # outputs with explicit time (sources): eval and dydt in one pass, common
        # subexpressions shared (the sin/cos of every line once instead of three times),
        # for the runtime's values cache: the output derivatives then cost nothing more
        funcs.append(ca.Function("mf_cas_evald", [p, t, x, u], [xdot, y, w, ca.densify(dydt)],
                                 {"cse": True}))
    return funcs


def _wrapper(f: ca.Function, c_name: str, args: str, call_args: list[str], outs: list[str]) -> str:
    """A C function with the runtime's signature calling CasADi's f; an output "0" is
    one the caller does not want (CasADi's code skips a null result)."""
    n_arg, n_res = max(f.sz_arg(), 1), max(f.sz_res(), 1)
    n_iw, n_w = max(f.sz_iw(), 1), max(f.sz_w(), 1)
    lines = [f"static int {c_name}({args}) {{",
             f"    const casadi_real *arg[{n_arg}] = {{0}};",
             f"    casadi_real *res[{n_res}] = {{0}};",
             f"    casadi_int cas_iw[{n_iw}];",
             f"    casadi_real cas_w[{n_w}];"]
    lines += [f"    arg[{i}] = {a};" for i, a in enumerate(call_args)]
    lines += [f"    res[{i}] = {r};" for i, r in enumerate(outs) if r != "0"]
    lines += [f"    return {f.name()}(arg, res, cas_iw, cas_w, 0) ? -1 : 0;", "}"]
    return "\n".join(lines)


def _hidden_inputs(m: ExplicitModel) -> list[str]:
    return list(m.table["inputs"]) if getattr(m, "table", None) else []


def _table_function(m: ExplicitModel) -> ca.Function | None:
    """mf_cas_targ(p, t) = [tau; dtau/dt]: where the runtime evaluates the table's
    spline (the local named by __MountFMI(table(argument=...)), a function of p and t
    only, so it never depends on the values it selects)."""
    if not getattr(m, "table", None):
        return None
    name = m.table["argument"]
    expr = next((e for v, e in m.locals if v.name == name), None)
    if expr is None:
        raise ValueError(f"{m.name}: the table argument {name} was eliminated (no local)")
    free = {s.name() for s in ca.symvar(expr)} - {s.name() for s in ca.symvar(m.p)} - {m.t.name()}
    if free:
        raise ValueError(f"{m.name}: the table argument {name} depends on {sorted(free)}; "
                         "it may depend on parameters and time only")
    nu, hidden = len(m.inputs), _hidden_inputs(m)
    if [v.name for v in m.inputs[nu - 3:]] != hidden:
        raise ValueError(f"{m.name}: the table's inputs must be the last three inputs")
    return ca.Function("mf_cas_targ", [m.p, m.t], [ca.vertcat(expr, ca.jacobian(expr, m.t))])


def variable_table(m: ExplicitModel) -> list[VariableEntry]:
    """Value references in one table: parameters, calculated parameters, inputs,
    outputs, states, derivatives, locals."""
    rows: list[VariableEntry] = []
    for i, v in enumerate(m.parameters):
        rows.append(VariableEntry(v.name, "parameter", i, v.description, v.unit,
                                  float(v.binding), v.min, v.max))
    calc = [(v, e) for v, e in m.locals if v.kind == "parameter"]
    plain = [(v, e) for v, e in m.locals if v.kind != "parameter"]
    local_index = {id(v): i for i, (v, _) in enumerate(m.locals)}
    for v, _ in calc:
        rows.append(VariableEntry(v.name, "calculatedParameter", local_index[id(v)],
                                  v.description, v.unit))
    hidden = _hidden_inputs(m)
    for i, v in enumerate(m.inputs):
        if v.name in hidden:
            continue  # filled by the runtime from the table, not a variable of the FMU
        start = float(v.start) if isinstance(v.start, float) else 0.0
        rows.append(VariableEntry(v.name, "input", i, v.description, v.unit, start, v.min, v.max))
    for i, (v, _) in enumerate(m.outputs):
        rows.append(VariableEntry(v.name, "output", i, v.description, v.unit))
    state_vr = {}
    for i, v in enumerate(m.states):
        s = m.state_start[i]
        start = float(s) if s.is_constant() else None
        state_vr[i] = len(rows)
        rows.append(VariableEntry(v.name, "state", i, v.description, v.unit, start))
    for i, v in enumerate(m.states):
        unit = None
        if v.unit:
            unit = {"m": "m/s", "m/s": "m/s2", "m/s2": "m/s3"}.get(v.unit)
        rows.append(VariableEntry(f"der({v.name})", "derivative", i, f"time derivative of {v.name}",
                                  unit, derivative_of=state_vr[i]))
    for v, _ in plain:
        rows.append(VariableEntry(v.name, "local", local_index[id(v)], v.description, v.unit))
    return rows


def array_sizes(m: ExplicitModel, rows: list[VariableEntry]) -> list[int] | None:
    """FMI 3 array variables: per row (vr), the number of elements of the array variable
    that starts there (1 a scalar, 0 a further element of an array, which has no value
    reference of its own in FMI 3); None for a model without arrays.  An array's
    elements must be consecutive rows of one kind with the same unit and bounds."""
    if not m.arrays:
        return None
    where = {r.name: vr for vr, r in enumerate(rows)}
    sizes = [1] * len(rows)
    for name, elements in m.arrays.items():
        vrs = [where.get(e) for e in elements]
        if any(v is None for v in vrs):
            continue  # not in the variable table (e.g. derivatives that stay states)
        first = rows[vrs[0]]
        if (vrs != list(range(vrs[0], vrs[0] + len(vrs)))
                or any((rows[v].kind, rows[v].unit, rows[v].min, rows[v].max)
                       != (first.kind, first.unit, first.min, first.max) for v in vrs)):
            raise ModelicaError(f"{m.name}: the elements of the array {name} are not "
                                "consecutive variables of one kind, unit and bounds; the FMI 3 "
                                "export needs them so (one array variable)")
        if first.kind not in ("parameter", "local", "calculatedParameter"):
            raise ModelicaError(f"{m.name}: the array {name} is {first.kind}; the FMI 3 export "
                                "supports arrays of parameters and local variables only")
        sizes[vrs[0]] = len(vrs)
        for v in vrs[1:]:
            sizes[v] = 0
    return sizes


# C's elementary functions -> the runtime's deterministic ones (runtime/mf_math.c): libm's
# differ between platforms in the last bit, the FMU's results must not.
DETERMINISTIC_MATH = {"sin": "mf_sin", "cos": "mf_cos", "tan": "mf_tan", "asin": "mf_asin",
                      "acos": "mf_acos", "atan": "mf_atan", "atan2": "mf_atan2",
                      "sinh": "mf_sinh", "cosh": "mf_cosh", "tanh": "mf_tanh", "exp": "mf_exp",
                      "expm1": "mf_expm1", "log": "mf_ln", "log1p": "mf_log1p",
                      "log10": "mf_log10", "pow": "mf_pow", "cbrt": "mf_cbrt"}
# exact in IEEE arithmetic (correctly rounded or exact by definition) on every platform
EXACT_MATH = frozenset({"sqrt", "fabs", "floor", "ceil", "trunc", "round", "fmod", "fmin",
                        "fmax", "copysign", "ldexp", "frexp"})
# what else <math.h> offers that CasADi can emit: left to the platform's libm
PLATFORM_MATH = frozenset({"asinh", "acosh", "atanh", "erf", "erfc", "hypot", "exp2",
                           "log2", "tgamma", "lgamma", "remainder", "nearbyint", "rint"})
_CALL = re.compile(r"(?<![A-Za-z0-9_.])([a-z][a-z0-9]*)\s*\(")


def platform_math(code: str) -> list[str]:
    """The libm functions a generated model.c still calls (no deterministic twin)."""
    return sorted({f for f in _CALL.findall(code) if f in PLATFORM_MATH})


def deterministic_math(code: str) -> tuple[str, list[str]]:
    """CasADi's C with every libm call that has a deterministic twin renamed to it, and
    the libm functions still called (whose last bits may then differ by platform)."""
    left = platform_math(code)
    return _CALL.sub(lambda mo: DETERMINISTIC_MATH.get(mo.group(1), mo.group(1)) + "(", code), left


_TRIG = re.compile(r"^\s*(a\d+)=mf_(sin|cos)\((a\d+)\);$")
_TOKEN = re.compile(r"\ba\d+\b")


def pair_sincos(code: str) -> str:
    """CasADi's C with each `A=mf_sin(X); ... B=mf_cos(X);` pair (either order) of one
    function body made one `mf_sincos(X,&A,&B);` at the first line: one argument
    reduction instead of two, the same bits (mf_math.c). Only where that is exactly
    equivalent: straight-line statements between, X not assigned there, B not named."""
    lines = code.split("\n")
    gone: set[int] = set()
    for i, line in enumerate(lines):
        mo = _TRIG.match(line)
        if not mo or i in gone:
            continue
        a, kind, arg = mo.groups()
        seen: set[str] = set()
        for j in range(i + 1, len(lines)):
            text = lines[j]
            other = _TRIG.match(text)
            if (other and j not in gone and other.group(2) != kind and other.group(3) == arg
                    and other.group(1) not in seen and other.group(1) not in (a, arg)):
                b = other.group(1)
                sn, cs = (a, b) if kind == "sin" else (b, a)
                lines[i] = f"{line[:len(line) - len(line.lstrip())]}mf_sincos({arg},&{sn},&{cs});"
                gone.add(j)
                break
            body = text.strip()
            if not text.startswith("  ") or body.startswith(("return", "}", "{")):
                break  # the end of the function body
            if body.split("=", 1)[0] == arg:
                break  # X changes
            seen.update(_TOKEN.findall(text))
    return "\n".join(line for k, line in enumerate(lines) if k not in gone)


_SINCOS = re.compile(r"^(\s*)mf_sincos\((a\d+),&(a\d+),&(a\d+)\);$")
_ASSIGN = re.compile(r"^\s*(a\d+)=([^;]*);$")


def _statement(line: str):
    """(defs, uses) of a straight-line scalar assignment of CasADi's C that only reads the
    function's arguments (arg, never written) and its scalars, else None."""
    mo = _ASSIGN.match(line)
    if mo and not re.search(r"\b(res|w|iw)\b", mo.group(2)):
        return {mo.group(1)}, set(_TOKEN.findall(mo.group(2)))
    return None


def pair_sincos2(code: str) -> str:
    """Consecutive `mf_sincos` calls of pair_sincos's output two by two as one
    `mf_sincos2` (mf_math.c: the same bits, both reductions side by side): the second
    call's angle and the statements it needs move up before the first call, where that is
    exactly equivalent: straight-line scalar statements between, and the moved ones not
    reading the first call's results.  CasADi reuses its scalars, so a moved statement
    (or the second call) may write what the first call or a statement left behind reads
    or writes: it then writes a fresh scalar (declared where it is first written), and a
    copy to the old name stands where the statement stood."""
    lines = code.split("\n")
    tokens = _TOKEN.findall(code)
    width = len(tokens[0]) - 1 if tokens else 4
    counter = [max((int(t[1:]) for t in tokens), default=0)]

    def fresh() -> str:
        counter[0] += 1
        return f"a{counter[0]:0{width}d}"

    def sub(text: str, ren: dict) -> str:
        return _TOKEN.sub(lambda mo: ren.get(mo.group(0), mo.group(0)), text)

    i = 0
    while i < len(lines):
        first = _SINCOS.match(lines[i])
        if not first:
            i += 1
            continue
        j, stmts = i + 1, {}
        while j < len(lines) and not _SINCOS.match(lines[j]):
            st = _statement(lines[j])
            if st is None:
                break
            stmts[j] = st
            j += 1
        if j >= len(lines) or not _SINCOS.match(lines[j]):
            i = j if j > i else i + 1
            continue
        defs1, uses1 = {first.group(3), first.group(4)}, {first.group(2)}
        second = _SINCOS.match(lines[j])
        need, moved = {second.group(2)}, []
        for k in range(j - 1, i, -1):      # the backward slice of the second angle
            d, u = stmts[k]
            if d & need:
                moved.append(k)
                need = (need - d) | u
        if need & defs1:                   # the second angle needs the first call
            i = j
            continue
        ind = first.group(1)
        block, rest, ren = [], [], {}
        before = [(defs1, uses1)]          # what runs before a moved statement now ...
        for k in range(i + 1, j):          # ... and ran before it: conflicts to rename
            d, u = stmts[k]
            if k not in moved:
                rest.append(lines[k])
                before.append((d, u))
                continue
            (v,), mo = d, _ASSIGN.match(lines[k])
            rhs = sub(mo.group(2), ren)
            if any(v in dm or v in um for dm, um in before):
                nv = fresh()
                block.append(f"{ind}casadi_real {nv}={rhs};")
                rest.append(f"{ind}{v}={nv};")
                before.append(({v}, {nv}))
                ren[v] = nv
            else:
                block.append(f"{ind}{v}={rhs};")
                ren.pop(v, None)
        x2 = ren.get(second.group(2), second.group(2))
        outs, copies = [], []
        for o in (second.group(3), second.group(4)):
            if any(o in dm or o in um for dm, um in before):
                no = fresh()
                block.append(f"{ind}casadi_real {no};")
                copies.append(f"{ind}{o}={no};")
                outs.append(no)
            else:
                outs.append(o)
        block.append(f"{ind}mf_sincos2({first.group(2)},{x2},&{first.group(3)},"
                     f"&{first.group(4)},&{outs[0]},&{outs[1]});")
        lines[i:j + 1] = block + rest + copies
        i += len(block) + len(rest) + len(copies)
    return "\n".join(lines)


def _model_c(m: ExplicitModel, identifier: str, rows: list[VariableEntry], guid: str,
             time_row: bool = False) -> str:
    """model.c; with time_row (FMI 3) the variable table ends with the independent
    variable `time` (MF_TIME, vr = len(rows)), which FMI 2 leaves implicit."""
    funcs = _functions(m)
    f_targ = _table_function(m)
    # with the combined pass (sources), mf_eval and mf_dydt call it too: one generated
    # body instead of three (a third of the compile time of a many-line source)
    f_eval, f_jac, f_check, f_start, f_dydt = funcs[:5]
    f_evald = funcs[5] if len(funcs) > 5 else None
    if f_evald:
        funcs = [f_jac, f_check, f_start, f_evald]
    cg = ca.CodeGenerator("mf_casadi", {"with_header": False, "casadi_real": "double",
                                        "casadi_int": "long long int", "main": False,
                                        "verbose": False, "mex": False})
    for f in funcs + ([f_targ] if f_targ else []):
        cg.add(f)
    cas = cg.dump()
    # CasADi declares its functions extern; keep them private to this shared library.
    for f in funcs + ([f_targ] if f_targ else []):
        cas = cas.replace(f"CASADI_SYMBOL_EXPORT int {f.name()}(", f"static int {f.name()}(")
    cas = pair_sincos2(pair_sincos(deterministic_math(cas)[0]))
    sig = "const double *p, double t, const double *x, const double *u, "
    if f_evald:
        eval_c = _wrapper(f_evald, "mf_eval", sig + "double *xdot, double *y, double *w",
                          ["p", "&t", "x", "u"], ["xdot", "y", "w", "0"])
        dydt_c = _wrapper(f_evald, "mf_dydt", sig + "double *dy", ["p", "&t", "x", "u"],
                          ["0", "0", "0", "dy"])
    else:
        eval_c = _wrapper(f_eval, "mf_eval", sig + "double *xdot, double *y, double *w",
                          ["p", "&t", "x", "u"], ["xdot", "y", "w"])
        dydt_c = _wrapper(f_dydt, "mf_dydt", sig + "double *dy", ["p", "&t", "x", "u"], ["dy"])
    exp = m.experiment
    out = [
        f"/* Generated by MountFMI from Modelica class {m.name}. Do not edit. */",
        "#include <math.h>",
        "#include <stddef.h>",
        '#include "mountfmi_model.h"',
        '#include "mf_math.h"   /* deterministic sin, exp, pow, ...: the same bits everywhere */',
        "",
        "/* ---- CasADi-generated equations ---- */",
        "#if defined(__GNUC__)  /* CasADi's signatures carry work arrays it may not use */",
        "#pragma GCC diagnostic push",
        '#pragma GCC diagnostic ignored "-Wunused-parameter"',
        "#endif",
        cas,
        "#if defined(__GNUC__)",
        "#pragma GCC diagnostic pop",
        "#endif",
        "/* ---- wrappers: work arrays on the stack, no global mutable state ---- */",
        eval_c,
        _wrapper(f_jac, "mf_jac",
                 "const double *p, double t, const double *x, const double *u, double *J",
                 ["p", "&t", "x", "u"], ["J"]),
        _wrapper(f_check, "mf_check", "const double *p, double *g", ["p"], ["g"]),
        _wrapper(f_start, "mf_start", "const double *p, double *x0", ["p"], ["x0"]),
        dydt_c,
        _wrapper(f_evald, "mf_evald",
                 "const double *p, double t, const double *x, const double *u, "
                 "double *xdot, double *y, double *w, double *dy",
                 ["p", "&t", "x", "u"], ["xdot", "y", "w", "dy"]) if f_evald else "",
        *([_wrapper(f_targ, "mf_targ", "const double *p, double t, double *tau", ["p", "&t"],
                    ["tau"])] if f_targ else []),
        "",
        "static const mf_variable mf_vars[] = {",
    ]
    for r in rows:
        start = r.start if r.start is not None else 0.0
        out.append(f"    {{{_c_string(r.name)}, {_KIND[r.kind]}, {r.index}, {_fmt(start)}, "
                   f"{_fmt(r.min)}, {_fmt(r.max)}, 0}},")
    if time_row:
        out.append('    {"time", MF_TIME, 0, 0, -INFINITY, INFINITY, 0},')
    elif not rows:
        out.append('    {"", MF_TIME, 0, 0, 0, 0, 0},')
    out.append("};")
    out.append("")
    sizes = array_sizes(m, rows) if time_row else None
    if sizes is not None:  # FMI 3 array variables (runtime/fmi3.c)
        out.append("static const int mf_array_size[] = {")
        out += [f"    {', '.join(map(str, sizes[i:i + 16]))}," for i in range(0, len(sizes), 16)]
        out.append("    1,  /* time */")
        out.append("};")
        out.append("")
    msgs = [msg for _, msg in m.checks]
    out.append("static const char *const mf_check_messages[] = {")
    out += [f"    {_c_string(s)}," for s in msgs] or ['    "",']
    out.append("};")
    out += [
        "",
        "const mf_model MF_MODEL = {",
        f"    {_c_string(identifier)}, {_c_string(guid)},",
        f"    {len(m.states)}, {len(m.inputs)}, {len(m.outputs)}, {len(m.parameters)}, {len(m.locals)},",
        f"    {len(rows) + (1 if time_row else 0)}, mf_vars,",
        "    mf_eval, mf_jac,",
        f"    {len(m.checks)}, mf_check, mf_check_messages,",
        "    mf_start,",
        f"    {_fmt(exp.get('StartTime', 0.0))}, {_fmt(exp.get('StopTime', 1.0))}, "
        f"{_fmt(exp.get('Tolerance', 1e-8))}, {_fmt(exp.get('Interval', 1e-3))},",
        "    mf_dydt,",
        f"    {'mf_evald' if f_evald else 'NULL'},",
    ]
    out.append("    mf_array_size," if sizes is not None else "    NULL,  /* no array variables */")
    out += [
        (f"    {_c_string(m.table['file'])}, {len(m.inputs) - 3}, mf_targ,  /* table: mf_table.c */"
         if f_targ else "    NULL, 0, NULL,  /* no table */"),
        "};",
        "",
    ]
    return "\n".join(out)


def _structural(expr: ca.SX, columns: list[tuple[ca.SX, object]]) -> list[set]:
    """Per element of `expr`, the keys of the columns (symbol, key) it depends on
    structurally: the sparsity of CasADi's Jacobian, the same analysis as mf_jac's."""
    n = expr.numel()
    if n == 0 or not columns:
        return [set() for _ in range(n)]
    sp = ca.jacobian(expr, ca.vertcat(*[c for c, _ in columns])).sparsity()
    out = [set() for _ in range(n)]
    for r, c in zip(*sp.get_triplet()):
        out[r].add(columns[c][1])
    return out


def dependencies(m: ExplicitModel, rows: list[VariableEntry], time_vr: int | None = None):
    """(run, init): the ModelStructure dependencies, by value reference (0-based rows).

    run: each output and state derivative -> the inputs and states it depends on (the
    knowns of Continuous-Time Mode and of communication points), and time (`time_vr`,
    FMI 3's independent variable) when it depends on it explicitly.
    init: each initial unknown -> its knowns in Initialization Mode (FMI 2.0 2.2.8, FMI
    3.0 2.4.8): the inputs, the variables with initial="exact" (the free parameters and
    the states with a literal start) and time; an unknown that depends on no input lists
    none, so an importer sees no algebraic loop at initialization through it (without
    the attribute FMI reads "depends on every known").  The initial unknowns are the
    outputs, the state derivatives, the calculated parameters and the states whose start
    is an expression of parameters (these enter the others through that expression).
    A table's inputs (filled by the runtime from the spline at the table argument, a
    function of parameters and time) stand for what that argument depends on."""
    vr_of = {(r.kind, r.index): vr for vr, r in enumerate(rows)}
    nx = len(m.states)
    exact = [i for i in range(nx) if m.state_start[i].is_constant()]
    x_init = ca.vertcat(*[m.states[i].sym if i in exact else m.state_start[i]
                          for i in range(nx)]) if nx else ca.SX(0, 1)
    hidden = set(_hidden_inputs(m))
    table_inputs = [(v.sym, ("table", v.name)) for v in m.inputs if v.name in hidden]
    inputs = [(v.sym, vr_of[("input", i)]) for i, v in enumerate(m.inputs)
              if v.name not in hidden]
    states = [(m.states[i].sym, vr_of[("state", i)]) for i in range(nx)]
    time = [(m.t, "time")]
    params = [(v.sym, vr_of[("parameter", i)]) for i, v in enumerate(m.parameters)]
    through_table = set()
    if table_inputs:
        arg = next(e for v, e in m.locals if v.name == m.table["argument"])
        (through_table,) = _structural(arg, params + time)

    def keys(found: set, knowns: set) -> list[int]:
        if any(isinstance(k, tuple) for k in found):
            found = (found | (through_table & knowns)) - {k for k in found
                                                          if isinstance(k, tuple)}
        if "time" in found:
            found = (found - {"time"}) | ({time_vr} if time_vr is not None else set())
        return sorted(found)

    xdot = ca.vertcat(*m.derivatives) if m.derivatives else ca.SX(0, 1)
    y = ca.vertcat(*[e for _, e in m.outputs]) if m.outputs else ca.SX(0, 1)
    unknowns = [("derivative", i) for i in range(xdot.numel())] + \
               [("output", i) for i in range(y.numel())]
    run_found = _structural(ca.vertcat(xdot, y), states + inputs + table_inputs + time)
    run = {vr_of[u]: keys(f, {"time"}) for u, f in zip(unknowns, run_found) if u in vr_of}

    calc = [(i, e) for i, (v, e) in enumerate(m.locals) if v.kind == "parameter"]
    start = [(i, m.state_start[i]) for i in range(nx) if i not in exact]
    init_expr = ca.vertcat(ca.substitute(ca.vertcat(xdot, y), m.x, x_init) if nx
                           else ca.vertcat(xdot, y),
                           *[e for _, e in calc], *[e for _, e in start])
    init_unknowns = (unknowns + [("calculatedParameter", i) for i, _ in calc]
                     + [("state", i) for i, _ in start])
    init_found = _structural(init_expr, inputs + [states[i] for i in exact] + params
                             + table_inputs + time)
    init = {vr_of[u]: keys(f, through_table) for u, f in zip(init_unknowns, init_found)
            if u in vr_of}
    return run, init


def _merge_arrays(deps: dict, sizes: list[int] | None) -> dict:
    """FMI 3: an array variable is one unknown and one known, at its first element's
    value reference (a scalar's own): the union of its elements' dependencies."""
    if sizes is None:
        return deps
    first, head = {}, 0
    for vr, n in enumerate(sizes):
        head = vr if n else head
        first[vr] = head
    out: dict[int, set] = {}
    for vr, ds in deps.items():
        out.setdefault(first[vr], set()).update(first.get(d, d) for d in ds)
    return {vr: sorted(ds) for vr, ds in out.items()}


def _units_logs_experiment(root, units: set, exp: dict) -> None:
    """UnitDefinitions (if any unit), LogCategories and DefaultExperiment: the same
    elements, in the same order, in FMI 2 and FMI 3 model descriptions."""
    if units:
        ud = ET.SubElement(root, "UnitDefinitions")
        for u in sorted(units):
            ue = ET.SubElement(ud, "Unit", {"name": u})
            if u in _UNITS:
                ET.SubElement(ue, "BaseUnit", {k: str(v) for k, v in _UNITS[u].items()})
    cats = ET.SubElement(root, "LogCategories")
    for name, desc in (("logEvents", "Events"), ("logStatusWarning", "Warnings"),
                       ("logStatusError", "Errors"), ("logAll", "Everything")):
        ET.SubElement(cats, "Category", {"name": name, "description": desc})
    ET.SubElement(root, "DefaultExperiment", {
        "startTime": _xml_num(exp.get("StartTime", 0.0)),
        "stopTime": _xml_num(exp.get("StopTime", 1.0)),
        "tolerance": _xml_num(exp.get("Tolerance", 1e-8)),
        "stepSize": _xml_num(exp.get("Interval", 1e-3))})


def _catalogue_xml(iface, described: dict | None) -> None:
    """The catalogue declaration and the derived transfer function, inside the MountFMI
    Interface element (FMI 2 allows one element per vendor Tool; FMI 3 uses the same
    layout so that one reader serves both):

        <Catalogue mount="series" role="forceElement" linear="true"/>
        <TransferFunction of="dynamicStiffness" variable="s" definition="..." parameters="K C">
          <Numerator><Coefficient power="1" value="C*K"/><Coefficient power="0" value="0"/></Numerator>
          <Denominator><Coefficient power="1" value="C"/><Coefficient power="0" value="K"/></Denominator>
        </TransferFunction>

    `mount` is absent for the shared roles (body, baseExcitation), `linear` for roles
    that carry no transfer function, TransferFunction for those and for nonlinear models.
    Coefficients are in the highest power of s first; see export/transfer.py."""
    if not described or not described.get("catalogue"):
        return
    cat = described["catalogue"]
    attrs = {"mount": cat["mount"]} if cat.get("mount") is not None else {}
    attrs["role"] = cat["role"]
    if cat.get("signal") is not None:
        attrs["signal"] = cat["signal"]
    if described.get("linear") is not None:
        attrs["linear"] = "true" if described["linear"] else "false"
    ET.SubElement(iface, "Catalogue", attrs)
    tf = described.get("transfer")
    if not tf:
        return
    el = ET.SubElement(iface, "TransferFunction", {
        "of": tf["of"], "variable": tf["variable"], "definition": tf["definition"],
        "parameters": " ".join(tf["parameters"])})
    for tag, key in (("Numerator", "numerator"), ("Denominator", "denominator")):
        part = ET.SubElement(el, tag)
        n = len(tf[key])
        for i, c in enumerate(tf[key]):
            ET.SubElement(part, "Coefficient", {"power": str(n - 1 - i), "value": c})


def _model_description(m: ExplicitModel, identifier: str, rows, guid: str,
                       sources: list[str], about: dict[str, str],
                       described: dict | None = None) -> str:
    root = ET.Element("fmiModelDescription", {
        "fmiVersion": "2.0", "modelName": m.name, "guid": guid,
        "description": m.description, **about,
        "variableNamingConvention": "structured", "numberOfEventIndicators": "0",
    })
    common = {"modelIdentifier": identifier, "canGetAndSetFMUstate": "true",
              "canSerializeFMUstate": "true", "providesDirectionalDerivative": "true",
              "canNotUseMemoryManagementFunctions": "true"}
    me = ET.SubElement(root, "ModelExchange", {**common, "completedIntegratorStepNotNeeded": "true"})
    cs = ET.SubElement(root, "CoSimulation", {
        **common, "canHandleVariableCommunicationStepSize": "true",
        "canInterpolateInputs": "true", "maxOutputDerivativeOrder": "1"})
    for el in (me, cs):
        sf = ET.SubElement(el, "SourceFiles")
        for s in sources:
            ET.SubElement(sf, "File", {"name": s})
    _units_logs_experiment(root, {r.unit for r in rows if r.unit}, m.experiment)
    # FMI 2 cannot say "input v_a is the derivative of input s_a", nor how many input
    # derivatives fmi2SetRealInputDerivatives accepts; importers that know MountFMI read
    # it here (the harness does), others see plain inputs and canInterpolateInputs.
    va = ET.SubElement(root, "VendorAnnotations")
    tool = ET.SubElement(va, "Tool", {"name": "MountFMI"})
    iface = ET.SubElement(tool, "Interface",
                          {"maxInputDerivativeOrder": str(MAX_INPUT_DERIVATIVE_ORDER)})
    for k in sorted(m.input_derivatives):
        ET.SubElement(iface, "InputDerivative", {"input": k, "derivative": m.input_derivatives[k]})
    _catalogue_xml(iface, described)
    mv = ET.SubElement(root, "ModelVariables")
    for vr, r in enumerate(rows):
        attrs = {"name": r.name, "valueReference": str(vr)}
        if r.description:
            attrs["description"] = r.description
        real = {}
        if r.kind == "parameter":
            attrs.update(causality="parameter", variability="fixed", initial="exact")
            real["start"] = _xml_num(r.start)
        elif r.kind == "calculatedParameter":
            attrs.update(causality="calculatedParameter", variability="fixed", initial="calculated")
        elif r.kind == "input":
            attrs.update(causality="input", variability="continuous")
            real["start"] = _xml_num(r.start)
        elif r.kind == "output":
            attrs.update(causality="output", variability="continuous", initial="calculated")
        elif r.kind == "state":
            if r.start is not None:
                attrs.update(causality="local", variability="continuous", initial="exact")
                real["start"] = _xml_num(r.start)
            else:
                attrs.update(causality="local", variability="continuous", initial="calculated")
        elif r.kind == "derivative":
            attrs.update(causality="local", variability="continuous", initial="calculated")
            real["derivative"] = str(r.derivative_of + 1)
        else:
            attrs.update(causality="local", variability="continuous", initial="calculated")
        if r.unit:
            real["unit"] = r.unit
        if r.min != -math.inf:
            real["min"] = _xml_num(r.min)
        if r.max != math.inf:
            real["max"] = _xml_num(r.max)
        sv = ET.SubElement(mv, "ScalarVariable", attrs)
        order = ("declaredType", "quantity", "unit", "min", "max", "start", "derivative")
        ET.SubElement(sv, "Real", {k: real[k] for k in order if k in real})
    ms = ET.SubElement(root, "ModelStructure")
    run, init = dependencies(m, rows)   # FMI 2 indices: value reference + 1

    def unknown(parent, vr, deps):
        ds = [d + 1 for d in deps[vr]]
        ET.SubElement(parent, "Unknown", {"index": str(vr + 1),
                                          "dependencies": " ".join(map(str, ds)),
                                          "dependenciesKind": " ".join(["dependent"] * len(ds))})

    for tag, kind, deps in (("Outputs", "output", run), ("Derivatives", "derivative", run)):
        vrs = [vr for vr, r in enumerate(rows) if r.kind == kind]
        if vrs:
            el = ET.SubElement(ms, tag)
            for vr in vrs:
                unknown(el, vr, deps)
    if init:
        el = ET.SubElement(ms, "InitialUnknowns")
        for vr in sorted(init):
            unknown(el, vr, init)
    ET.indent(root, "  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _model_description3(m: ExplicitModel, identifier: str, rows, token: str,
                        about: dict[str, str], described: dict | None = None) -> str:
    """FMI 3.0 modelDescription.xml: the same variables and value references as FMI 2
    (vr = position in the variable table) plus the independent variable `time` at
    vr = len(rows); ModelStructure refers to value references.  A Modelica array (FMI 2:
    scalars f[1] ... f[n] at consecutive vrs) is one array variable `f` with a
    <Dimension> at the vr of its first element (`array_sizes`)."""
    time_vr = len(rows)
    root = ET.Element("fmiModelDescription", {
        "fmiVersion": "3.0", "modelName": m.name, "instantiationToken": token,
        "description": m.description, **about,
        "variableNamingConvention": "structured",
    })
    common = {"modelIdentifier": identifier, "canGetAndSetFMUState": "true",
              "canSerializeFMUState": "true", "providesDirectionalDerivatives": "true",
              "providesAdjointDerivatives": "true"}
    ET.SubElement(root, "ModelExchange", {**common, "needsCompletedIntegratorStep": "false"})
    # No input derivatives in FMI 3 Co-Simulation: inputs are held over each doStep.
    ET.SubElement(root, "CoSimulation", {
        **common, "canHandleVariableCommunicationStepSize": "true",
        "maxOutputDerivativeOrder": "1", "hasEventMode": "false",
        "providesIntermediateUpdate": "false", "mightReturnEarlyFromDoStep": "false"})
    _units_logs_experiment(root, {r.unit for r in rows if r.unit} | {"s"}, m.experiment)
    mv = ET.SubElement(root, "ModelVariables")
    ET.SubElement(mv, "Float64", {"name": "time", "valueReference": str(time_vr),
                                  "description": "Simulation time", "causality": "independent",
                                  "variability": "continuous", "unit": "s"})
    sizes = array_sizes(m, rows) or [1] * len(rows)
    for vr, r in enumerate(rows):
        if sizes[vr] == 0:
            continue  # an element of the array variable declared at its first element
        name = r.name[:r.name.index("[")] if sizes[vr] > 1 else r.name
        a = {"name": name, "valueReference": str(vr)}
        if r.description:
            a["description"] = r.description
        start = None
        if r.kind == "parameter":
            a.update(causality="parameter", variability="fixed", initial="exact")
            start = r.start
        elif r.kind == "calculatedParameter":
            a.update(causality="calculatedParameter", variability="fixed", initial="calculated")
        elif r.kind == "input":
            a.update(causality="input", variability="continuous")
            start = r.start
        elif r.kind == "output":
            a.update(causality="output", variability="continuous", initial="calculated")
        elif r.kind == "state" and r.start is not None:
            a.update(causality="local", variability="continuous", initial="exact")
            start = r.start
        else:
            a.update(causality="local", variability="continuous", initial="calculated")
        if r.unit:
            a["unit"] = r.unit
        if r.min != -math.inf:
            a["min"] = _xml_num(r.min)
        if r.max != math.inf:
            a["max"] = _xml_num(r.max)
        if start is not None:
            a["start"] = (_xml_num(start) if sizes[vr] == 1 else  # arrays: every element
                          " ".join(_xml_num(rows[vr + k].start) for k in range(sizes[vr])))
        if r.kind == "derivative":
            a["derivative"] = str(r.derivative_of)  # FMI 3: the state's value reference
        el = ET.SubElement(mv, "Float64", a)
        if sizes[vr] > 1:
            ET.SubElement(el, "Dimension", {"start": str(sizes[vr])})
    ms = ET.SubElement(root, "ModelStructure")
    run, init = dependencies(m, rows, time_vr)
    arrays = array_sizes(m, rows)
    run, init = _merge_arrays(run, arrays), _merge_arrays(init, arrays)

    def unknown(tag, vr, deps):
        ET.SubElement(ms, tag, {"valueReference": str(vr),
                                "dependencies": " ".join(map(str, deps[vr])),
                                "dependenciesKind": " ".join(["dependent"] * len(deps[vr]))})

    for vr, r in enumerate(rows):
        if r.kind == "output":
            unknown("Output", vr, run)
    for vr, r in enumerate(rows):
        if r.kind == "derivative":
            unknown("ContinuousStateDerivative", vr, run)
    for vr in sorted(init):
        unknown("InitialUnknown", vr, init)
    # Which input is the derivative of which (FMI 3 cannot say it either); no input
    # derivatives in FMI 3 Co-Simulation, hence maxInputDerivativeOrder = 0.
    ann = ET.SubElement(ET.SubElement(root, "Annotations"), "Annotation", {"type": "MountFMI"})
    iface = ET.SubElement(ann, "Interface", {"maxInputDerivativeOrder": "0"})
    for k in sorted(m.input_derivatives):
        ET.SubElement(iface, "InputDerivative", {"input": k, "derivative": m.input_derivatives[k]})
    _catalogue_xml(iface, described)
    ET.indent(root, "  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


FMI3_DEFINE = "MF_FMI3"  # selects the FMI 3 glue (runtime/fmi3.c)


def build_description(identifier: str, sources: list[str], description: str = "") -> str:
    """sources/buildDescription.xml of an FMI 3 source-code FMU: one configuration for
    every platform, the C files to compile, the define that selects the FMI 3 glue and
    the include directory (sources/ itself: headers and runtime are next to model.c)."""
    root = ET.Element("fmiBuildDescription", {"fmiVersion": "3.0"})
    bc = ET.SubElement(root, "BuildConfiguration", {
        "modelIdentifier": identifier,
        "description": description or f"{identifier}: generated model.c and the MountFMI runtime"})
    sfs = ET.SubElement(bc, "SourceFileSet", {"language": "C99"})
    for f in sources:
        ET.SubElement(sfs, "SourceFile", {"name": f})
    ET.SubElement(sfs, "PreprocessorDefinition", {
        "name": FMI3_DEFINE, "value": "1", "description": "compile the FMI 3.0 glue (fmi3.c); without it "
                                            "fmi3.c is empty"})
    ET.SubElement(sfs, "IncludeDirectory", {"name": "."})
    ET.indent(root, "  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _guid(*parts: str) -> str:
    h = hashlib.sha256("\0".join(parts).encode()).hexdigest()
    return "{%s-%s-%s-%s-%s}" % (h[:8], h[8:12], h[12:16], h[16:20], h[20:32])


def generate(m: ExplicitModel, identifier: str, sources: list[str],
             about: dict[str, str], runtime_digest: str = "",
             described: dict | None = None) -> GeneratedModel:
    """Generate model.c and modelDescription.xml; the GUID hashes both (and the runtime).
    `about`: the fmiModelDescription's author, version, copyright, license and
    generationTool (metadata.About.attributes); `described`: the catalogue entry
    ({"catalogue", "linear", "transfer"}, see `_catalogue_xml`), None for a class outside
    the catalogue."""
    rows = variable_table(m)
    placeholder = "{00000000-0000-0000-0000-000000000000}"
    c0 = _model_c(m, identifier, rows, placeholder)
    x0 = _model_description(m, identifier, rows, placeholder, sources, about,
                            described)
    guid = _guid(c0, x0, runtime_digest)
    return GeneratedModel(
        model_identifier=identifier,
        model_c=c0.replace(placeholder, guid),
        model_description=x0.replace(placeholder, guid),
        guid=guid, variables=rows)


def generate3(m: ExplicitModel, identifier: str, sources: list[str], about: dict[str, str],
              runtime_digest: str = "", described: dict | None = None) -> GeneratedModel:
    """The FMI 3.0 variant: the same generated equations and variable table as
    `generate` (model.c differs only by the `time` row and the token), an FMI 3
    modelDescription and sources/buildDescription.xml.  The instantiationToken hashes
    all three and the runtime."""
    rows = variable_table(m)
    placeholder = "{00000000-0000-0000-0000-000000000000}"
    c0 = _model_c(m, identifier, rows, placeholder, time_row=True)
    x0 = _model_description3(m, identifier, rows, placeholder, about,
                             described)
    bd = build_description(identifier, sources, m.description)
    token = _guid(c0, x0, bd, runtime_digest)
    return GeneratedModel(
        model_identifier=identifier,
        model_c=c0.replace(placeholder, token),
        model_description=x0.replace(placeholder, token),
        guid=token, variables=rows, fmi_version=3, build_description=bd)
