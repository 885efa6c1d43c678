"""The pymoca front end and its pinned workaround for the modifier-scoping bug."""
import re

import pytest

from mountfmi.export import frontend

SCOPE = """
package L "t"
  model Inner
    parameter Real K = 1;
    parameter Real G = 5;
    Real x(start = 0);
  equation
    der(x) = -K*x + G;
  end Inner;
  model Outer
    parameter Real K = 300 "outer K, differs from Inner.K";
    parameter Real G = 400;
    Inner a(K=K);
    Inner d(K=G);
  end Outer;
end L;
"""


def _binding_name(model, name):
    b = model.variables[name].binding
    return str(b)


def test_modifier_refers_to_the_enclosing_scope(make_library):
    tree = frontend.load_library(make_library({"package.mo": SCOPE}))
    m = frontend.flatten(tree, "L.Outer")
    assert _binding_name(m, "a.K") == "K"     # not a.K = a.K
    assert _binding_name(m, "d.K") == "G"     # not d.K = d.G
    assert m.variables["d.G"].binding == 5.0


def test_without_the_fix_pymoca_resolves_modifiers_wrongly(make_library):
    # Pins the upstream bug: if pymoca fixes it, this test fails and the workaround can go.
    tree = frontend.load_library(make_library({"package.mo": SCOPE}))
    m = frontend.flatten(tree, "L.Outer", fix_scoping=False)
    assert _binding_name(m, "a.K") == "a.K"
    assert _binding_name(m, "d.K") == "d.G"


def test_package_folder_layout_and_annotations(make_library):
    lib = make_library({
        "package.mo": 'within;\npackage L "lib"\n  annotation(Documentation(info="<html>x</html>"));\nend L;\n',
        "package.order": "Sub\nM\n",
        "Sub/package.mo": 'within L;\npackage Sub "sub"\nend Sub;\n',
        "Sub/C.mo": 'within L.Sub;\nmodel C "c"\n  parameter Real k(unit="N/m", min=0) = 2 "stiffness";\nend C;\n',
        "M.mo": 'within L;\nmodel M "m"\n  Sub.C c(k=3);\n  input Real u; input Real du;\n  output Real y;\n'
                'equation\n  y = c.k*u;\n  annotation(__MountFMI(inputDerivatives(u = du)), '
                'experiment(StopTime=2, Tolerance=1e-9));\nend M;\n',
    })
    m = frontend.flatten(frontend.load_library(lib), "L.M")
    assert m.input_derivatives == {"u": "du"}
    assert m.experiment == {"StopTime": 2.0, "Tolerance": 1e-9}
    assert m.variables["c.k"].unit == "N/m" and m.variables["c.k"].min == 0.0
    assert m.variables["c.k"].binding == 3.0


def test_bad_input_derivative_declaration(make_library):
    lib = make_library({"package.mo": 'package L "t"\nmodel M\n input Real u;\n output Real y;\n'
                        'equation\n y = u;\n annotation(__MountFMI(inputDerivatives(u = nope)));\n'
                        'end M;\nend L;\n'})
    with pytest.raises(frontend.ModelicaError, match="nope, which is not an input"):
        frontend.flatten(frontend.load_library(lib), "L.M")


def test_not_a_package_folder(tmp_path):
    with pytest.raises(frontend.ModelicaError, match="not a Modelica package folder"):
        frontend.load_library(tmp_path)


TABLE_MODEL = ('package L "t"\nmodel M\n input Real a; input Real b; input Real c;\n'
               ' Real tau;\n output Real y;\nequation\n tau = time - 1;\n y = a + b + c;\n'
               ' annotation(__MountFMI(table({table})));\nend M;\nend L;\n')
TABLE_OK = ('file="t.csv", default="modelica://L/Resources/t.csv", argument=tau, value=a, '
            'first=b, second=c')


def test_table_declaration(make_library):
    """__MountFMI(table(...)): the three inputs the runtime fills, where, from which file."""
    lib = make_library({"package.mo": TABLE_MODEL.replace("{table}", TABLE_OK),
                        "Resources/t.csv": "0,0\n"})
    tree = frontend.load_library(lib)
    m = frontend.flatten(tree, "L.M")
    assert m.table == {"file": "t.csv", "default": "modelica://L/Resources/t.csv",
                       "argument": "tau", "inputs": ["a", "b", "c"]}
    assert frontend.resource_text(tree, m.table["default"]) == "0,0\n"
    with pytest.raises(frontend.ModelicaError, match="does not name a file"):
        frontend.resource_text(tree, "modelica://L/Resources/../../x.csv")


@pytest.mark.parametrize("table,msg", [
    ('file="t.csv", default="modelica://L/t.csv", argument=tau, value=a, first=b',
     "needs exactly file, default, argument, value, first, second"),
    (TABLE_OK.replace("argument=tau", "argument=y"), "argument=y is not a local variable"),
    (TABLE_OK.replace("first=b", "first=tau"), "tau is not an input"),
    (TABLE_OK.replace("first=b", "first=a"), "three different inputs"),
    (TABLE_OK.replace('"t.csv"', '"../t.csv"'), "must be a plain file name"),
    (TABLE_OK.replace('"modelica://L/Resources/t.csv"', '"Resources/t.csv"'), "modelica:// URI"),
])
def test_bad_table_declaration(make_library, table, msg):
    lib = make_library({"package.mo": TABLE_MODEL.replace("{table}", table)})
    with pytest.raises(frontend.ModelicaError, match=msg):
        frontend.flatten(frontend.load_library(lib), "L.M")


FINAL = """
package L "t"
  model Spring
    parameter Real c = 1;
    parameter Real s_rel0 = 0 "unstretched length";
    Real x(start = 0);
  equation
    der(x) = -c*(x - s_rel0);
  end Spring;
  model M
    parameter Real K = 3;
    Spring a(c=K, final s_rel0=0.5);
    Spring b(c=K);
  protected
    parameter Real hidden = 2 "protected: not for importers";
  equation
    assert(hidden > 0, "hidden > 0");
  end M;
end L;
"""


def test_final_modifiers_and_protected_parameters_are_not_settable(make_library):
    """pymoca 0.12 drops `final` from modifiers; the front end keeps it, and the
    exporter makes final and protected parameters calculated ones, as a Modelica tool
    keeps them off the interface."""
    from mountfmi.export import structure
    tree = frontend.load_library(make_library({"package.mo": FINAL}))
    m = frontend.flatten(tree, "L.M")
    assert m.variables["a.s_rel0"].final and m.variables["a.s_rel0"].binding == 0.5
    assert not m.variables["b.s_rel0"].final
    assert m.variables["hidden"].protected and not m.variables["K"].protected
    e = structure.reduce(m)
    assert sorted(v.name for v in e.parameters) == ["K", "b.s_rel0"]
    calculated = {v.name for v, _ in e.locals if v.kind == "parameter"}
    assert {"a.s_rel0", "hidden", "a.c", "b.c"} <= calculated


FUNCTION = """
package L "t"
  function chain "x[i] = a x[i-1] + 1, x[0] = x0"
    input Real x0;
    input Real a;
    input Integer n;
    output Real x[n];
  protected
    Real prev;
  algorithm
    prev := x0;
    for i in 1:n loop
      x[i] := a*prev + 1;
      prev := x[i];
    end for;
  end chain;
  model M
    constant Integer n = 4;
    parameter Real x0 = 2;
    parameter Real a = 3;
    parameter Real x[n] = chain(x0, a, n);
    output Real y;
  equation
    y = x[n]*time;
  end M;
end L;
"""


def test_a_function_with_an_algorithm_returns_an_array(make_library):
    """A binding by a function call: the algorithm runs on the CasADi symbols (the form
    BaseRoad's generator states take), the same values as the recursion by hand."""
    import casadi as ca
    from mountfmi.export import structure
    tree = frontend.load_library(make_library({"package.mo": FUNCTION}))
    e = structure.reduce(frontend.flatten(tree, "L.M"))
    xs = [ex for v, ex in e.locals if v.name.startswith("x[")]
    f = ca.Function("f", [e.p], [ca.vertcat(*xs)])
    values = [float(v) for v in f([2.0, 3.0]).full().ravel()]
    assert values == [7.0, 22.0, 67.0, 202.0]


@pytest.mark.parametrize("body, says", [
    ("  algorithm\n    x[2] := x[1];\n", "x[1] is used before it is assigned"),
    ("  algorithm\n    while true loop\n    end while;\n", "unsupported statement WhileStatement"),
    ("  algorithm\n    x0 := 1;\n", "the input x0 cannot be assigned"),
])
def test_function_errors_name_the_function(make_library, body, says):
    text = FUNCTION.replace(
        "  protected\n    Real prev;\n  algorithm\n    prev := x0;\n    for i in 1:n loop\n"
        "      x[i] := a*prev + 1;\n      prev := x[i];\n    end for;\n", body)
    assert text != FUNCTION
    tree = frontend.load_library(make_library({"package.mo": text}))
    with pytest.raises(frontend.ModelicaError, match="function L.chain: " + re.escape(says)):
        frontend.flatten(tree, "L.M")


def test_a_function_call_needs_its_arguments(make_library):
    tree = frontend.load_library(make_library({"package.mo": FUNCTION.replace(
        "chain(x0, a, n)", "chain(x0, n)")}))
    with pytest.raises(frontend.ModelicaError, match="function L.chain takes 3 arguments"):
        frontend.flatten(tree, "L.M")
