"""The package's imports go one way: no mountfmi module imports, directly or through
others, a module that imports it back.

The graph is read from the source with `ast`, every import statement counted, also
the ones inside functions (a lazy import is still a dependency; rig <-> fit was one).
Importing a submodule's own package (`from . import x` inside mountfmi.cosim) is not
an edge back: the package is the folder, not a module that depends on its members.
"""
from __future__ import annotations

import ast
from pathlib import Path

import networkx as nx

PACKAGE = Path(__file__).resolve().parents[1] / "python" / "mountfmi"


def _module_name(path: Path, root: Path) -> str:
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def import_graph(root: Path = PACKAGE) -> nx.DiGraph:
    """Directed graph module -> imported module over every mountfmi module under root."""
    modules = {_module_name(p, root): p for p in sorted(root.rglob("*.py"))}
    graph = nx.DiGraph()
    graph.add_nodes_from(modules)
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")[:len(package.split(".")) - node.level + 1]
                    base = ".".join(base + ([node.module] if node.module else []))
                else:
                    base = node.module or ""
                # `from pkg import sub` imports the submodule; `from mod import name` mod
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base
                           for a in node.names]
            else:
                continue
            for target in targets:
                while target and target not in modules:     # mountfmi.fmu.X -> mountfmi.fmu
                    target = target.rpartition(".")[0]
                if target and target != name and not name.startswith(target + "."):
                    graph.add_edge(name, target, line=node.lineno)
    return graph


def test_graph_sees_the_package():
    g = import_graph()
    assert {"mountfmi.experiment", "mountfmi.experiment.run", "mountfmi.cosim.master",
            "mountfmi.export.package", "mountfmi.parameters"} <= set(g)
    assert g.has_edge("mountfmi.experiment.run", "mountfmi.experiment.engines")
    assert g.has_edge("mountfmi.experiment.engines", "mountfmi.fmu")    # inside a function
    assert not g.has_edge("mountfmi.cosim.master", "mountfmi.cosim")     # its own package


def test_no_import_cycle():
    g = import_graph()
    cycles = sorted(c[c.index(min(c)):] + c[:c.index(min(c))] for c in nx.simple_cycles(g))
    assert not cycles, "import cycles among mountfmi modules: " + "; ".join(
        " -> ".join(f"{a} (line {g.edges[a, b]['line']})" for a, b in zip(c, c[1:] + c[:1]))
        + f" -> {c[0]}" for c in cycles)


#: The flow, upstream first: a module may import its own floor and those above it, never
#: one below. Each entry is a top-level module or package of mountfmi; the annexes
#: (the studies beyond the article, then the maintainers' tools) come after the flow.
FLOORS = [
    ("base", {"atomic", "cache", "data"}),
    (".mo -> FMU", {"export"}),
    ("FMU", {"fmu"}),
    ("command line", {"cli"}),
    ("catalogue", {"mounts", "parameters", "closedform"}),
    ("signals", {"excitation"}),
    ("master", {"cosim"}),
    ("estimators", {"estimate"}),
    ("reports", {"report", "plots"}),
    ("experiment", {"experiment"}),
    ("sweep", {"sweep"}),
    ("entry point", {"__main__"}),
    ("annex: vehicle studies", {"vehicle"}),
    ("annex: test rig", {"rig"}),
    ("annex: tools", {"tools"}),
]


def _floor(module: str) -> int:
    top = module.split(".")[1] if "." in module else module
    for i, (_, names) in enumerate(FLOORS):
        if top in names:
            return i
    raise AssertionError(f"{module}: not on any floor of FLOORS (add it where it belongs)")


def test_top_level_is_the_flow():
    """Every top-level module or package stands on one floor, and the top level holds only
    the flow, `cli` and the three annex packages."""
    tops = {p.stem for p in PACKAGE.glob("*.py")} | {
        p.name for p in PACKAGE.iterdir() if (p / "__init__.py").is_file()}
    on_floors = set().union(*(names for _, names in FLOORS))
    assert tops - {"__init__"} == on_floors


def test_no_module_reaches_back_up_the_flow():
    g = import_graph()
    back = [(a, b) for a, b in g.edges if a != "mountfmi" and b != "mountfmi"
            and _floor(b) > _floor(a)]
    assert not back, "imports against the flow: " + "; ".join(
        f"{a} (floor {FLOORS[_floor(a)][0]!r}, line {g.edges[a, b]['line']}) imports "
        f"{b} (floor {FLOORS[_floor(b)][0]!r})" for a, b in sorted(back))


def test_floor_check_can_fail():
    """An edge from the master back to the sweep would be found."""
    assert _floor("mountfmi.sweep.run") > _floor("mountfmi.cosim.master")
    assert _floor("mountfmi.tools.bench") > _floor("mountfmi.vehicle.design") > _floor("mountfmi.sweep")
