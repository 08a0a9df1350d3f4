"""Plots of results."""

from confiner.plots._deformed import plot_deformed

__all__ = ["plot_deformed"]
