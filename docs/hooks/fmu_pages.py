"""The FMU reference: one page per FMU of the manifest, generated at build time.

A page is the FMU's own ``documentation/index.html`` (the FMI 2 one, the FMI 3 one for a
model without an FMI 2 FMU), written by the exporter (`mountfmi.export.docpage`), so the
handbook shows what the FMU ships and the two cannot disagree: each ``<section>`` of its
``<main>`` becomes a Markdown heading (its ``<h2>``, with the section's id, so the table of
contents lists it) followed by the section's content as raw HTML.  Links into the FMU
(the licence) become the entry's path as code.  Only what the manifest knows and the page
does not say is added: the files of both FMI versions and the platforms of their binaries.
A test checks that every FMU of the manifest has a page listing every variable.
"""
from __future__ import annotations

import json
import posixpath
import re
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

from mountfmi import data
from mountfmi.export.docpage import PAGE_ENTRY, info_fragment

#: The FMI platform folders and what they run on.
PLATFORMS = {
    "linux64": "Linux x86_64", "win64": "Windows x86_64",
    "darwin64": "macOS (universal: Intel and Apple silicon)",
    "x86_64-linux": "Linux x86_64", "aarch64-linux": "Linux aarch64",
    "x86_64-windows": "Windows x86_64", "x86_64-darwin": "macOS Intel",
    "aarch64-darwin": "macOS Apple silicon",
}
#: links the site can follow; any other href or src points inside the FMU
_OUTSIDE = re.compile(r"^(https?:|mailto:|#)")


def manifest(fmu_dir: Path) -> dict:
    return json.loads((fmu_dir / "manifest.json").read_text())


def page_name(model: str) -> str:
    """Where the page of `model` lives in the site (docs-relative)."""
    return f"fmus/{model}.md"


def models(fmu_dir: Path) -> list[str]:
    """Every model of the manifest, FMI 2 and FMI 3 (one page each name)."""
    m = manifest(fmu_dir)
    return sorted(set(m.get("models", {})) | set(m.get("fmi3_models", {})))


def _cell(text) -> str:
    """Plain text as a table cell: one line, Markdown's own characters escaped."""
    text = " ".join(("" if text is None else str(text)).split())
    text = text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    return re.sub(r"([\\`*_\[\]|])", r"\\\1", text)


def _files(m: dict, model: str) -> list[tuple[int, str, dict]]:
    """(FMI version, path under fmus/, manifest entry) of the model's FMUs, FMI 2 first."""
    out = []
    for version, key, default in ((2, "models", f"{model}.fmu"),
                                  (3, "fmi3_models", f"fmi3/{model}.fmu")):
        entry = m.get(key, {}).get(model)
        if entry:
            out.append((version, entry.get("path", default), entry))
    return out


def documentation(path: Path) -> ET.Element:
    """The ``<body>`` of the FMU's documentation/index.html as an element (its ``<header>``
    and ``<main>``), parsed by the exporter's strict parser.  The ``<head>`` is left out:
    it holds the page's ``<style>``, which that parser refuses."""
    with zipfile.ZipFile(path) as z:
        if PAGE_ENTRY not in z.namelist():
            raise RuntimeError(f"{path}: no {PAGE_ENTRY} (rebuild the FMU)")
        html = z.read(PAGE_ENTRY).decode("utf-8")
    start, end = html.find("<body>"), html.rfind("</body>")
    if start < 0 or end < start or html.count("<body>") != 1:
        raise RuntimeError(f"{path}: {PAGE_ENTRY} has no single <body>")
    return info_fragment(f"<html>{html[start:end + len('</body>')]}</html>",
                         f"{path.name}:{PAGE_ENTRY}")


def _unlink(element: ET.Element) -> None:
    """Links and images into the FMU (``licenses/LICENSE.txt``) as the entry's path in
    code: the site has no such file."""
    for parent in list(element.iter()):
        for i, child in enumerate(parent):
            target = child.get("href") or child.get("src")
            if target is None or _OUTSIDE.match(target):
                continue
            entry = posixpath.normpath(posixpath.join(posixpath.dirname(PAGE_ENTRY), target))
            code = ET.Element("code")
            code.text, code.tail = entry, child.tail
            parent[i] = code


def _html(elements, text: str | None = None) -> str:
    """The elements (with their tails) as one raw HTML block, in a ``<div>`` so that
    Markdown leaves all of it alone."""
    div = ET.Element("div", {"class": "fmu-documentation"})
    div.text = text if (text or "").strip() else "\n"
    div.extend(elements)
    if len(div) and not (div[-1].tail or "").strip():
        div[-1].tail = "\n"            # the page's indentation of </section>
    return ET.tostring(div, encoding="unicode", method="html").strip()


def _heading(text: str) -> str:
    return re.sub(r"([\\`*_\[\]#{}<>])", r"\\\1", " ".join(text.split()))


def _platforms(files) -> list[str]:
    lines = ["| FMI | folder | platform |", "|---|---|---|"]
    for version, _, entry in files:
        for folder in data.platforms(entry):
            lines.append(f"| {version} | `{folder}` | {PLATFORMS.get(folder, folder)} |")
    return lines


def render(fmu_dir: Path, model: str) -> str:
    """The Markdown page of one FMU: its own documentation page plus the files and
    platforms from the manifest."""
    files = _files(manifest(fmu_dir), model)
    shown = files[0][1]
    body = documentation(fmu_dir / shown)
    _unlink(body)
    header, main = body.find("header"), body.find("main")
    if main is None:
        raise RuntimeError(f"fmus/{shown}: {PAGE_ENTRY} has no <main>")
    h1 = header.find("h1") if header is not None else None
    title = "".join(h1.itertext()) if h1 is not None else model
    lines = [f"# {_heading(title)}", ""]
    rest = [e for e in header if e is not h1] if header is not None else []
    if rest:
        lines += [_html(rest), ""]
    lines.append("- files: " + ", ".join(f"FMI {v}.0 `fmus/{p}`" for v, p, _ in files))
    lines.append(f"- this page: the `{PAGE_ENTRY}` of `fmus/{shown}` (what Dymola, "
                 "OMEdit and Simulink show for it)")
    if len(files) > 1:
        lines.append("- the FMI 3 variant has the same variables with the same value "
                     "references (arrays are single array variables there) and adds the "
                     "independent variable `time`")
    lines.append("")
    for section in main:
        h2 = section.find("h2")
        if section.tag != "section" or h2 is None:
            raise RuntimeError(f"fmus/{shown}: {PAGE_ENTRY} has a <{section.tag}> in its "
                               "<main> that is not a <section> with an <h2>")
        anchor = f" {{#{section.get('id')}}}" if section.get("id") else ""
        lines += [f"## {_heading(''.join(h2.itertext()))}{anchor}", ""]
        content = [e for e in section if e is not h2]
        if content or (h2.tail or "").strip():
            lines += [_html(content, h2.tail), ""]
    lines += ["## Platforms", ""] + _platforms(files) + [""]
    return "\n".join(lines)


def index_rows(fmu_dir: Path) -> str:
    """The table of every FMU (name linked to its page, role, the FMU page's description)."""
    m = manifest(fmu_dir)
    lines = ["| FMU | role | description |", "|---|---|---|"]
    for model in models(fmu_dir):
        files = _files(m, model)
        cat = files[0][2].get("catalogue") or {}
        role = cat.get("role", "")
        if cat.get("mount"):
            role = f"{role} ({cat['mount']})"
        elif cat.get("signal"):
            role = f"{role} ({cat['signal']})"
        description = documentation(fmu_dir / files[0][1]).find("header/p")
        text = "".join(description.itertext()) if description is not None else ""
        lines.append(f"| [{model}]({model}.md) | {role} | {_cell(text)} |")
    return "\n".join(lines)
