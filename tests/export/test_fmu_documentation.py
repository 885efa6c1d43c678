"""What every shipped FMU says about itself, and the generators behind it.

- the modelDescription's version, author, copyright, license and generationTool are the
  package's version, LICENSE's copyright line and the pinned tools (FMI 2 and FMI 3);
- documentation/licenses/LICENSE.txt is the repository's LICENSE, byte for byte;
- documentation/index.html is one well-formed HTML5 page (checked by a strict parser
  written here, not the generator's own) listing every variable of the modelDescription
  (read by fmpy) with its unit, in the table of its causality;
- every entry is stored, not deflated (git deltas successive builds);
- a version bump makes the FMUs and the manifest's built_from stale.
"""
from __future__ import annotations

import re
import zipfile
from html.parser import HTMLParser

import casadi
import fmpy
import pymoca
import pytest

import mountfmi
from mountfmi import data
from mountfmi.export import docpage, frontend, metadata, package, toolchain

FMUS = data.fmu_dir()
ALL = sorted(FMUS.glob("*.fmu")) + sorted(FMUS.glob("fmi3/*.fmu"))
IDS = [p.relative_to(FMUS).as_posix() for p in ALL]
LICENSE = data.license_file().read_bytes()
VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source",
        "track", "wbr"}   # HTML5's void elements: no end tag


class StrictPage(HTMLParser):
    """An HTML5 page that no browser has to repair: a doctype first, one <html> with
    <head> and <body>, every non-void element closed by its own end tag, no end tag for a
    void element.  Collects the rows of every table with an id: (name, cells by header)."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.errors, self.doctype, self.seen = [], [], None, []
        self.tables: dict[str, list[dict]] = {}
        self._table = self._headers = self._row = self._cell = None
        self.text = []

    def handle_decl(self, decl):
        if self.seen:
            self.errors.append("doctype after content")
        self.doctype = decl

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if not self.seen and self.doctype is None:
            self.errors.append("no doctype before <html>")
        if tag == "html" and "html" in self.seen:
            self.errors.append("a second <html>")
        self.seen.append(tag)
        if tag not in VOID:
            self.stack.append(tag)
        if tag == "table" and attrs.get("id"):
            self._table, self._headers = attrs["id"], []
            self.tables[self._table] = []
        elif tag == "tr" and self._table:
            self._row = []
        elif tag in ("td", "th") and self._row is not None:
            self._cell = {"text": "", "code": None, "th": tag == "th"}
        elif tag == "code" and self._cell is not None and self._cell["code"] is None:
            self._cell["code"] = ""

    def handle_startendtag(self, tag, attrs):
        if tag not in VOID:
            self.errors.append(f"<{tag}/> on a non-void element")
        self.handle_starttag(tag, attrs)

    def handle_endtag(self, tag):
        if tag in VOID:
            self.errors.append(f"</{tag}> on a void element")
            return
        if not self.stack or self.stack[-1] != tag:
            self.errors.append(f"</{tag}> closes {self.stack[-1:] or 'nothing'}")
            return
        self.stack.pop()
        if tag in ("td", "th") and self._cell is not None:
            self._row.append(self._cell)
            self._cell = None
        elif tag == "code" and self._cell is not None and isinstance(self._cell["code"], str):
            self._cell["code"] = (self._cell["code"], )   # closed: a tuple, no more text
        elif tag == "tr" and self._row is not None:
            if all(c["th"] for c in self._row):
                self._headers = [c["text"] for c in self._row]
            else:
                cells = dict(zip(self._headers, self._row))
                self.tables[self._table].append(cells)
            self._row = None
        elif tag == "table":
            self._table = None

    def handle_data(self, text):
        self.text.append(text)
        if self._cell is not None:
            self._cell["text"] += text
            if isinstance(self._cell["code"], str):
                self._cell["code"] += text

    def check(self, page: str) -> "StrictPage":
        self.feed(page)
        self.close()
        if self.stack:
            self.errors.append(f"not closed: {self.stack}")
        if (self.doctype or "").lower() != "doctype html":
            self.errors.append(f"doctype {self.doctype!r}")
        if self.seen[:1] != ["html"] or self.seen.count("html") != 1:
            self.errors.append("not one <html> as the root")
        for tag in ("head", "body", "title", "main"):
            if self.seen.count(tag) != 1:
                self.errors.append(f"{self.seen.count(tag)} <{tag}>")
        return self


def _entries(path):
    with zipfile.ZipFile(path) as z:
        return z.infolist(), {n: z.read(n) for n in z.namelist()}


def _root_attributes(md: bytes) -> dict:
    import xml.etree.ElementTree as ET
    return dict(ET.fromstring(md).attrib)


@pytest.fixture(scope="module", params=ALL, ids=IDS)
def fmu(request):
    infos, entries = _entries(request.param)
    return request.param, infos, entries


def test_every_fmu_of_the_manifest_is_checked():
    import json
    manifest = json.loads((FMUS / "manifest.json").read_text())
    assert IDS == sorted(f"{m}.fmu" for m in manifest["models"]) + sorted(
        e["path"] for e in manifest["fmi3_models"].values())
    assert len(IDS) >= 50


def test_model_description_carries_the_metadata(fmu):
    path, _, entries = fmu
    attrs = _root_attributes(entries["modelDescription.xml"])
    holder_line = re.search(rb"^Copyright \(c\) .*$", LICENSE, re.M)[0].decode()
    assert attrs["version"] == mountfmi.__version__
    assert attrs["author"] == "the MountFMI developers"
    assert attrs["copyright"] == holder_line == "Copyright (c) 2026, the MountFMI developers"
    assert attrs["license"] == "BSD-3-Clause"
    assert attrs["generationTool"] == (f"MountFMI {mountfmi.__version__} (pymoca "
                                       f"{pymoca.__version__}, CasADi {casadi.__version__}, zig "
                                       f"{toolchain.ZIGLANG_VERSION})")


def test_the_licence_inside_is_the_repository_licence(fmu):
    _, _, entries = fmu
    assert entries["documentation/licenses/LICENSE.txt"] == LICENSE


def test_every_entry_is_stored(fmu):
    _, infos, _ = fmu
    deflated = [i.filename for i in infos if i.compress_type != zipfile.ZIP_STORED]
    assert not deflated
    assert all(i.compress_size == i.file_size for i in infos)


def test_the_page_is_well_formed_and_lists_every_variable_with_its_unit(fmu):
    path, _, entries = fmu
    page = entries["documentation/index.html"].decode("utf-8")
    checked = StrictPage().check(page)
    assert checked.errors == []
    assert page.count("<html") == 1          # the info's own <html> is gone
    md = fmpy.read_model_description(str(path))
    table_of = {"input": "inputs", "output": "outputs", "parameter": "parameters"}
    listed = {t: {row["Name"]["code"][0]: row for row in rows}
              for t, rows in checked.tables.items() if t in docpage.TABLE_IDS}
    assert sum(len(v) for v in listed.values()) == len(md.modelVariables)
    for v in md.modelVariables:
        row = listed[table_of.get(v.causality, "other-variables")].get(v.name)
        assert row is not None, (v.name, v.causality)
        assert row["Unit"]["text"] == (v.unit or ""), v.name
        if v.causality in ("input", "parameter"):
            shown = row["Start" if v.causality == "input" else "Default"]["text"]
            assert shown == (v.start if isinstance(v.start, str) else
                             " ".join(v.start) if v.start else ""), v.name
    text = "".join(checked.text)
    assert f"pip install mountfmi=={mountfmi.__version__}" in text
    assert md.modelName in text and "BSD-3-Clause" in text
    assert md.description in text


def test_the_page_shows_the_derived_transfer_function():
    _, entries = _entries(FMUS / "QuarterCarSeries.fmu")
    page = entries["documentation/index.html"].decode()
    assert "T(s) = C·K / (C·M·s² + K·M·s + C·K)" in page
    _, entries = _entries(FMUS / "fmi3" / "SeriesMount.fmu")
    page = entries["documentation/index.html"].decode()
    assert "k(s) = C·K·s / (C·s + K)" in page
    assert "<code>QuarterCarSeries</code> documents it" in page
    # the info annotation's inner HTML, as written in SeriesMount.mo
    assert ('<div class="modelica-info">\n<p>The mount <code>Mounts.SeriesMount</code> as a '
            "force element for co-simulation: the importer\nsupplies") in page


# --------------------------------------------------------------------------- generators

MD = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="L.M" guid="{x}" description="a &lt; b &amp; &quot;c&quot;"
    version="1.0.0" license="BSD-3-Clause" generationTool="t">
  <CoSimulation modelIdentifier="M"/>
  <ModelVariables>
    <ScalarVariable name="k" valueReference="0" causality="parameter" variability="fixed"
        description="spring &lt;script&gt;"><Real unit="N/m" start="1" min="0"/></ScalarVariable>
    <ScalarVariable name="x" valueReference="1" causality="local"><Real/></ScalarVariable>
    <ScalarVariable name="der(x)" valueReference="2" causality="local"><Real derivative="2"/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"""


def test_text_is_escaped_and_the_info_keeps_its_markup():
    page = docpage.page(MD, "<html><p>a &lt;tag&gt; &amp; <b>bold</b><br></p></html>")
    assert StrictPage().check(page).errors == []
    assert "spring &lt;script&gt;" in page and "<script" not in page
    assert "<title>M (FMI 2.0): a &lt; b &amp; \"c\"</title>" in page
    assert "<p>a &lt;tag&gt; &amp; <b>bold</b><br></p>" in page
    assert page.count("<html") == 1
    rows = StrictPage().check(page).tables["other-variables"]
    assert [(r["Name"]["text"], r["Kind"]["text"]) for r in rows] == [
        ("x", "state"), ("der(x)", "derivative of x")]


@pytest.mark.parametrize("info, message", [
    ("<html><p>a <b>b</p></html>", r"line 1, column 16\): </p> closes <b>"),
    ("<p>never closed", r"<p> not closed"),
    ("<p>x</p></ul>", r"</ul> closes no open element"),
    ("<p/>", r"<p/> does not close <p>"),
    ("<br></br>", r"</br>: <br> has no end tag"),
    ("<p>x<script>alert(1)</script></p>", r"<script> is not allowed"),
])
def test_a_malformed_info_is_a_clear_error(info, message):
    with pytest.raises(docpage.DocumentationError, match=r"^L\.M: the info annotation .*" + message):
        docpage.page(MD, info)


def test_a_malformed_info_fails_the_build_naming_the_class(make_library):
    lib = make_library({"FMUs/package.mo": 'within L;\npackage FMUs "f"\nend FMUs;\n',
                        "FMUs/package.order": "A\n",
                        "FMUs/A.mo": """within L.FMUs;
                        model A "a"
                          parameter Real k = 1;
                          input Real u;
                          output Real y;
                        equation
                          y = k*u;
                          annotation(Documentation(info="<html><p>open</html>"));
                        end A;
                        """})
    tree = frontend.load_library(lib)
    with pytest.raises(package.BuildError, match=r"^L\.FMUs\.A: the info annotation is not "
                                                 r"well-formed HTML .*</html> closes <p>"):
        package.fmu_sources("L.FMUs.A", tree)


@pytest.mark.parametrize("coefficients, text", [
    (["C*M", "K*M", "C*K"], "C·M·s² + K·M·s + C·K"),
    (["C*K", "0"], "C·K·s"),
    (["C + Cd", "K"], "(C + Cd)·s + K"),
    (["1", "-K", "0", "K**(1/2)"], "s³ − K·s² + K^(1/2)"),
    (["-C", "2"], "−C·s + 2"),
    (["0"], "0"),
])
def test_polynomials_read_as_written(coefficients, text):
    assert docpage._polynomial(coefficients, "s") == text


# --------------------------------------------------------------------------- metadata

def test_the_metadata_come_from_the_version_and_the_licence(monkeypatch, tmp_path):
    about = metadata.about()
    assert about.attributes() == {
        "author": "the MountFMI developers", "version": mountfmi.__version__,
        "copyright": "Copyright (c) 2026, the MountFMI developers", "license": "BSD-3-Clause",
        "generationTool": about.generation_tool}
    other = tmp_path / "LICENSE"
    other.write_text(LICENSE.decode().replace("2026, the MountFMI developers",
                                              "2026-2027, Someone Else"))
    monkeypatch.setattr(data, "license_file", lambda: other)
    assert (metadata.about().author, metadata.about().copyright) == (
        "Someone Else", "Copyright (c) 2026-2027, Someone Else")
    other.write_text("MIT License\n\nCopyright (c) 2026, x\n")
    with pytest.raises(metadata.MetadataError, match=r"starts with 'MIT License', not "
                                                     r"'BSD 3-Clause License'"):
        metadata.about()
    other.write_text("BSD 3-Clause License\n\nAll rights reserved.\n")
    with pytest.raises(metadata.MetadataError, match=r"no line 'Copyright \(c\) <years>, <holder>'"):
        metadata.about()


def test_a_version_bump_makes_the_fmus_and_built_from_stale(monkeypatch):
    before = package.built_from()
    assert before["version"] == mountfmi.__version__
    monkeypatch.setattr(mountfmi, "__version__", "99.0.0")
    assert package.built_from() == {**before, "version": "99.0.0"}
    problems = package.check_fresh(models=["Body"], compare_binaries=False)
    assert len(problems) == 1 and problems[0].startswith("Body.fmu is stale: modelDescription.xml, "
                                                         "documentation/index.html, ")
    assert "fmi3/Body.fmu is stale: modelDescription.xml, documentation/index.html" in problems[0]
