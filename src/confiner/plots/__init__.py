"""Plots of results."""

from confiner.plots._deformed import plot_deformed
from confiner.plots._history import plot_history

__all__ = ["plot_deformed", "plot_history"]
