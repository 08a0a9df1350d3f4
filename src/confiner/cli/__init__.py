"""The command-line interface (thin layer over the public API)."""

from confiner.cli._main import build_parser, main

__all__ = ["build_parser", "main"]
