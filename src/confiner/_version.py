"""Package version (single source)."""

__version__ = "0.3.0"
