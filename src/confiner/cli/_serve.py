"""``confiner serve``: the local web page (identify, simulate) and its HTTP API."""

from __future__ import annotations

import argparse
import contextlib
from typing import Any

from confiner._errors import UsageError


def _port(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a port number, got {text!r}") from None
    if not 1 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"a port is between 1 and 65535, got {text}")
    return value


def add_parser(subparsers: Any) -> None:
    """Register the sub-command."""
    p = subparsers.add_parser(
        "serve",
        help="the local web page: identify a table, run a simulation (needs confiner[web])",
        description=(
            "Serve confiner's page on this computer (127.0.0.1 only) and open it in the "
            "browser: upload a measurement table and get E_cell, the charts and the report, "
            "or run a simulation. Scripts can POST a table to /api/identify (form field "
            "'file', other fields named as the options of `confiner identify`, e.g. "
            "e_gel_kpa) and get the results CSV. Uploads are limited to 50 MiB. Stop with "
            "Ctrl-C (exit code 0)."
        ),
    )
    p.add_argument("--port", type=_port, help="port to listen on (default: a free one)")
    p.add_argument("--no-browser", action="store_true", help="do not open the browser")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Execute ``confiner serve``; returns the exit code."""
    try:
        from confiner.web import serve
    except ImportError as exc:
        raise UsageError(
            f"the web page needs the optional extra: pip install 'confiner[web]' ({exc.name} "
            "is missing)"
        ) from None
    with contextlib.suppress(KeyboardInterrupt):  # stopping the server is its normal end
        serve(args.port, open_browser=not args.no_browser)
    return 0
