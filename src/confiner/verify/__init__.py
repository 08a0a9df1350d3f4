"""Independent-code cross-checks (CalculiX)."""

from confiner.verify._calculix import (
    CalculixResult,
    ccx_available,
    run_calculix,
    write_calculix_input,
)

__all__ = ["CalculixResult", "ccx_available", "run_calculix", "write_calculix_input"]
