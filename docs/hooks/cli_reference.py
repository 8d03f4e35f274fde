"""MkDocs hook: the command-line reference (``docs/cli.md``) rendered from the parsers.

The page holds one marker line, ``<!-- hydrajax-cli-reference -->``; at build time this hook
replaces it by the ``format_help()`` text of ``hydrajax`` and of every subcommand (and of
``rig``'s own subcommands), taken from :func:`hydrajax.cli.build_parser`.  The reference is
therefore the parsers themselves and cannot drift from them.  ``build_parser()`` without
arguments builds every command in full; it imports the command modules (JAX among them)
but computes nothing, so no float64 setting is needed here.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import pathlib
import sys
from collections.abc import Iterator

MARKER = "<!-- hydrajax-cli-reference -->"
HELP_WIDTH = "100"
"""Columns argparse wraps the help at (``COLUMNS``), fixed so the page is the same on
every machine whatever the terminal that runs the build."""


@contextlib.contextmanager
def _columns(width: str) -> Iterator[None]:
    old = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = width
    try:
        yield
    finally:
        if old is None:
            os.environ.pop("COLUMNS", None)
        else:
            os.environ["COLUMNS"] = old


def _subcommands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    """The subparsers of ``parser`` by name, in the order they were added."""
    for action in parser._actions:  # argparse keeps no public list of its subparsers
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def _fence(text: str) -> str:
    return "```text\n" + text.rstrip() + "\n```\n"


def render(repo_root: pathlib.Path) -> str:
    """The reference as markdown: an overview table, then one section per command."""
    if str(repo_root) not in sys.path:
        sys.path.insert(0, str(repo_root))  # a checkout that is not pip-installed
    from hydrajax.cli import COMMAND_HELP, build_parser

    with _columns(HELP_WIDTH):
        parser = build_parser()
        commands = _subcommands(parser)
        out = ["| command | what it does |", "|---|---|"]
        out += [f"| [`hydrajax {n}`](#hydrajax-{n}) | {COMMAND_HELP[n]} |" for n in commands]
        out += ["", "## hydrajax", "", _fence(parser.format_help())]
        for name, sub in commands.items():
            out += [f"## hydrajax {name}", "", _fence(sub.format_help())]
            for name2, sub2 in _subcommands(sub).items():
                out += [f"### hydrajax {name} {name2}", "", _fence(sub2.format_help())]
    return "\n".join(out)


def on_page_markdown(markdown: str, page, config, files) -> str:
    """MkDocs event: fill the marker of the page that has one."""
    if MARKER not in markdown:
        return markdown
    root = pathlib.Path(config["config_file_path"]).resolve().parent
    return markdown.replace(MARKER, render(root))
