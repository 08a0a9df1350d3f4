"""The cell's contact surface is smooth: no scallops between its nodes.

The C1 master (the cell's surface) hands the gel's contact load on to its corner and
mid nodes as the quadratic edges do (1:4:1 for a uniform pressure). With confiner
<= 0.3's quartic corrections the corners took 40 % more than their share, and every
corner node inside the contact became a kink of the surface: the slope jumped by
-11 degrees on the default mesh at E_cell/E_gel = 1, and by -11.8 to -14.5 degrees on
the small model. Measured now on the small model: 0.09 to 0.45 degree inside the contact
(the kink at the contact edge, where the pressure falls to zero, is physical and left
out).
"""

from __future__ import annotations

import numpy as np


def _slope_jumps(x: np.ndarray, edges: np.ndarray) -> list[tuple[float, float]]:
    """(r, slope jump in degrees) at every node shared by two consecutive quadratic edges."""
    jumps = []
    by_start = {int(e[0]): e for e in edges}
    for e in edges:
        f = by_start.get(int(e[2]))
        if f is None:
            continue
        a, m, b = x[e]
        end = (a - 4 * m + 3 * b) / 2  # tangent of edge e at its end
        c, n, d = x[f]
        start = (-3 * c + 4 * n - d) / 2  # tangent of the next edge at its start
        sine = (end[0] * start[1] - end[1] * start[0]) / (
            np.linalg.norm(end) * np.linalg.norm(start)
        )
        jumps.append((float(x[e[2], 0]), float(np.degrees(np.arcsin(sine)))))
    return jumps


def test_cell_surface_has_no_kinks_inside_the_contact(small_model, small_result) -> None:
    mesh = small_model.mesh
    x = small_result.mesh.positions(small_result.steps[-1].u)
    radius = small_result.contact_radius
    inside = [
        (r, jump)
        for r, jump in _slope_jumps(x, np.asarray(mesh.cell_surface_edges))
        if r < 0.8 * radius
    ]
    assert len(inside) >= 4
    worst = max(abs(jump) for _, jump in inside)
    assert worst < 1.0, inside  # measured 0.45 degree; 14.5 before the fix
