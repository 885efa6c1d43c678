"""The CLI reference, generated from the argparse parsers at build time.

`mountfmi.cli.build_parser()` returns the full parser with every verb; this module walks
it, so the page says exactly what `python -m mountfmi <verb> --help` says: a verb or an
option added, renamed or removed changes the page on the next build.
"""
from __future__ import annotations

import argparse
import re


def _cell(text) -> str:
    """Plain text as a table cell: one line, Markdown's own characters escaped."""
    text = " ".join(("" if text is None else str(text)).split())
    text = text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    return re.sub(r"([\\`*_\[\]|])", r"\\\1", text)


def _code(text) -> str:
    """Text for a code span in a table cell: one line, the table's pipes escaped."""
    return " ".join(str(text).split()).replace("|", "\\|")


def verbs(parser: argparse.ArgumentParser) -> dict:
    """{verb: its subparser}, in the order they were registered."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def _helps(parser: argparse.ArgumentParser) -> dict:
    """{verb: its one-line help} as `python -m mountfmi --help` lists them."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return {a.dest: a.help for a in action._choices_actions}
    return {}


def arguments(parser: argparse.ArgumentParser) -> list:
    """[(names, help, default)] of every argument of one parser but -h."""
    formatter = parser._get_formatter()
    out = []
    for action in parser._actions:
        if isinstance(action, (argparse._HelpAction, argparse._SubParsersAction)):
            continue
        if action.option_strings:
            names = ", ".join(action.option_strings)
            if action.nargs != 0:
                metavar = formatter._format_args(action, action.dest.upper())
                names = f"{names} {metavar}"
        else:
            names = formatter._format_args(action, action.dest)
        help_text = formatter._expand_help(action) if action.help else ""
        default = action.default
        if default in (None, False, argparse.SUPPRESS) or action.nargs == 0:
            default = ""
        out.append((names, help_text, default))
    return out


def _section(title: str, parser: argparse.ArgumentParser, level: int) -> list:
    lines = [f"{'#' * level} {title}", ""]
    if parser.description:
        lines += [_cell(parser.description), ""]
    usage = parser.format_usage().strip()
    lines += ["```text", usage, "```", ""]
    args = arguments(parser)
    if args:
        lines += ["| argument | what | default |", "|---|---|---|"]
        lines += [f"| `{_code(n)}` | {_cell(h)} | {'' if d == '' else f'`{_code(d)}`'} |"
                  for n, h, d in args]
        lines.append("")
    return lines


def render(parser: argparse.ArgumentParser | None = None) -> str:
    """The Markdown of the whole command line (docs/cli.md holds the page around it)."""
    if parser is None:
        from mountfmi.cli import build_parser
        parser = build_parser()
    subs = verbs(parser)
    helps = _helps(parser)
    lines = ["| verb | what |", "|---|---|"]
    lines += [f"| [`{v}`](#{v}) | {_cell(helps.get(v) or '')} |" for v in subs]
    lines.append("")
    top = [a for a in arguments(parser)]
    if top:
        lines += ["## python -m mountfmi", "", "| argument | what | default |", "|---|---|---|"]
        lines += [f"| `{_code(n)}` | {_cell(h)} | {'' if d == '' else f'`{_code(d)}`'} |"
                  for n, h, d in top]
        lines.append("")
    for verb, sub in subs.items():
        lines += _section(verb, sub, 2)
    return "\n".join(lines)
