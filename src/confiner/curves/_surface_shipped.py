"""Master surfaces shipped with the package (built by ``make surfaces``)."""

from __future__ import annotations

from collections.abc import Sequence
from functools import cache
from importlib import resources

from confiner.config import Config
from confiner.curves._build import curve_key
from confiner.curves._surface_table import MasterSurface

_PACKAGE = "confiner.data.surfaces"

TIED_KEYS: dict[str, tuple[str, ...]] = {"geometry.cell_height": ("load.displacement",)}
"""Keys a shipped surface over an axis sets equal to it at every point: a cap of
height h0 is pressed by h0, until the far-field gel reaches the glass (the
hemisphere's 0.5 D0)."""


def surface_key(config: Config, axis: str, tied: Sequence[str] | None = None) -> str:
    """The key a surface is looked up by: :func:`curve_key` of ``config`` with the
    swept ``axis`` and the keys ``tied`` to it at their defaults (their values in
    ``config`` are not the surface's), and the axis.

    ``tied`` defaults to :data:`TIED_KEYS` of the axis: the keys a shipped surface
    over that axis ties to it.
    """
    tied = TIED_KEYS.get(axis, ()) if tied is None else tied
    defaults = Config()
    updates = {}
    for key in (axis, *tied):
        section, _, name = key.partition(".")
        updates[key] = getattr(getattr(defaults, section), name)
    return f"{axis}:{curve_key(config.with_updates(updates))}"


@cache
def shipped_surfaces() -> dict[str, MasterSurface]:
    """The shipped master surfaces by :func:`surface_key` (read once)."""
    out: dict[str, MasterSurface] = {}
    for entry in resources.files(_PACKAGE).iterdir():
        if entry.name.endswith(".tsv"):
            surface = MasterSurface.from_text(entry.read_text(encoding="utf-8"), entry.name)
            config = Config.from_dict(surface.metadata["config"])
            tied = surface.metadata.get("tied_keys", [])
            out[surface_key(config, surface.axis, tied)] = surface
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
