"""Index reduction, state selection and causalization on small models with known answers.

Each model's explicit ODE is compared with one derived by hand, numerically at random
points, so a wrong state selection or a wrong solve cannot pass.
"""
import casadi as ca
import numpy as np
import pytest

from mountfmi.export import frontend, structure

CONNECTOR = """
connector Flange "flange"
  Real s(unit="m");
  flow Real f(unit="N");
end Flange;
model Spring
  parameter Real c = 1;
  Flange a; Flange b;
  Real f;
equation
  f = c*(b.s - a.s); a.f = -f; b.f = f;
end Spring;
model Damper
  parameter Real d = 1;
  Flange a; Flange b;
  Real s_rel; Real f;
equation
  s_rel = b.s - a.s; f = d*der(s_rel); a.f = -f; b.f = f;
end Damper;
model Mass
  parameter Real m = 1;
  Flange a;
  Real s; Real v;
equation
  a.s = s; v = der(s); m*der(v) = a.f;
end Mass;
model Position
  input Real s_ref;
  Flange flange;
equation
  flange.s = s_ref;
end Position;
"""


def _library(make_library, body: str):
    return frontend.load_library(make_library({"package.mo": f'package L "t"\n{CONNECTOR}\n{body}\nend L;\n'}))


def _eval(model, expr, values):
    syms = [v.sym for v in model.parameters] + [v.sym for v in model.states] + [v.sym for v in model.inputs]
    f = ca.Function("f", [ca.vertcat(*syms)], [ca.vertcat(*expr)])
    return np.array(f([values[s.name()] for s in syms])).ravel()


QC_PARALLEL = """
model QC
  parameter Real M = 250; parameter Real K = 16000; parameter Real C = 1000;
  input Real s_base; input Real v_base;
  output Real s_body;
  Spring sp(c=K); Damper da(d=C); Mass body(m=M); Position base;
equation
  base.s_ref = s_base;
  connect(base.flange, sp.a); connect(base.flange, da.a);
  connect(sp.b, body.a); connect(da.b, body.a);
  s_body = body.s;
  annotation(__MountFMI(inputDerivatives(s_base = v_base)));
end QC;
"""


def test_parallel_quarter_car_is_index_reduced_to_the_mass_states(make_library):
    tree = _library(make_library, QC_PARALLEL)
    m = structure.reduce(frontend.flatten(tree, "L.QC"))
    assert [v.name for v in m.states] == ["body.s", "body.v"]
    rng = np.random.default_rng(1)
    for _ in range(5):
        vals = {"M": rng.uniform(100, 400), "K": rng.uniform(1e3, 1e5), "C": rng.uniform(10, 3e3),
                "body.s": rng.normal(), "body.v": rng.normal(), "s_base": rng.normal(),
                "v_base": rng.normal()}
        xdot = _eval(m, m.derivatives, vals)
        acc = -(vals["K"] * (vals["body.s"] - vals["s_base"])
                + vals["C"] * (vals["body.v"] - vals["v_base"])) / vals["M"]
        np.testing.assert_allclose(xdot, [vals["body.v"], acc], rtol=1e-13)


def test_missing_input_derivative_declaration_is_a_clear_error(make_library):
    tree = _library(make_library, QC_PARALLEL.replace(
        "annotation(__MountFMI(inputDerivatives(s_base = v_base)));", ""))
    with pytest.raises(frontend.ModelicaError, match=r"needs der\(s_base\).*inputDerivatives"):
        structure.reduce(frontend.flatten(tree, "L.QC"))


def test_series_of_two_dampers_keeps_one_state(make_library):
    # body -(K || Cd)- node -C- base: three candidate states, two independent (type I)
    tree = _library(make_library, """
model T1
  parameter Real M = 250; parameter Real K = 16000; parameter Real C = 1000; parameter Real Cd = 200;
  input Real s_base; input Real v_base;
  output Real s_body;
  Spring sp(c=K); Damper dc(d=C); Damper dd(d=Cd); Mass body(m=M); Position base;
equation
  base.s_ref = s_base;
  connect(base.flange, dc.a); connect(dc.b, sp.a); connect(dc.b, dd.a);
  connect(sp.b, body.a); connect(dd.b, body.a);
  s_body = body.s;
  annotation(__MountFMI(inputDerivatives(s_base = v_base)));
end T1;
""")
    m = structure.reduce(frontend.flatten(tree, "L.T1"))
    assert len(m.states) == 3 and {"body.s", "body.v"} <= {v.name for v in m.states}
    # Check the ODE against the hand derivation: node xd with C (xd' - y') = Cd (x' - xd') + K (x - xd)
    rng = np.random.default_rng(2)
    names = [v.name for v in m.states]
    other = [n for n in names if n not in ("body.s", "body.v")][0]
    for _ in range(5):
        vals = {"M": 250.0, "K": rng.uniform(1e3, 1e5), "C": rng.uniform(100, 3e3),
                "Cd": rng.uniform(100, 3e3), "body.s": rng.normal(), "body.v": rng.normal(),
                "s_base": rng.normal(), "v_base": rng.normal(), other: rng.normal()}
        x, v, y, vy = vals["body.s"], vals["body.v"], vals["s_base"], vals["v_base"]
        # the remaining state is a damper elongation; recover the node position from it
        xd = (x - vals[other]) if other.startswith("dd") else (y + vals[other])
        xd_dot = (vals["C"] * vy + vals["Cd"] * v + vals["K"] * (x - xd)) / (vals["C"] + vals["Cd"])
        acc = -(vals["K"] * (x - xd) + vals["Cd"] * (v - xd_dot)) / vals["M"]
        xdot = dict(zip(names, _eval(m, m.derivatives, vals)))
        np.testing.assert_allclose(xdot["body.v"], acc, rtol=1e-11)
        expected_other = (v - xd_dot) if other.startswith("dd") else (xd_dot - vy)
        np.testing.assert_allclose(xdot[other], expected_other, rtol=1e-11, atol=1e-12)


def test_parameter_pivots_become_guards(make_library):
    tree = _library(make_library, QC_PARALLEL)
    m = structure.reduce(frontend.flatten(tree, "L.QC"))
    msgs = [msg for _, msg in m.checks]
    assert any(msg.startswith("M must be non-zero") for msg in msgs)


def test_unbalanced_model_is_refused(make_library):
    tree = _library(make_library, """
model U
  Real x; Real y;
equation
  der(x) = -x;
end U;
""")
    with pytest.raises(frontend.ModelicaError, match="not balanced: 1 equations for 2 unknowns"):
        structure.reduce(frontend.flatten(tree, "L.U"))


def test_nonlinear_algebraic_equation_is_refused(make_library):
    tree = _library(make_library, """
model N
  Real x(start=1); Real y;
equation
  der(x) = -y; y*y*y + y = x;
end N;
""")
    with pytest.raises(frontend.ModelicaError, match="nonlinear algebraic"):
        structure.reduce(frontend.flatten(tree, "L.N"))


def test_a_chain_of_calculated_parameters_stays_one_shared_expression(make_library):
    """p_k = mod(16807 p_(k-1), 2^31 - 1), k = 1..60 (BaseRoad's generator), used by
    every equation: each p_k is closed once, in dependency order, so the outputs stay
    linear in the chain's length (re-substituting the whole vector until nothing changed
    copied every level: 60^2/2 mods) and the values are the exact integer sequence."""
    n = 60
    params = "\n".join(f"  parameter Real p{k} = mod(16807*p{k - 1}, 2147483647);"
                       for k in range(1, n + 1))
    outs = "\n".join(f"  output Real y{k};" for k in range(1, n + 1))
    eqs = "\n".join(f"  y{k} = p{k}*time;" for k in range(1, n + 1))
    tree = _library(make_library, f"model Chain\n  parameter Real p0 = 7;\n{params}\n{outs}\n"
                                  f"equation\n{eqs}\nend Chain;\n")
    m = structure.reduce(frontend.flatten(tree, "L.Chain"))
    assert [v.name for v in m.parameters] == ["p0"]
    f = ca.Function("f", [m.p, m.t], [ca.vertcat(*[e for _, e in m.outputs])])
    assert f.n_instructions() < 10 * n, f.n_instructions()
    x, want = 7, []
    for _ in range(n):
        x = x * 16807 % 2147483647
        want.append(x)
    assert np.array(f(7.0, 1.0)).ravel().tolist() == want


def test_a_cycle_of_parameter_bindings_is_refused(make_library):
    tree = _library(make_library, """
model Cyc
  parameter Real a = 2*b; parameter Real b = a + 1;
  output Real y;
equation
  y = a*time;
end Cyc;
""")
    with pytest.raises(frontend.ModelicaError, match="form a cycle"):
        structure.reduce(frontend.flatten(tree, "L.Cyc"))
