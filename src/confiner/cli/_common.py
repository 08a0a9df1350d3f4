"""Options shared by several sub-commands."""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from confiner.config import Config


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
    from confiner.config import Config, load_config, parse_assignments

    config = load_config(args.config) if getattr(args, "config", None) else Config()
    if getattr(args, "assignments", None):
        config = config.with_updates(parse_assignments(args.assignments))
    return config


def add_curve_option(p: argparse.ArgumentParser) -> None:
    """``--curve FILE``: a master-curve table instead of the shipped one."""
    p.add_argument(
        "--curve",
        metavar="FILE.tsv",
        help="master curve (from `confiner curve build`; a master surface is recognised); "
        "default: the shipped curve matching --config/--set",
    )


def curve_from_args(
    args: argparse.Namespace, pressure_driven: bool = False, height_given: bool = False
) -> Any:
    """The master curve (or surface) named by ``--curve`` or ``--surface``, else the
    shipped curve for the configuration (the shipped surface over P/E_gel when its
    load is a pressure, or when ``pressure_driven``: a pressure was given; the shipped
    surface over h0/D0 when ``height_given``: the cells' heights were given)."""
    from confiner._errors import UsageError
    from confiner.curves import default_curve

    curve, surface = getattr(args, "curve", None), getattr(args, "surface", None)
    parameter = getattr(args, "parameter", None)
    if curve and surface:
        raise UsageError("give --curve or --surface, not both")
    if surface:
        if parameter not in (None, "modulus_ratio"):
            raise UsageError(f"--parameter {parameter} takes a master curve, not --surface")
        return load_surface(surface)
    if curve:
        return _of_parameter(load_curve(curve), parameter, curve)
    config = config_from_args(args)
    if parameter not in (None, "modulus_ratio"):
        from confiner.curves._parameter import curve_parameter

        return default_curve(config, parameter=curve_parameter(parameter).key)
    if height_given:
        if config.load.mode == "pressure" or pressure_driven:
            raise UsageError(
                "the cells' heights (h0_um) and a pressure were both given: no shipped table "
                "runs over both; give --surface FILE (a surface over one of them), or rename "
                "the column that should not be used (e.g. --map h0_um=height_um)"
            )
        return height_surface(config)
    if config.load.mode == "pressure" or pressure_driven:
        return pressure_surface(config)
    return default_curve(config)


def height_surface(config: Any) -> Any:
    """The shipped master surface over the cell height h0/D0 for ``config`` (its cell
    base picks the bonded or the sliding one); a :class:`LookupError` says which exist.

    The shipped ones press each cap by its own height: a travel set in ``config`` is
    not theirs, and is refused rather than ignored.
    """
    from confiner.config import Config
    from confiner.curves import default_surface

    if config.load.displacement != Config().load.displacement:
        raise LookupError(
            f"load.displacement = {config.load.displacement:g} was set, but the shipped "
            "tables over h0/D0 press each cap by its own height (the far-field gel just "
            "reaching the glass); build a surface at that travel with `confiner surface "
            "build` and pass it with --surface, or leave load.displacement at its default"
        )
    return default_surface(config, axis="geometry.cell_height")


def _of_parameter(curve: Any, parameter: str | None, path: str) -> Any:
    """``curve`` if it runs over ``--parameter`` (when given), else a one-line error."""
    from confiner._errors import UsageError

    if parameter is None or getattr(curve, "axis", None):
        return curve
    name = str(curve.parameter).partition(".")[2]
    if name != parameter:
        raise UsageError(
            f"--curve {path} runs over {name}, not {parameter}; drop --parameter or give a "
            f"curve built with `confiner curve build --parameter {parameter}`"
        )
    return curve


def pressure_surface(config: Any) -> Any:
    """The shipped master surface over P/E_gel for a pressure-driven ``config``.

    The shipped surfaces model the device's gel, laterally infinite (a roller on the
    gel's side, ``geometry.lateral = "roller"``): with the default free-sided slab,
    which under a pressure would be in uniaxial stress, that one is used.
    """
    from confiner.curves import default_surface

    config = config.with_updates({"load.mode": "pressure"})
    try:
        return default_surface(config)
    except LookupError:
        if config.geometry.lateral != "free" or config.geometry.cell_spacing is not None:
            raise
        return default_surface(config.with_updates({"geometry.lateral": "roller"}))


def load_surface(path: str, option: str = "--surface") -> Any:
    """A master-surface file, or a one-line error saying why it is not one."""
    from confiner._errors import UsageError
    from confiner.curves import MasterSurface

    try:
        return MasterSurface.load(path)
    except FileNotFoundError:
        raise UsageError(f"{option} {path}: no such file") from None
    except (ValueError, KeyError, TypeError, UnicodeDecodeError) as exc:
        text = str(exc).removeprefix(f"{path}: ")
        raise UsageError(
            f"{option} {path}: not a master surface of `confiner surface build` ({text})"
        ) from None


def load_curve(path: str) -> Any:
    """A master-curve file (a master surface too), or a one-line error saying why not."""
    from confiner._errors import UsageError
    from confiner.curves import MasterCurve
    from confiner.curves._surface_table import is_surface_file

    try:
        if is_surface_file(path):
            return load_surface(path, option="--curve")
        return MasterCurve.load(path)
    except FileNotFoundError:
        raise UsageError(f"--curve {path}: no such file") from None
    except (ValueError, KeyError, TypeError, UnicodeDecodeError) as exc:
        text = str(exc).removeprefix(f"{path}: ")
        raise UsageError(
            f"--curve {path}: not a master curve of `confiner curve build` ({text})"
        ) from None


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
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated numbers, got {text!r}"
        ) from None
    if not values:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}")
    return values


def positive_float_list(text: str) -> list[float]:
    """Comma-separated numbers, each finite and > 0 (argparse type)."""
    values = float_list(text)
    bad = [v for v in values if not (math.isfinite(v) and v > 0)]
    if bad:
        raise argparse.ArgumentTypeError(f"every value must be > 0, got {bad[0]:g} in {text!r}")
    return values


def _number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


def positive_float(text: str) -> float:
    """A number > 0 (argparse type)."""
    value = _number(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
    return value


def non_negative_float(text: str) -> float:
    """A number >= 0 (argparse type)."""
    value = _number(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text}")
    return value


def positive_int(text: str) -> int:
    """An integer >= 1 (argparse type)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {text}")
    return value


def fraction(text: str) -> float:
    """A number strictly between 0 and 1, e.g. a confidence level (argparse type)."""
    value = _number(text)
    if not 0.0 < value < 1.0:
        hint = f" (for {value:g} % give {value / 100:g})" if 1 < value < 100 else ""
        raise argparse.ArgumentTypeError(f"must be a fraction between 0 and 1, got {text}{hint}")
    return value


def significance(text: str) -> float:
    """A significance level in (0, 0.5] (argparse type)."""
    value = fraction(text)
    if value > 0.5:
        raise argparse.ArgumentTypeError(
            f"a significance level is at most 0.5 (usually 0.05), got {text}"
        )
    return value
