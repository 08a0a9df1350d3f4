"""Master curves shipped with the package (built by ``make tables``)."""

from __future__ import annotations

from functools import cache
from importlib import resources

from confiner.config import Config
from confiner.curves._build import curve_base_config
from confiner.curves._table import MasterCurve

_PACKAGE = "confiner.data.curves"


@cache
def shipped_curves() -> dict[str, MasterCurve]:
    """The shipped master curves, by the configuration hash of the current code (read once).

    A table's stored configuration is read back through :class:`Config`, so keys
    added to confiner after the table was built take their defaults (which keep
    the behaviour the table was computed with); the key is the hash of that.
    """
    out: dict[str, MasterCurve] = {}
    for entry in resources.files(_PACKAGE).iterdir():
        if entry.name.endswith(".tsv"):
            curve = MasterCurve.from_text(entry.read_text(), source=entry.name)
            config = curve_base_config(Config.from_dict(curve.metadata["config"]))
            out[config.digest()] = curve
    return out


def default_curve(config: Config | None = None) -> MasterCurve:
    """The shipped master curve for ``config`` (moduli ignored; default ``Config()``).

    Raises
    ------
    LookupError
        When no shipped curve has exactly this configuration; the message lists
        the shipped ones and how to build a new one.
    """
    base = curve_base_config(config or Config())
    curves = shipped_curves()
    try:
        return curves[base.digest()]
    except KeyError:
        labels = ", ".join(sorted(str(c.metadata.get("label")) for c in curves.values()))
        raise LookupError(
            "no shipped master curve for this configuration (it differs from the shipped "
            f"ones: {labels or 'none'}); build one with `confiner curve build` and pass "
            "it with --curve"
        ) from None
