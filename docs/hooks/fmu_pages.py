"""The FMU reference: one page per FMU of the manifest, generated at build time.

Everything on a page is read from the FMUs themselves and from ``manifest.json``
(`mountfmi.data.fmu_dir`): the variables with their units, start values and limits from
each modelDescription, the input-derivative pairs from its MountFMI annotation, the
catalogue declaration, the states, the exact k(s) or T(s) the exporter derived and the
platforms of every binary.  Nothing is copied by hand, so a rebuilt or added FMU has
its page on the next build, and a test checks that every FMU of the manifest has one.
"""
from __future__ import annotations

import json
import re
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import fmpy

#: The FMI platform folders and what they run on.
PLATFORMS = {
    "linux64": "Linux x86_64", "win64": "Windows x86_64",
    "darwin64": "macOS (universal: Intel and Apple silicon)",
    "x86_64-linux": "Linux x86_64", "aarch64-linux": "Linux aarch64",
    "x86_64-windows": "Windows x86_64", "x86_64-darwin": "macOS Intel",
    "aarch64-darwin": "macOS Apple silicon",
}
ROLES = {
    "forceElement": "force element: flange motion in, forces out (stitched assemblies)",
    "quarterCar": "quarter car: road motion in, body motion out (monolithic assembly)",
    "twoMassQuarterCar": "two-mass quarter car with wheel and tyre (`design`, `comfort`)",
    "rig": "the article's impact-hammer test rig (`rig`, `fit`)",
    "body": "the sprung mass of the stitched assemblies",
    "baseExcitation": "a base-motion source: no inputs, outputs s, v = der(s), a = der(v)",
}
_ARRAY = re.compile(r"^(?P<name>[A-Za-z_]\w*)\[(?P<index>\d+)\]$")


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


def _number(x) -> str:
    if x is None or x == "":
        return ""
    try:
        v = float(x)
    except (TypeError, ValueError):
        return _cell(x)
    return f"{v:g}"


def _input_derivatives(path: Path) -> dict:
    """{derivative input: the input it is the derivative of} from the MountFMI annotation."""
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    return {e.get("derivative"): e.get("input") for e in root.iter("InputDerivative")}


def _grouped(variables):
    """Top-level variables, FMI 2 array elements f[1]..f[n] folded into one row."""
    rows, arrays = [], {}
    for v in variables:
        m = _ARRAY.match(v.name)
        if m:
            key = (m["name"], v.causality)
            if key not in arrays:
                arrays[key] = [v, []]
                rows.append(arrays[key])
            arrays[key][1].append(v)
        elif "." not in v.name and not v.name.startswith("der("):
            rows.append([v, None])
    out = []
    for v, elements in rows:
        if elements is None:
            out.append((v.name, v, _number(v.start)))
        else:
            starts = [_number(e.start) for e in elements]
            same = len(set(starts)) == 1
            start = starts[0] if same else f"{starts[0]}, {starts[1]}, … ({len(starts)} values)"
            name = _ARRAY.match(v.name)["name"]
            out.append((f"{name}[1..{len(elements)}]", v, start))
    return out


def _table(rows, derivative_of) -> list[str]:
    lines = ["| name | unit | start | min | max | description |",
             "|---|---|---|---|---|---|"]
    for name, v, start in rows:
        desc = _cell(v.description)
        if name in derivative_of and f"der({derivative_of[name]})" not in desc:
            desc += f" (the derivative of `{derivative_of[name]}`)"
        lines.append(f"| `{name}` | {_cell(v.unit)} | {start} | {_number(v.min)} | "
                     f"{_number(v.max)} | {desc} |")
    return lines


def polynomial(coefficients) -> str:
    """'C*K s + K' from the manifest's coefficients, highest power of s first."""
    n = len(coefficients) - 1
    terms = []
    for i, c in enumerate(coefficients):
        c = c.strip()
        if c in ("0", "0.0"):
            continue
        power = n - i
        coef = f"({c})" if ("+" in c or "-" in c[1:]) and power else c
        s = "" if power == 0 else ("s" if power == 1 else f"s^{power}")
        terms.append(coef if not s else (s if coef == "1" else f"{coef} {s}"))
    return " + ".join(terms) if terms else "0"


def _transfer(entry) -> list[str]:
    t = entry.get("transfer")
    if entry.get("linear") is False:
        return ["Not linear: no exact transfer function (the harness says "
                "\"no closed form\" for it)."]
    if not t:
        return []
    name = "k(s)" if t["of"] == "dynamicStiffness" else "T(s)"
    what = ("the dynamic stiffness" if t["of"] == "dynamicStiffness"
            else "the transmissibility")
    return [f"{what.capitalize()}, derived by the exporter from the model's own equations "
            f"(`{t['definition']}`; parameters {', '.join(f'`{p}`' for p in t['parameters'])}):",
            "", "```text",
            f"{name} = ({polynomial(t['numerator'])}) / ({polynomial(t['denominator'])})",
            "```"]


def _capabilities(md) -> list[str]:
    out = []
    kinds = [k for k, x in (("Co-Simulation", md.coSimulation),
                            ("Model Exchange", md.modelExchange)) if x is not None]
    out.append(f"- interfaces: {', '.join(kinds)}")
    cs = md.coSimulation
    if cs is not None:
        caps = [("variable communication steps", cs.canHandleVariableCommunicationStepSize),
                ("input derivatives (interpolates inputs)", getattr(cs, "canInterpolateInputs", False)),
                ("get/set FMU state", cs.canGetAndSetFMUstate),
                ("serialize FMU state", cs.canSerializeFMUstate),
                ("directional derivatives", cs.providesDirectionalDerivative)]
        out.append("- Co-Simulation: " + ", ".join(n for n, ok in caps if ok)
                   + f"; output derivatives up to order {cs.maxOutputDerivativeOrder}")
    de = md.defaultExperiment
    if de is not None:
        out.append(f"- default experiment: {de.startTime or 0} to {de.stopTime} s, "
                   f"tolerance {de.tolerance}, step {de.stepSize} s")
    return out


def _platforms(m: dict, model: str) -> list[str]:
    lines = ["| FMI | folder | platform |", "|---|---|---|"]
    for version, key in ((2, "models"), (3, "fmi3_models")):
        entry = m.get(key, {}).get(model)
        if not entry:
            continue
        for binary in sorted(entry.get("binaries_sha256", {})):
            folder = binary.split("/")[1]
            lines.append(f"| {version} | `{folder}` | {PLATFORMS.get(folder, folder)} |")
    return lines


def render(fmu_dir: Path, model: str) -> str:
    """The Markdown page of one FMU."""
    m = manifest(fmu_dir)
    entry2 = m.get("models", {}).get(model)
    entry3 = m.get("fmi3_models", {}).get(model)
    entry = entry2 or entry3
    path = fmu_dir / (f"{model}.fmu" if entry2 else entry3.get("path", f"fmi3/{model}.fmu"))
    md = fmpy.read_model_description(str(path))
    derivative_of = _input_derivatives(path)
    cat = entry.get("catalogue") or {}
    lines = [f"# {model}", "", f"> {_cell(md.description)}", ""]
    files = []
    if entry2:
        files.append(f"FMI 2.0 `fmus/{model}.fmu`")
    if entry3:
        files.append(f"FMI 3.0 `fmus/{entry3.get('path', f'fmi3/{model}.fmu')}`")
    lines += [f"- Modelica class: `{entry['class']}`", f"- files: {', '.join(files)}"]
    if cat:
        role = cat.get("role")
        what = ROLES.get(role, role)
        if cat.get("mount"):
            what = f"mount `{cat['mount']}`, {what}"
        if cat.get("signal"):
            what += f"; signal `{cat['signal']}`"
        lines.append(f"- catalogue: {what}")
    states = entry.get("states") or []
    lines.append(f"- states: {', '.join(f'`{s}`' for s in states) if states else 'none'}")
    lines += _capabilities(md)
    lines.append("")
    for causality, title in (("input", "Inputs"), ("output", "Outputs"),
                             ("parameter", "Parameters")):
        rows = _grouped(v for v in md.modelVariables if v.causality == causality)
        if rows:
            lines += [f"## {title}", ""] + _table(rows, derivative_of) + [""]
    if entry3 and entry2:
        lines += ["The FMI 3 variant has the same variables with the same value references "
                  "(arrays are single array variables there) and adds the independent "
                  "variable `time`.", ""]
    transfer = _transfer(entry)
    if transfer:
        lines += ["## Transfer function", ""] + transfer + [""]
    lines += ["## Platforms", ""] + _platforms(m, model) + [""]
    return "\n".join(lines)


def index_rows(fmu_dir: Path) -> str:
    """The table of every FMU (name linked to its page, description, role)."""
    m = manifest(fmu_dir)
    lines = ["| FMU | role | description |", "|---|---|---|"]
    for model in models(fmu_dir):
        entry = m.get("models", {}).get(model) or m["fmi3_models"][model]
        cat = entry.get("catalogue") or {}
        role = cat.get("role", "")
        if cat.get("mount"):
            role = f"{role} ({cat['mount']})"
        elif cat.get("signal"):
            role = f"{role} ({cat['signal']})"
        path = entry.get("path", f"{model}.fmu")
        md = fmpy.read_model_description(str(fmu_dir / path))
        lines.append(f"| [{model}]({model}.md) | {role} | {_cell(md.description)} |")
    return "\n".join(lines)
