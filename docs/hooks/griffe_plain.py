"""Griffe extension: the package's docstrings are plain prose, not Markdown.

They write units and optional parts in brackets ("[N/m]", "phase_deg[, coherence]"),
which Markdown reads as reference links ("[text] [id]") and mkdocs-autorefs then
reports as unresolved.  Escaping a bracket that follows another keeps the text as
written.
"""
from __future__ import annotations

import re

import griffe

_REFERENCE = re.compile(r"\](\s?)\[")


class PlainDocstrings(griffe.Extension):
    def on_instance(self, *, obj, **kwargs) -> None:
        if obj.docstring is not None:
            obj.docstring.value = _REFERENCE.sub(r"]\1\\[", obj.docstring.value)
