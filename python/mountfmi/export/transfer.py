"""Exact transfer functions of linear models, derived from the exported equations, and a
safe evaluator of the stored result.

Derivation (at build time, SymPy imported lazily): the explicit model of structure.py,
`xdot = f(p, t, x, u)`, `y = g(p, t, x, u)` in CasADi SX, is *linear* when the Jacobians
of f and g with respect to x and u depend on neither x, u nor t, and f and g have no
explicit t dependence.  A constant term that depends on the parameters only (every spring's
free length `s_rel0`, a preload, gravity) is allowed: it shifts the operating point and
leaves G(s) of the deviations exact (f = A x + B u + c(p)); a progressive spring, a
time-varying source or any other dependence of A, B, C, D on x, u or t is nonlinear.  For a linear model the
Jacobian entries (expressions in the parameters only) are carried over to SymPy by
walking the SX graph, and G(s) = C (sI - A)^-1 B + D is formed, cancelled and split into
numerator and denominator polynomials in s whose coefficients are expressions in the
parameter symbols, printed deterministically (same text on every run and PYTHONHASHSEED):

- force element: the dynamic stiffness k(s), f_b = -k(s) (S_b - S_a) and f_a = -f_b,
  with v = s S for the declared velocity inputs (inputDerivatives):
  k(s) = G_{f_b,s_a} + s G_{f_b,v_a} = -(G_{f_b,s_b} + s G_{f_b,v_b}); a model for which
  the two sides differ, or f_a != -f_b, is not a mount between two flanges (build error);
- quarter car: the transmissibility T(s) = S_body/S_base = G_{s_body,s_base} + s G_{s_body,v_base}.

Stored form (the manifest entry's "transfer", the modelDescription's TransferFunction):

    {"of": "dynamicStiffness" | "transmissibility", "variable": "s",
     "definition": "...", "parameters": ["K", "C"],
     "numerator": ["C*K", "0"], "denominator": ["C", "K"]}     # highest power of s first

Evaluation (at run time, no SymPy): `evaluate(stored, s, **params)` parses each
coefficient with `ast` and allows only numbers, parameter names (dotted names too),
+ - * / ** and unary minus, vectorised over complex s and array-valued parameters with
numpy broadcasting.  No eval().
"""
from __future__ import annotations

import ast
import dataclasses
import functools
import math
import operator

import numpy as np

__all__ = ["TransferError", "Derivation", "derive", "is_linear", "evaluate", "coefficients",
           "DYNAMIC_STIFFNESS", "TRANSMISSIBILITY", "DEFINITIONS", "ROLE_TRANSFER"]

DYNAMIC_STIFFNESS = "dynamicStiffness"
TRANSMISSIBILITY = "transmissibility"
DEFINITIONS = {
    DYNAMIC_STIFFNESS: "f_b = -k(s) (S_b - S_a), f_a = -f_b",
    TRANSMISSIBILITY: "T(s) = S_body / S_base",
}
#: which transfer function a catalogue role carries (roles not listed carry none)
ROLE_TRANSFER = {"forceElement": DYNAMIC_STIFFNESS, "quarterCar": TRANSMISSIBILITY}
VARIABLE = "s"


class TransferError(Exception):
    """The model's transfer function cannot be derived or stored; the message says why."""


@dataclasses.dataclass
class Derivation:
    """Result of `derive`: linear or not, and the stored form of a linear one."""

    linear: bool
    transfer: dict | None
    reason: str = ""   # why not linear (for messages and the build report)


# --------------------------------------------------------------------------- CasADi -> SymPy


def _sympy_converter():
    import casadi as ca
    import sympy as sp

    binary = {ca.OP_ADD: operator.add, ca.OP_SUB: operator.sub, ca.OP_MUL: operator.mul,
              ca.OP_DIV: operator.truediv, ca.OP_POW: operator.pow,
              ca.OP_CONSTPOW: operator.pow}
    unary = {ca.OP_NEG: operator.neg, ca.OP_SQ: lambda a: a ** 2,
             ca.OP_SQRT: sp.sqrt, ca.OP_INV: lambda a: 1 / a, ca.OP_TWICE: lambda a: 2 * a,
             ca.OP_ASSIGN: lambda a: a}
    names = {getattr(ca, n): n[3:].lower() for n in dir(ca) if n.startswith("OP_")}
    memo: dict[int, tuple] = {}   # element hash -> (SX kept alive, SymPy expression)
    symbols: dict[str, object] = {}

    def constant(v: float):
        if not math.isfinite(v):
            raise TransferError(f"the coefficient constant {v} is not finite")
        if v == int(v) and abs(v) < 2 ** 53:
            return sp.Integer(int(v))
        return sp.Rational(repr(v))   # the shortest decimal that gives v: 0.1 -> 1/10

    def convert(e):
        """SymPy expression of a scalar SX (an expression in symbols and constants)."""
        stack = [e]
        while stack:
            node = stack[-1]
            key = node.element_hash()
            if key in memo:
                stack.pop()
                continue
            if node.is_symbolic():
                n = node.name()
                symbols.setdefault(n, sp.Symbol(n, real=True))
                memo[key] = (node, symbols[n])
                stack.pop()
                continue
            if node.is_constant():
                memo[key] = (node, constant(float(node)))
                stack.pop()
                continue
            op = node.op()
            if op not in binary and op not in unary:
                raise TransferError(
                    f"the operation {names.get(op, op)!r} in a coefficient of the linear "
                    "model has no exact rational form (only + - * / ^ and sqrt of the "
                    "parameters are supported)")
            deps = [node.dep(i) for i in range(node.n_dep())]
            todo = [d for d in deps if d.element_hash() not in memo]
            if todo:
                stack.extend(todo)
                continue
            args = [memo[d.element_hash()][1] for d in deps]
            val = binary[op](*args[:2]) if op in binary else unary[op](args[0])
            memo[key] = (node, val)
            stack.pop()
        return memo[e.element_hash()][1]

    return convert, symbols


# --------------------------------------------------------------------------- linearity


def _vec(items):
    import casadi as ca
    return ca.vertcat(*items) if items else ca.SX(0, 1)


def is_linear(explicit) -> tuple[bool, str]:
    """(linear, reason): the test described in the module docstring, on the SX graph."""
    import casadi as ca
    f = _vec(explicit.derivatives)
    g = _vec([e for _, e in explicit.outputs])
    fg = ca.vertcat(f, g)
    xu = ca.vertcat(explicit.x, explicit.u)
    if fg.numel() == 0:
        return True, ""
    J = ca.jacobian(fg, xu)
    if xu.numel() and ca.depends_on(J, xu):
        return False, "its equations are nonlinear in the states or inputs"
    if ca.depends_on(fg, explicit.t):
        return False, "its equations depend explicitly on time"
    # A constant term in the parameters (a spring's free length s_rel0, a preload,
    # gravity) moves the operating point, not the transfer function: such an affine
    # time-invariant model has the exact G(s) of its linear part.
    return True, ""


# --------------------------------------------------------------------------- derivation


def _state_space(explicit):
    """A, B, C, D (SymPy matrices in the parameters), the row of each output name and the
    column of each input name."""
    import casadi as ca
    import sympy as sp
    convert, symbols = _sympy_converter()
    f = _vec(explicit.derivatives)
    g = _vec([e for _, e in explicit.outputs])
    x, u = explicit.x, explicit.u

    def mat(expr, wrt):
        rows, cols = expr.numel(), wrt.numel()
        if rows == 0 or cols == 0:
            return sp.zeros(rows, cols)
        J = ca.jacobian(expr, wrt)
        return sp.Matrix([[sp.cancel(convert(J[i, j])) for j in range(cols)] for i in range(rows)])

    A, B, C, D = mat(f, x), mat(f, u), mat(g, x), mat(g, u)
    out_row = {v.name: i for i, (v, _) in enumerate(explicit.outputs)}
    in_col = {v.name: j for j, v in enumerate(explicit.inputs)}
    return A, B, C, D, out_row, in_col, symbols


def _transfer(A, B, C, D, row: int, columns: list, s):
    """G(s) of output `row` for the input combination sum_k w_k(s) u_{j_k}, as one SymPy
    expression (columns: [(column, weight)]): (C adj(sI - A) b + d det(sI - A)) / det(sI - A),
    adjugate and determinant by Berkowitz (division-free, 4x faster than LU here)."""
    import sympy as sp
    n = A.shape[0]
    b = sp.zeros(n, 1)
    d = sp.Integer(0)
    for j, w in columns:
        b += w * B[:, j]
        d += w * D[row, j]
    c = C[row, :]
    if n == 0 or all(e == 0 for e in b) or all(e == 0 for e in c):
        return sp.cancel(d)
    M = s * sp.eye(n) - A
    det = M.det(method="berkowitz")
    adj = M.adjugate(method="berkowitz")
    return sp.cancel(sp.together(((c * adj * b)[0, 0] + d * det) / det))


class _Printer:
    """sympy.sstr with fixed settings; rational powers as **(p/q) (the evaluator's
    grammar has no function calls, so sqrt(K) is printed K**(1/2))."""

    def __init__(self):
        import sympy as sp
        from sympy.printing.str import StrPrinter

        class P(StrPrinter):
            def _print_Pow(self, expr, rational=False):
                b, e = expr.as_base_exp()
                if e.is_Rational and not e.is_Integer:
                    return f"{self.parenthesize(b, sp.printing.precedence.PRECEDENCE['Pow'])}**({e.p}/{e.q})"
                return super()._print_Pow(expr, rational)

            def _print_Symbol(self, expr):
                return expr.name

        self._p = P({"order": "lex", "full_prec": True})

    def __call__(self, expr) -> str:
        return self._p.doprint(expr)


def _canonical(expr, s, params: list[str]) -> tuple[list[str], list[str], list[str]]:
    """Numerator and denominator coefficients (highest power of s first) as text, and the
    parameters that occur, in model order.  The fraction is cancelled, and its sign fixed
    so that the first term (in SymPy's canonical order) of the denominator's leading
    coefficient is positive."""
    import sympy as sp
    num, den = sp.fraction(sp.cancel(sp.together(expr)))
    if den == 0:
        raise TransferError("the transfer function has a zero denominator")
    pn, pd = sp.Poly(sp.expand(num), s), sp.Poly(sp.expand(den), s)
    lead = sp.expand(pd.LC())
    first = sp.Add.make_args(lead)
    first = sorted(first, key=sp.default_sort_key)[0]
    if first.as_coeff_Mul()[0] < 0:
        pn, pd = -pn, -pd
    printer = _Printer()
    ncoef = [printer(sp.expand(c)) for c in pn.all_coeffs()]
    dcoef = [printer(sp.expand(c)) for c in pd.all_coeffs()]
    used = set()
    for c in pn.all_coeffs() + pd.all_coeffs():
        used |= {str(x) for x in sp.sympify(c).free_symbols}
    unknown = used - set(params)
    if unknown:
        raise TransferError(f"the transfer function depends on {sorted(unknown)}, which are "
                            "not free parameters of the model")
    return ncoef, dcoef, [p for p in params if p in used]


def derive(explicit, role: str, input_derivatives: dict | None = None) -> Derivation:
    """The role's transfer function (ROLE_TRANSFER) of an ExplicitModel, or linear=False.

    Raises TransferError when the model is linear but the transfer function cannot be
    formed or is not what the role promises (a force element whose two flanges do not
    see the same k(s), or f_a != -f_b)."""
    of = ROLE_TRANSFER.get(role)
    if of is None:
        raise TransferError(f"role {role!r} has no transfer function")
    linear, reason = is_linear(explicit)
    if not linear:
        return Derivation(False, None, reason)
    import sympy as sp
    pairs = dict(explicit.input_derivatives if input_derivatives is None else input_derivatives)
    A, B, C, D, out_row, in_col, symbols = _state_space(explicit)
    params = [v.name for v in explicit.parameters]
    if VARIABLE in params:
        raise TransferError(f"a parameter is named {VARIABLE!r}, the Laplace variable of the "
                            "stored transfer function; rename it")
    s = sp.Symbol(VARIABLE)

    def side(position: str):
        cols = [(in_col[position], sp.Integer(1))]
        vel = pairs.get(position)
        if vel is not None:
            cols.append((in_col[vel], s))
        return cols

    def need(names, where):
        for n in names:
            if n not in where:
                raise TransferError(f"the model has no {n!r}")

    if of == DYNAMIC_STIFFNESS:
        need(("f_a", "f_b"), out_row)
        need(("s_a", "s_b"), in_col)
        k = _transfer(A, B, C, D, out_row["f_b"], side("s_a"), s)
        k_b = _transfer(A, B, C, D, out_row["f_b"], side("s_b"), s)
        if sp.cancel(k + k_b) != 0:
            raise TransferError(
                "f_b does not depend on the flange motion through S_b - S_a alone "
                f"(from the base flange k(s) = {sp.sstr(k)}, from the body flange "
                f"k(s) = {sp.sstr(-k_b)}): the element is not a mount between two flanges")
        for pos in ("s_a", "s_b"):
            fa = _transfer(A, B, C, D, out_row["f_a"], side(pos), s)
            fb = k if pos == "s_a" else k_b
            if sp.cancel(fa + fb) != 0:
                raise TransferError("f_a is not -f_b (the mount must pass its force on "
                                    "unchanged: a massless element between two flanges)")
        expr = k
    else:
        need(("s_body",), out_row)
        need(("s_base",), in_col)
        expr = _transfer(A, B, C, D, out_row["s_body"], side("s_base"), s)
    num, den, used = _canonical(expr, s, params)
    return Derivation(True, {"of": of, "variable": VARIABLE, "definition": DEFINITIONS[of],
                             "parameters": used, "numerator": num, "denominator": den})


# --------------------------------------------------------------------------- evaluation

_BINOPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
           ast.Div: operator.truediv, ast.Pow: operator.pow}


def _dotted(node) -> str | None:
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.Attribute):
        base = _dotted(node.value)
        return None if base is None else f"{base}.{node.attr}"
    return None


@functools.lru_cache(maxsize=4096)
def _compile(text: str):
    """A coefficient's text -> a closure of the parameter values; only the grammar of the
    module docstring is accepted."""
    if not isinstance(text, str) or len(text) > 100_000:
        raise ValueError(f"bad transfer-function coefficient {text!r}")
    try:
        tree = ast.parse(text, mode="eval")
    except SyntaxError as exc:
        raise ValueError(f"transfer-function coefficient {text!r} is not an expression: {exc}") from None

    def build(node):
        if isinstance(node, ast.Expression):
            return build(node.body)
        if isinstance(node, ast.Constant) and type(node.value) in (int, float):
            v = float(node.value)
            return lambda p: v
        name = _dotted(node)
        if name is not None:
            def look(p, name=name):
                try:
                    return p[name]
                except KeyError:
                    raise ValueError(f"transfer function needs parameter {name!r}") from None
            return look
        if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
            f, a, b = _BINOPS[type(node.op)], build(node.left), build(node.right)
            return lambda p: f(a(p), b(p))
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            a = build(node.operand)
            return (lambda p: -a(p)) if isinstance(node.op, ast.USub) else a
        raise ValueError(f"transfer-function coefficient {text!r}: {type(node).__name__} "
                         "is not allowed (numbers, parameter names, + - * / ** only)")

    return build(tree)


def coefficients(stored: dict, **params) -> tuple[list, list]:
    """Numerator and denominator coefficients (highest power first) at `params` (floats
    or arrays; parameters not used by the transfer function are ignored)."""
    missing = [n for n in stored.get("parameters", []) if n not in params]
    if missing:
        raise ValueError(f"the {stored.get('of', 'transfer')} function needs "
                         f"{', '.join(missing)} (it depends on "
                         f"{', '.join(stored['parameters'])})")
    values = {n: np.asarray(params[n], dtype=float) for n in stored.get("parameters", [])}
    num = [_compile(c)(values) for c in stored["numerator"]]
    den = [_compile(c)(values) for c in stored["denominator"]]
    return num, den


def evaluate(stored: dict, s, **params) -> np.ndarray:
    """The stored transfer function at complex `s` (array), parameters by name (floats or
    arrays, broadcast against s); extra parameters are ignored, a missing one is an
    error.  `stored` is a manifest entry's "transfer" (or the same read from the
    modelDescription)."""
    if not stored:
        raise ValueError("no transfer function (the model is not linear)")
    num, den = coefficients(stored, **params)
    s = np.asarray(s, dtype=complex)

    def horner(cs):
        acc = np.zeros(np.broadcast_shapes(s.shape, *[np.shape(c) for c in cs]), dtype=complex)
        for c in cs:
            acc = acc * s + c
        return acc

    return horner(num) / horner(den)
