"""Charts for experimentalists: abacus, gel sweep, population, master curve."""

from confiner.charts._charts import (
    DEFAULT_GELS_KPA,
    describe_curve,
    natural_order,
    plot_abacus,
    plot_curve,
    plot_gel_sweep,
    plot_population,
)

__all__ = [
    "DEFAULT_GELS_KPA",
    "describe_curve",
    "natural_order",
    "plot_abacus",
    "plot_curve",
    "plot_gel_sweep",
    "plot_population",
]
