"""Master surfaces shipped with the package (built by ``make surfaces``)."""

from __future__ import annotations

from functools import cache
from importlib import resources

from confiner.config import Config
from confiner.curves._build import curve_key
from confiner.curves._surface_table import MasterSurface

_PACKAGE = "confiner.data.surfaces"


def surface_key(config: Config, axis: str) -> str:
    """The key a surface is looked up by: :func:`curve_key` of ``config`` with the
    swept ``axis`` at its default (its value in ``config`` is not the surface's), and
    the axis."""
    section, _, name = axis.partition(".")
    default = getattr(getattr(Config(), section), name)
    return f"{axis}:{curve_key(config.with_updates({axis: default}))}"


@cache
def shipped_surfaces() -> dict[str, MasterSurface]:
    """The shipped master surfaces by :func:`surface_key` (read once)."""
    out: dict[str, MasterSurface] = {}
    for entry in resources.files(_PACKAGE).iterdir():
        if entry.name.endswith(".tsv"):
            surface = MasterSurface.from_text(entry.read_text(encoding="utf-8"), entry.name)
            config = Config.from_dict(surface.metadata["config"])
            out[surface_key(config, surface.axis)] = surface
    return out


def default_surface(
    config: Config | None = None, axis: str = "load.pressure_ratio"
) -> MasterSurface:
    """The shipped master surface over ``axis`` for ``config`` (moduli, the axis' own
    value and step controls ignored).

    Raises
    ------
    LookupError
        When none is shipped for this configuration; the message says how to build one.
    """
    surfaces = shipped_surfaces()
    try:
        return surfaces[surface_key(config or Config(), axis)]
    except KeyError:
        labels = ", ".join(sorted(str(s.metadata.get("label")) for s in surfaces.values()))
        raise LookupError(
            f"no shipped master surface over {axis} for this configuration (shipped: "
            f"{labels or 'none yet'}); build one with `confiner surface build` and pass it "
            "with --surface"
        ) from None
