"""Reading configurations from TOML files and ``key=value`` strings."""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from confiner._errors import ConfigError
from confiner.config._schema import Config


def load_config(path: str | Path) -> Config:
    """Read and validate a TOML configuration file."""
    path = Path(path)
    try:
        with path.open("rb") as fh:
            data = tomllib.load(fh)
    except FileNotFoundError:
        raise ConfigError(f"configuration file {str(path)!r} does not exist") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: not valid TOML: {exc}") from None
    return Config.from_dict(data)


def parse_value(text: str) -> Any:
    """Interpret a command-line value as TOML (numbers, booleans), else as a string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def parse_assignments(items: list[str]) -> dict[str, Any]:
    """Parse ``["cell.nu=0.45", ...]`` into ``{"cell.nu": 0.45}``."""
    out: dict[str, Any] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"--set expects key=value, got {item!r}")
        out[key.strip()] = parse_value(value.strip())
    return out
