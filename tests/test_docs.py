"""The documentation site: it builds with no warning, needs no internet, and what its
pages show is what the code does (examples run, commands and options exist)."""

from __future__ import annotations

import doctest
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"

# Pages whose ```python blocks are run in order, one namespace per page: blocks with
# `>>>` prompts as doctests (their printed figures are checked), the others executed.
EXAMPLE_PAGES = ("getting_started.md", "measuring.md", "input_format.md", "assumptions.md")
FENCE = re.compile(r"^```(\w*)[^\n]*\n(.*?)^```", re.MULTILINE | re.DOTALL)


def _blocks(page: Path, language: str) -> list[str]:
    return [body for lang, body in FENCE.findall(page.read_text()) if lang == language]


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The site built with ``--strict`` into a temporary folder (skipped without mkdocs)."""
    pytest.importorskip("mkdocs")
    pytest.importorskip("material")
    pytest.importorskip("mkdocstrings_handlers.python")
    out = tmp_path_factory.mktemp("site")
    env = dict(os.environ, NO_MKDOCS_2_WARNING="1")
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT / "src"), env.get("PYTHONPATH")]))
    proc = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(out)],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    log = proc.stdout + proc.stderr
    warnings = [line for line in log.splitlines() if re.match(r"\s*(WARNING|ERROR)\b", line)]
    assert proc.returncode == 0 and not warnings, log
    return out


def test_site_builds_strict_with_every_page(site: Path) -> None:
    for page in (
        "index.html",
        "getting_started.html",
        "measuring.html",
        "input_format.html",
        "results.html",
        "assumptions.html",
        "cli.html",
        "verification.html",
        "architecture.html",
        "api/index.html",
    ):
        assert (site / page).is_file(), page
    api = {name: (site / "api" / f"{name}.html").read_text() for name in ("identify", "curves")}
    assert 'id="confiner.identify.identify_cells"' in api["identify"]
    assert 'id="confiner.curves.MasterCurve"' in api["curves"]
    # Sphinx roles in docstrings are turned into links or code, never left as text.
    assert ":func:" not in api["identify"] and ":class:" not in api["curves"]


def test_site_needs_no_internet(site: Path) -> None:
    """No web fonts, no scripts or style sheets from elsewhere (search is local)."""
    remote = re.compile(r"""<(?:script|link|img)\b[^>]*\b(?:src|href)=["'](?:https?:)?//""")
    for page in site.rglob("*.html"):
        text = page.read_text()
        assert not remote.search(text), page
        assert "fonts.googleapis" not in text and "fonts.gstatic" not in text, page
    assert (site / "search" / "search_index.json").is_file()


def test_cli_page_is_the_parsers_help(site: Path) -> None:
    from confiner.cli._main import build_parser

    text = (site / "cli.html").read_text()
    parser = build_parser()
    (sub,) = (a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    for name in sub.choices:
        assert f"confiner {name}" in text, name
    assert "--d0-um" in text and "--diameter-scale" in text


@pytest.mark.parametrize("page", EXAMPLE_PAGES)
def test_page_examples_run_and_print_what_the_page_says(
    page: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)  # an example that writes a file writes it here
    namespace: dict[str, object] = {"__name__": f"docs_{page[:-3]}"}
    parser, runner = doctest.DocTestParser(), doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    blocks = _blocks(DOCS / page, "python")
    assert blocks, f"{page} has no python example"
    for i, block in enumerate(blocks):
        if ">>> " in block:
            test = parser.get_doctest(block, namespace, f"{page}[{i}]", str(DOCS / page), 0)
            result = runner.run(test, clear_globs=False)
            assert result.failed == 0, f"{page}: example block {i} failed (see output above)"
            namespace.update(test.globs)  # DocTest works on a copy: later blocks see its names
        else:
            exec(compile(block, f"{page}[{i}]", "exec"), namespace)


def _command_lines(page: Path) -> list[str]:
    """Shell lines that run confiner, from the page's bash blocks (continuations joined)."""
    lines = []
    for block in _blocks(page, "bash"):
        for line in block.replace("\\\n", " ").splitlines():
            line = line.split(" #", 1)[0].strip()
            if re.match(r"^(\S*/)?confiner\s", line):
                lines.append(line)
    return lines


@pytest.mark.parametrize(
    "page", ["README.md", *sorted(f"docs/{p.name}" for p in DOCS.glob("*.md"))]
)
def test_documented_commands_and_options_exist(page: str) -> None:
    """Every `confiner COMMAND --option` in a page's bash blocks is in the parser."""
    from confiner.cli._main import build_parser

    for line in _command_lines(ROOT / page):
        words = shlex.split(line)[1:]
        parser = build_parser()
        path = []
        while words and not words[0].startswith("-"):
            subs = [a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction"]
            if not subs or words[0] not in subs[0].choices:
                break
            path.append(words[0])
            parser = subs[0].choices[words.pop(0)]
        assert path, f"{page}: {line!r} names no confiner command"
        known = {opt for action in parser._actions for opt in action.option_strings}
        for word in words:
            option = word.split("=", 1)[0]
            if option.startswith("--"):
                assert option in known, f"{page}: `confiner {' '.join(path)}` has no {option}"
