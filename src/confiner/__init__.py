"""confiner: finite-element model of the dynamic cell confiner.

Turns gel stiffness and measured cell diameters into cell stiffness. The core is
dimensionless: lengths in initial cell diameters D0, stresses in the gel's
Young's modulus E_gel.
"""

from confiner._errors import ConfigError, ConfinerError, ConvergenceError
from confiner._version import __version__
from confiner.config import Config, load_config
from confiner.model import build_model, simulate
from confiner.results import Result

__all__ = [
    "Config",
    "ConfigError",
    "ConfinerError",
    "ConvergenceError",
    "Result",
    "__version__",
    "build_model",
    "load_config",
    "simulate",
]
