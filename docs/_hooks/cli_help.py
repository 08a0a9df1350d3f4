"""MkDocs hooks of the confiner site (``hooks:`` in mkdocs.yml; not a page).

- ``<!-- confiner-help: identify -->`` in a page is replaced by the output of
  ``confiner identify --help`` as the installed code prints it (a sub-sub-command:
  ``curve build``; an unknown command is a build error), and
  ``<!-- confiner-help-all -->`` by a section per command and sub-command, so the
  command-line reference cannot drift from the parser: a new command appears by itself.
- The docstrings use Sphinx roles (:func:`x`, :class:`~a.b.C`), which mkdocstrings
  leaves as text: they become optional cross-references (a link where the name is
  documented on the site, plain code otherwise).
"""

from __future__ import annotations

import argparse
import os
import re
from typing import Any

HELP_MARKER = re.compile(r"<!--\s*confiner-help:\s*([a-z -]*?)\s*-->")
HELP_ALL_MARKER = re.compile(r"<!--\s*confiner-help-all\s*-->")
ROLE = re.compile(r":(?:func|class|meth|data|mod|attr|exc|obj):\s*<code>(~?)([\w.]+)</code>")
DIRECTIVE = re.compile(r"^:::\s*([\w.]+)", re.MULTILINE)
HELP_WIDTH = "78"  # argparse wraps at $COLUMNS - 2; fixed so the page does not depend on the shell


_PAGE_MODULE: dict[str, str] = {}


def _subcommands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def _subparser(parser: argparse.ArgumentParser, name: str) -> argparse.ArgumentParser:
    choices = _subcommands(parser)
    if name not in choices:
        raise KeyError(name)
    return choices[name]


def all_commands() -> list[str]:
    """Every command and sub-command, in the parser's order (``""`` is ``confiner``)."""
    from confiner.cli._main import build_parser

    found: list[str] = []

    def walk(parser: argparse.ArgumentParser, path: list[str]) -> None:
        found.append(" ".join(path))
        for name, sub in _subcommands(parser).items():
            walk(sub, [*path, name])

    walk(build_parser(), [])
    return found


def cli_help(command: str) -> str:
    """``confiner COMMAND --help`` as text (``command`` may be ``"curve build"``)."""
    from confiner.cli._main import build_parser

    saved = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = HELP_WIDTH
    try:
        parser = build_parser()
        for name in command.split():
            parser = _subparser(parser, name)
        return parser.format_help()
    finally:
        if saved is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = saved


def on_page_markdown(markdown: str, page: Any, config: Any, files: Any) -> str:
    """Expand the ``confiner-help`` markers; note the module an API page documents."""
    directive = DIRECTIVE.search(markdown)
    _PAGE_MODULE[page.file.src_path] = directive.group(1) if directive else ""

    def block(command: str) -> str:
        try:
            text = cli_help(command)
        except KeyError as exc:
            raise ValueError(
                f"{page.file.src_path}: no confiner command {command!r} for its help marker"
            ) from exc
        shown = f"confiner {command}".strip()
        return f"```text\n$ {shown} --help\n{text.rstrip()}\n```"

    def expand_all(match: re.Match[str]) -> str:
        return "\n\n".join(f"## {f'confiner {c}'.strip()}\n\n{block(c)}" for c in all_commands())

    markdown = HELP_ALL_MARKER.sub(expand_all, markdown)
    return HELP_MARKER.sub(lambda m: block(m.group(1).strip()), markdown)


def on_page_content(html: str, page: Any, config: Any, files: Any) -> str:
    """Sphinx roles in rendered docstrings -> optional cross-references."""

    module = _PAGE_MODULE.get(page.file.src_path, "")

    def link(match: re.Match[str]) -> str:
        tilde, name = match.groups()
        shown = name.rsplit(".", 1)[-1] if tilde else name
        # An unqualified name is looked up in the module the page documents.
        target = name if "." in name or not module else f"{module}.{name}"
        return f'<autoref identifier="{target}" optional><code>{shown}</code></autoref>'

    return ROLE.sub(link, html)
