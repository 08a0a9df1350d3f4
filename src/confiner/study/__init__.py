"""Reproducible studies built on the public API."""

from confiner.study._seed import SEED_GELS_KPA, SEED_LAMBDAS, seed_study, seed_study_markdown

__all__ = ["SEED_GELS_KPA", "SEED_LAMBDAS", "seed_study", "seed_study_markdown"]
