"""The live progress bar of a sweep (tqdm, on stderr)."""

from __future__ import annotations

import sys
from typing import Any


class Progress:
    """Points done of the total, failures and ETA; off when ``enabled`` is False.

    Points found in the store count as done from the start; the ETA is tqdm's,
    from the rate of the points computed in this run.

    Parameters
    ----------
    total : int
        Points of the sweep.
    done : int
        Points already in the store.
    enabled : bool
        Draw the bar (``--quiet`` turns it off).
    label : str
        The bar's description.
    dashboard : str, optional
        The Dask dashboard's address, printed above the bar.
    """

    def __init__(
        self,
        total: int,
        done: int = 0,
        *,
        enabled: bool = True,
        label: str = "sweep",
        dashboard: str | None = None,
    ) -> None:
        self.failures = 0
        self.bar: Any = None
        if not enabled:
            return
        from tqdm import tqdm

        tqdm.monitor_interval = 0  # no monitor thread (worker processes are forked)
        if dashboard:
            print(f"{label}: Dask dashboard at {dashboard}", file=sys.stderr, flush=True)
        self.bar = tqdm(
            total=total, initial=done, desc=label, unit="point", file=sys.stderr, smoothing=0.1
        )
        self.bar.set_postfix(failed=0)

    def update(self, row: dict[str, Any]) -> None:
        """Count one finished point (a failure unless its status is ``"converged"``)."""
        if row.get("status") != "converged":
            self.failures += 1
        if self.bar is not None:
            self.bar.set_postfix(failed=self.failures, refresh=False)
            self.bar.update(1)

    def close(self) -> None:
        """Finish the bar's line."""
        if self.bar is not None:
            self.bar.close()
