"""The front page and the handbook say what is true, and cannot drift from the code.

* the CLI reference (generated from the parsers at build time) has every verb and every
  option, and the README's table of verbs a line for every verb;
* every command line the README, the handbook and the examples show parses with the real
  parser (a renamed or removed option fails here);
* every FMU of the manifest has its generated page, listing every variable its
  modelDescription declares;
* the README is one screen, and every relative link in it and in the handbook resolves
  (to a file, a generated page, or a heading of the page it names).
"""
from __future__ import annotations

import re
import shlex
import sys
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

def test_every_fmu_of_the_manifest_has_its_page():
    fmu_dir = data.fmu_dir()
    manifest = fmu_pages.manifest(fmu_dir)
    models = set(manifest["models"]) | set(manifest["fmi3_models"])
    assert set(fmu_pages.models(fmu_dir)) == models
    table = fmu_pages.index_rows(fmu_dir)
    for model in sorted(models):
        assert f"[{model}]({model}.md)" in table, model
        page = fmu_pages.render(fmu_dir, model)
        entry = manifest["models"].get(model) or manifest["fmi3_models"][model]
        path = fmu_dir / entry.get("path", f"{model}.fmu")
        md = fmpy.read_model_description(str(path))
        for v in md.modelVariables:
            if v.causality in ("input", "output", "parameter") and "." not in v.name:
                name = re.sub(r"\[\d+\]$", "[1..", v.name)
                assert f"`{name}" in page, (model, v.name)
        for binary in entry["binaries_sha256"]:
            assert f"`{binary.split('/')[1]}`" in page, (model, binary)
        if entry.get("transfer"):
            assert "## Transfer function" in page, model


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
