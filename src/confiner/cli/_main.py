"""Command-line entry point: ``confiner <command> ...``."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from confiner._errors import ConfigError, MeasurementTableError
from confiner.cli import _chart, _curve, _identify, _measure, _simulate, _study


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every sub-command."""
    from confiner import __version__

    parser = argparse.ArgumentParser(
        prog="confiner",
        description="Finite-element model of the dynamic cell confiner.",
    )
    parser.add_argument("--version", action="version", version=f"confiner {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    _simulate.add_parser(sub)
    _identify.add_parser(sub)
    _measure.add_parser(sub)
    _curve.add_parser(sub)
    _chart.add_parser(sub)
    _study.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit code (0 ok, 1 not converged, 2 bad input)."""
    parser = build_parser()
    args = parser.parse_args(list(argv) if argv is not None else None)
    if not getattr(args, "run", None):
        parser.print_help()
        return 2
    try:
        return int(args.run(args))
    except ConfigError as exc:
        print(f"confiner: configuration error: {exc}", file=sys.stderr)
        return 2
    except (LookupError, MeasurementTableError) as exc:
        # No shipped curve for the configuration, or an unusable measurement table.
        print(f"confiner {args.command}: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
