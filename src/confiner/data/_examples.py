"""Where the shipped example files are."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

_PACKAGE = "confiner.data.examples"


def example_experiment() -> Path:
    """Path of the shipped synthetic example experiment (a measurement CSV).

    Two conditions (``control``, ``blebbistatin``), three dishes each, gels of
    5 and 15 kPa, 36 cells, one of them with ``df_um`` missing. It is
    synthetic: made by ``studies/make_example_experiment.py`` from known
    medians (800 and 400 Pa) through the shipped master curve; the JSON file
    beside it (:func:`example_experiment_description`) says how.

    Examples
    --------
    >>> example_experiment().name
    'example_experiment.csv'
    """
    return Path(str(resources.files(_PACKAGE).joinpath("example_experiment.csv")))


def example_experiment_description() -> Path:
    """Path of the JSON file that says how the example experiment was made."""
    return Path(str(resources.files(_PACKAGE).joinpath("example_experiment.json")))
