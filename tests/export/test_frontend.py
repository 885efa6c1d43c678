"""The pymoca front end and its pinned workaround for the modifier-scoping bug."""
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
