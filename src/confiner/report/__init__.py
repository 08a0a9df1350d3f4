"""The HTML report: one self-contained page per identification."""

from confiner.report._build import build_report
from confiner.report._results import read_results, sidecar_path

__all__ = ["build_report", "read_results", "sidecar_path"]
