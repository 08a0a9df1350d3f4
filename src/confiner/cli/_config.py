"""``confiner config template|check``: a commented default, and a file validated."""

from __future__ import annotations

import argparse
import sys
from typing import Any


def add_parser(subparsers: Any) -> None:
    """Register ``config`` and its actions."""
    p = subparsers.add_parser(
        "config", help="print a commented default configuration, or check one"
    )
    sub = p.add_subparsers(dest="config_command", metavar="ACTION")
    t = sub.add_parser("template", help="print every key with its default and meaning (TOML)")
    t.add_argument("--out", metavar="FILE.toml", help="write to a file instead of printing")
    t.add_argument("--force", action="store_true", help="replace an existing --out file")
    t.set_defaults(run=run_template)
    c = sub.add_parser(
        "check", help="validate a configuration file; print what differs from the default"
    )
    c.add_argument("file", metavar="FILE.toml")
    c.set_defaults(run=run_check)
    p.set_defaults(run=lambda args: (p.print_help(), 2)[1])


def run_template(args: argparse.Namespace) -> int:
    """Execute ``confiner config template``."""
    from confiner._files import check_output, write_atomic
    from confiner.config._template import config_template

    text = config_template()
    if args.out:
        out = check_output(args.out, force=args.force, suffixes=(".toml",), what="configuration")
        write_atomic(out, text)
        print(f"wrote {out}", file=sys.stderr)
    else:
        sys.stdout.write(text)
    return 0


def run_check(args: argparse.Namespace) -> int:
    """Execute ``confiner config check``: exit 0 if valid, 2 with the error if not."""
    from confiner.config import Config, load_config

    config = load_config(args.file)  # ConfigError -> exit 2 with the key, value and range
    default = Config().to_dict()

    def shown(value: object) -> object:  # tuples (the Ogden lists) as the TOML lists
        return list(value) if isinstance(value, tuple) else value

    changed = [
        f"  {section}.{key} = {shown(value)!r} (default {shown(default[section][key])!r})"
        for section, values in config.to_dict().items()
        for key, value in values.items()
        if value != default[section][key]
    ]
    print(f"{args.file}: valid; {len(changed) or 'no'} value(s) differ from the default")
    for line in changed:
        print(line)
    return 0
