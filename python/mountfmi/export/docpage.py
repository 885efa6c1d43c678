"""documentation/index.html of an FMU: one HTML5 page that documents it.

The page is generated from the modelDescription.xml the FMU ships (metadata, every
variable with its unit, start value and limits, the catalogue declaration and the derived
transfer function), so it cannot disagree with it, plus the Modelica class's info
annotation (its inner HTML: the ``<html>`` wrapper is dropped) and the other FMUs of the
same mount.  It is built as an ElementTree and written by its HTML serializer, which
escapes every text and attribute; the info annotation is parsed strictly (every element
closed, end tags matching) so that a malformed one is a clear build error instead of a page
whose structure a browser guesses.  No timestamps: the page is as reproducible as the FMU.
"""
from __future__ import annotations

import dataclasses
import posixpath
import re
import xml.etree.ElementTree as ET
from html.parser import HTMLParser

from . import catalogue, metadata, transfer

__all__ = ["DocumentationError", "page", "info_fragment", "VOID_ELEMENTS", "PAGE_ENTRY",
           "TABLE_IDS"]

PAGE_ENTRY = "documentation/index.html"
#: elements written without an end tag (those of ElementTree's HTML serializer, a
#: superset of HTML5's void elements); the info parser expects none for them
VOID_ELEMENTS = frozenset(ET.HTML_EMPTY)
#: id of the table listing each kind of variable (every variable is in exactly one)
TABLE_IDS = ("inputs", "outputs", "parameters", "other-variables")
# raw-text elements: their content is not escaped by the serializer, and a static page
# inside an FMU has no use for them
_REFUSED = frozenset({"script", "style", "iframe", "object", "embed"})
# elements whose content the page's own indentation may rearrange (never the info's)
_BLOCKS = frozenset({"html", "head", "body", "header", "main", "section", "footer", "table",
                     "thead", "tbody", "dl", "details"})
_SUPERSCRIPT = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")
_INTERFACES = {"ModelExchange": "Model Exchange", "CoSimulation": "Co-Simulation",
               "ScheduledExecution": "Scheduled Execution"}
_SYMBOL = {transfer.DYNAMIC_STIFFNESS: ("k", "dynamic stiffness"),
           transfer.TRANSMISSIBILITY: ("T", "transmissibility")}
_CSS = """body{font-family:system-ui,sans-serif;max-width:60rem;margin:2rem auto;padding:0 1rem;\
line-height:1.45}
table{border-collapse:collapse;margin:.5rem 0}th,td{border:1px solid #bbb;padding:.2rem .5rem;\
text-align:left;vertical-align:top}
th{background:#eee}dl.facts{display:grid;grid-template-columns:max-content auto;gap:.2rem 1rem}
dl.facts dt{font-weight:600}dl.facts dd{margin:0}.formula{font-size:1.15rem}"""


class DocumentationError(ValueError):
    """The info annotation cannot be put in the page (malformed HTML, active content)."""


# --------------------------------------------------------------------------- info annotation

class _StrictFragment(HTMLParser):
    """HTML -> ElementTree, refusing what a browser would have to repair."""

    def __init__(self, where: str):
        super().__init__(convert_charrefs=True)
        self.where = where
        self.root = ET.Element("div")
        self.stack = [self.root]

    def _fail(self, what: str):
        line, col = self.getpos()
        raise DocumentationError(f"{self.where}: the info annotation is not well-formed HTML "
                                 f"(line {line}, column {col + 1}): {what}")

    def handle_starttag(self, tag, attrs):
        if tag in _REFUSED:
            self._fail(f"<{tag}> is not allowed in an FMU's static documentation page")
        el = ET.SubElement(self.stack[-1], tag, {k: k if v is None else v for k, v in attrs})
        if tag not in VOID_ELEMENTS:
            self.stack.append(el)

    def handle_startendtag(self, tag, attrs):
        if tag not in VOID_ELEMENTS:
            self._fail(f"<{tag}/> does not close <{tag}> in HTML: write <{tag}></{tag}>")
        self.handle_starttag(tag, attrs)

    def handle_endtag(self, tag):
        if tag in VOID_ELEMENTS:
            self._fail(f"</{tag}>: <{tag}> has no end tag")
        if len(self.stack) == 1:
            self._fail(f"</{tag}> closes no open element")
        if self.stack[-1].tag != tag:
            self._fail(f"</{tag}> closes <{self.stack[-1].tag}>")
        self.stack.pop()

    def handle_data(self, data):
        parent = self.stack[-1]
        if len(parent):
            parent[-1].tail = (parent[-1].tail or "") + data
        else:
            parent.text = (parent.text or "") + data

    def finish(self) -> ET.Element:
        self.close()
        if len(self.stack) > 1:
            self._fail("<" + "> <".join(e.tag for e in self.stack[1:]) + "> not closed")
        return self.root


def info_fragment(info: str, where: str = "the class") -> ET.Element:
    """The info annotation's inner HTML in a ``<div class="modelica-info">``: the content of
    its ``<html>`` (of its ``<body>`` if it has one), or the whole text if it has no
    ``<html>``.  DocumentationError, naming `where`, for malformed HTML."""
    parser = _StrictFragment(where)
    parser.feed(info)
    root = parser.finish()
    outer = [e for e in root]
    if (len(outer) == 1 and outer[0].tag == "html" and not (root.text or "").strip()
            and not (outer[0].tail or "").strip()):
        root = outer[0]
        body = root.find("body")
        if body is not None:
            root = body
    out = ET.Element("div", {"class": "modelica-info"})
    out.text = root.text
    out.extend(list(root))
    if len(out):
        out[-1].tail = (out[-1].tail or "").rstrip() or None
    return out


# --------------------------------------------------------------------------- model description

@dataclasses.dataclass
class _Variable:
    name: str
    causality: str
    description: str
    unit: str
    start: str
    min: str
    max: str
    size: str = ""                   # FMI 3 array dimensions ("3" or "2x3"), else ""
    kind: str = ""                   # what a local is: state, derivative of x, ...
    derivative_of: str = ""          # an input declared the derivative of another input


def _variables(root: ET.Element) -> list[_Variable]:
    """Every variable of an FMI 2 or FMI 3 modelDescription, in its order."""
    fmi3 = root.get("fmiVersion", "").startswith("3")
    input_of = {el.get("derivative"): el.get("input") for el in root.iter("InputDerivative")}
    elements = list(root.find("ModelVariables"))
    attrs = [dict(el.attrib) if fmi3 else {**el.attrib, **el[0].attrib} for el in elements]
    by_ref = ({a["valueReference"]: a["name"] for a in attrs} if fmi3
              else {str(i + 1): a["name"] for i, a in enumerate(attrs)})
    states = {by_ref[a["derivative"]] for a in attrs if "derivative" in a}
    out = []
    for el, a in zip(elements, attrs):
        causality = a.get("causality", "local")
        if "derivative" in a:
            kind = f"derivative of {by_ref[a['derivative']]}"
        elif a["name"] in states:
            kind = "state"
        else:
            kind = {"calculatedParameter": "calculated parameter",
                    "independent": "independent variable"}.get(causality, "local")
        dims = [d.get("start") or d.get("valueReference", "?") for d in el.findall("Dimension")]
        out.append(_Variable(a["name"], causality, a.get("description", ""), a.get("unit", ""),
                             a.get("start", ""), a.get("min", ""), a.get("max", ""),
                             "x".join(dims), kind, input_of.get(a["name"], "")))
    return out


# --------------------------------------------------------------------------- building blocks

def _sub(parent: ET.Element, tag: str, text: str | None = None, **attrs: str) -> ET.Element:
    el = ET.SubElement(parent, tag, {k.rstrip("_"): v for k, v in attrs.items()})
    el.text = text
    return el


def _code(parent: ET.Element, text: str, tail: str | None = None) -> ET.Element:
    el = _sub(parent, "code", text)
    el.tail = tail
    return el


def _indent(el: ET.Element, level: int = 0) -> None:
    """Line breaks and indentation inside the page's own block elements; mixed content and
    everything inside the info annotation (a <pre> among it) are left exactly as they are."""
    if (el.tag not in _BLOCKS or not len(el) or (el.text or "").strip()
            or any((c.tail or "").strip() for c in el)):
        return
    pad = "\n" + "  " * (level + 1)
    el.text = pad
    for child in el:
        _indent(child, level + 1)
        child.tail = pad
    el[-1].tail = "\n" + "  " * level


def _words(camel: str) -> str:
    return re.sub(r"(?<=[a-z])([A-Z])", r" \1", camel).lower()


def _polynomial(coefficients: list[str], variable: str) -> str:
    """Stored coefficients (highest power first, SymPy's text) as a readable polynomial:
    ['C*M', 'K*M', 'C*K'] -> 'C·M·s² + K·M·s + C·K'."""
    n, terms = len(coefficients) - 1, []
    for i, c in enumerate(coefficients):
        c, p = c.strip(), n - i
        if c == "0":
            continue
        text = c.replace("**", "^").replace("*", "·")
        compound = " + " in c or " - " in c
        negative = not compound and text.startswith("-")
        text = f"({text})" if compound else text.lstrip("-")
        power = "" if p == 0 else variable + (str(p).translate(_SUPERSCRIPT) if p > 1 else "")
        if power:
            text = power if text == "1" else f"{text}·{power}"
        terms.append(("−" if negative else "+", text))
    if not terms:
        return "0"
    first = ("−" if terms[0][0] == "−" else "") + terms[0][1]
    return " ".join([first] + [f"{sign} {t}" for sign, t in terms[1:]])


def _fraction(num: list[str], den: list[str], variable: str) -> str:
    n, d = _polynomial(num, variable), _polynomial(den, variable)
    if d == "1":
        return n
    wrap = lambda t: f"({t})" if " " in t else t   # noqa: E731  (a sum needs brackets)
    return f"{wrap(n)} / {wrap(d)}"


def _variable_table(parent: ET.Element, table_id: str, rows: list[_Variable],
                    columns: tuple[str, ...]) -> None:
    if not rows:
        _sub(parent, "p", "None.")
        return
    table = _sub(parent, "table", id=table_id)
    head = _sub(_sub(table, "thead"), "tr")
    for c in columns:
        _sub(head, "th", c)
    body = _sub(table, "tbody")
    for v in rows:
        tr = _sub(body, "tr")
        _code(_sub(tr, "td"), v.name, f"[{v.size}]" if v.size else None)
        cells = {"Unit": v.unit, "Start": v.start, "Default": v.start, "Min": v.min,
                 "Max": v.max, "Derivative of": v.derivative_of, "Description": v.description,
                 "Kind": v.kind}
        for c in columns[1:]:
            _sub(tr, "td", cells[c] or None)


# --------------------------------------------------------------------------- the sections

def _about(main: ET.Element, md: ET.Element, ident: str, described: dict | None) -> None:
    sec = _sub(main, "section", id="about")
    _sub(sec, "h2", "About this FMU")
    facts = _sub(sec, "dl", class_="facts")

    def fact(term: str, text: str | None = None) -> ET.Element:
        _sub(facts, "dt", term)
        return _sub(facts, "dd", text)

    fmi3 = md.get("fmiVersion", "").startswith("3")
    _code(fact("Modelica class"), md.get("modelName", ""))
    fact("FMI version", f"{md.get('fmiVersion')}: "
         + ", ".join(_INTERFACES[el.tag] for el in md if el.tag in _INTERFACES))
    _code(fact("Model identifier"), ident)
    _code(fact("Instantiation token" if fmi3 else "GUID"),
          md.get("instantiationToken" if fmi3 else "guid", ""))
    for term, key in (("Version", "version"), ("Author", "author"), ("Copyright", "copyright")):
        fact(term, md.get(key) or None)
    href = posixpath.relpath(metadata.LICENSE_ENTRY, posixpath.dirname(PAGE_ENTRY))
    _sub(fact("Licence", f"{md.get('license', '')}: "), "a", href, href=href)
    fact("Generated by", md.get("generationTool") or None)
    exp = md.find("DefaultExperiment")
    if exp is not None:
        fact("Default experiment", f"from {exp.get('startTime', '0')} s to "
             f"{exp.get('stopTime', '?')} s, tolerance {exp.get('tolerance', '?')}, "
             f"step {exp.get('stepSize', '?')} s")
    if described:
        decl = described["catalogue"]
        text = _words(decl["role"])
        if decl.get("mount"):
            text = f"the {decl['mount']} mount's {text}"
        if decl.get("signal"):
            text += f" (signal {decl['signal']})"
        fact("Catalogue", text)


# what a transfer function says of the quarter car: (the FMU of the mount that documents
# the other one, the relation)
_RELATION = {transfer.DYNAMIC_STIFFNESS: ("quarterCar", "A body of mass M on this mount has "
                                          "T(s) = k(s) / (M·s² + k(s))"),
             transfer.TRANSMISSIBILITY: ("forceElement", "With k(s) the dynamic stiffness of "
                                         "its mount, T(s) = k(s) / (M·s² + k(s))")}


def _transfer_function(main: ET.Element, described: dict, ident: str,
                       family: dict | None) -> None:
    sec = _sub(main, "section", id="transfer-function")
    _sub(sec, "h2", "Transfer function")
    tf = described["transfer"]
    if not tf:
        _sub(sec, "p", "The model is nonlinear: it has no transfer function.")
        return
    sym, what = _SYMBOL.get(tf["of"], (tf["of"], _words(tf["of"])))
    var, num, den = tf["variable"], tf["numerator"], tf["denominator"]
    p = _sub(sec, "p", f"The exact {what}, derived by the exporter from the model's linear "
             "equations (")
    _code(p, tf["definition"], ", Laplace variable ")
    _code(p, var, "):")
    _sub(sec, "p", f"{sym}({var}) = {_fraction(num, den, var)}", class_="formula")
    table = _sub(sec, "table", id="transfer-coefficients")
    tr = _sub(_sub(table, "thead"), "tr")
    for c in ("Power of " + var, "Numerator", "Denominator"):
        _sub(tr, "th", c)
    tb = _sub(table, "tbody")
    for power in range(max(len(num), len(den)) - 1, -1, -1):
        tr = _sub(tb, "tr")
        _sub(tr, "td", str(power))
        for coefs in (num, den):
            cell = _sub(tr, "td")
            if power < len(coefs):
                _code(cell, coefs[len(coefs) - 1 - power])
    if tf["of"] in _RELATION:
        role, text = _RELATION[tf["of"]]
        p = _sub(sec, "p", text)
        other = (family or {}).get(role)
        if other and other != ident:
            p.text += f"; the {_words(role)} FMU "
            _code(p, other, " documents it, derived from its own equations.")
        else:
            p.text += "."


def _variable_sections(main: ET.Element, variables: list[_Variable]) -> None:
    """One table a causality (inputs, outputs, parameters), then every other variable."""
    groups = (("inputs", "Inputs", "input",
               ("Name", "Unit", "Start", "Min", "Max", "Derivative of", "Description")),
              ("outputs", "Outputs", "output", ("Name", "Unit", "Min", "Max", "Description")),
              ("parameters", "Parameters", "parameter",
               ("Name", "Unit", "Default", "Min", "Max", "Description")))
    for table_id, title, causality, columns in groups:
        sec = _sub(main, "section", id=f"section-{table_id}")
        _sub(sec, "h2", title)
        _variable_table(sec, table_id, [v for v in variables if v.causality == causality],
                        columns)
    listed = {causality for _, _, causality, _ in groups}
    rest = [v for v in variables if v.causality not in listed]
    sec = _sub(main, "section", id="section-other-variables")
    _sub(sec, "h2", "Other variables")
    details = _sub(sec, "details")
    _sub(details, "summary", f"{len(rest)} more variables: states, their derivatives, "
         "calculated parameters and internal variables")
    _variable_table(details, "other-variables", rest,
                    ("Name", "Kind", "Unit", "Start", "Description"))


def _project(main: ET.Element, md: ET.Element, ident: str) -> None:
    version, fmi3 = md.get("version", ""), md.get("fmiVersion", "").startswith("3")
    sec = _sub(main, "section", id="project")
    _sub(sec, "h2", "Where it comes from")
    p = _sub(sec, "p", f"MountFMI {version}, installed with ")
    _code(p, f"pip install mountfmi=={version}", ". This FMU is built from the Modelica class ")
    _code(p, md.get("modelName", ""), " of the MountFMI library (")
    _code(p, "modelica/MountFMI/", " in the project's repository, inside the package when "
          "installed); ")
    _code(p, f"python -m mountfmi build{' --fmi 3' if fmi3 else ''} {ident}",
          " rebuilds it, byte for byte with the pinned toolchain.")
    p = _sub(sec, "p", f"Licence: {md.get('license', '')}, the text is ")
    _code(p, metadata.LICENSE_ENTRY, " in this FMU.")


# --------------------------------------------------------------------------- the page

def page(model_description: str, info: str = "", family: dict | None = None) -> str:
    """The HTML5 page of the FMU whose modelDescription.xml is `model_description`.

    `info`: the Modelica class's info annotation (HTML); `family`: the class's mount in the
    catalogue ({"description", "forceElement", "quarterCar", ...}: Catalogue.mounts()),
    None outside it."""
    md = ET.fromstring(model_description)
    cls = md.get("modelName", "")
    fragment = info_fragment(info, cls) if info.strip() else None
    interfaces = [el for el in md if el.tag in _INTERFACES]
    ident = interfaces[0].get("modelIdentifier") if interfaces else cls.rsplit(".", 1)[-1]
    described = catalogue.from_model_description(model_description)

    html = ET.Element("html", lang="en")
    head = _sub(html, "head")
    _sub(head, "meta", charset="utf-8")
    _sub(head, "meta", name="viewport", content="width=device-width, initial-scale=1")
    _sub(head, "meta", name="generator", content=md.get("generationTool", ""))
    _sub(head, "title", f"{ident} (FMI {md.get('fmiVersion')}): {md.get('description', '')}")
    _sub(head, "style", _CSS)
    body = _sub(html, "body")
    header = _sub(body, "header")
    _sub(header, "h1", ident)
    _sub(header, "p", md.get("description") or None, class_="description")
    main = _sub(body, "main")
    _about(main, md, ident, described)
    info_div = None
    if fragment is not None:
        sec = _sub(main, "section", id="model")
        _sub(sec, "h2", "The model")
        info_div = _sub(sec, "div")   # filled after the indentation (see _indent)
    if described and (described["transfer"] or described["linear"] is False):
        _transfer_function(main, described, ident, family)
    _variable_sections(main, _variables(md))
    _project(main, md, ident)
    _indent(html)
    if info_div is not None:   # after _indent: the info's own whitespace stays as written
        info_div.attrib, info_div.text = fragment.attrib, fragment.text
        info_div.extend(list(fragment))
    return "<!DOCTYPE html>\n" + ET.tostring(html, encoding="unicode", method="html") + "\n"
