"""MkDocs hook: the pages generated from the project itself when the handbook is built.

* the CLI reference on ``cli.md``, from the argparse parsers (`cli_reference`);
* ``fmus/<Model>.md`` for every FMU of the manifest (its own documentation/index.html),
  and the table of them on ``fmus/index.md`` (`fmu_pages`);
* ``examples/index.md`` and ``examples/<name>.md`` with each example's figure
  (`example_pages`).

Generated pages exist only in the built site (``site/``, not checked in).  `on_nav`
puts the per-FMU and per-example pages under their sections, in order.
"""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import cli_reference  # noqa: E402
import example_pages  # noqa: E402
import fmu_pages  # noqa: E402

from mkdocs.structure.files import File  # noqa: E402
from mkdocs.structure.nav import Section  # noqa: E402
from mkdocs.structure.pages import Page  # noqa: E402

#: The markers replaced on their pages: the table of every FMU, the CLI reference.
FMU_TABLE = "<!-- the FMU table: generated -->"
CLI_REFERENCE = "<!-- the CLI reference: generated -->"


def _fmu_dir():
    from mountfmi import data
    return data.fmu_dir()


def generated_pages() -> dict:
    """{docs-relative path: Markdown} of every generated page."""
    fmu_dir = _fmu_dir()
    pages = {"examples/index.md": example_pages.index()}
    for model in fmu_pages.models(fmu_dir):
        pages[fmu_pages.page_name(model)] = fmu_pages.render(fmu_dir, model)
    for script in example_pages.scripts():
        pages[f"examples/{script.stem}.md"] = example_pages.render(script)
    return pages


def on_files(files, config):
    for path, text in generated_pages().items():
        files.append(File.generated(config, path, content=text))
    for script in example_pages.scripts():
        png = example_pages.figure(script)
        if png.is_file():
            files.append(File.generated(config, f"examples/{script.stem}.png",
                                        abs_src_path=str(png)))
    return files


def on_page_markdown(markdown, page, config, files):
    if page.file.src_uri == "fmus/index.md":
        return _replace(markdown, FMU_TABLE, fmu_pages.index_rows(_fmu_dir()))
    if page.file.src_uri == "cli.md":
        return _replace(markdown, CLI_REFERENCE, cli_reference.render())
    return markdown


def _replace(markdown, marker, text):
    if marker not in markdown:
        raise RuntimeError(f"the page lost its marker {marker}")
    return markdown.replace(marker, text)


def _section(items, title):
    for item in items:
        if isinstance(item, Section):
            if item.title == title:
                return item
            found = _section(item.children, title)
            if found is not None:
                return found
    return None


def on_nav(nav, config, files):
    fill = {"FMU reference": [fmu_pages.page_name(m) for m in fmu_pages.models(_fmu_dir())],
            "Examples": [f"examples/{s.stem}.md" for s in example_pages.scripts()]}
    for title, paths in fill.items():
        section = _section(nav.items, title)
        if section is None:
            raise RuntimeError(f"mkdocs.yml has no nav section {title!r} for the generated pages")
        for path in paths:
            file = files.get_file_from_path(path)
            page = file.page if file.page is not None else Page(None, file, config)
            page.parent = section
            section.children.append(page)
    pages = [p for p in _walk(nav.items)]
    nav.pages = pages
    for i, page in enumerate(pages):
        page.previous_page = pages[i - 1] if i else None
        page.next_page = pages[i + 1] if i + 1 < len(pages) else None
    return nav


def _walk(items):
    for item in items:
        if isinstance(item, Section):
            yield from _walk(item.children)
        elif isinstance(item, Page):
            yield item
