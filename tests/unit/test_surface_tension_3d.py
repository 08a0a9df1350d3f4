"""The 3D surface tension (:class:`confiner.fem._surface_tension_3d.SurfaceTension3D`):
its area on a sphere, and its gradient and Hessian against finite differences."""

from __future__ import annotations

import numpy as np
import pytest

from confiner.fem._surface_tension_3d import SurfaceTension3D
from confiner.mesh import MeshSpec3D, build_confiner_mesh_3d

R = 0.5


def _quarter(core: int = 2, shell: int = 2):  # type: ignore[no-untyped-def]
    spec = MeshSpec3D(cell_core=core, cell_shell=shell, gel_size=0.5)
    return build_confiner_mesh_3d(spec, gel_height=1.0, gel_half_width=1.0)


def test_the_area_of_the_quarter_hemisphere_converges_to_pi_r2_over_2(record) -> None:  # type: ignore[no-untyped-def]
    """The quad9 faces interpolate the sphere; the area's error falls with the faces'
    size at the interpolation's order or faster (measured ratios printed in the record)."""
    errors = []
    for core, shell in ((1, 1), (2, 2), (4, 4)):
        mesh = _quarter(core, shell)
        term = SurfaceTension3D(mesh.points, mesh.faces["cell_surface"], 1.0)
        area = term.area(np.zeros(3 * mesh.n_points))
        assert term.energy(np.zeros(3 * mesh.n_points)) == pytest.approx(area)
        errors.append(abs(area / (np.pi * R * R / 2) - 1))
    record("3D surface tension: the quarter hemisphere's area",
           ", ".join(f"{e:.1e}" for e in errors), "pi R^2 / 2", "falls >= 8x per halving",
           "quad9 faces on the sphere")  # fmt: skip
    assert errors[2] < 1e-5
    assert errors[0] / errors[1] > 8 and errors[1] / errors[2] > 8


def test_gradient_and_hessian_match_finite_differences() -> None:
    """A distorted state (random displacements of 5 % D0): the gradient against central
    differences of the energy, the Hessian against central differences of the gradient,
    both to 1e-7 relative; the Hessian is symmetric; the convex one is PSD."""
    mesh = _quarter(1, 1)
    term = SurfaceTension3D(mesh.points, mesh.faces["cell_surface"], 0.3)
    rng = np.random.default_rng(3)
    u = 0.05 * rng.standard_normal(3 * mesh.n_points)
    g = term.gradient(u)
    dofs = np.unique(term.dofs)
    h = 1e-6

    def unit(k: int) -> np.ndarray:
        return np.eye(1, len(u), k)[0]

    fd = np.array([(term.energy(u + h * unit(k)) - term.energy(u - h * unit(k))) / (2 * h)
                   for k in dofs])  # fmt: skip
    assert np.allclose(g[dofs], fd, rtol=1e-7, atol=1e-9 * np.abs(g).max())
    H = term.hessian(u)
    dense = np.zeros((len(u), len(u)))
    for d, block in zip(H.dofs, H.blocks, strict=True):
        dense[np.ix_(d, d)] += block
    assert np.allclose(dense, dense.T, atol=1e-12)
    picks = dofs[:: max(1, len(dofs) // 40)]
    for k in picks:
        e = unit(k)
        column = (term.gradient(u + h * e) - term.gradient(u - h * e)) / (2 * h)
        assert np.allclose(dense[:, k], column, rtol=1e-6, atol=1e-7 * np.abs(dense).max())
    convex = term.hessian(u, convex=True).blocks
    assert np.linalg.eigvalsh(convex).min() > -1e-12 * np.abs(convex).max()


def test_a_negative_tension_is_refused() -> None:
    mesh = _quarter(1, 1)
    with pytest.raises(ValueError, match="the tension must be >= 0"):
        SurfaceTension3D(mesh.points, mesh.faces["cell_surface"], -1.0)
