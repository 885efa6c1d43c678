"""From a flat DAE to an explicit ODE: Pantelides index reduction, dummy-derivative
state selection, BLT causalization and symbolic solution of the blocks.

Why our own: pymoca 0.12 makes every variable under der() a state (the parallel mount
comes out index 2), and casadi's `dae_reduce_index` keeps redundant states and drops
input derivatives (TOOLCHAIN.md).  The algorithms are the textbook ones:
- Pantelides (1988) on the structural incidence, equations differentiated symbolically;
- Mattsson & Soederlind (1993) dummy derivatives, columns picked numerically at a
  random parameter point, greedily in a preference order (keep masses' states);
- BLT by maximum matching and strongly connected components (networkx);
- linear blocks solved by symbolic Gaussian elimination whose pivots are chosen
  numerically at the same random point; parameter-only pivots become run-time guards.
Nonlinear algebraic blocks are refused with a message, not solved approximately.
"""
from __future__ import annotations

import dataclasses

import casadi as ca
import networkx as nx
import numpy as np

from .frontend import FlatModel, ModelicaError, Variable

__all__ = ["ExplicitModel", "reduce"]


@dataclasses.dataclass
class ExplicitModel:
    """xdot = f(p, t, x, u), y = g(p, t, x, u), w = h(p, t, x, u), all as SX."""

    name: str
    description: str
    info: str
    experiment: dict
    t: ca.SX
    parameters: list[Variable]  # free parameters, order of p
    inputs: list[Variable]  # order of u
    states: list[Variable]  # order of x
    state_start: list[ca.SX]  # in p
    derivatives: list[ca.SX]  # xdot
    outputs: list[tuple[Variable, ca.SX]]
    locals: list[tuple[Variable, ca.SX]]  # includes calculated parameters (in p only)
    checks: list[tuple[ca.SX, str]]  # g(p) > 0 must hold
    input_derivatives: dict[str, str]
    arrays: dict[str, list[str]] = dataclasses.field(default_factory=dict)  # FlatModel.arrays
    table: dict | None = None  # FlatModel.table: inputs the runtime fills from a table

    @property
    def p(self) -> ca.SX:
        return ca.vertcat(*[v.sym for v in self.parameters]) if self.parameters else ca.SX(0, 1)

    @property
    def x(self) -> ca.SX:
        return ca.vertcat(*[v.sym for v in self.states]) if self.states else ca.SX(0, 1)

    @property
    def u(self) -> ca.SX:
        return ca.vertcat(*[v.sym for v in self.inputs]) if self.inputs else ca.SX(0, 1)


def _inputs_in_order(model: FlatModel) -> list[Variable]:
    """The inputs in declaration order, a table's three (value, first, second) last and
    adjacent: the runtime fills them as u[nu - 3 ..]."""
    hidden = model.table["inputs"] if model.table else []
    return ([v for v in model.of_kind("input") if v.name not in hidden]
            + [model.variables[n] for n in hidden])


def _name(sym: ca.SX) -> str:
    return sym.name()


def _symvars(expr: ca.SX) -> list[ca.SX]:
    return ca.symvar(expr)


# --------------------------------------------------------------------------- parameters


def _resolve_parameters(model: FlatModel):
    """Split parameters into free ones (literal values) and calculated ones (bindings to
    other parameters, or `final` or protected ones: what a Modelica tool does not offer
    for setting), and express the calculated ones in the free ones."""
    params = model.of_kind("parameter")
    free = [v for v in params if isinstance(v.binding, float) and not v.final
            and not v.protected]
    calculated = [v for v in params if v not in free]
    free_syms = {_name(v.sym) for v in free}
    raw = {_name(v.sym): (ca.SX(v.binding) if isinstance(v.binding, float) else v.binding)
           for v in calculated}
    # Bindings may refer to other calculated parameters: close them in dependency order,
    # each once, so that a parameter used by many others stays one shared expression (a
    # chain p_k = f(p_(k-1)) stays linear in size; re-substituting the whole vector until
    # a fixed point copied every level, quadratic in the chain's length).  One generation
    # of the order at a time, in one substitution: bindings that share subexpressions (the
    # elements of an array a function returns) keep sharing them.
    deps = nx.DiGraph()
    deps.add_nodes_from(raw)
    for n, e in raw.items():
        deps.add_edges_from((d, n) for d in {_name(s) for s in _symvars(e)} if d in raw)
    try:
        position = {n: i for i, n in enumerate(raw)}
        generations = [sorted(g, key=position.get) for g in nx.topological_generations(deps)]
    except nx.NetworkXUnfeasible:
        cycle = [a for a, _ in nx.find_cycle(deps)]
        raise ModelicaError(f"{model.name}: the bindings of parameters {cycle} form a "
                            "cycle") from None
    closed: dict[str, ca.SX] = {}
    for names in generations:
        exprs = [raw[n] for n in names]
        used = list({_name(s): s for e in exprs for s in _symvars(e) if _name(s) in raw}.values())
        if used:
            exprs = ca.substitute(exprs, used, [closed[_name(s)] for s in used])
        closed.update(zip(names, exprs))
    subs_from = [v.sym for v in calculated]
    subs_to = [closed[_name(v.sym)] for v in calculated]
    for v, e in zip(calculated, subs_to):
        left = {_name(s) for s in _symvars(e)} - free_syms - {"time"}
        if left:
            raise ModelicaError(f"{model.name}: parameter {v.name} depends on {sorted(left)}, "
                                "which are not parameters")
    return free, list(zip(calculated, subs_to)), subs_from, subs_to


# --------------------------------------------------------------------------- Pantelides


class _System:
    """Equations and variables of the index reduction, with the A/B maps of Pantelides."""

    def __init__(self, model: FlatModel, equations: list[ca.SX], texts: list[str]):
        self.model = model
        self.eqs = list(equations)
        self.texts = list(texts)
        self.B: list[int | None] = [None] * len(self.eqs)  # eq -> its derivative eq
        self.pred: list[int | None] = [None] * len(self.eqs)
        self.sym: dict[str, ca.SX] = {}
        self.A: dict[str, str | None] = {}  # var -> its derivative var
        self.anti: dict[str, str] = {}  # derivative var -> var
        self.order: dict[str, int] = {}
        self.had_der: set[str] = set()
        unknowns = model.of_kind("local", "output")
        for v in unknowns:
            self._add(_name(v.sym), v.sym, 0)
        for vname, dsym in model.derivatives.items():
            var = model.variables.get(vname)
            if var is None or var.kind not in ("local", "output"):
                continue  # der(input) is rewritten before; der(parameter) is an error
            self._add(_name(dsym), dsym, 1)
            self.A[vname] = _name(dsym)
            self.anti[_name(dsym)] = vname
            self.had_der.add(vname)
        self.inputs = {_name(v.sym): v for v in model.of_kind("input")}

    def _add(self, name: str, sym: ca.SX, order: int):
        self.sym[name] = sym
        self.A.setdefault(name, None)
        self.order[name] = order

    def derivative_var(self, name: str) -> str:
        if self.A.get(name) is None:
            dname = f"der({name})"
            self._add(dname, ca.SX.sym(dname), self.order[name] + 1)
            self.A[name] = dname
            self.anti[dname] = name
        return self.A[name]

    def incidence(self, i: int) -> list[str]:
        return [n for n in (_name(s) for s in _symvars(self.eqs[i])) if n in self.sym]

    def eligible(self, i: int) -> list[str]:
        return [n for n in self.incidence(i) if self.A[n] is None]

    def differentiate(self, i: int) -> int:
        """Append d/dt of equation i; input derivatives come from the declared pairs."""
        r = self.eqs[i]
        zs, dzs = [], []
        for s in _symvars(r):
            n = _name(s)
            if n in self.sym:
                zs.append(s)
                dzs.append(self.sym[self.derivative_var(n)])
            elif n in self.inputs:
                pair = self.model.input_derivatives.get(n)
                if pair is None:
                    raise ModelicaError(
                        f"{self.model.name}: index reduction must differentiate the equation "
                        f"'{self.texts[i]}', which needs der({n}); declare which input is "
                        f"its derivative in the class annotation, e.g. "
                        f"annotation(__MountFMI(inputDerivatives({n} = v_{n})))")
                zs.append(s)
                dzs.append(self.inputs[pair].sym)
            elif n == "time":
                zs.append(s)
                dzs.append(ca.SX(1))
        dr = ca.jtimes(r, ca.vertcat(*zs), ca.vertcat(*dzs)) if zs else ca.SX(0)
        self.eqs.append(ca.simplify(dr))
        self.texts.append(f"d/dt({self.texts[i]})")
        self.B.append(None)
        self.pred.append(i)
        self.B[i] = len(self.eqs) - 1
        return len(self.eqs) - 1


def _pantelides(system: _System) -> None:
    assign: dict[str, int] = {}
    n_original = len(system.eqs)
    max_eqs = 20 * n_original + 20

    def augment(i, colored_eqs, colored_vars) -> bool:
        colored_eqs.add(i)
        elig = system.eligible(i)
        for j in elig:
            if j not in assign:
                assign[j] = i
                return True
        for j in elig:
            if j not in colored_vars:
                colored_vars.add(j)
                if augment(assign[j], colored_eqs, colored_vars):
                    assign[j] = i
                    return True
        return False

    for k in range(n_original):
        i = k
        while True:
            ce, cv = set(), set()
            if augment(i, ce, cv):
                break
            if not cv:
                raise ModelicaError(
                    f"{system.model.name}: the equations are structurally singular: "
                    f"'{system.texts[i]}' determines no unknown that another equation does "
                    "not already determine (too many equations for these variables)")
            # sorted: set order varies with PYTHONHASHSEED, and the order in which
            # derivative variables are created shapes the generated code
            for j in sorted(cv):
                system.derivative_var(j)
            for e in sorted(ce):
                system.differentiate(e)
            for j in sorted(cv):
                assign[system.A[j]] = system.B[assign[j]]
            i = system.B[i]
            if len(system.eqs) > max_eqs:
                raise ModelicaError(f"{system.model.name}: index reduction does not terminate "
                                    "(the DAE is probably ill-posed)")


# --------------------------------------------------------------------------- dummy derivatives


def _random_point(system: _System, params: list[Variable], rng) -> tuple[list, list, dict]:
    """(symbols, values, {symbol's element hash: value}) of a random point."""
    syms, vals = [], []
    for v in params:
        base = v.binding if isinstance(v.binding, float) else 1.0
        base = base if base != 0 else 1.0
        syms.append(v.sym)
        vals.append(base * rng.uniform(0.6, 1.7))
    for n, s in system.sym.items():
        syms.append(s)
        vals.append(rng.uniform(-1.0, 1.0))
    for v in system.inputs.values():
        syms.append(v.sym)
        vals.append(rng.uniform(-1.0, 1.0))
    syms.append(system.model.time)
    vals.append(rng.uniform(0.1, 1.0))
    return syms, vals, {s.element_hash(): v for s, v in zip(syms, vals)}


def _numeric(expr: ca.SX, point) -> np.ndarray:
    """expr at the point, as a function of only the symbols it uses (a Function of every
    symbol of the point, per call, made large models quadratic to build)."""
    value = point[2]
    used = ca.symvar(expr)
    f = ca.Function("f", [ca.vertcat(*used) if used else ca.SX(0, 1)], [ca.densify(expr)])
    return np.array(f(np.array([value[s.element_hash()] for s in used])), dtype=float)


def _dummy_derivatives(system: _System, point) -> set[str]:
    """Mattsson-Soederlind: at each differentiation level choose as many dummy
    derivatives as there are differentiated equations, among the highest derivatives."""

    def keep_preference(n: str) -> tuple:
        # Lower sorts first = picked as dummy first.  Variables that the model wrote
        # under der() itself (masses, dampers) are kept as states before those the
        # index reduction introduced, and shallower names (body.s) before deeper ones.
        base = n
        while base in system.anti:
            base = system.anti[base]
        return (base in system.had_der, base in kinematic, -base.count("."), base)

    # Positions whose derivative is another state, as in `v = der(s)` of a mass: the
    # natural second-order states, kept before the relative positions of compliances.
    kinematic = set()
    for i in range(len(system.eqs)):
        if system.pred[i] is not None:
            continue
        inc = system.incidence(i)
        if len(inc) == 2:
            for a, b in (inc, inc[::-1]):
                if a in system.anti and b in system.had_der:
                    kinematic.add(system.anti[a])

    dummies: set[str] = set()
    H = [i for i in range(len(system.eqs)) if system.B[i] is None and system.pred[i] is not None]
    Z = [n for n in system.sym if system.A[n] is None and system.order[n] >= 1]
    while H:
        Z = sorted(Z, key=keep_preference)
        G = _numeric(ca.jacobian(ca.vertcat(*[system.eqs[i] for i in H]),
                                 ca.vertcat(*[system.sym[n] for n in Z])), point)
        chosen, cols = [], np.zeros((len(H), 0))
        scale = max(np.abs(G).max(), 1e-300)
        for c, n in enumerate(Z):
            trial = np.column_stack([cols, G[:, c]])
            if np.linalg.matrix_rank(trial, tol=1e-9 * scale) > cols.shape[1]:
                cols, chosen = trial, chosen + [n]
            if len(chosen) == len(H):
                break
        if len(chosen) < len(H):
            raise ModelicaError(
                f"{system.model.name}: no consistent state selection: the differentiated "
                f"constraints {[system.texts[i] for i in H]} are singular in "
                f"{[n for n in Z]}")
        dummies |= set(chosen)
        H = [system.pred[i] for i in H if system.pred[system.pred[i]] is not None]
        Z = [system.anti[n] for n in chosen]
    return dummies


# --------------------------------------------------------------------------- causalization


def _solve_linear(r: ca.SX, unknowns: list[ca.SX], point, texts: list[str],
                  guards: list, param_names: set[str]) -> list[ca.SX]:
    """Solve the linear block r(unknowns) = 0 by Gaussian elimination with pivots chosen
    numerically (symbolic QR gives sqrt-laden, less accurate expressions)."""
    n = len(unknowns)
    U = ca.vertcat(*unknowns)
    J = ca.jacobian(r, U)
    if ca.depends_on(J, U):
        raise ModelicaError(
            "nonlinear algebraic equations are not supported; the block "
            f"{texts} is nonlinear in {[_name(u) for u in unknowns]}")
    b = -ca.substitute(r, U, ca.DM.zeros(n))
    A = [[J[i, j] for j in range(n)] for i in range(n)]
    rhs = [b[i] for i in range(n)]
    An = _numeric(J, point)
    for k in range(n):
        piv = k + int(np.argmax(np.abs(An[k:, k])))
        if abs(An[piv, k]) <= 1e-12 * max(np.abs(An).max(), 1e-300):
            raise ModelicaError(f"singular linear block {texts} for {[_name(u) for u in unknowns]}")
        A[k], A[piv] = A[piv], A[k]
        rhs[k], rhs[piv] = rhs[piv], rhs[k]
        An[[k, piv]] = An[[piv, k]]
        p = A[k][k]
        _guard(p, guards, param_names, _name(unknowns[k]))
        for i in range(k + 1, n):
            if An[i, k] == 0 and A[i][k].is_zero():
                continue
            f = A[i][k] / p
            for j in range(k, n):
                A[i][j] = ca.simplify(A[i][j] - f * A[k][j])
            rhs[i] = rhs[i] - f * rhs[k]
            An[i, k:] -= (An[i, k] / An[k, k]) * An[k, k:]
    sol = [None] * n
    for k in reversed(range(n)):
        acc = rhs[k]
        for j in range(k + 1, n):
            if not A[k][j].is_zero():
                acc = acc - A[k][j] * sol[j]
        sol[k] = acc / A[k][k]
    return sol


def _guard(pivot: ca.SX, guards: list, param_names: set[str], what: str) -> None:
    """Record a parameter-only pivot as a run-time condition `pivot != 0`."""
    if pivot.is_constant():
        return
    names = {_name(s) for s in _symvars(pivot)}
    if names <= param_names:
        text = str(pivot)
        if any(text == t for _, _, t in guards):
            return
        guards.append((ca.if_else(ca.fabs(pivot) > 0, 1, -1),
                       f"{text} must be non-zero: the model divides by it when solving "
                       f"for {what}; check {', '.join(sorted(names))}", text))


def _matching(incidence: list[list[str]]) -> dict[str, int]:
    """Maximum matching variable -> equation by augmenting paths (Kuhn), in a fixed
    order: networkx's matchings iterate over sets, whose order follows PYTHONHASHSEED,
    and a different matching gives different (equivalent) generated code."""
    eq_of: dict[str, int] = {}

    def augment(i, seen):
        for n in incidence[i]:
            if n in seen:
                continue
            seen.add(n)
            if n not in eq_of or augment(eq_of[n], seen):
                eq_of[n] = i
                return True
        return False

    for i in range(len(incidence)):
        augment(i, set())
    return eq_of


def _causalize(system: _System, states: list[str], point, guards, param_names):
    """Match equations to unknowns, order them in blocks, solve each block."""
    unknowns = [n for n in system.sym if n not in states]
    if len(unknowns) != len(system.eqs):
        raise ModelicaError(
            f"{system.model.name}: after index reduction {len(system.eqs)} equations for "
            f"{len(unknowns)} unknowns")
    unknown_set = set(unknowns)
    incidence = [[n for n in system.incidence(i) if n in unknown_set] for i in range(len(system.eqs))]
    eq_of = _matching(incidence)
    unmatched = [system.texts[i] for i in range(len(system.eqs)) if i not in eq_of.values()]
    if unmatched:
        free = [n for n in unknowns if n not in eq_of]
        raise ModelicaError(
            f"{system.model.name}: structurally singular: equations {unmatched} have no "
            f"unknown left to determine, while {free} are determined by no equation")
    dg = nx.DiGraph()
    dg.add_nodes_from(range(len(system.eqs)))
    for i in range(len(system.eqs)):
        for n in system.incidence(i):
            if n in unknown_set and eq_of[n] != i:
                dg.add_edge(eq_of[n], i)  # eq_of[n] must be solved before i
    cond = nx.condensation(dg)
    var_of = {i: ("v", n) for n, i in eq_of.items()}
    solution: dict[str, ca.SX] = {}
    for c in nx.topological_sort(cond):
        block = sorted(cond.nodes[c]["members"])
        names = [var_of[i][1] for i in block]
        r = ca.vertcat(*[system.eqs[i] for i in block])
        # the unknowns of earlier blocks that this one uses, by their solutions (only
        # those: substituting every solved unknown made the loop quadratic in size)
        used = [s for s in _symvars(r) if _name(s) in solution]
        if used:
            r = ca.substitute(r, ca.vertcat(*used), ca.vertcat(*[solution[_name(s)] for s in used]))
        sol = _solve_linear(r, [system.sym[n] for n in names], point,
                            [system.texts[i] for i in block], guards, param_names)
        for n, e in zip(names, sol):
            solution[n] = ca.simplify(e)
    return solution


# --------------------------------------------------------------------------- driver


def reduce(model: FlatModel, seed: int = 20251013) -> ExplicitModel:
    """Turn a flat model into an explicit ODE with outputs, or raise ModelicaError."""
    rng = np.random.default_rng(seed)
    free, calculated, dep_syms, dep_exprs = _resolve_parameters(model)
    param_names = {_name(v.sym) for v in free}

    dep_v, dep_e = (ca.vertcat(*dep_syms), ca.vertcat(*dep_exprs)) if dep_syms else (None, None)

    def subst_params(e):
        if e is None or isinstance(e, float) or not dep_syms:
            return e
        return ca.substitute(e, dep_v, dep_e)

    eqs = [subst_params(e) for e in model.equations]
    for vname in model.derivatives:
        var = model.variables.get(vname)
        if var is None:
            raise ModelicaError(f"{model.name}: der({vname}) of an unknown name")
        if var.kind == "parameter":
            raise ModelicaError(f"{model.name}: der({vname}) of a parameter")
        if var.kind == "input":
            pair = model.input_derivatives.get(vname)
            if pair is None:
                raise ModelicaError(
                    f"{model.name}: the equations use der({vname}) of an input; declare its "
                    f"derivative: annotation(__MountFMI(inputDerivatives({vname} = ...)))")
            d = model.derivatives[vname]
            eqs = [ca.substitute(e, d, model.variables[pair].sym) for e in eqs]

    unknowns = model.of_kind("local", "output")
    if len(eqs) != len(unknowns):
        raise ModelicaError(
            f"{model.name}: the model is not balanced: {len(eqs)} equations for "
            f"{len(unknowns)} unknowns ({'too many equations' if len(eqs) > len(unknowns) else 'too few equations'})")
    system = _System(model, eqs, model.equation_text)
    _pantelides(system)
    # every parameter bound to a literal, settable or not (`final`, protected): the point,
    # and so the pivots and the generated code, do not depend on which ones are settable
    point = _random_point(system, [v for v in model.of_kind("parameter")
                                   if isinstance(v.binding, float)], rng)
    dummies = _dummy_derivatives(system, point)
    states = [n for n in system.sym if system.A[n] is not None and system.A[n] not in dummies]
    guards: list = []
    solution = _causalize(system, states, point, guards, param_names)

    state_vars = []
    for n in states:
        v = model.variables.get(n)
        if v is None:  # a derivative that stays a state (higher-order chains)
            v = Variable(name=n, sym=system.sym[n], kind="local")
        state_vars.append(v)
    xdot = [solution[system.A[n]] for n in states]

    def value_of(v: Variable) -> ca.SX:
        n = _name(v.sym)
        return system.sym[n] if n in states else solution[n]

    outputs = [(v, value_of(v)) for v in model.of_kind("output")]
    locals_ = [(v, e) for v, e in calculated]
    locals_ += [(v, value_of(v)) for v in model.of_kind("local") if _name(v.sym) not in states]

    checks = []
    for cond, msg in model.asserts:
        cond = subst_params(cond)
        extra = {_name(s) for s in _symvars(cond)} - param_names
        if extra:
            raise ModelicaError(f"{model.name}: assert('{msg}') depends on {sorted(extra)}; "
                                "only asserts on parameters are supported")
        checks.append((ca.if_else(cond, 1, -1), msg))
    checks += [(g, msg) for g, msg, _ in guards]

    starts = []
    for v in state_vars:
        s = subst_params(v.start) if v.start is not None else 0.0
        starts.append(ca.SX(s) if isinstance(s, float) else s)

    return ExplicitModel(
        name=model.name, description=model.description, info=model.info,
        experiment=model.experiment, t=model.time, parameters=free,
        inputs=_inputs_in_order(model), states=state_vars, state_start=starts,
        derivatives=xdot, outputs=outputs, locals=locals_, checks=checks,
        input_derivatives=model.input_derivatives, arrays=model.arrays, table=model.table,
    )
