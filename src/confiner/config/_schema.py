"""The simulation configuration: immutable, validated once, dimensionless inside.

Keys are grouped in sections (``geometry``, ``cell``, ``gel``, ``model``, ``load``,
``mesh``, ``contact``, ``solver``) and addressed as ``section.key`` in the CLI.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from dataclasses import dataclass, field
from typing import Any

from confiner._errors import ConfigError
from confiner.config._load_program import check_load_program
from confiner.config._prony import check_prony, check_prony_load


def _check_range(
    key: str,
    value: float,
    low: float | None,
    high: float | None,
    *,
    open_low: bool = False,
    open_high: bool = False,
) -> None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(f"{key} must be a number, got {value!r}")
    too_low = low is not None and (value <= low if open_low else value < low)
    too_high = high is not None and (value >= high if open_high else value > high)
    if too_low or too_high:
        lo = "-inf" if low is None else f"{low:g}"
        hi = "inf" if high is None else f"{high:g}"
        brackets = ("(" if open_low else "[") + f"{lo}, {hi}" + (")" if open_high else "]")
        raise ConfigError(f"{key} = {value!r} is outside the allowed range {brackets}")


def _check_choice(key: str, value: str, choices: tuple[str, ...]) -> None:
    if value not in choices:
        raise ConfigError(f"{key} = {value!r} is not one of {', '.join(map(repr, choices))}")


FORMULATIONS = ("displacement", "mixed")

#: The flattest attached cell (``geometry.cell_height``, h0 / D0) the mesh is made for.
MIN_CELL_HEIGHT = 0.2

#: The material laws a configuration may name (``cell.material``, ``gel.material``);
#: each is a factory in :data:`confiner.materials.LAWS`.
MATERIALS = ("neo_hooke", "mooney_rivlin", "ogden")
#: Largest accepted C01 / (C10 + C01) (1 would leave no I1 term).
MAX_C01_FRACTION = 0.9
#: Largest accepted |alpha| of an Ogden term.
MAX_OGDEN_ALPHA = 30.0
#: Largest accepted volume penalty p (``cell.volume_penalty``): V/V0 - 1 falls like
#: 1/p, to ~1e-6 here, while the tangent's condition number grows like p.
MAX_VOLUME_PENALTY = 1e6
#: The cell models (``cell.model``) and the cortex-shell cell's interiors (``cell.interior``).
CELL_MODELS = ("homogeneous", "cortex_shell")
INTERIORS = ("solid", "fluid")
#: Range of the cortex thickness / D0 (``cell.cortex_thickness``): ~70 nm to 1.5 um on a
#: 15 um cell, around the ~190 nm of Clark et al. 2013.
CORTEX_THICKNESS_RANGE = (0.005, 0.1)
#: Largest cortical tension T / (E_gel D0) (``cell.cortex_tension``).
MAX_CORTEX_TENSION = 1.0


def _number_list(key: str, value: Any) -> tuple[float, ...]:
    """A TOML list (or one number) of numbers as a tuple of floats."""
    items = [value] if isinstance(value, int | float) and not isinstance(value, bool) else value
    if not isinstance(items, list | tuple) or not items:
        raise ConfigError(
            f"{key} must be a non-empty list of numbers, got {value!r} "
            f'(TOML: {key.split(".")[1]} = [2.0]; --set "{key}=[2.0]")'
        )
    for item in items:
        if isinstance(item, bool) or not isinstance(item, int | float):
            raise ConfigError(f"{key} must be a list of numbers, got {value!r}")
    return tuple(float(item) for item in items)


def _check_material(section: Any, name: str) -> None:
    """Validate (and normalise the lists of) the material keys of a cell/gel section."""
    _check_choice(f"{name}.material", section.material, MATERIALS)
    fraction = section.mooney_rivlin_c01_fraction
    _check_range(f"{name}.mooney_rivlin_c01_fraction", fraction, 0.0, MAX_C01_FRACTION)
    alpha = _number_list(f"{name}.ogden_alpha", section.ogden_alpha)
    shares = _number_list(f"{name}.ogden_mu_fractions", section.ogden_mu_fractions)
    object.__setattr__(section, "ogden_alpha", alpha)
    object.__setattr__(section, "ogden_mu_fractions", shares)
    for a in alpha:
        if a == 0.0 or not abs(a) <= MAX_OGDEN_ALPHA:
            raise ConfigError(
                f"{name}.ogden_alpha = {list(alpha)!r}: every exponent must be non-zero and "
                f"within [-{MAX_OGDEN_ALPHA:g}, {MAX_OGDEN_ALPHA:g}]"
            )
    if len(shares) != len(alpha):
        raise ConfigError(
            f"{name}.ogden_mu_fractions = {list(shares)!r} has {len(shares)} entries but "
            f"{name}.ogden_alpha has {len(alpha)}; give one share per exponent"
        )
    if any(not 0.0 < f <= 1.0 for f in shares) or abs(sum(shares) - 1.0) > 1e-9:
        raise ConfigError(
            f"{name}.ogden_mu_fractions = {list(shares)!r}: each term's share of the initial "
            "shear modulus must be in (0, 1] and the shares must sum to 1"
        )
    if section.material == "mooney_rivlin":
        # lambda = lambda_Lame - 4 C01 (small-strain E and nu kept) must stay >= 0.
        nu_min = fraction / (1.0 + 2.0 * fraction)
        if section.nu < nu_min:
            raise ConfigError(
                f"{name}.mooney_rivlin_c01_fraction = {fraction!r} needs {name}.nu >= "
                f"{nu_min:.4g} (got {section.nu!r}); its (ln J)^2 coefficient lambda - 4 C01 "
                "would be negative. Lower the fraction or raise nu"
            )


#: Outer side of the gel: traction-free, or a roller (symmetry) boundary u_r = 0.
LATERAL_BOUNDARIES = ("free", "roller")
#: The parts of a 3D model that can be meshed (``geometry.symmetry``).
SYMMETRY_CHOICES = ("quarter", "half", "none")
#: Smallest cell spacing / D0: the cells' initial footprints (diameter 1) must not overlap.
MIN_CELL_SPACING = 1.0
#: Largest footprint aspect ratio of the elongated 3D cell (``geometry.cell_aspect``).
MAX_CELL_ASPECT = 3.0
#: Range of the neighbouring cell's centre distance / D0 (``geometry.neighbour_distance``).
NEIGHBOUR_DISTANCE_RANGE = (1.2, 20.0)
#: Largest cell spacing / D0 (beyond it, use ``lateral = "roller"`` with ``gel_radius``).
MAX_CELL_SPACING = 2000.0
_DEFAULT_GEL_RADIUS = 50.0


@dataclass(frozen=True)
class GeometryConfig:
    """Cell shape and gel size (lengths in initial cell diameters D0).

    ``lateral`` is the gel's outer side r = gel_radius: ``"free"`` (traction-free, an
    isolated gel disc) or ``"roller"`` (u_r = 0, u_z free: a symmetry plane, or the
    laterally infinite gel when the radius is large). ``cell_spacing`` (centre
    distance of the cells of a culture on a square array, in D0) makes the model the
    unit cell of the culture: the area per cell is spacing^2, the gel radius that of
    the axisymmetric cylinder of equal area (spacing / sqrt(pi); plane strain: a row
    of cells, half-width spacing / 2) and the outer side a roller whatever
    ``lateral`` says (:func:`confiner.model.outer_radius`).
    ``cell_height`` is the attached cell's height h0 / D0 (D0: the footprint's
    diameter, what a microscope sees from above): 0.5 is the hemisphere, below it a
    spherical cap (contact angle 2 atan(2 h0); ``mesh/_cap.py``).
    ``symmetry`` is the part of a 3D model that is meshed: ``"quarter"`` (two
    symmetry planes, x = 0 and y = 0), ``"half"`` (y = 0) or ``"none"``
    (:func:`confiner.model.config_mesh_3d`); the 2D models ignore it.
    ``cell_aspect`` (3D only) is the attached cell's footprint aspect ratio, major over
    minor axis: 1 the hemisphere, above it a half-ellipsoid of the same height whose
    footprint has the area of a D0 disc (axes D0 sqrt(aspect) along x and
    D0 / sqrt(aspect) along y).
    ``neighbour_distance`` (3D only, with ``symmetry = "half"``) puts an identical
    cell at that centre distance along +x (in D0): the plane halfway between the two
    is a symmetry plane, so the model is the cell and its half of the gel towards the
    neighbour, the whole gel on its other side (``confiner.mesh.build_confiner_mesh_3d``).
    """

    cell_shape: str = "attached_hemisphere"
    cell_base: str = "bonded"
    gel_height: float = 39.0
    gel_radius: float = _DEFAULT_GEL_RADIUS
    lateral: str = "free"
    cell_spacing: float | None = None
    cell_height: float = 0.5
    symmetry: str = "quarter"
    cell_aspect: float = 1.0
    neighbour_distance: float | None = None

    def __post_init__(self) -> None:
        _check_choice("geometry.symmetry", self.symmetry, SYMMETRY_CHOICES)
        if self.neighbour_distance is not None:
            _check_range("geometry.neighbour_distance", self.neighbour_distance,
                         *NEIGHBOUR_DISTANCE_RANGE)  # fmt: skip
            if self.symmetry != "half":
                raise ConfigError(
                    f"geometry.neighbour_distance needs geometry.symmetry = 'half' (got "
                    f"{self.symmetry!r}): a neighbour along x leaves only the plane y = 0 "
                    "as a symmetry plane"
                )
            if self.cell_spacing is not None:
                raise ConfigError(
                    "geometry.neighbour_distance (one neighbour) and geometry.cell_spacing "
                    "(a square array) describe different cultures; give one or the other"
                )
        _check_range("geometry.cell_aspect", self.cell_aspect, 1.0, MAX_CELL_ASPECT)
        _check_choice(
            "geometry.cell_shape", self.cell_shape, ("attached_hemisphere", "suspended_sphere")
        )
        _check_range("geometry.cell_height", self.cell_height, MIN_CELL_HEIGHT, 0.5)
        if self.cell_shape != "attached_hemisphere" and self.cell_height != 0.5:
            raise ConfigError(
                f"geometry.cell_height = {self.cell_height!r} applies to the attached cell "
                f"only, not to geometry.cell_shape = {self.cell_shape!r} (a sphere's height "
                "is its diameter); leave geometry.cell_height at 0.5 or set "
                "geometry.cell_shape = 'attached_hemisphere'"
            )
        _check_choice("geometry.cell_base", self.cell_base, ("bonded", "sliding"))
        _check_range("geometry.gel_height", self.gel_height, 0.1, 1000.0)
        _check_range("geometry.gel_radius", self.gel_radius, 2.0, 1000.0)
        _check_choice("geometry.lateral", self.lateral, LATERAL_BOUNDARIES)
        spacing = self.cell_spacing
        if spacing is None:
            return
        if isinstance(spacing, bool) or not isinstance(spacing, int | float):
            raise ConfigError(f"geometry.cell_spacing must be a number, got {spacing!r}")
        if not MIN_CELL_SPACING < spacing <= MAX_CELL_SPACING:
            raise ConfigError(
                f"geometry.cell_spacing = {spacing!r} is outside the allowed range "
                f"({MIN_CELL_SPACING:g}, {MAX_CELL_SPACING:g}]: the centre distance of "
                "neighbouring cells in D0 must exceed one diameter (cells that do not "
                "overlap); for an isolated cell leave it unset"
            )
        if self.gel_radius != _DEFAULT_GEL_RADIUS:
            raise ConfigError(
                f"geometry.gel_radius = {self.gel_radius!r} contradicts geometry.cell_spacing "
                f"= {spacing!r} (the unit cell's radius follows from the spacing); give one "
                "or the other"
            )


def _check_cortex(cell: Any) -> None:
    """The cortex-shell keys (``cell.model`` and the ``cortex_*``/``interior*`` keys)."""
    _check_choice("cell.model", cell.model, CELL_MODELS)
    _check_choice("cell.interior", cell.interior, INTERIORS)
    _check_range("cell.cortex_thickness", cell.cortex_thickness, *CORTEX_THICKNESS_RANGE)
    _check_range("cell.cortex_modulus_ratio", cell.cortex_modulus_ratio, 0.0, 1e4, open_low=True)
    _check_range("cell.cortex_tension", cell.cortex_tension, 0.0, MAX_CORTEX_TENSION)
    if cell.interior_modulus_ratio is not None:
        _check_range(
            "cell.interior_modulus_ratio", cell.interior_modulus_ratio, 0.0, 1e4, open_low=True
        )
    _check_range("cell.interior_viscosity", cell.interior_viscosity, 0.0, 1e6, open_low=True)


@dataclass(frozen=True)
class CellConfig:
    """Cell material: ratio E_cell/E_gel (or a physical modulus), Poisson's ratio,
    element formulation (``mixed``: locking-free volumetric term, for nu -> 1/2) and
    the hyperelastic law (``material``; E and nu are its small-strain moduli; the
    Ogden lists may be given as TOML lists and are stored as tuples)."""

    modulus_ratio: float | None = None
    nu: float = 0.49
    E_pa: float | None = None
    formulation: str = "displacement"
    material: str = "neo_hooke"
    mooney_rivlin_c01_fraction: float = 0.0
    ogden_alpha: tuple[float, ...] = (2.0,)
    ogden_mu_fractions: tuple[float, ...] = (1.0,)
    volume_penalty: float = 0.0
    prony_fractions: tuple[float, ...] = ()
    prony_times: tuple[float, ...] = ()
    model: str = "homogeneous"
    cortex_thickness: float = 0.013
    cortex_modulus_ratio: float = 10.0
    cortex_tension: float = 0.0
    interior: str = "solid"
    interior_modulus_ratio: float | None = None
    interior_viscosity: float = 0.04

    def __post_init__(self) -> None:
        _check_choice("cell.formulation", self.formulation, FORMULATIONS)
        _check_range("cell.volume_penalty", self.volume_penalty, 0.0, MAX_VOLUME_PENALTY)
        _check_cortex(self)
        if self.modulus_ratio is not None:
            _check_range("cell.modulus_ratio", self.modulus_ratio, 0.0, 1e4, open_low=True)
        if self.E_pa is not None:
            _check_range("cell.E_pa", self.E_pa, 0.0, 1e9, open_low=True)
        _check_range("cell.nu", self.nu, 0.0, 0.5, open_high=True)
        _check_material(self, "cell")
        check_prony(self, "cell")


@dataclass(frozen=True)
class GelConfig:
    """Gel material: Poisson's ratio, element formulation, the hyperelastic law (the
    keys of :class:`CellConfig`), optionally a physical modulus."""

    nu: float = 0.49
    E_pa: float | None = None
    formulation: str = "displacement"
    material: str = "neo_hooke"
    mooney_rivlin_c01_fraction: float = 0.0
    ogden_alpha: tuple[float, ...] = (2.0,)
    ogden_mu_fractions: tuple[float, ...] = (1.0,)
    volume_penalty: float = 0.0
    prony_fractions: tuple[float, ...] = ()
    prony_times: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        _check_choice("gel.formulation", self.formulation, FORMULATIONS)
        _check_range("gel.volume_penalty", self.volume_penalty, 0.0, MAX_VOLUME_PENALTY)
        if self.E_pa is not None:
            _check_range("gel.E_pa", self.E_pa, 0.0, 1e9, open_low=True)
        _check_range("gel.nu", self.nu, 0.0, 0.5, open_high=True)
        _check_material(self, "gel")
        check_prony(self, "gel")


@dataclass(frozen=True)
class ModelConfig:
    """Kinematics of the model: axisymmetric or plane strain (2D), or 3d (docs/3d.md)."""

    kinematics: str = "axisymmetric"

    def __post_init__(self) -> None:
        _check_choice("model.kinematics", self.kinematics, ("axisymmetric", "plane_strain", "3d"))


@dataclass(frozen=True)
class LoadConfig:
    """Piston load: travel delta/D0, or pressure P/E_gel on the piston, in time.

    Default: a ramp to ``displacement`` (or ``pressure_ratio``) over unit time.
    ``program`` is a table of (time, value) pairs (time in units of
    ``time_scale_s`` seconds; the value the travel / D0 or P / E_gel), linear
    between them; the shorthand ``speed`` (value per unit time), ``hold`` (time at
    the peak), ``release`` (back to 0 at the same speed) and ``rest`` (time at 0
    after the release) builds one (:mod:`confiner.config._load_program`).
    """

    mode: str = "displacement"
    displacement: float = 0.5
    pressure_ratio: float = 0.05
    program: tuple[tuple[float, float], ...] = ()
    speed: float | None = None
    hold: float = 0.0
    release: bool = False
    rest: float = 0.0
    time_scale_s: float = 1.0

    def __post_init__(self) -> None:
        _check_choice("load.mode", self.mode, ("displacement", "pressure"))
        _check_range("load.displacement", self.displacement, 0.0, 2.0, open_low=True)
        _check_range("load.pressure_ratio", self.pressure_ratio, 0.0, 10.0, open_low=True)
        check_load_program(self)


@dataclass(frozen=True)
class MeshConfig:
    """Mesh preset, an extra refinement factor and the gel's layout.

    ``gel_layout`` ``"transition"`` coarsens the gel away from the cell through 3:1
    transition layers; ``"tensor"`` is the tensor-product grid of confiner <= 0.2
    (several times more gel elements, the same answer within the mesh error; kept
    for comparison).
    """

    preset: str = "default"
    refinement: float = 1.0
    gel_layout: str = "transition"

    def __post_init__(self) -> None:
        _check_choice("mesh.preset", self.preset, ("coarse", "default", "fine", "seed"))
        _check_range("mesh.refinement", self.refinement, 0.25, 4.0)
        _check_choice("mesh.gel_layout", self.gel_layout, ("transition", "tensor"))


@dataclass(frozen=True)
class ContactConfig:
    """Augmented-Lagrangian contact.

    ``penalty`` is dimensionless: the penalty of a point is penalty * E / h with E
    the stiffer modulus of the pair and h the slave edge length. The converged
    result does not depend on it (the multipliers close the gaps).
    ``gap_tolerance`` (D0) bounds the contact KKT residual at the final state:
    every penetration and every gap held open by a pressure. At the default
    1e-7, lambda_d is converged in it to ~5e-8 and reruns agree to ~5e-8 even
    on a soft, path-sensitive cell (E_cell/E_gel = 0.01; 1e-6 gave 7e-7).
    ``ramp_penalty`` multiplies the penalties during the load ramp (displacement
    load); the final Uzawa loop runs at the full penalty. A softer contact on the
    way takes fewer Newton iterations (a 40-point master curve: 10820 -> 8063,
    every point on the same branch, energies equal to 3e-8); 1 keeps the full
    penalty throughout.
    ``glass`` chooses where the glass holds the cell surface and the gel bottom:
    ``"edges"`` at points along each quadratic edge (the attached cell 8
    intervals, the sphere 4; the gel at its edges' Bernstein control points),
    ``"nodes"`` at the nodes only (confiner <= 0.3: a soft cell's edges dipped up
    to 3.5e-3 D0 into the glass between them; docs/model.md, Contact).
    ``master_curve`` chooses the gel-cell master curve's tangent corrections:
    ``"quartic"`` (confiner <= 0.3, the shipped tables' model) hands a uniform
    contact load to an edge's corners and mid node as 0.467 : 0.533 instead of the
    quadratic edge's 1/3 : 2/3, which scallops the cell surface (12-14 degree slope
    kinks at its nodes on the small model) and stalls the pressure mode on soft
    cells; ``"consistent"`` hands it on 1:4:1 (docs/model.md, Contact).
    """

    penalty: float = 10.0
    gap_tolerance: float = 1e-7
    max_augmentations: int = 30
    ramp_penalty: float = 0.3
    glass: str = "edges"
    master_curve: str = "quartic"

    def __post_init__(self) -> None:
        _check_range("contact.penalty", self.penalty, 0.0, 1e6, open_low=True)
        _check_range("contact.ramp_penalty", self.ramp_penalty, 0.0, 1.0, open_low=True)
        _check_range("contact.gap_tolerance", self.gap_tolerance, 0.0, 1e-2, open_low=True)
        _check_range("contact.max_augmentations", self.max_augmentations, 1, 1000)
        _check_choice("contact.glass", self.glass, ("edges", "nodes"))
        _check_choice("contact.master_curve", self.master_curve, ("quartic", "consistent"))


@dataclass(frozen=True)
class SolverConfig:
    """Newton and load-stepping controls."""

    linear_solver: str = "auto"
    residual_rtol: float = 1e-9
    increment_atol: float = 1e-6
    max_iterations: int = 50
    initial_step: float = 0.1
    min_step: float = 1e-4
    max_step: float = 0.25
    max_time_step: float | None = None

    def __post_init__(self) -> None:
        if self.max_time_step is not None:
            _check_range("solver.max_time_step", self.max_time_step, 0.0, 1e9, open_low=True)
        _check_choice("solver.linear_solver", self.linear_solver, ("auto", "superlu", "pardiso"))
        _check_range("solver.residual_rtol", self.residual_rtol, 0.0, 1e-3, open_low=True)
        _check_range("solver.increment_atol", self.increment_atol, 0.0, 1e-2, open_low=True)
        _check_range("solver.max_iterations", self.max_iterations, 1, 500)
        _check_range("solver.initial_step", self.initial_step, 0.0, 1.0, open_low=True)
        _check_range("solver.min_step", self.min_step, 0.0, 0.5, open_low=True)
        _check_range("solver.max_step", self.max_step, 0.0, 1.0, open_low=True)


_SECTIONS: dict[str, type] = {
    "geometry": GeometryConfig,
    "cell": CellConfig,
    "gel": GelConfig,
    "model": ModelConfig,
    "load": LoadConfig,
    "mesh": MeshConfig,
    "contact": ContactConfig,
    "solver": SolverConfig,
}


ADDED_KEYS: tuple[tuple[str, str], ...] = (
    *(
        (section, key)
        for section in ("cell", "gel")
        for key in (
            "material",
            "mooney_rivlin_c01_fraction",
            "ogden_alpha",
            "ogden_mu_fractions",
            "volume_penalty",
            "prony_fractions",
            "prony_times",
        )
    ),
    ("geometry", "lateral"),
    ("geometry", "cell_spacing"),
    ("geometry", "cell_height"),
    ("geometry", "cell_aspect"),
    ("geometry", "neighbour_distance"),
    ("contact", "glass"),
    ("contact", "master_curve"),
    *(("load", key) for key in ("program", "speed", "hold", "release", "rest", "time_scale_s")),
    ("solver", "max_time_step"),
    *(
        ("cell", key)
        for key in (
            "model",
            "cortex_thickness",
            "cortex_modulus_ratio",
            "cortex_tension",
            "interior",
            "interior_modulus_ratio",
            "interior_viscosity",
        )
    ),
    ("geometry", "symmetry"),
)
"""Configuration keys introduced after confiner 0.3 (the material laws, the volume
penalty, the unit cell, the cell height): left out of
:meth:`Config.digest` at their defaults. A key added later goes here too."""


def _plain(value: Any) -> Any:
    """Tuples (nested too: ``load.program``) as lists, the form JSON and TOML hold."""
    return [_plain(v) for v in value] if isinstance(value, tuple) else value


@dataclass(frozen=True)
class Config:
    """Complete, validated simulation configuration.

    Build it with ``Config()`` (defaults), ``Config.from_dict({...})``,
    :func:`confiner.load_config` (TOML) or ``config.with_updates({"cell.nu": 0.45})``.
    """

    geometry: GeometryConfig = field(default_factory=GeometryConfig)
    cell: CellConfig = field(default_factory=CellConfig)
    gel: GelConfig = field(default_factory=GelConfig)
    model: ModelConfig = field(default_factory=ModelConfig)
    load: LoadConfig = field(default_factory=LoadConfig)
    mesh: MeshConfig = field(default_factory=MeshConfig)
    contact: ContactConfig = field(default_factory=ContactConfig)
    solver: SolverConfig = field(default_factory=SolverConfig)

    def __post_init__(self) -> None:
        ratio, e_cell, e_gel = self.cell.modulus_ratio, self.cell.E_pa, self.gel.E_pa
        if e_cell is not None and e_gel is None:
            raise ConfigError(
                "cell.E_pa is set but gel.E_pa is not; give both or cell.modulus_ratio"
            )
        if (
            e_cell is not None
            and e_gel is not None
            and ratio is not None
            and abs(ratio - e_cell / e_gel) > 1e-9 * ratio
        ):
            raise ConfigError(
                f"cell.modulus_ratio = {ratio!r} contradicts cell.E_pa / gel.E_pa = "
                f"{e_cell / e_gel!r}; give one or the other"
            )
        check_prony_load(self)

    @property
    def modulus_ratio(self) -> float:
        """E_cell / E_gel, from the ratio or the physical moduli (default 1)."""
        if self.cell.modulus_ratio is not None:
            return self.cell.modulus_ratio
        if self.cell.E_pa is not None and self.gel.E_pa is not None:
            return self.cell.E_pa / self.gel.E_pa
        return 1.0

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Config:
        """Build from nested ``{section: {key: value}}``; unknown keys are errors."""
        if not isinstance(data, dict):
            raise ConfigError(
                f"configuration must be a table of sections, got {type(data).__name__}"
            )
        kwargs = {}
        for section, values in data.items():
            if section not in _SECTIONS:
                raise ConfigError(
                    f"unknown section {section!r}; expected one of {', '.join(_SECTIONS)}"
                )
            if not isinstance(values, dict):
                raise ConfigError(f"section {section!r} must be a table, got {values!r}")
            section_cls = _SECTIONS[section]
            names = {f.name for f in dataclasses.fields(section_cls)}
            for key in values:
                if key not in names:
                    raise ConfigError(
                        f"unknown key {section}.{key}; {section} has {', '.join(sorted(names))}"
                    )
            kwargs[section] = section_cls(**values)
        return cls(**kwargs)

    def to_dict(self) -> dict[str, Any]:
        """Nested plain-data form, as JSON and TOML hold it (lists, not tuples;
        round-trips through :meth:`from_dict`)."""
        return {
            section: {key: _plain(value) for key, value in values.items()}
            for section, values in dataclasses.asdict(self).items()
        }

    def with_updates(self, updates: dict[str, Any]) -> Config:
        """A copy with dotted keys replaced, e.g. ``{"cell.modulus_ratio": 0.3}``."""
        data = self.to_dict()
        for dotted, value in updates.items():
            section, _, key = dotted.partition(".")
            if not key:
                raise ConfigError(f"key {dotted!r} must be of the form section.key")
            if section not in data:
                raise ConfigError(f"unknown section {section!r} in {dotted!r}")
            if key not in data[section]:
                raise ConfigError(
                    f"unknown key {dotted}; {section} has {', '.join(sorted(data[section]))}"
                )
            data[section][key] = value
        return Config.from_dict(data)

    def digest(self) -> str:
        """Short hash of the configuration (provenance, and the key of stored points).

        Keys added after digests were first stored (:data:`ADDED_KEYS`) are left out
        while they hold their default, so a configuration keeps the digest it had
        before they existed: the shipped checkpoints, sweep stores and verification
        runs stay valid.
        """
        data, defaults = self.to_dict(), _DEFAULTS
        for section, key in ADDED_KEYS:
            if data[section][key] == defaults[section][key]:
                del data[section][key]
        text = json.dumps(data, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


_DEFAULTS: dict[str, Any] = Config().to_dict()
"""The default configuration in :meth:`Config.to_dict` form (for :meth:`Config.digest`)."""
