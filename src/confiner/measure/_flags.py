"""Quality flags of a measured cell, each with its reason."""

from __future__ import annotations

from dataclasses import dataclass, field

from confiner._errors import ConfigError
from confiner.measure._shape import CellShape

#: Flag codes, in the order they are written to ``measure_flag``.
FLAGS = ("border", "touching", "out_of_focus", "saturated", "unpaired", "elongated")

#: The moment ellipse's aspect (major / minor) above which a cell read by one diameter
#: is flagged ``elongated``: read as a round cell of that diameter, its widening misses
#: the elongation's correction (k - 1 of 0.1-5 % at this aspect, more beyond;
#: docs/3d.md, the elongated cell). ``--diameter axes`` writes its axes instead, which
#: ``confiner identify`` corrects with.
ELONGATED_ASPECT = 1.2


@dataclass(frozen=True)
class FlagOptions:
    """Limits beyond which a cell is flagged.

    Attributes
    ----------
    max_blur_px : float
        Edge blur above which the cell is out of focus (px).
    max_saturated_fraction : float
        Fraction of the cell's pixels at the detector maximum above which it is flagged.
    """

    max_blur_px: float = 3.5
    max_saturated_fraction: float = 0.01

    def __post_init__(self) -> None:
        if not self.max_blur_px > 0:
            raise ConfigError(f"max_blur_px {self.max_blur_px}: must be > 0 (px)")
        if not 0 <= self.max_saturated_fraction <= 1:
            raise ConfigError(f"max_saturated_fraction {self.max_saturated_fraction}: allowed 0..1")


@dataclass
class Flags:
    """Flags collected for one output row (codes and human-readable reasons)."""

    codes: list[str] = field(default_factory=list)
    reasons: list[str] = field(default_factory=list)

    def add(self, code: str, reason: str) -> None:
        """Record a flag (a code may come from several frames; reasons accumulate)."""
        if code not in FLAGS:
            raise ValueError(f"unknown flag {code!r}")
        if code not in self.codes:
            self.codes.append(code)
        self.reasons.append(reason)

    @property
    def flag(self) -> str:
        """``"ok"`` or the codes joined by ``;`` in :data:`FLAGS` order."""
        return ";".join(c for c in FLAGS if c in self.codes) or "ok"

    @property
    def note(self) -> str:
        """The reasons joined by ``; `` (empty when ok)."""
        return "; ".join(self.reasons)


def flag_cell(
    shape: CellShape,
    frame: str,
    flags: Flags,
    options: FlagOptions,
    names: dict[int, str] | None = None,
    *,
    aspect: bool = True,
) -> None:
    """Add the flags one frame's measurement of a cell deserves.

    Parameters
    ----------
    shape : CellShape
    frame : str
        Which frame, for the reasons (``"before"``, ``"after"``, ``"frame 3"``).
    flags : Flags
        Collector, updated in place.
    options : FlagOptions
    names : dict, optional
        Label -> cell id in that frame, to name touching neighbours.
    aspect : bool
        Flag an oval outline (:data:`ELONGATED_ASPECT`); off when the cell's axes
        are written (``--diameter axes``).
    """
    if shape.touches_border:
        flags.add("border", f"touches the image border in the {frame} frame (size truncated)")
    if shape.neighbours:
        who = ", ".join(f"cell {(names or {}).get(n, n)}" for n in shape.neighbours)
        flags.add("touching", f"touches {who} in the {frame} frame (split by watershed)")
    if shape.blur_px > options.max_blur_px:
        flags.add(
            "out_of_focus",
            f"edge blur {shape.blur_px:.1f} px > {options.max_blur_px:g} px in the {frame} frame",
        )
    ratio = shape.ellipse_major_px / shape.ellipse_minor_px if shape.ellipse_minor_px > 0 else 1.0
    # (a cut outline's aspect is not the cell's: the border flag says it already)
    if aspect and not shape.touches_border and ratio > ELONGATED_ASPECT:
        flags.add(
            "elongated",
            f"oval in the {frame} frame (moment-ellipse aspect {ratio:.2f}): read as a round "
            "cell of its diameter, without the elongation's correction; --diameter axes "
            "writes its axes, which identify corrects with",
        )
    if shape.saturated_fraction > options.max_saturated_fraction:
        flags.add(
            "saturated",
            f"{100 * shape.saturated_fraction:.0f} % of its pixels saturated in the {frame} frame",
        )
