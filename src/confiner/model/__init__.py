"""Assembling the confiner model from a configuration and running it."""

from confiner.model._build import Model, build_model
from confiner.model._problem import EnergyParts, Problem
from confiner.model._simulate import piston_area, simulate

__all__ = ["EnergyParts", "Model", "Problem", "build_model", "piston_area", "simulate"]
