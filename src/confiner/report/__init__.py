"""The HTML report: one self-contained page per identification."""

from confiner.report._build import build_report

__all__ = ["build_report"]
