"""The importing guide (docs/importing/): its Modelica example is valid Modelica, and its
interface table (docs/importing/index.md) is what the FMUs declare (names, causality, units, which input is the derivative of which)."""
import re
from pathlib import Path

import pymoca.parser
import pytest

from mountfmi import fmu as F

from interop_helpers import MODELS

REPO = Path(__file__).resolve().parents[2]
GUIDE = REPO / "docs" / "importing"
DOC = GUIDE / "index.md"
FAMILIES = {
    "mounts": ["ParallelMount", "SeriesMount", "ExtendedSeriesTypeI", "ExtendedSeriesTypeII",
               "ExtendedSeriesTypeIII"],
    "quarter cars": ["QuarterCarParallel", "QuarterCarSeries", "QuarterCarTypeI",
                     "QuarterCarTypeII", "QuarterCarTypeIII"],
}


def _table():
    rows = []
    for line in DOC.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 6 and cells[2] in ("input", "output", "parameter"):
            fmus = []
            for name in cells[0].split(","):
                name = name.strip().strip("`")
                fmus += FAMILIES.get(name, [name])
            rows.append((fmus, cells[1].strip("`"), cells[2], cells[3], cells[5].strip("`")))
    return rows


def test_modelica_example_parses():
    blocks = [b for page in sorted(GUIDE.glob("*.md"))
              for b in re.findall(r"```modelica\n(.*?)```", page.read_text(), re.S)]
    assert blocks
    for b in blocks:
        tree = pymoca.parser.parse(b, bypass_cache=True)
        assert tree.classes


def _fmu_path(interop_fmus, name):
    p = interop_fmus / f"{name}.fmu" if name in MODELS else REPO / "fmus" / f"{name}.fmu"
    return p if p.is_file() else None


def test_interface_table_matches_the_fmus(interop_fmus):
    rows = _table()
    assert len(rows) > 30
    documented = {}
    for fmus, var, caus, unit, der_of in rows:
        for name in fmus:
            documented.setdefault(name, set()).add(var)
    checked = 0
    for name in sorted(documented):
        path = _fmu_path(interop_fmus, name)
        if path is None:
            continue
        f = F.open_fmu(path)
        for fmus, var, caus, unit, der_of in rows:
            if name not in fmus:
                continue
            v = f.variable(var)
            assert (v.causality, v.unit) == (caus, unit), (name, var)
            if caus == "input" and der_of:
                assert f.input_derivatives.get(der_of) == var, (name, var)
        top = {v.name for v in f.md.modelVariables
               if v.causality in ("input", "output", "parameter") and "." not in v.name}
        assert top == documented[name], (name, top ^ documented[name])
        checked += 1
    assert checked >= len(MODELS)
