"""Modelica front end: load a library folder with pymoca, flatten one class, and turn the
flat equations into CasADi symbols.

pymoca does the parsing and flattening (extends, modifiers, connect/flow); everything
after that -- index reduction, causalization, code -- is ours (structure.py, codegen.py),
because pymoca 0.12 has no index reduction and its CasADi backend trips over casadi 3.8.

Workaround pinned by tests/export/test_frontend.py: pymoca's `flatten_to_tree` resolves
modifier values in the enclosing scope during instantiation and then re-resolves every
symbol attribute a second time with the component's prefix, so `mount(K=K)` silently
becomes `mount.K = mount.K` (and `d(K=G)` becomes `d.K = d.G` when the inner class has a
`G`).  The instantiation already produced fully qualified names, so the second pass must
not add a prefix; `_flatten_tree` swaps in a flattener that does exactly that, and a
binding-equation generator that does the same for modifiers of variables
(`src(u=u)` would otherwise become `src.u = src.u`).
"""
from __future__ import annotations

import contextlib
import copy
import dataclasses
import math
import re
from pathlib import Path

import casadi as ca
import pymoca.ast as mast
import pymoca.parser
from pymoca.tree import _flattening

__all__ = ["ModelicaError", "FlatModel", "Variable", "load_library", "flatten", "class_annotation"]


class ModelicaError(Exception):
    """A Modelica model the exporter cannot translate; the message says why and where."""


@dataclasses.dataclass
class Variable:
    """One scalar of the flat model, with the attributes the FMU needs."""

    name: str
    sym: ca.SX
    kind: str  # "parameter", "input", "output", "local"
    description: str = ""
    unit: str | None = None
    start: object = None  # float, or an SX expression in parameters
    min: float = -math.inf
    max: float = math.inf
    binding: object = None  # parameters: float or SX expression in other parameters
    final: bool = False


@dataclasses.dataclass
class FlatModel:
    """A flat Modelica class as symbolic residual equations `0 = r(der(x), x, u, p, t)`."""

    name: str
    description: str
    variables: dict[str, Variable]
    time: ca.SX
    derivatives: dict[str, ca.SX]  # variable name -> symbol standing for der(variable)
    equations: list[ca.SX]
    equation_text: list[str]
    asserts: list[tuple[ca.SX, str]]
    input_derivatives: dict[str, str]  # input name -> name of the input that is its der()
    experiment: dict[str, float]
    info: str
    table: dict | None = None  # __MountFMI(table(...)), see _table()

    def of_kind(self, *kinds: str) -> list[Variable]:
        return [v for v in self.variables.values() if v.kind in kinds]


# --------------------------------------------------------------------------- loading


def load_library(path: str | Path) -> mast.Tree:
    """Parse a Modelica library folder (package.mo / package.order layout)."""
    path = Path(path)
    if not (path / "package.mo").is_file():
        raise ModelicaError(f"{path} is not a Modelica package folder (no package.mo)")
    tree = _parse_folder(path)
    tree.mountfmi_root = path.resolve()   # resolves modelica://<package>/... (resource_text)
    return tree


def resource_text(tree: mast.Tree, uri: str) -> str:
    """The text of the library file `modelica://<top package>/<path>` (e.g. a table's
    default data), from the folder load_library read the tree from."""
    root = getattr(tree, "mountfmi_root", None)
    m = re.fullmatch(r"modelica://([A-Za-z_][A-Za-z0-9_]*)/(.+)", uri)
    if root is None or m is None or m.group(1) != root.name:
        raise ModelicaError(f"cannot resolve {uri!r}: not a modelica://"
                            f"{getattr(root, 'name', '<library>')}/... file of the library")
    path = (root / m.group(2)).resolve()
    if root not in path.parents or not path.is_file():
        raise ModelicaError(f"{uri} does not name a file in {root}")
    return path.read_text()


def _parse_folder(path: Path) -> mast.Tree:
    """Read every file of the package into one source text and parse it once.

    Files are nested in the order package.order gives (then alphabetical), so the
    result does not depend on directory listing order.
    """
    text = _package_text(path)
    try:
        return pymoca.parser.parse(text, bypass_cache=True)
    except Exception as exc:  # pymoca raises several types for syntax errors
        raise ModelicaError(f"cannot parse Modelica library {path}: {exc}") from exc


def _strip_within(text: str) -> str:
    lines = [ln for ln in text.splitlines() if not ln.strip().startswith("within")]
    return "\n".join(lines)


def _ordered_children(path: Path) -> list[Path]:
    children = {p.stem if p.is_file() else p.name: p for p in path.iterdir()
                if (p.is_file() and p.suffix == ".mo" and p.stem != "package")
                or (p.is_dir() and (p / "package.mo").is_file())}
    order_file = path / "package.order"
    order = order_file.read_text().split() if order_file.is_file() else []
    names = [n for n in order if n in children] + sorted(set(children) - set(order))
    return [children[n] for n in names]


def _package_text(path: Path) -> str:
    """package.mo with the package's children inserted right after its header, so they
    come before the package's own annotation (which must be last in a class)."""
    own = _strip_within((path / "package.mo").read_text())
    inner = []
    for child in _ordered_children(path):
        inner.append(_package_text(child) if child.is_dir() else _strip_within(child.read_text()))
    header = re.search(r'\bpackage\s+' + re.escape(path.name) + r'\b\s*("(?:[^"\\]|\\.)*")?', own)
    if header is None:
        raise ModelicaError(f"{path / 'package.mo'} does not declare package {path.name}")
    cut = header.end()
    return own[:cut] + "\n" + "\n".join(inner) + "\n" + own[cut:]


def find_class(tree: mast.Tree, name: str) -> mast.Class:
    node = tree
    for part in name.split("."):
        try:
            node = node.classes[part]
        except KeyError:
            raise ModelicaError(f"class {name} not found (no {part!r})") from None
    return node


# --------------------------------------------------------------------------- annotations


def _mod_value(node):
    """Python value of an annotation modification (numbers, strings, refs, nested)."""
    if isinstance(node, mast.ClassModification):
        return {a.value.component.name: _mod_value(a.value.modifications[0]
                                                   if len(a.value.modifications) == 1
                                                   else a.value.modifications)
                for a in node.arguments if isinstance(a.value, mast.ElementModification)}
    if isinstance(node, list):
        return [_mod_value(n) for n in node]
    if isinstance(node, mast.Primary):
        return node.value
    if isinstance(node, mast.ComponentRef):
        return _ref_name(node)
    if isinstance(node, mast.Expression) and node.operator == "-" and len(node.operands) == 1:
        return -_mod_value(node.operands[0])
    return node


def class_annotation(cls: mast.Class) -> dict:
    ann = getattr(cls, "annotation", None)
    return _mod_value(ann) if isinstance(ann, mast.ClassModification) else {}


# --------------------------------------------------------------------------- flattening


class _NoRePrefix(_flattening.ComponentRefFlattener):
    """Resolve symbol attributes as they are: instantiation already qualified them."""

    def __init__(self, container, instance_prefix):
        super().__init__(container, "")


def _generate_value_equations(flat_class) -> None:
    """pymoca's `_generate_value_equations` (binding `x = value` of non-parameters, MLS
    5.6.2) without its second resolution of values instantiation already resolved: a
    modifier `src(u=u)` arrives as the enclosing scope's symbol and must stay `u`, not
    become `src.u`.  Unresolved source-scope expressions keep pymoca's treatment."""
    walker = _flattening.TreeWalker()
    for flat_name, sym in list(flat_class.symbols.items()):
        value = sym.value
        if value is None or (isinstance(value, mast.Primary) and value.value is None):
            continue
        if {"constant", "parameter"} & set(sym.prefixes):
            continue
        if isinstance(value, _flattening.InstanceSymbol) and _flattening._get_constant_value(value) is None:
            rhs = mast.ComponentRef(name=value.name)  # already the qualified name
        else:
            rhs = copy.deepcopy(_flattening._to_ast_value(value))
            prefix = flat_name.rsplit(".", 1)[0] if "." in flat_name else ""
            walker.walk(_flattening._EquationRefResolver(flat_class, prefix), rhs)
        flat_class.equations.append(mast.Equation(left=mast.ComponentRef(name=flat_name), right=rhs))
        sym.value = mast.Primary(value=None)


@contextlib.contextmanager
def _scoping_fix():
    original = _flattening.ComponentRefFlattener, _flattening._generate_value_equations
    _flattening.ComponentRefFlattener = _NoRePrefix
    _flattening._generate_value_equations = _generate_value_equations
    try:
        yield
    finally:
        _flattening.ComponentRefFlattener, _flattening._generate_value_equations = original


def _flatten_tree(tree: mast.Tree, name: str, fix_scoping: bool = True) -> mast.Class:
    ctx = _scoping_fix() if fix_scoping else contextlib.nullcontext()
    try:
        with ctx:
            flat = _flattening.flatten_to_tree(tree, mast.ComponentRef.from_string(name))
    except ModelicaError:
        raise
    except Exception as exc:
        raise ModelicaError(f"pymoca cannot flatten {name}: {exc}") from exc
    return flat.classes[name]


def _ref_name(ref) -> str:
    if isinstance(ref, str):
        return ref
    name = ref.name
    c = ref
    while c.child:
        c = c.child[0]
        name += "." + c.name
    for idx in ref.indices:
        if idx and any(i is not None for i in idx):
            raise ModelicaError(f"arrays are not supported ({name}[...])")
    return name


_FUNCS = {
    "sin": ca.sin, "cos": ca.cos, "tan": ca.tan, "asin": ca.asin, "acos": ca.acos,
    "atan": ca.atan, "sinh": ca.sinh, "cosh": ca.cosh, "tanh": ca.tanh, "exp": ca.exp,
    "log": ca.log, "log10": lambda x: ca.log(x) / math.log(10), "sqrt": ca.sqrt,
    "abs": ca.fabs, "sign": ca.sign, "atan2": ca.atan2, "min": ca.fmin, "max": ca.fmax,
    # exact on every platform (floor is an IEEE operation): repeated signals, mod(time, T)
    "floor": ca.floor, "ceil": ca.ceil, "mod": lambda a, b: a - ca.floor(a / b) * b,
}
_BINARY = {
    "+": lambda a, b: a + b, "-": lambda a, b: a - b, "*": lambda a, b: a * b,
    "/": lambda a, b: a / b, "^": lambda a, b: a ** b, "<": lambda a, b: a < b,
    ">": lambda a, b: a > b, "<=": lambda a, b: a <= b, ">=": lambda a, b: a >= b,
    "==": lambda a, b: a == b, "<>": lambda a, b: a != b, "and": ca.logic_and,
    "or": ca.logic_or,
}


class _Converter:
    """pymoca expression trees -> CasADi SX, with der(v) mapped to its own symbol."""

    def __init__(self, symbols: dict[str, ca.SX], time: ca.SX, constants: dict[str, float]):
        self.symbols = symbols
        self.time = time
        self.constants = constants
        self.derivatives: dict[str, ca.SX] = {}

    def der_symbol(self, name: str) -> ca.SX:
        if name not in self.derivatives:
            self.derivatives[name] = ca.SX.sym(f"der({name})")
        return self.derivatives[name]

    def __call__(self, e):
        if isinstance(e, (int, float, bool)):
            return ca.SX(float(e))
        if isinstance(e, mast.Primary):
            if isinstance(e.value, (int, float, bool)):
                return ca.SX(float(e.value))
            raise ModelicaError(f"unsupported literal {e.value!r}")
        if isinstance(e, (mast.ComponentRef, str, mast.Symbol)):
            name = e.name if isinstance(e, mast.Symbol) else _ref_name(e)
            if name == "time":
                return self.time
            if name in self.symbols:
                return self.symbols[name]
            if name in self.constants:
                return ca.SX(self.constants[name])
            if name in ("pi", "Modelica.Constants.pi"):
                return ca.SX(math.pi)
            raise ModelicaError(f"unknown name {name!r}")
        if isinstance(e, mast.IfExpression):
            result = self(e.expressions[-1])
            for cond, expr in reversed(list(zip(e.conditions, e.expressions[:-1]))):
                result = ca.if_else(self(cond), self(expr), result)
            return result
        if isinstance(e, mast.Expression):
            op, args = e.operator, e.operands
            if not isinstance(op, str):  # function calls carry a ComponentRef
                op = _ref_name(op)
            if op == "der":
                target = args[0]
                if not isinstance(target, (mast.ComponentRef, str)):
                    raise ModelicaError("der() of an expression is not supported; "
                                        "introduce a variable for it")
                return self.der_symbol(_ref_name(target))
            if op in ("-", "+") and len(args) == 1:
                return -self(args[0]) if op == "-" else self(args[0])
            if op == "not":
                return ca.logic_not(self(args[0]))
            if op in _BINARY and len(args) == 2:
                return _BINARY[op](self(args[0]), self(args[1]))
            if op in _FUNCS:
                return _FUNCS[op](*[self(a) for a in args])
            raise ModelicaError(f"unsupported operator or function {op!r}")
        if isinstance(e, mast.Array):
            raise ModelicaError("arrays are not supported")
        raise ModelicaError(f"unsupported expression {type(e).__name__}")


def _attr(sym, name):
    v = getattr(sym, name, None)
    if isinstance(v, mast.Primary):
        return v.value
    return v


def _number_or_expr(convert: _Converter, value):
    if value is None:
        return None
    if isinstance(value, mast.Primary):
        return None if value.value is None else float(value.value)
    if isinstance(value, (int, float)):
        return float(value)
    return convert(value)


def flatten(tree: mast.Tree, name: str, fix_scoping: bool = True) -> FlatModel:
    """Flatten class `name` of `tree` into a FlatModel."""
    cls = find_class(tree, name)
    flat = _flatten_tree(tree, name, fix_scoping)
    time = ca.SX.sym("time")

    symbols: dict[str, ca.SX] = {}
    constants: dict[str, float] = {}
    raw = {}
    for sname, s in flat.symbols.items():
        if hasattr(s, "_connector_type"):
            continue  # connector stub, its leaves are symbols of their own
        type_name = _ref_name(s.type) if not isinstance(s.type, str) else s.type
        if type_name not in ("Real", "Integer", "Boolean"):
            raise ModelicaError(f"{name}: variable {sname} of type {type_name} is not supported"
                                " (Real scalars only)")
        if "constant" in s.prefixes:
            val = _attr(s, "value")
            if not isinstance(val, (int, float)):
                raise ModelicaError(f"{name}: constant {sname} needs a literal value")
            constants[sname] = float(val)
            continue
        symbols[sname] = ca.SX.sym(sname)
        raw[sname] = s
    convert = _Converter(symbols, time, constants)

    variables: dict[str, Variable] = {}
    for sname, s in raw.items():
        pre = s.prefixes
        kind = ("parameter" if "parameter" in pre else "input" if "input" in pre
                else "output" if "output" in pre else "local")
        var = Variable(
            name=sname, sym=symbols[sname], kind=kind, description=s.comment or "",
            unit=_attr(s, "unit") or None, final=bool(getattr(s, "final", False)),
        )
        lo, hi = _attr(s, "min"), _attr(s, "max")
        var.min = float(lo) if isinstance(lo, (int, float)) else -math.inf
        var.max = float(hi) if isinstance(hi, (int, float)) else math.inf
        if kind == "parameter":
            var.binding = _number_or_expr(convert, s.value)
            if var.binding is None:
                var.binding = _number_or_expr(convert, s.start)
            if var.binding is None:
                raise ModelicaError(f"{name}: parameter {sname} has no value")
        else:
            var.start = _number_or_expr(convert, s.start)
            if "output" in pre and "input" in pre:
                raise ModelicaError(f"{name}: {sname} is both input and output")
        variables[sname] = var

    equations, texts, asserts = [], [], []
    for eq in flat.equations:
        if isinstance(eq, mast.Function) and str(eq.name) == "assert" or (
                getattr(eq, "name", None) is not None and _safe_name(eq) == "assert"):
            cond = convert(eq.arguments[0])
            msg = eq.arguments[1] if len(eq.arguments) > 1 else None
            text = msg.value if isinstance(msg, mast.Primary) else "assertion failed"
            asserts.append((cond, str(text)))
            continue
        if not isinstance(eq, mast.Equation):
            raise ModelicaError(f"{name}: unsupported equation {type(eq).__name__} "
                                "(if/for/when equations are not supported)")
        lhs, rhs = convert(eq.left), convert(eq.right)
        text = f"{_text(eq.left)} = {_text(eq.right)}"
        if ca.simplify(lhs - rhs).is_zero():
            # pymoca 0.12 resolves a modifier binding of a *variable* (not a parameter),
            # e.g. `Force force(f=f)`, in the component's own scope: `force.f = force.f`.
            raise ModelicaError(
                f"{name}: the equation '{text}' is an identity; pymoca resolves modifier "
                "bindings of variables in the wrong scope -- write the binding as an "
                "equation (e.g. `force.f = f;`) instead of a modifier")
        equations.append(lhs - rhs)
        texts.append(text)
    if getattr(flat, "initial_equations", None):
        raise ModelicaError(f"{name}: initial equations are not supported; use start values")

    ann = class_annotation(cls)
    vendor = ann.get("__MountFMI", {}) or {}
    pairs = vendor.get("inputDerivatives", {}) or {}
    input_derivatives = {str(k): str(v) for k, v in pairs.items()}
    for k, v in input_derivatives.items():
        for n in (k, v):
            if n not in variables or variables[n].kind != "input":
                raise ModelicaError(f"{name}: __MountFMI(inputDerivatives({k} = {v})) names "
                                    f"{n}, which is not an input of the class")
    table = _table(name, vendor.get("table"), variables)
    exp = ann.get("experiment", {}) or {}
    experiment = {k: float(v) for k, v in exp.items() if isinstance(v, (int, float))}
    doc = ann.get("Documentation", {}) or {}
    return FlatModel(
        name=name, description=cls.comment or "", variables=variables, time=time,
        derivatives=convert.derivatives, equations=equations, equation_text=texts,
        asserts=asserts, input_derivatives=input_derivatives, experiment=experiment,
        info=str(doc.get("info", "")) if isinstance(doc, dict) else "",
        table=table,
    )


_TABLE_KEYS = ("file", "default", "argument", "value", "first", "second")


def _table(name: str, ann, variables: dict) -> dict | None:
    """`__MountFMI(table(file="table.csv", default="modelica://...", argument=tau,
    value=s, first=ds, second=dds))`: a table the FMU's runtime reads from
    resources/<file> (shipped: the library file `default`) and whose natural cubic spline
    it writes, at the local `argument`, into the inputs `value`, `first`, `second` (its
    value and first two derivatives) before every evaluation.  Those inputs are not
    variables of the FMU; the class stays plain Modelica (another tool sees inputs).
    Returns {"file", "default", "argument", "inputs": [value, first, second]}."""
    if ann is None:
        return None
    where = f"{name}: __MountFMI(table(...))"
    if not isinstance(ann, dict) or sorted(ann) != sorted(_TABLE_KEYS):
        got = ", ".join(sorted(ann)) if isinstance(ann, dict) else repr(ann)
        raise ModelicaError(f"{where} needs exactly {', '.join(_TABLE_KEYS)} (got {got})")
    for k in ("file", "default"):
        if not isinstance(ann[k], str) or not ann[k]:
            raise ModelicaError(f"{where}: {k} must be a non-empty string")
    if not re.fullmatch(r"[A-Za-z0-9_.-]+", ann["file"]):
        raise ModelicaError(f"{where}: file={ann['file']!r} must be a plain file name")
    if not ann["default"].startswith("modelica://"):
        raise ModelicaError(f"{where}: default={ann['default']!r} must be a modelica:// URI")
    arg = str(ann["argument"])
    if arg not in variables or variables[arg].kind != "local":
        raise ModelicaError(f"{where}: argument={arg} is not a local variable of the class")
    inputs = [str(ann[k]) for k in ("value", "first", "second")]
    for n in inputs:
        if n not in variables or variables[n].kind != "input":
            raise ModelicaError(f"{where}: {n} is not an input of the class")
    if len(set(inputs)) != 3:
        raise ModelicaError(f"{where}: value, first and second must be three different inputs")
    return {"file": ann["file"], "default": ann["default"], "argument": arg, "inputs": inputs}


def _safe_name(eq) -> str:
    try:
        return _ref_name(eq.name)
    except Exception:
        return ""


def _text(e) -> str:
    """Readable Modelica-like text of an expression, for error messages."""
    if isinstance(e, mast.Primary):
        return repr(e.value)
    if isinstance(e, mast.Symbol):
        return e.name
    if isinstance(e, (mast.ComponentRef, str)):
        return _ref_name(e)
    if isinstance(e, mast.Expression):
        args = [_text(a) for a in e.operands]
        op = e.operator if isinstance(e.operator, str) else _ref_name(e.operator)
        if op in _BINARY and len(args) == 2:
            return f"({args[0]} {op} {args[1]})"
        if op == "-" and len(args) == 1:
            return f"-{args[0]}"
        return f"{op}({', '.join(args)})"
    return type(e).__name__
