"""The front page and the handbook say what is true, and cannot drift from the code.

* the CLI reference (generated from the parsers at build time) has every verb and every
  option, and the README's table of verbs a line for every verb;
* every command line the README, the handbook and the examples show parses with the real
  parser (a renamed or removed option fails here);
* every FMU of the manifest has its generated page, which is the FMU's own
  documentation/index.html (every heading, formula and variable of it) and lists every
  variable its modelDescription declares;
* the README is one screen, and every relative link in it and in the handbook resolves
  (to a file, a generated page, or a heading of the page it names).
"""
from __future__ import annotations

import html
import json
import re
import shlex
import sys
import zipfile
from html.parser import HTMLParser
from pathlib import Path

import fmpy
import pytest

from mountfmi import data
from mountfmi.cli import build_parser

REPO = Path(__file__).resolve().parents[1]
DOCS = REPO / "docs"
sys.path.insert(0, str(DOCS / "hooks"))

import cli_reference  # noqa: E402
import example_pages  # noqa: E402
import fmu_pages  # noqa: E402

README_LINES = 80
#: Options that end the parse (argparse exits after printing): not parsed as commands.
COMING = {"--version"}
_LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
_FENCE = re.compile(r"```[a-z]*\n(.*?)```", re.S)


def _pages():
    return sorted(DOCS.rglob("*.md"))


def _generated() -> set:
    """Docs-relative paths of the pages and figures the build generates."""
    out = {fmu_pages.page_name(m) for m in fmu_pages.models(data.fmu_dir())}
    out.add("examples/index.md")
    for script in example_pages.scripts():
        out |= {f"examples/{script.stem}.md", f"examples/{script.stem}.png"}
    return out


def _slug(heading: str) -> str:
    """The anchor of a heading as Python-Markdown's toc (and GitHub) make it."""
    text = re.sub(r"`|\*|<[^>]+>", "", heading).strip().lower()
    text = re.sub(r"[^\w\s-]", "", text)
    return re.sub(r"[-\s]+", "-", text).strip("-")


def _anchors(path: Path) -> set:
    text = path.read_text()
    if path == DOCS / "cli.md":                 # filled from the parsers at build time
        text += "\n" + cli_reference.render()
    text = _FENCE.sub("", text)
    return {_slug(m) for m in re.findall(r"^#+\s+(.*)$", text, re.M)}


# ------------------------------------------------------------------- the CLI

def test_cli_reference_has_every_verb_and_option():
    parser = build_parser()
    page = cli_reference.render(parser)
    sections = re.split(r"^## ", page, flags=re.M)
    by_verb = {s.split("\n", 1)[0].strip(): s for s in sections[1:]}
    verbs = cli_reference.verbs(parser)
    assert verbs and set(verbs) <= set(by_verb), set(verbs) - set(by_verb)
    for verb, sub in verbs.items():
        assert f"[`{verb}`](#{verb})" in page, verb
        for action in sub._actions:
            for option in action.option_strings:
                if option not in ("-h", "--help"):
                    assert f"`{option}" in by_verb[verb] or f", {option}" in by_verb[verb], \
                        (verb, option)
    assert "<!-- the CLI reference: generated -->" in (DOCS / "cli.md").read_text()


def test_the_reference_follows_a_changed_parser():
    parser = build_parser()
    sub = cli_reference.verbs(parser)["run"]
    sub.add_argument("--a-new-option", help="added for this test")
    assert "--a-new-option" in cli_reference.render(parser)


def test_readme_has_a_line_for_every_verb():
    readme = (REPO / "README.md").read_text()
    listed = set(re.findall(r"^\| `([a-z-]+)` \|", readme, re.M))
    verbs = set(cli_reference.verbs(build_parser()))
    assert verbs <= listed, f"verbs missing from the README's table: {verbs - listed}"
    assert listed <= verbs | COMING, f"the README lists verbs there are not: {listed - verbs}"


def _commands():
    """(file, command line) of every `python -m mountfmi ...` in a code block or a
    docstring's indented command: placeholders (<...>, …, [...], DIR) are skipped."""
    texts = [(p, p.read_text()) for p in [REPO / "README.md", *_pages()]]
    texts += [(p, p.read_text()) for p in example_pages.scripts()]
    out = []
    for path, text in texts:
        blocks = _FENCE.findall(text) if path.suffix == ".md" else [text]
        for block in blocks:
            joined = re.sub(r"\\\n\s*", " ", block)
            for line in joined.splitlines():
                line = line.split("#")[0].strip()
                if not line.startswith("python -m mountfmi "):
                    continue
                if re.search(r"<|…|\[|\.\.\.|\bDIR\b|FILE|FMU_DIR|HOST", line):
                    continue
                out.append((path.relative_to(REPO).as_posix(), line))
    return out


def test_documented_commands_parse():
    commands = _commands()
    assert len(commands) > 15, commands
    for where, line in commands:
        args = shlex.split(line)[3:]
        if set(args) & COMING:
            continue
        try:
            build_parser().parse_args(args)
        except Exception as exc:            # noqa: BLE001 - UsageError, SystemExit
            pytest.fail(f"{where}: `{line}` does not parse: {exc}")


# ------------------------------------------------------------------- the FMUs

def _shown(fmu_dir, manifest, model):
    """The FMU whose documentation the site page shows: the FMI 2 one, else the FMI 3 one."""
    if model in manifest["models"]:
        return fmu_dir / manifest["models"][model].get("path", f"{model}.fmu")
    return fmu_dir / manifest["fmi3_models"][model].get("path", f"fmi3/{model}.fmu")


_VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta",
         "source", "track", "wbr"}


class _Facts(HTMLParser):
    """From an FMU's documentation/index.html: its h2 headings, its formulas and the
    text of every <code> in its tables (the variable names)."""

    def __init__(self, html):
        super().__init__()
        self.stack, self.h2, self.formulas, self.codes = [], [], [], []
        self.feed(html)

    def handle_starttag(self, tag, attrs):
        if tag in _VOID:
            return
        self.stack.append((tag, dict(attrs).get("class")))
        if tag == "h2":
            self.h2.append("")
        elif tag == "code" and any(t == "table" for t, _ in self.stack):
            self.codes.append("")
        elif self.stack[-1] == ("p", "formula"):
            self.formulas.append("")

    def handle_endtag(self, tag):
        assert self.stack.pop()[0] == tag, tag

    def handle_data(self, data):
        tags = [t for t, _ in self.stack]
        if tags and tags[-1] == "h2":
            self.h2[-1] += data
        elif tags and tags[-1] == "code" and "table" in tags:
            self.codes[-1] += data
        elif self.stack and self.stack[-1] == ("p", "formula"):
            self.formulas[-1] += data


def test_every_fmu_of_the_manifest_has_its_page():
    fmu_dir = data.fmu_dir()
    manifest = fmu_pages.manifest(fmu_dir)
    models = set(manifest["models"]) | set(manifest["fmi3_models"])
    assert set(fmu_pages.models(fmu_dir)) == models
    table = fmu_pages.index_rows(fmu_dir)
    for model in sorted(models):
        assert f"[{model}]({model}.md)" in table, model
        page = fmu_pages.render(fmu_dir, model)
        md = fmpy.read_model_description(str(_shown(fmu_dir, manifest, model)))
        assert md.description and html.escape(md.description, quote=False) in page, model
        for v in md.modelVariables:
            assert f"<code>{html.escape(v.name, quote=False)}</code>" in page, (model, v.name)
        for key in ("models", "fmi3_models"):
            for binary in manifest[key].get(model, {}).get("binaries_sha256", {}):
                assert f"`{binary.split('/')[1]}`" in page, (model, binary)
        entry = manifest["models"].get(model) or manifest["fmi3_models"][model]
        if entry.get("transfer"):
            assert "## Transfer function {#transfer-function}" in page, model


def test_an_fmu_page_is_the_fmus_own_documentation():
    """Every heading, formula and table entry of the FMU's documentation/index.html is on
    its site page, and no link of it points into the FMU (a broken link on the site)."""
    fmu_dir = data.fmu_dir()
    manifest = fmu_pages.manifest(fmu_dir)
    for model in fmu_pages.models(fmu_dir):
        with zipfile.ZipFile(_shown(fmu_dir, manifest, model)) as z:
            facts = _Facts(z.read("documentation/index.html").decode())
        page = fmu_pages.render(fmu_dir, model)
        assert len(facts.h2) >= 6 and len(facts.codes) > 3, model
        for h2 in facts.h2:
            assert re.search(rf"^## {re.escape(h2)}( {{#[\w-]+}})?$", page, re.M), (model, h2)
        for text in facts.formulas + facts.codes:
            assert html.escape(text, quote=False) in page, (model, text)
        if manifest["models"].get(model, {}).get("transfer"):
            assert facts.formulas, model
        for target in re.findall(r'(?:href|src)="([^"]*)"', page):
            assert re.match(r"https?:|mailto:|#", target), (model, target)
        assert "<code>documentation/licenses/LICENSE.txt</code>" in page, model


def _copy_with_page(src, dest, change):
    """A copy of the FMU `src` at `dest` whose documentation/index.html is change(html)."""
    dest.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(src) as z, zipfile.ZipFile(dest, "w") as out:
        for info in z.infolist():
            content = z.read(info)
            if info.filename == "documentation/index.html":
                content = change(content.decode()).encode()
            out.writestr(info, content)


def test_the_page_follows_a_changed_fmu_documentation(tmp_path):
    fmu_dir, model = data.fmu_dir(), "QuarterCarSeries"
    manifest = fmu_pages.manifest(fmu_dir)
    formula = "T(s) = C·K / (C·M·s² + K·M·s + C·K)"
    assert formula in fmu_pages.render(fmu_dir, model)

    def change(page):
        assert formula in page
        page = page.replace(formula, "T(s) = 42")
        return page.replace("</main>", '<section id="extra"><h2>A new section</h2>'
                            "<p>Only in <i>this</i> copy.</p></section></main>")

    (tmp_path / "manifest.json").write_text(json.dumps(
        {"models": {model: manifest["models"][model]},
         "fmi3_models": {model: manifest["fmi3_models"][model]}}))
    _copy_with_page(fmu_dir / f"{model}.fmu", tmp_path / f"{model}.fmu", change)
    page = fmu_pages.render(tmp_path, model)
    assert "T(s) = 42" in page and formula not in page
    assert "\n## A new section {#extra}\n" in page
    assert "<p>Only in <i>this</i> copy.</p>" in page
    assert page.index("## Where it comes from") < page.index("## A new section")


def test_a_model_with_only_an_fmi3_fmu_shows_the_fmi3_page(tmp_path):
    fmu_dir, model = data.fmu_dir(), "Body"
    entry = fmu_pages.manifest(fmu_dir)["fmi3_models"][model]
    (tmp_path / "manifest.json").write_text(json.dumps({"fmi3_models": {model: entry}}))
    path = entry.get("path", f"fmi3/{model}.fmu")
    _copy_with_page(fmu_dir / path, tmp_path / path, lambda page: page)
    page = fmu_pages.render(tmp_path, model)
    assert f"FMI 3.0 `fmus/{path}`" in page and "FMI 2.0" not in page
    assert "<dd>3.0: " in page and "FMI 3 variant" not in page
    assert "<code>time</code>" in page


def test_a_malformed_fmu_page_fails_the_build(tmp_path):
    fmu_dir, model = data.fmu_dir(), "Body"
    entry = fmu_pages.manifest(fmu_dir)["models"][model]
    (tmp_path / "manifest.json").write_text(json.dumps({"models": {model: entry}}))
    _copy_with_page(fmu_dir / f"{model}.fmu", tmp_path / f"{model}.fmu",
                    lambda page: page.replace("</h2>", "", 1))
    with pytest.raises(ValueError, match="not well-formed"):
        fmu_pages.render(tmp_path, model)


# ------------------------------------------------------------ README and links

def test_readme_is_one_screen():
    lines = (REPO / "README.md").read_text().splitlines()
    assert len(lines) <= README_LINES, f"README.md has {len(lines)} lines (at most {README_LINES})"


def _links(path: Path):
    text = _FENCE.sub("", path.read_text())
    text = re.sub(r"`[^`\n]*`", "", text)
    for target in _LINK.findall(text):
        if re.match(r"[a-z]+:", target):
            continue
        yield target


@pytest.mark.parametrize("path", [REPO / "README.md", REPO / "benchmarks" / "README.md", *_pages()],
                         ids=lambda p: p.relative_to(REPO).as_posix())
def test_relative_links_resolve(path):
    generated = _generated()
    for target in _links(path):
        file, _, anchor = target.partition("#")
        dest = (path.parent / file).resolve() if file else path
        in_docs = dest.is_relative_to(DOCS)
        rel = dest.relative_to(DOCS).as_posix() if in_docs else None
        assert dest.exists() or rel in generated, f"{path.name}: {target} does not resolve"
        if anchor and dest.suffix == ".md" and dest.exists():
            assert anchor in _anchors(dest), f"{path.name}: no heading #{anchor} in {file}"


def test_a_broken_link_is_found(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("# Title\n\n[gone](nowhere.md) and [ok](#title) and `[not](a-link.md)`\n")
    assert list(_links(page)) == ["nowhere.md", "#title"]
    assert _anchors(page) == {"title"}


# ------------------------------------------------------------------ examples

def test_an_example_whose_check_fails_exits_1_naming_it(tmp_path):
    """The examples fail loudly: a failed `require` is one line on stderr and exit 1."""
    import subprocess
    script = tmp_path / "99_wrong.py"
    script.write_text(f"import sys; sys.path.insert(0, {str(REPO / 'examples')!r})\n"
                      "from _example import main, require, setup\n"
                      "def run():\n"
                      "    png, _ = setup(__file__, 'A wrong example.')\n"
                      "    require(1 + 1 == 3, 'one and one make three')\n"
                      "main(run)\n")
    done = subprocess.run([sys.executable, str(script), "--out", str(tmp_path)],
                          capture_output=True, text=True)
    assert done.returncode == 1
    assert done.stderr.strip() == "99_wrong.py: FAILED: one and one make three"


def test_every_example_has_a_title_and_checks_itself():
    scripts = example_pages.scripts()
    assert len(scripts) >= 6
    for script in scripts:
        text = script.read_text()
        assert example_pages.title(script) != script.stem, script.name
        assert "require(" in text and "main(run)" in text, script.name
