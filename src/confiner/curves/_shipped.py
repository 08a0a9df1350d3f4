"""Master curves shipped with the package (built by ``make tables``)."""

from __future__ import annotations

from functools import cache
from importlib import resources

from confiner.config import Config
from confiner.curves._build import curve_key
from confiner.curves._table import MasterCurve

_PACKAGE = "confiner.data.curves"


@cache
def shipped_curves() -> dict[str, MasterCurve]:
    """The shipped master curves by :func:`curve_key` under the current code (read once).

    A table's stored configuration is read back through :class:`Config`, so keys
    added to confiner after the table was built take their defaults (which keep
    the behaviour the table was computed with); the key is computed from that.
    """
    out: dict[str, MasterCurve] = {}
    for entry in resources.files(_PACKAGE).iterdir():
        if entry.name.endswith(".tsv"):
            curve = MasterCurve.from_text(entry.read_text(), source=entry.name)
            out[curve_key(Config.from_dict(curve.metadata["config"]))] = curve
    return out


def default_curve(config: Config | None = None) -> MasterCurve:
    """The shipped master curve for ``config`` (moduli and step controls ignored, see
    :func:`curve_key`; default ``Config()``).

    Raises
    ------
    LookupError
        When no shipped curve has exactly this configuration; the message lists
        the shipped ones and how to build a new one.
    """
    curves = shipped_curves()
    try:
        return curves[curve_key(config or Config())]
    except KeyError:
        labels = ", ".join(sorted(str(c.metadata.get("label")) for c in curves.values()))
        raise LookupError(
            "no shipped master curve for this configuration (it differs from the shipped "
            f"ones: {labels or 'none'}); build one with `confiner curve build` and pass "
            "it with --curve"
        ) from None
