"""The Prony-series keys of the cell and gel sections (``prony_fractions``,
``prony_times``): a viscoelastic law (:class:`confiner.materials.Viscoelastic`)."""

from __future__ import annotations

import math
from typing import Any

from confiner._errors import ConfigError

#: Largest accepted relaxation time tau_i / t_s (beyond it a term is elastic for any
#: program a solve can step through).
MAX_PRONY_TIME = 1e12


def _numbers(key: str, value: Any) -> tuple[float, ...]:
    """A TOML list (possibly empty, or one number) of numbers as a tuple of floats."""
    items = [value] if isinstance(value, int | float) and not isinstance(value, bool) else value
    if not isinstance(items, list | tuple) or any(
        isinstance(v, bool) or not isinstance(v, int | float) for v in items
    ):
        raise ConfigError(
            f"{key} must be a list of numbers, got {value!r} "
            f'(TOML: {key.split(".")[1]} = [0.5]; --set "{key}=[0.5]"; [] for none)'
        )
    return tuple(float(v) for v in items)


def check_prony(section: Any, name: str) -> None:
    """Validate (and store as tuples) ``name.prony_fractions`` and ``name.prony_times``."""
    fractions = _numbers(f"{name}.prony_fractions", section.prony_fractions)
    times = _numbers(f"{name}.prony_times", section.prony_times)
    object.__setattr__(section, "prony_fractions", fractions)
    object.__setattr__(section, "prony_times", times)
    if len(fractions) != len(times):
        raise ConfigError(
            f"{name}.prony_fractions = {list(fractions)!r} has {len(fractions)} entries but "
            f"{name}.prony_times has {len(times)}; give one relaxation time per fraction"
        )
    if any(not 0.0 < g < 1.0 for g in fractions) or not sum(fractions) < 1.0:
        raise ConfigError(
            f"{name}.prony_fractions = {list(fractions)!r}: each fraction g_i of the "
            "instantaneous shear modulus must be in (0, 1) and their sum < 1 (the relaxed "
            "share 1 - sum g_i must stay positive)"
        )
    if any(not (0.0 < t <= MAX_PRONY_TIME and math.isfinite(t)) for t in times):
        raise ConfigError(
            f"{name}.prony_times = {list(times)!r}: each relaxation time tau_i / t_s must "
            f"be in (0, {MAX_PRONY_TIME:g}]"
        )
    if fractions and section.formulation == "mixed":
        raise ConfigError(
            f"{name}.prony_fractions = {list(fractions)!r} needs {name}.formulation = "
            "'displacement' (the mixed formulation takes no history-dependent law); "
            f"set {name}.formulation = 'displacement' or {name}.prony_fractions = []"
        )


def check_prony_load(config: Any) -> None:
    """A viscoelastic law follows a travel program in time, not a pressure target."""
    if config.load.mode != "pressure":
        return
    for name in ("cell", "gel"):
        fractions = getattr(config, name).prony_fractions
        if fractions:
            raise ConfigError(
                f"{name}.prony_fractions = {list(fractions)!r} with load.mode = 'pressure': "
                "a pressure target is a search over static solves, which a viscoelastic "
                "law has no answer for; use load.mode = 'displacement' or "
                f"{name}.prony_fractions = []"
            )
