"""Material laws by name: the factories that turn a configuration section into a law."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Protocol

from confiner.materials._base import Hyperelastic
from confiner.materials._mooney_rivlin import MooneyRivlin
from confiner.materials._neo_hooke import NeoHooke
from confiner.materials._ogden import Ogden
from confiner.materials._viscoelastic import Viscoelastic


class MaterialSettings(Protocol):
    """What a law factory reads: a ``cell`` or ``gel`` configuration section."""

    @property
    def nu(self) -> float:
        """Small-strain Poisson's ratio."""
        ...

    @property
    def material(self) -> str:
        """Name of the law in :data:`LAWS`."""
        ...

    @property
    def mooney_rivlin_c01_fraction(self) -> float:
        """C01 / (C10 + C01)."""
        ...

    @property
    def ogden_alpha(self) -> Sequence[float]:
        """Ogden exponents."""
        ...

    @property
    def ogden_mu_fractions(self) -> Sequence[float]:
        """Each Ogden term's share of the initial shear modulus."""
        ...


#: A factory: (small-strain Young's modulus, the section) -> the law.
LawFactory = Callable[[float, MaterialSettings], Hyperelastic]


def _neo_hooke(youngs_modulus: float, settings: MaterialSettings) -> Hyperelastic:
    return NeoHooke.from_youngs(youngs_modulus, settings.nu)


def _mooney_rivlin(youngs_modulus: float, settings: MaterialSettings) -> Hyperelastic:
    return MooneyRivlin.from_youngs(
        youngs_modulus, settings.nu, settings.mooney_rivlin_c01_fraction
    )


def _ogden(youngs_modulus: float, settings: MaterialSettings) -> Hyperelastic:
    return Ogden.from_youngs(
        youngs_modulus, settings.nu, settings.ogden_alpha, settings.ogden_mu_fractions
    )


#: The registered laws by configuration name (``cell.material``, ``gel.material``).
LAWS: dict[str, LawFactory] = {
    "neo_hooke": _neo_hooke,
    "mooney_rivlin": _mooney_rivlin,
    "ogden": _ogden,
}


def register_law(name: str, factory: LawFactory) -> None:
    """Add a law under ``name`` (a new name; the built-in ones cannot be replaced).

    The configuration accepts only the names it validates
    (:data:`confiner.config.MATERIALS`); a registered law is for models built from
    the API with :func:`law_from_settings`.
    """
    if name in LAWS:
        raise ValueError(f"a material law named {name!r} is already registered")
    LAWS[name] = factory


def law_from_settings(youngs_modulus: float, settings: MaterialSettings) -> Hyperelastic:
    """The law ``settings.material`` with small-strain Young's modulus ``youngs_modulus``.

    Parameters
    ----------
    youngs_modulus : float
        Small-strain Young's modulus (in units of the gel's; the cell:
        ``config.modulus_ratio``, the gel: 1).
    settings : MaterialSettings
        The ``cell`` or ``gel`` section of a :class:`~confiner.config.Config`. Where it
        has non-empty ``prony_fractions`` (and ``prony_times``), the law is wrapped in a
        :class:`~confiner.materials.Viscoelastic` whose instantaneous law it is.

    Examples
    --------
    >>> from confiner.config import Config
    >>> law = law_from_settings(1.0, Config().with_updates({"cell.material": "ogden"}).cell)
    >>> type(law).__name__, law.alpha
    ('Ogden', (2.0,))
    """
    try:
        factory = LAWS[settings.material]
    except KeyError:
        raise ValueError(
            f"unknown material {settings.material!r}; registered: {', '.join(LAWS)}"
        ) from None
    law = factory(youngs_modulus, settings)
    # A Prony series (cell.prony_fractions, cell.prony_times) makes it viscoelastic:
    # the law above is then the instantaneous response.
    fractions = tuple(getattr(settings, "prony_fractions", ()))
    if fractions:
        return Viscoelastic(law, fractions, tuple(getattr(settings, "prony_times", ())))
    return law
