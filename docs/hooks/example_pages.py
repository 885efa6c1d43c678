"""The examples' pages, generated at build time from ``examples/*.py``.

Each example is a script whose module docstring is its page text (its first line the
title) and which writes its figure to ``examples/output/<name>.png``; the page shows the
text, the figure and the script.  CI runs every example before it builds the handbook
(`examples/run_all.py`); with ``MOUNTFMI_DOCS_REQUIRE_FIGURES=1`` (set there) a missing
figure fails the build instead of leaving a note on the page.
"""
from __future__ import annotations

import ast
import os
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples"
OUTPUT = EXAMPLES / "output"
REQUIRE_ENV = "MOUNTFMI_DOCS_REQUIRE_FIGURES"


class MissingFigure(RuntimeError):
    """An example's figure is not there although the build requires it."""


def scripts() -> list[Path]:
    """The examples, in file-name order (the names start with their order: 01_...)."""
    return sorted(p for p in EXAMPLES.glob("[0-9]*.py"))


def title(script: Path) -> str:
    doc = ast.get_docstring(ast.parse(script.read_text())) or script.stem
    return doc.strip().splitlines()[0].rstrip(".")


def figure(script: Path) -> Path:
    return OUTPUT / f"{script.stem}.png"


def render(script: Path) -> str:
    text = script.read_text()
    doc = ast.get_docstring(ast.parse(text)) or ""
    head, _, body = doc.strip().partition("\n")
    lines = [f"# {head.rstrip('.')}", "", body.strip(), "",
             f"Run it from the repository root: `python examples/{script.name}` "
             "(it exits non-zero, naming what is wrong, when its result disagrees with "
             "the closed form).", ""]
    if figure(script).is_file():
        lines += [f"![{head.rstrip('.')}]({script.stem}.png)", ""]
    elif os.environ.get(REQUIRE_ENV) == "1":
        raise MissingFigure(f"{figure(script)} is missing: run python examples/run_all.py "
                            "before building the handbook")
    else:
        lines += [f"!!! note \"No figure in this build\"\n    Run `python examples/{script.name}` "
                  "(or `python examples/run_all.py`) and build again to see it here.", ""]
    lines += ["## The script", "", "(its docstring is the text above)", "", "```python",
              _without_docstring(text), "```", ""]
    for path in shown_files(script):
        rel = path.relative_to(EXAMPLES).as_posix()
        lines += [f"### `examples/{rel}`", "", f"```{LANGUAGES.get(path.suffix, 'text')}",
                  path.read_text().rstrip(), "```", ""]
    return "\n".join(lines)


#: Code-block languages of the files an example shows besides its script.
LANGUAGES = {".mo": "modelica", ".py": "python", ".csv": "text"}


def shown_files(script: Path) -> list[Path]:
    """The files an example names in its SHOWN_FILES (globs relative to examples/)."""
    for node in ast.parse(script.read_text()).body:
        if (isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "SHOWN_FILES"
                                                 for t in node.targets)):
            patterns = ast.literal_eval(node.value)
            return sorted(p for pattern in patterns for p in EXAMPLES.glob(pattern))
    return []


def _without_docstring(text: str) -> str:
    body = ast.parse(text).body
    if body and isinstance(body[0], ast.Expr) and isinstance(getattr(body[0], "value", None),
                                                             ast.Constant):
        text = "\n".join(text.splitlines()[body[0].end_lineno:])
    return text.strip()


def index() -> str:
    lines = ["# Examples", "",
             "Short scripts in `examples/`, each showing one thing and drawing its figure. "
             "Each checks its own result against the closed form (or the value it set up) "
             "and fails loudly when it is wrong; CI runs all of them "
             "(`python examples/run_all.py`) before it builds this handbook.", "",
             "| example | run it |", "|---|---|"]
    lines += [f"| [{title(s)}]({s.stem}.md) | `python examples/{s.name}` |" for s in scripts()]
    return "\n".join(lines) + "\n"
