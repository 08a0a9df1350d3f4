"""Data shipped with confiner: master curves and a synthetic example experiment."""

from confiner.data._examples import example_experiment, example_experiment_description

__all__ = ["example_experiment", "example_experiment_description"]
