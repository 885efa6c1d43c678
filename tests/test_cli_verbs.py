"""The verb table of mountfmi.cli: `python -m mountfmi --help` imports no verb module,
`<verb> --help` only its own and none of the heavy libraries (what makes the command
line answer at once), every verb of the table registers, and the table and the full
parser agree.  Imports are checked, not times: a test of times fails on a loaded machine.
"""
import argparse
import os
import subprocess
import sys
from pathlib import Path

import pytest

from mountfmi import cli

REPO = Path(__file__).resolve().parents[1]

#: What no --help may import: seconds of start-up for text that needs none of it.
HEAVY = ("scipy.signal", "scipy.optimize", "scipy.stats", "scipy.interpolate",
         "matplotlib", "networkx", "casadi", "pymoca", "sympy", "dask", "distributed")

#: Run `cli.main(argv)` in a fresh interpreter and print the modules it imported.
_PROBE = """
import sys
from mountfmi import cli
try:
    code = cli.main(sys.argv[1:])
except SystemExit as exc:
    code = exc.code
print("\\nMODULES", code, " ".join(sorted(sys.modules)))
"""


def _imported(*argv) -> tuple[int, set]:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(REPO / "python"), os.environ.get("PYTHONPATH", "")]))
    r = subprocess.run([sys.executable, "-c", _PROBE, *argv], capture_output=True,
                       text=True, cwd=REPO, env=env, timeout=120)
    last = r.stdout.strip().splitlines()[-1].split()
    assert last[0] == "MODULES", r.stdout + r.stderr
    return int(last[1] or 0), set(last[2:])


def test_help_imports_no_verb_module():
    code, mods = _imported("--help")
    assert code == 0
    verb_modules = {v.module for v in cli.VERBS.values()}
    assert not mods & verb_modules, sorted(mods & verb_modules)
    assert not mods & set(HEAVY), sorted(mods & set(HEAVY))


@pytest.mark.parametrize("verb", list(cli.VERBS))
def test_verb_help_imports_its_module_and_nothing_heavy(verb):
    code, mods = _imported(verb, "--help")
    assert code == 0
    assert cli.VERBS[verb].module in mods
    others = {v.module for n, v in cli.VERBS.items() if n != verb}
    # a verb may use another's module (fit uses rig's), but not every one of them
    assert others - mods, f"{verb} --help imported every verb module"
    assert not mods & set(HEAVY), sorted(mods & set(HEAVY))


@pytest.mark.parametrize("verb", list(cli.VERBS))
def test_every_verb_registers_and_its_help_exits_0(verb, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main([verb, "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith(f"usage: python -m mountfmi {verb} ")


def _choices(parser):
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return sub, sub.choices


def test_the_table_and_the_full_parser_agree():
    sub, choices = _choices(cli.build_parser())
    assert list(choices) == list(cli.VERBS)
    helps = {a.dest: a.help for a in sub._choices_actions}
    assert helps == {n: v.help for n, v in cli.VERBS.items()}
    for name, parser in choices.items():      # the full subparsers, not the listing's
        assert any(a.option_strings for a in parser._actions
                   if "-h" not in a.option_strings), name


@pytest.mark.parametrize("verb", list(cli.VERBS))
def test_each_module_registers_its_verb_alone(verb):
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers()
    cli.VERBS[verb].register(sub)
    assert list(sub.choices) == [verb]


def test_the_listing_is_the_full_parsers():
    """main answers --help from the table alone, with the full parser's text."""
    assert cli.build_parser(verbs=()).format_help() == cli.build_parser().format_help()


@pytest.mark.parametrize("argv, word", [
    ([], "required: verb"),
    (["no-such-verb"], "invalid choice: 'no-such-verb'"),
    (["no-such-verb", "--help"], "invalid choice"),
    (["--no-such-option"], "required: verb"),
])
def test_a_missing_or_unknown_verb_is_one_line_exit_2(argv, word, capsys):
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert word in err and err.count("\n") == 1, err
