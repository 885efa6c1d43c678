"""Every non-partial model class of the library loads in an independent Modelica front end.

rumoca (PyPI, pinned in the `test` extra) parses, resolves and flattens the library on its
own, so a class that only pymoca and the project's front end accept is caught here: a
parameter binding that depends on itself (MLS 7.2.3: BaseRoad's generator states before
they came from Sources.parkMillerStates) is refused by rumoca as it is by OMEdit and Dymola.
rumoca 0.10 drops modifiers inside `redeclare`, so this checks that each class loads, not
its numbers (the exporter's tests and the FMUs' references check those).
"""
from __future__ import annotations

import pytest

from library_helpers import LIBRARY, library_tree

rumoca = pytest.importorskip("rumoca")


def model_classes(node=None, prefix="") -> list[str]:
    """Qualified names of the non-partial models and blocks of the library's packages, in
    package order (not the replaceable model classes declared inside models)."""
    node = node or library_tree()
    out = []
    for name, cls in node.classes.items():
        full = f"{prefix}{name}"
        if cls.type in ("model", "block") and not cls.partial:
            out.append(full)
        elif cls.type == "package":
            out += model_classes(cls, f"{full}.")
    return out


MODELS = model_classes()


@pytest.fixture(scope="module")
def session():
    return rumoca.Session(roots=[str(LIBRARY.parent)])


def test_the_models_are_found():
    assert "MountFMI.FMUs.BaseRoad" in MODELS and "MountFMI.Examples.StaticLoad" in MODELS
    assert "MountFMI.Interfaces.PartialMount" not in MODELS   # partial
    assert "MountFMI.Sources.parkMillerStates" not in MODELS  # a function


@pytest.mark.parametrize("model", MODELS)
def test_model_class_loads_in_rumoca(session, model):
    session.load(str(LIBRARY / "package.mo"), model=model)   # raises on any error


def test_rumoca_refuses_a_binding_that_depends_on_itself(session):
    """The check bites: BaseRoad's former binding of its states is refused."""
    source = """
model SelfBound
  constant Integer n = 3;
  parameter Real x0 = 7;
  parameter Real x[n] = cat(1, {mod(16807*x0, 2147483647)},
                             {mod(16807*x[i - 1], 2147483647) for i in 2:n});
  Real y;
equation
  y = x[n]*time;
end SelfBound;
"""
    with pytest.raises(rumoca.RumocaError, match="cyclic dependency"):
        rumoca.Session().loads(source, model="SelfBound")
