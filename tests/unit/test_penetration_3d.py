"""The 3D penetration checks: which surface into which, and what is reported but not checked."""

from __future__ import annotations

import numpy as np
import pytest

from confiner import Config
from confiner.model._build3d import build_model_3d, model_mesh_3d
from confiner.model._measure3d import deepest_penetration_3d

DEPTH = 0.01


@pytest.fixture(scope="module")
def model():  # type: ignore[no-untyped-def]
    """The smallest 3D model: the gel's bottom touches the cell's pole at rest."""
    return build_model_3d(
        Config().with_updates(
            {
                "model.kinematics": "3d",
                "mesh.preset": "coarse",
                "mesh.refinement": 0.5,
                "geometry.gel_height": 3.0,
                "geometry.gel_radius": 3.0,
            }
        )
    )


def _node_at_pole(x: np.ndarray, nodes: np.ndarray) -> int:
    on_axis = nodes[np.hypot(x[nodes, 0], x[nodes, 1]) < 1e-12]
    return int(on_axis[np.argmax(x[on_axis, 2])])


def _checks(model, x):  # type: ignore[no-untyped-def]
    mesh = model_mesh_3d(model)
    return deepest_penetration_3d(x, model.problem.contacts, mesh, model.gel_cell)


def test_at_rest_nothing_penetrates(model) -> None:  # type: ignore[no-untyped-def]
    x = model.problem.points.copy()
    pen = _checks(model, x)
    assert pen.depth < 1e-9, pen.depths
    assert max(pen.unchecked.values()) < 1e-9


def test_a_gel_node_pushed_into_the_cell_is_its_depth(model) -> None:  # type: ignore[no-untyped-def]
    """The gel's (the master's) nodes against the cell's (the slave's) faces: 2D's check
    of the master's nodes against the slave's surface."""
    x = model.problem.points.copy()
    mesh = model_mesh_3d(model)
    node = _node_at_pole(x, np.unique(mesh.faces["gel_bottom"]))
    x[node, 2] -= DEPTH
    pen = _checks(model, x)
    # The distance to the cell's coarse quad9 faces through the pole: 0.009998, their
    # nearest point not quite the pole (2e-4 relative).
    assert pen.depths["gel nodes inside the cell"] == pytest.approx(DEPTH, rel=1e-3)


def test_a_cell_node_pushed_into_the_gel_is_checked_on_the_contact_surface(
    model,  # type: ignore[no-untyped-def]
) -> None:
    """The cell's (the slave's) nodes against the gel's C1 contact surface are checked;
    against the gel's own quad9 faces they are reported, not checked."""
    x = model.problem.points.copy()
    mesh = model_mesh_3d(model)
    node = _node_at_pole(x, np.unique(mesh.faces["cell_surface"]))
    x[node, 2] += DEPTH
    pen = _checks(model, x)
    # The gel's bottom is flat at rest: its C1 surface is its quad9 faces there.
    assert pen.depths["cell nodes inside the gel's contact surface"] == pytest.approx(DEPTH)
    assert pen.unchecked["cell nodes inside the gel's quad9 faces"] == pytest.approx(DEPTH)
    assert "cell nodes inside the gel's quad9 faces" not in pen.depths
    report = pen.report()
    assert report["cell nodes inside the gel's quad9 faces (not checked)"] == pytest.approx(DEPTH)
    assert pen.depth == max(pen.depths.values())


def test_a_point_on_a_folded_surface_is_checked_against_the_nearest_side() -> None:
    """A thin slab's top (z = h, facing up) over a wider underside (z = 0, facing down),
    the way a soft cell's top lies over its flank rolled onto the glass. A point just
    above the top's edge (on a symmetry plane its projection lands a little beyond the
    plane) projects inside the underside only: the contact's rule (the most interior
    projection) takes the underside, a gap of minus the slab's height, "inside". The
    validity checks take the nearest face on which the point projects to
    NEAREST_TOLERANCE (measured in 3D at E_cell/E_gel = 0.1: gel nodes on the cell's
    top reported 0.111 D0 inside the cell before, 1.2e-3 D0 after)."""
    from confiner.contact._mortar3d import FaceSurface, surface_projection

    h = 0.1
    order = [0, 6, 8, 2, 3, 7, 5, 1, 4]  # quad9: corners counter-clockwise, mid-edges, centre

    def face(x0: float, x1: float, z: float) -> np.ndarray:
        gx, gy = np.meshgrid(np.linspace(x0, x1, 3), np.linspace(0.0, 1.0, 3), indexing="ij")
        return np.column_stack([gx.ravel(), gy.ravel(), np.full(9, z)])[order]

    top = face(0.0, 1.0, h)
    under = face(-0.5, 1.5, 0.0)[[0, 3, 2, 1, 7, 6, 5, 4, 8]]  # facing down
    x = np.concatenate([top, under])
    surface = FaceSurface(np.array([np.arange(9), 9 + np.arange(9)]))
    p = np.array([[1.0004, 0.5, h + 1e-3], [0.5, 0.5, 0.4 * h]])
    default_face, _, default_gap = surface_projection(p, x, surface)
    assert default_face[0] == 1 and default_gap[0] == pytest.approx(-(h + 1e-3), abs=1e-12)
    nearest_face, _, gap = surface_projection(p, x, surface, nearest=True)
    assert nearest_face[0] == 0 and gap[0] == pytest.approx(1e-3, abs=1e-12)
    # A point inside the slab, nearer the underside: its depth there, 0.4 h.
    assert nearest_face[1] == 1 and gap[1] == pytest.approx(-0.4 * h, abs=1e-12)
