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
(`src(u=u)` would otherwise become `src.u = src.u`).  pymoca also drops the `final` of a
modifier (`springK(final s_rel0=0)`): `_final_modifiers` and `_final_symbols` keep it.

Modelica functions (MLS 12) with an algorithm section of assignments and `for` loops are
run symbolically where they are called (`_call`): a binding such as BaseRoad's generator
states, a recursion over an array, is a function call in plain Modelica, since a binding
that depends on itself is refused by other tools (MLS 7.2.3).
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
from pymoca.tree import _flattening, _instantiation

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
    protected: bool = False  # declared (or inside a component declared) protected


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
    # Modelica arrays, flattened to scalars named `f[1]` ... `f[n]` (one-dimensional):
    # array name -> its element names in order (FMI 3 exports each as one array variable)
    arrays: dict[str, list[str]] = dataclasses.field(default_factory=dict)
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
        with _keep_reductions(), _final_modifiers():
            return pymoca.parser.parse(text, bypass_cache=True)
    except ModelicaError:
        raise
    except Exception as exc:  # pymoca raises several types for syntax errors
        raise ModelicaError(f"cannot parse Modelica library {path}: {exc}") from exc


_REDUCE = "__for__"  # operator of a reduction/constructor body: operands [expr, ForIndex...]


@contextlib.contextmanager
def _keep_reductions():
    """pymoca 0.12's parser drops the iterators of `sum(e for k in 1:n)` and
    `{e for k in 1:n}` silently (the body stays, with `k` unbound).  Keep them: the
    body becomes `Expression(operator="__for__", operands=[e, ForIndex, ...])`, which the
    flattening carries through untouched and `_Converter` expands.  It also reads the
    range `a:b:c` as end b, step c; put them right (pinned by tests/export/test_arrays.py)."""
    listener = pymoca.parser.ASTListener
    operands, constructor = listener._function_call_operands, listener.exitPrimary_function_arguments

    def wrap(self, func_args, ops):
        if func_args is None or not func_args.for_indices():
            return ops
        if len(ops) != 1 or len(func_args.for_indices()) != 1:
            raise ModelicaError("a reduction takes one expression and one `for` clause "
                                "(e.g. sum(a[k]*b[k] for k in 1:n))")
        return [mast.Expression(operator=_REDUCE,
                                operands=[ops[0]] + list(self.ast[func_args.for_indices()[0]]))]

    def call_operands(self, ctx):
        return wrap(self, ctx.function_arguments(), operands(self, ctx))

    def array_constructor(self, ctx):
        constructor(self, ctx)
        ops = wrap(self, ctx.function_arguments(), self.ast[ctx].values)
        self.ast[ctx] = ops[0] if ops and isinstance(ops[0], mast.Expression) and \
            ops[0].operator == _REDUCE else self.ast[ctx]

    simple = listener.exitSimple_expression

    def range_expression(self, ctx):
        """`a:b:c` is start a, step b, end c (MLS 3.4.4); pymoca 0.12 makes b the end."""
        simple(self, ctx)
        node = self.ast[ctx]
        if isinstance(node, mast.Slice) and len(ctx.expr()) == 3:
            node.stop, node.step = node.step, node.stop

    listener._function_call_operands = call_operands
    listener.exitPrimary_function_arguments = array_constructor
    listener.exitSimple_expression = range_expression
    try:
        yield
    finally:
        listener._function_call_operands, listener.exitPrimary_function_arguments = operands, constructor
        listener.exitSimple_expression = simple


@contextlib.contextmanager
def _final_modifiers():
    """pymoca 0.12's parser drops the `final` of a modifier (`springK(final s_rel0 = 0)`,
    MLS 7.2.6): keep it on the argument (`final`), which `_final_symbols` carries to the
    modified component, so that the exporter treats it like a `final` declaration (a
    calculated parameter, not one an importer may set)."""
    listener = pymoca.parser.ASTListener
    argument = listener.exitArgument

    def exit_argument(self, ctx):
        argument(self, ctx)
        production = ctx.element_modification_or_replaceable() or ctx.element_redeclaration()
        self.ast[ctx].final = production is not None and production.FINAL() is not None

    listener.exitArgument = exit_argument
    try:
        yield
    finally:
        listener.exitArgument = argument


@contextlib.contextmanager
def _final_symbols():
    """A component modified by a `final` modifier is final (pymoca 0.12 applies the
    value, then copies the declaration's own `final` over the instance's)."""
    apply, copy_contents = _instantiation._apply_modifications, _instantiation._copy_symbol_contents

    def apply_modifications(instance, modification_environment, class_modification=None):
        for arg in modification_environment.arguments:
            mod = arg.value
            if (getattr(arg, "final", False) and isinstance(mod, mast.ElementModification)
                    and not mod.component.child and mod.component.name == instance.name):
                instance.final = True
        return apply(instance, modification_environment, class_modification)

    def copy_symbol_contents(to_symbol):
        final = getattr(to_symbol, "final", False)
        copy_contents(to_symbol)
        to_symbol.final = bool(to_symbol.final or final)

    _instantiation._apply_modifications = apply_modifications
    _instantiation._copy_symbol_contents = copy_symbol_contents
    try:
        yield
    finally:
        _instantiation._apply_modifications, _instantiation._copy_symbol_contents = \
            apply, copy_contents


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
        with ctx, _final_symbols():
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


def _is_scalar_dims(dims) -> bool:
    return all(d is None or (isinstance(d, mast.Primary) and d.value is None)
               for row in (dims or [[None]]) for d in row)


def _has_subscripts(ref) -> bool:
    return any(i is not None for idx in ref.indices for i in (idx or []))


_ELEMENTWISE = {".*": "*", "./": "/", ".^": "^", ".+": "+", ".-": "-"}
_REDUCTIONS = {"sum": lambda a, b: a + b, "product": lambda a, b: a * b,
               "min": ca.fmin, "max": ca.fmax}


class _Converter:
    """pymoca expression trees -> CasADi SX, with der(v) mapped to its own symbol.

    One-dimensional arrays (`arrays`: name -> element SX) convert to Python lists of
    SX: element references with constant subscripts (`f[k]` in a `for` equation or a
    reduction, `f[2]`), whole arrays in elementwise operations, array constructors
    `{...}` and `{e for k in 1:n}`, `fill`/`zeros`/`ones`/`cat(1, ...)`, `size(a, 1)`
    and the reductions `sum`,
    `product`, `min`, `max` of one array or of `e for k in range`."""

    def __init__(self, symbols: dict[str, ca.SX], time: ca.SX, constants: dict[str, float],
                 arrays: dict[str, list[ca.SX]] | None = None, functions=None):
        self.symbols = symbols
        self.time = time
        self.constants = constants
        self.arrays = arrays or {}
        self.functions = functions  # name -> flat function class or None (`_functions`)
        self.env: dict[str, int] = {}  # for-loop and reduction iterators in scope
        self.derivatives: dict[str, ca.SX] = {}

    def der_symbol(self, name: str) -> ca.SX:
        if name not in self.derivatives:
            self.derivatives[name] = ca.SX.sym(f"der({name})")
        return self.derivatives[name]

    # -- constant integers: sizes, subscripts, ranges

    def integer(self, e, what: str) -> int:
        value = self(e)
        if isinstance(value, list) or not value.is_constant():
            raise ModelicaError(f"{what} must be a constant integer expression, not {_text(e)}")
        f = float(ca.DM(value))
        if f != int(f):
            raise ModelicaError(f"{what} must be an integer, not {f:g} ({_text(e)})")
        return int(f)

    def range_values(self, e) -> list[int]:
        if isinstance(e, mast.Slice):
            start = self.integer(e.start, "a range start")
            stop = self.integer(e.stop, "a range end")
            step = self.integer(e.step, "a range step")
            if step == 0:
                raise ModelicaError(f"a range step of 0 ({_text(e)})")
            return list(range(start, stop + (1 if step > 0 else -1), step))
        if isinstance(e, mast.Array):
            return [self.integer(v, "a range element") for v in e.values]
        raise ModelicaError(f"unsupported iteration range {_text(e)} (use a:b or a:step:b)")

    def iterate(self, indices, body):
        """Yield body() for every combination of the iterators (ForIndex list)."""
        if not indices:
            yield body()
            return
        first, rest = indices[0], indices[1:]
        if first.name in self.env or first.name in self.symbols or first.name in self.arrays:
            raise ModelicaError(f"the iterator {first.name} hides another name")
        for k in self.range_values(first.expression):
            self.env[first.name] = k
            try:
                yield from self.iterate(rest, body)
            finally:
                del self.env[first.name]

    # -- references

    def element_name(self, ref) -> str:
        """The flat name of a reference to one scalar: `x`, `a.b` or `f[3]`."""
        if not isinstance(ref, mast.ComponentRef) or not _has_subscripts(ref):
            return _ref_name(ref)
        base = _ref_name(mast.ComponentRef(name=ref.name, child=ref.child))
        c = ref
        while c.child:
            c = c.child[0]
            if _has_subscripts(c):
                raise ModelicaError(f"arrays of components are not supported ({_text(ref)})")
        subs = ref.indices[0]
        if len(subs) != 1:
            raise ModelicaError(f"only one-dimensional arrays are supported ({_text(ref)})")
        if ref.child:
            raise ModelicaError(f"arrays of components are not supported ({_text(ref)})")
        if isinstance(subs[0], mast.Slice):
            raise ModelicaError(f"slices are not supported ({_text(ref)}); use a for loop")
        if base not in self.arrays:
            raise ModelicaError(f"{base} is not an array ({_text(ref)})")
        k = self.integer(subs[0], f"the subscript of {_text(ref)}")
        n = len(self.arrays[base])
        if not 1 <= k <= n:
            raise ModelicaError(f"subscript {k} out of range 1..{n} in {_text(ref)}")
        return f"{base}[{k}]"

    def reference(self, e):
        if isinstance(e, mast.Symbol):
            name = e.name
        elif isinstance(e, mast.ComponentRef) and _has_subscripts(e):
            name = self.element_name(e)
            base = name[:name.index("[")]
            return _assigned(self.arrays[base][int(name[name.index("[") + 1:-1]) - 1], name)
        else:
            name = _ref_name(e)
        if name in self.env:
            return ca.SX(float(self.env[name]))
        if name == "time":
            return self.time
        if name in self.symbols:
            return _assigned(self.symbols[name], name)
        if name in self.arrays:
            return [_assigned(v, f"{name}[{k + 1}]") for k, v in enumerate(self.arrays[name])]
        if name in self.constants:
            return ca.SX(self.constants[name])
        if name in ("pi", "Modelica.Constants.pi"):
            return ca.SX(math.pi)
        raise ModelicaError(f"unknown name {name!r}")

    # -- operations on scalars and lists

    @staticmethod
    def _map(fn, *args):
        lengths = {len(a) for a in args if isinstance(a, list)}
        if not lengths:
            return fn(*args)
        if len(lengths) > 1:
            raise ModelicaError(f"arrays of different sizes {sorted(lengths)} in one operation")
        n = lengths.pop()
        return [fn(*[a[i] if isinstance(a, list) else a for a in args]) for i in range(n)]

    def binary(self, op, a, b, e):
        la, lb = isinstance(a, list), isinstance(b, list)
        if op in _ELEMENTWISE:
            return self._map(_BINARY[_ELEMENTWISE[op]], a, b)
        if op in ("+", "-"):
            if la != lb:
                raise ModelicaError(f"'{op}' of an array and a scalar in {_text(e)}; "
                                    f"use '.{op}'")
            return self._map(_BINARY[op], a, b)
        if op == "*" and la and lb:  # scalar product of two vectors
            if len(a) != len(b):
                raise ModelicaError(f"scalar product of arrays of sizes {len(a)} and {len(b)}"
                                    f" in {_text(e)}")
            return self._fold(_REDUCTIONS["sum"], [x * y for x, y in zip(a, b)], e)
        if op == "*" or (op == "/" and not lb):
            return self._map(_BINARY[op], a, b)
        if la or lb:
            raise ModelicaError(f"'{op}' is not defined for arrays here ({_text(e)})")
        return _BINARY[op](a, b)

    @staticmethod
    def _fold(fn, values, e):
        if not values:
            raise ModelicaError(f"a reduction over an empty range ({_text(e)})")
        result = values[0]
        for v in values[1:]:
            result = fn(result, v)
        return result

    def __call__(self, e):
        if isinstance(e, (int, float, bool)):
            return ca.SX(float(e))
        if isinstance(e, mast.Primary):
            if isinstance(e.value, (int, float, bool)):
                return ca.SX(float(e.value))
            raise ModelicaError(f"unsupported literal {e.value!r}")
        if isinstance(e, (mast.ComponentRef, str, mast.Symbol)):
            return self.reference(e)
        if isinstance(e, mast.IfExpression):
            result = self(e.expressions[-1])  # this order of evaluation: der() symbols
            for cond, expr in reversed(list(zip(e.conditions, e.expressions[:-1]))):
                c = self(cond)
                if isinstance(c, list):
                    raise ModelicaError(f"an array as the condition of {_text(e)}")
                result = self._map(lambda a, b, c=c: ca.if_else(c, a, b), self(expr), result)
            return result
        if isinstance(e, mast.Array):
            values = [self(v) for v in e.values]
            if any(isinstance(v, list) for v in values):
                raise ModelicaError("only one-dimensional arrays are supported "
                                    f"(nested array constructor {_text(e)})")
            return values
        if isinstance(e, mast.Expression):
            op, args = e.operator, e.operands
            if op == _REDUCE:  # {body for k in range}
                body, indices = args[0], args[1:]
                values = list(self.iterate(indices, lambda: self(body)))
                if any(isinstance(v, list) for v in values):
                    raise ModelicaError(f"only one-dimensional arrays are supported ({_text(e)})")
                return values
            if not isinstance(op, str):  # function calls carry a ComponentRef
                op = _ref_name(op)
            if op == "der":
                target = args[0]
                if not isinstance(target, (mast.ComponentRef, str)):
                    raise ModelicaError("der() of an expression is not supported; "
                                        "introduce a variable for it")
                if isinstance(target, mast.ComponentRef) and not _has_subscripts(target) \
                        and _ref_name(target) in self.arrays:
                    return [self.der_symbol(n) for n in
                            (f"{target.name}[{k + 1}]" for k in
                             range(len(self.arrays[_ref_name(target)])))]
                return self.der_symbol(self.element_name(target))
            if op in ("-", "+") and len(args) == 1:
                return self._map(lambda a: -a, self(args[0])) if op == "-" else self(args[0])
            if op == "not":
                return self._map(ca.logic_not, self(args[0]))
            if (op in _BINARY or op in _ELEMENTWISE) and len(args) == 2:
                return self.binary(op, self(args[0]), self(args[1]), e)
            if op in _REDUCTIONS and len(args) == 1:
                values = self(args[0])
                if isinstance(values, list):
                    return self._fold(_REDUCTIONS[op], values, e)
                if op in ("sum", "product"):
                    raise ModelicaError(f"{op}() of a scalar ({_text(e)})")
            if op in ("zeros", "ones", "fill"):
                value = {"zeros": 0.0, "ones": 1.0}.get(op)
                sizes = args if value is not None else args[1:]
                if value is None:
                    value = self(args[0])
                    if isinstance(value, list):
                        raise ModelicaError(f"fill() of an array ({_text(e)})")
                if len(sizes) != 1:
                    raise ModelicaError(f"only one-dimensional arrays are supported ({_text(e)})")
                n = self.integer(sizes[0], f"the size in {_text(e)}")
                return [ca.SX(value) if isinstance(value, float) else value] * n
            if op == "cat" and len(args) >= 2:
                if self.integer(args[0], "cat()'s dimension") != 1:
                    raise ModelicaError(f"only one-dimensional arrays are supported ({_text(e)})")
                parts = [self(a) for a in args[1:]]
                if not all(isinstance(p, list) for p in parts):
                    raise ModelicaError(f"cat() of a scalar ({_text(e)}); write {{x}}")
                return [v for p in parts for v in p]
            if op == "size" and len(args) == 2:
                a = self(args[0])
                if not isinstance(a, list) or self.integer(args[1], "size()'s dimension") != 1:
                    raise ModelicaError(f"size() of a one-dimensional array only ({_text(e)})")
                return ca.SX(float(len(a)))
            if op in _FUNCS:
                return self._map(_FUNCS[op], *[self(a) for a in args])
            fn = self.functions(op) if self.functions else None
            if fn is not None:
                return _call(fn, op, [self(a) for a in args], self)
            raise ModelicaError(f"unsupported operator or function {op!r}")
        raise ModelicaError(f"unsupported expression {type(e).__name__}")


def _assigned(value, name: str):
    if value is None:
        raise ModelicaError(f"{name} is used before it is assigned a value")
    return value


def _functions(tree: mast.Tree, scope: str):
    """name -> the flattened Modelica function class it names, or None (not a function):
    looked up from the class `scope` outwards (`Sources.f` in MountFMI.FMUs.X is
    MountFMI.Sources.f), each flattened once."""
    cache: dict[str, mast.Class | None] = {}
    outer = scope.split(".")[:-1]

    def lookup(name: str):
        if name not in cache:
            cache[name] = None
            for k in range(len(outer), -1, -1):
                full = ".".join(outer[:k] + [name])
                try:
                    cls = find_class(tree, full)
                except ModelicaError:
                    continue
                if cls.type == "function":
                    cache[name] = _flatten_tree(tree, full)
                break
        return cache[name]

    return lookup


def _call(fn: mast.Class, name: str, args: list, caller: "_Converter"):
    """The value of a call of the Modelica function `fn` (one output): its algorithm run
    symbolically, assignment by assignment and `for` loops unrolled, on the CasADi values
    of the arguments -- the form MLS 12 gives a computation such as a recursion over an
    array, which a binding equation cannot express without depending on itself."""
    where = f"function {name}"
    inputs = [n for n, v in fn.symbols.items() if "input" in v.prefixes]
    outputs = [n for n, v in fn.symbols.items() if "output" in v.prefixes]
    if len(outputs) != 1:
        raise ModelicaError(f"{where}: functions with exactly one output are supported "
                            f"(it has {len(outputs)})")
    if len(args) != len(inputs):
        raise ModelicaError(f"{where} takes {len(inputs)} arguments ({', '.join(inputs)}), "
                            f"given {len(args)}")
    if getattr(fn, "equations", None):
        raise ModelicaError(f"{where}: a function has an algorithm section, not equations")
    local = _Converter({}, caller.time, {}, {}, caller.functions)
    for n, v in fn.symbols.items():
        if "constant" in v.prefixes:
            value = _attr(v, "value")
            if not isinstance(value, (int, float)):
                raise ModelicaError(f"{where}: constant {n} needs a literal value")
            local.constants[n] = float(value)
    for n, value in zip(inputs, args):
        (local.arrays if isinstance(value, list) else local.symbols)[n] = value
    for n, v in fn.symbols.items():
        if n in inputs or "constant" in v.prefixes:
            continue
        if _is_scalar_dims(v.dimensions):
            local.symbols[n] = None
        else:
            dims = [d for row in v.dimensions for d in row]
            if len(dims) != 1:
                raise ModelicaError(f"{where}: {n} has {len(dims)} dimensions; only "
                                    "one-dimensional arrays are supported")
            local.arrays[n] = [None] * local.integer(dims[0], f"the size of {n} in {where}")
        init = getattr(v, "value", None)
        if init is not None and not (isinstance(init, mast.Primary) and init.value is None):
            _assign(local, mast.ComponentRef(name=n), local(init), where, inputs)

    def run(statements):
        for st in statements:
            if isinstance(st, mast.AssignmentStatement):
                if len(st.left) != 1:
                    raise ModelicaError(f"{where}: an assignment to several outputs of a call "
                                        "is not supported")
                _assign(local, st.left[0], local(st.right), where, inputs)
            elif isinstance(st, mast.ForStatement):
                for _ in local.iterate(st.indices, lambda body=st.statements: run(body)):
                    pass
            else:
                raise ModelicaError(f"{where}: unsupported statement {type(st).__name__} "
                                    "(assignments and for loops are supported)")

    try:
        run(getattr(fn, "statements", []))
        return local.reference(mast.ComponentRef(name=outputs[0]))
    except ModelicaError as exc:
        raise ModelicaError(str(exc) if str(exc).startswith(where) else f"{where}: {exc}") \
            from None


def _assign(local: "_Converter", target, value, where: str, inputs: list[str]) -> None:
    """target := value in a function's algorithm (a scalar, an array element or a whole
    array of the same size)."""
    name = local.element_name(target)
    base = name.split("[", 1)[0]
    if base in inputs:
        raise ModelicaError(f"{where}: the input {base} cannot be assigned")
    if "[" in name:
        if isinstance(value, list):
            raise ModelicaError(f"{where}: {name} := an array")
        local.arrays[base][int(name[len(base) + 1:-1]) - 1] = value
    elif base in local.arrays:
        if not isinstance(value, list) or len(value) != len(local.arrays[base]):
            raise ModelicaError(f"{where}: {base} := a value of another size")
        local.arrays[base] = list(value)
    elif base in local.symbols:
        if isinstance(value, list):
            raise ModelicaError(f"{where}: the scalar {base} := an array")
        local.symbols[base] = value
    else:
        raise ModelicaError(f"{where}: {base} is not a variable of the function")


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
    if isinstance(value, ca.SX):  # an element of an array binding, already converted
        return float(ca.DM(value)) if value.is_constant() else value
    value = convert(value)
    if isinstance(value, list):
        raise ModelicaError("an array value for a scalar variable")
    return value


def flatten(tree: mast.Tree, name: str, fix_scoping: bool = True) -> FlatModel:
    """Flatten class `name` of `tree` into a FlatModel."""
    cls = find_class(tree, name)
    flat = _flatten_tree(tree, name, fix_scoping)
    time = ca.SX.sym("time")

    symbols: dict[str, ca.SX] = {}
    constants: dict[str, float] = {}
    arrays: dict[str, list[ca.SX]] = {}
    raw = {}
    for sname, s in flat.symbols.items():
        if hasattr(s, "_connector_type"):
            continue  # connector stub, its leaves are symbols of their own
        type_name = _ref_name(s.type) if not isinstance(s.type, str) else s.type
        if type_name not in ("Real", "Integer", "Boolean"):
            raise ModelicaError(f"{name}: variable {sname} of type {type_name} is not supported"
                                " (Real scalars only)")
        if "constant" in s.prefixes:
            if not _is_scalar_dims(s.dimensions):
                raise ModelicaError(f"{name}: constant {sname} is an array; array constants "
                                    "are not supported")
            val = _attr(s, "value")
            if not isinstance(val, (int, float)):
                raise ModelicaError(f"{name}: constant {sname} needs a literal value")
            constants[sname] = float(val)
    functions = _functions(tree, name)
    sizes = _Converter({}, time, constants, functions=functions)
    for sname, s in flat.symbols.items():
        if hasattr(s, "_connector_type") or "constant" in s.prefixes:
            continue
        if _is_scalar_dims(s.dimensions):
            symbols[sname] = ca.SX.sym(sname)
            raw[sname] = s
            continue
        dims = [d for row in s.dimensions for d in row]
        if len(dims) != 1:
            raise ModelicaError(f"{name}: {sname} has {len(dims)} dimensions; only "
                                "one-dimensional arrays are supported")
        try:
            n = sizes.integer(dims[0], f"the size of {sname}")
        except ModelicaError as exc:
            raise ModelicaError(f"{name}: {exc} (array sizes must be literals or "
                                "constants)") from None
        if n < 1:
            raise ModelicaError(f"{name}: {sname} has size {n}; arrays need at least one element")
        arrays[sname] = []
        for k in range(1, n + 1):
            ename = f"{sname}[{k}]"
            symbols[ename] = ca.SX.sym(ename)
            arrays[sname].append(symbols[ename])
            raw[ename] = (s, k, n)
    convert = _Converter(symbols, time, constants, arrays, functions)

    converted: dict[int, object] = {}   # id(attribute expression) -> its value, once

    def element(attr_value, k, n, what):
        """Element k of an array's attribute or binding: `each`/scalar, {..}, fill().
        The expression is converted once for all its elements (per element it made
        arrays quadratic in their size: 96 s for BaseRoad's nine arrays of 300)."""
        if attr_value is None or isinstance(attr_value, mast.Primary):
            return attr_value
        if id(attr_value) not in converted:
            converted[id(attr_value)] = (attr_value, convert(attr_value))
        value = converted[id(attr_value)][1]
        if not isinstance(value, list):
            return value
        if len(value) != n:
            raise ModelicaError(f"{name}: {what} has {len(value)} elements for an array of {n}")
        return value[k - 1]

    variables: dict[str, Variable] = {}
    for sname, s in raw.items():
        if isinstance(s, tuple):  # an element of an array
            s, k, n = s
            view = {a: element(getattr(s, a, None), k, n, f"{a} of {s.name}")
                    for a in ("value", "start", "min", "max", "unit")}
        else:
            view = {a: getattr(s, a, None) for a in ("value", "start", "min", "max", "unit")}
        val = lambda a: view[a].value if isinstance(view[a], mast.Primary) else view[a]
        pre = s.prefixes
        kind = ("parameter" if "parameter" in pre else "input" if "input" in pre
                else "output" if "output" in pre else "local")
        var = Variable(
            name=sname, sym=symbols[sname], kind=kind, description=s.comment or "",
            unit=val("unit") or None, final=bool(getattr(s, "final", False)),
            protected=getattr(s, "visibility", None) == mast.Visibility.PROTECTED,
        )
        lo, hi = val("min"), val("max")
        var.min = float(lo) if isinstance(lo, (int, float)) else -math.inf
        var.max = float(hi) if isinstance(hi, (int, float)) else math.inf
        if kind == "parameter":
            var.binding = _number_or_expr(convert, view["value"])
            if var.binding is None:
                var.binding = _number_or_expr(convert, view["start"])
            if var.binding is None:
                raise ModelicaError(f"{name}: parameter {sname} has no value")
        else:
            var.start = _number_or_expr(convert, view["start"])
            if "output" in pre and "input" in pre:
                raise ModelicaError(f"{name}: {sname} is both input and output")
        variables[sname] = var

    equations, texts, asserts = [], [], []

    def where() -> str:
        return (" (" + ", ".join(f"{k} = {v}" for k, v in convert.env.items()) + ")"
                if convert.env else "")

    def add(eq):
        if isinstance(eq, mast.ForEquation):
            for _ in convert.iterate(eq.indices, lambda: [add(q) for q in eq.equations]):
                pass
            return
        if isinstance(eq, mast.Function) and str(eq.name) == "assert" or (
                getattr(eq, "name", None) is not None and _safe_name(eq) == "assert"):
            cond = convert(eq.arguments[0])
            if isinstance(cond, list):
                raise ModelicaError(f"{name}: assert() of an array condition")
            msg = eq.arguments[1] if len(eq.arguments) > 1 else None
            text = msg.value if isinstance(msg, mast.Primary) else "assertion failed"
            asserts.append((cond, str(text)))
            return
        if not isinstance(eq, mast.Equation):
            raise ModelicaError(f"{name}: unsupported equation {type(eq).__name__} "
                                "(if/when equations are not supported)")
        lhs, rhs = convert(eq.left), convert(eq.right)
        text = f"{_text(eq.left)} = {_text(eq.right)}{where()}"
        if isinstance(lhs, list) or isinstance(rhs, list):
            if not (isinstance(lhs, list) and isinstance(rhs, list)):
                raise ModelicaError(f"{name}: the equation '{text}' sets an array equal to a "
                                    "scalar")
            if len(lhs) != len(rhs):
                raise ModelicaError(f"{name}: the equation '{text}' has arrays of sizes "
                                    f"{len(lhs)} and {len(rhs)}")
            pairs = [(a, b, f"{text} [{i + 1}]") for i, (a, b) in enumerate(zip(lhs, rhs))]
        else:
            pairs = [(lhs, rhs, text)]
        for a, b, t in pairs:
            if ca.simplify(a - b).is_zero():
                # pymoca 0.12 resolves a modifier binding of a *variable* (not a parameter),
                # e.g. `Force force(f=f)`, in the component's own scope: `force.f = force.f`.
                raise ModelicaError(
                    f"{name}: the equation '{t}' is an identity; pymoca resolves modifier "
                    "bindings of variables in the wrong scope -- write the binding as an "
                    "equation (e.g. `force.f = f;`) instead of a modifier")
            equations.append(a - b)
            texts.append(t)

    for eq in flat.equations:
        add(eq)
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
        arrays={a: [f"{a}[{k + 1}]" for k in range(len(e))] for a, e in arrays.items()},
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
    if isinstance(e, mast.ComponentRef) and _has_subscripts(e):
        subs = ", ".join(_text(i) for i in e.indices[0])
        head = f"{e.name}[{subs}]"
        return head + ("." + _text(e.child[0]) if e.child else "")
    if isinstance(e, (mast.ComponentRef, str)):
        return _ref_name(e)
    if isinstance(e, mast.Slice):
        step = "" if isinstance(e.step, mast.Primary) and e.step.value == 1 else f"{_text(e.step)}:"
        return f"{_text(e.start)}:{step}{_text(e.stop)}"
    if isinstance(e, mast.Array):
        return "{" + ", ".join(_text(v) for v in e.values) + "}"
    if isinstance(e, mast.ForIndex):
        return f"{e.name} in {_text(e.expression)}"
    if isinstance(e, mast.Expression):
        if e.operator == _REDUCE:
            return f"{_text(e.operands[0])} for {', '.join(_text(i) for i in e.operands[1:])}"
        args = [_text(a) for a in e.operands]
        op = e.operator if isinstance(e.operator, str) else _ref_name(e.operator)
        if (op in _BINARY or op in _ELEMENTWISE) and len(args) == 2:
            return f"({args[0]} {op} {args[1]})"
        if op == "-" and len(args) == 1:
            return f"-{args[0]}"
        return f"{op}({', '.join(args)})"
    return type(e).__name__
