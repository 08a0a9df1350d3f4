"""Options shared by several sub-commands."""

from __future__ import annotations

import argparse
import math
from typing import Any

from confiner.config import Config, load_config, parse_assignments


def add_config_options(p: argparse.ArgumentParser) -> None:
    """``--config FILE.toml`` and repeatable ``--set KEY=VALUE``."""
    p.add_argument("--config", metavar="FILE.toml", help="model configuration file")
    p.add_argument(
        "--set",
        metavar="KEY=VALUE",
        action="append",
        default=[],
        dest="assignments",
        help="override one configuration value (repeatable), e.g. model.kinematics=plane_strain",
    )


def config_from_args(args: argparse.Namespace) -> Config:
    """The configuration given by ``--config`` and ``--set``."""
    config = load_config(args.config) if getattr(args, "config", None) else Config()
    if getattr(args, "assignments", None):
        config = config.with_updates(parse_assignments(args.assignments))
    return config


def add_curve_option(p: argparse.ArgumentParser) -> None:
    """``--curve FILE``: a master-curve table instead of the shipped one."""
    p.add_argument(
        "--curve",
        metavar="FILE.tsv",
        help="master curve (from `confiner curve build`); default: the shipped curve "
        "matching --config/--set",
    )


def curve_from_args(args: argparse.Namespace) -> Any:
    """The master curve named by ``--curve``, else the shipped one for the configuration."""
    from confiner.curves import MasterCurve, default_curve

    if getattr(args, "curve", None):
        return MasterCurve.load(args.curve)
    return default_curve(config_from_args(args))


def clean_json(value: Any) -> Any:
    """NaN/inf to None, recursively (strict JSON)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: clean_json(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [clean_json(v) for v in value]
    return value


def float_list(text: str) -> list[float]:
    """Parse ``"1,5,10"`` into floats (argparse type)."""
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated numbers, got {text!r}"
        ) from None
