"""The grid spec: which configurations a sweep solves.

A grid is a base configuration, fixed dotted-key settings, and either *axes*
(dotted key -> list of values, solved as their full product, the first axis
varying slowest) or an explicit list of *points* (each a dict of dotted keys).
Every point is its own load-ramp solve from the undeformed state: nothing is
continued from a neighbouring point (soft cells have several equilibria, and only
the load path decides which one the cell is on).

The TOML form, read by :meth:`Grid.from_toml` (``confiner sweep SPEC.toml``)::

    base = "model.toml"          # optional configuration file, relative to the spec

    [fixed]                      # settings shared by every point
    "load.displacement" = 0.05
    "mesh.preset" = "coarse"

    [axes]                       # the product of these lists ...
    "cell.modulus_ratio" = [1.0, 0.3, 0.1]
    "model.kinematics" = ["axisymmetric", "plane_strain"]

    # ... or instead of [axes], a list of points:
    # [[points]]
    # "cell.modulus_ratio" = 1.0
    # "model.kinematics" = "plane_strain"

Keys may also be written as TOML tables (``[fixed.load]`` then ``displacement = 0.05``).
"""

from __future__ import annotations

import itertools
import os
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from confiner._errors import ConfigError
from confiner.config import Config, load_config


def flatten(table: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested tables to dotted keys; lists and scalars are leaves.

    Examples
    --------
    >>> flatten({"load": {"displacement": 0.05}, "cell.nu": 0.45})
    {'load.displacement': 0.05, 'cell.nu': 0.45}
    """
    out: dict[str, Any] = {}
    for key, value in table.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            out.update(flatten(value, name + "."))
        else:
            out[name] = value
    return out


@dataclass(frozen=True)
class Grid:
    """A grid of configurations to solve, one independent load-ramp solve each.

    Parameters
    ----------
    axes : mapping of str to sequence, optional
        Dotted key -> values; the grid is their product (first axis slowest).
    points : sequence of mapping, optional
        Instead of ``axes``: the points themselves, each dotted key -> value.
    fixed : mapping, optional
        Dotted key -> value shared by every point.
    base : Config, optional
        The configuration the settings are applied to (default ``Config()``).

    Examples
    --------
    >>> grid = Grid(axes={"cell.modulus_ratio": [1.0, 0.3], "cell.nu": [0.45, 0.49]},
    ...             fixed={"load.displacement": 0.05})
    >>> len(grid), grid.updates()[1]
    (4, {'cell.modulus_ratio': 1.0, 'cell.nu': 0.49})
    >>> grid.configs()[3].cell.modulus_ratio, grid.configs()[3].load.displacement
    (0.3, 0.05)
    """

    axes: Mapping[str, Sequence[Any]] = field(default_factory=dict)
    points: Sequence[Mapping[str, Any]] = ()
    fixed: Mapping[str, Any] = field(default_factory=dict)
    base: Config = field(default_factory=Config)

    def __post_init__(self) -> None:
        if self.axes and self.points:
            raise ConfigError(
                "a grid has either axes (a product) or points (a list), not both; "
                "write the product's points out, or drop one"
            )
        for key, values in self.axes.items():
            if isinstance(values, str | bytes) or not isinstance(values, Sequence):
                raise ConfigError(f"axis {key!r} must be a list of values, got {values!r}")
            if not values:
                raise ConfigError(f"axis {key!r} has no values; give at least one")
        swept = set(self.axes).union(*(set(p) for p in self.points))
        both = sorted(swept & set(self.fixed))
        if both:
            raise ConfigError(f"{', '.join(both)} is both fixed and swept; keep it in one place")
        self.configs()  # every point is a valid configuration (ConfigError names the key)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], root: str | os.PathLike[str] = ".") -> Grid:
        """A grid from the TOML form's tables (``base``, ``fixed``, ``axes``, ``points``)."""
        unknown = sorted(set(data) - {"base", "fixed", "axes", "points"})
        if unknown:
            raise ConfigError(
                f"unknown grid table(s) {', '.join(unknown)}; a grid has base, fixed, "
                "axes and points"
            )
        base = Config()
        if data.get("base"):
            path = Path(root) / str(data["base"])
            if not path.is_file():
                raise ConfigError(f"base configuration {str(path)!r} not found")
            base = load_config(path)
        points = data.get("points", [])
        if not isinstance(points, list) or not all(isinstance(p, Mapping) for p in points):
            raise ConfigError("points must be a list of tables ([[points]] in TOML)")
        return cls(
            axes=flatten(data.get("axes", {})),
            points=[flatten(p) for p in points],
            fixed=flatten(data.get("fixed", {})),
            base=base,
        )

    @classmethod
    def from_toml(cls, path: str | os.PathLike[str]) -> Grid:
        """Read a grid spec (the TOML form in the module docstring)."""
        path = Path(path)
        return cls.from_dict(read_grid_toml(path), root=path.parent)

    def updates(self) -> list[dict[str, Any]]:
        """The swept settings of every point, in grid order."""
        if self.points:
            return [dict(p) for p in self.points]
        keys = list(self.axes)
        return [dict(zip(keys, values, strict=True)) for values in itertools.product(
            *(self.axes[k] for k in keys)
        )]  # fmt: skip

    def configs(self) -> list[Config]:
        """The configuration of every point, in grid order."""
        return [self.base.with_updates({**self.fixed, **u}) for u in self.updates()]

    def __len__(self) -> int:
        return len(self.updates())


def read_grid_toml(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The tables of a grid spec file (a :class:`ConfigError` naming the file when it
    cannot be read)."""
    path = Path(path)
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ConfigError(f"grid spec {str(path)!r} not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"cannot read grid spec {str(path)!r}: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"grid spec {str(path)!r} is not valid TOML: {exc}") from None
