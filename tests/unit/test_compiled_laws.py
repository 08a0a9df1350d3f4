"""The compiled Mooney-Rivlin and Ogden kernels give the numpy element routines' numbers.

The numpy routines evaluate the laws' ``energy``/``stress``/``tangent`` (checked
against finite differences and closed forms in tests/unit/test_material_laws.py);
the compiled ones evaluate the same formulas per Gauss point (fem/_compiled_laws).
"""

import dataclasses

import numpy as np
import pytest

from confiner.fem import Axisymmetric, PlaneStrain
from confiner.fem._compiled import compiled_kernels_available
from confiner.fem._compiled_laws import CompiledPointwiseLaw
from confiner.materials import MooneyRivlin, NeoHooke, Ogden

from .test_compiled_kernels import _both, _distorted_body

pytestmark = pytest.mark.skipif(
    not compiled_kernels_available(), reason="numba not installed (the `fast` extra)"
)

LAWS = {
    "mooney_rivlin": MooneyRivlin.from_youngs(1.0, 0.45, 0.5),
    "ogden_3_terms": Ogden.from_youngs(1.0, 0.45, (5.0, -2.0, 1.3), (0.5, 0.3, 0.2)),
    "ogden_alpha_9": Ogden.from_youngs(1.0, 0.45, (9.0,), (1.0,)),
}


@pytest.mark.parametrize("name", list(LAWS))
@pytest.mark.parametrize("kinematics", [Axisymmetric(), PlaneStrain()], ids=lambda k: k.name)
def test_compiled_laws_match_numpy_on_distorted_elements(kinematics, name) -> None:
    body, u = _distorted_body(kinematics)
    body.material = LAWS[name]
    assert isinstance(body._compiled, CompiledPointwiseLaw)
    compiled, reference = _both(body, u)
    assert 0.05 < reference["min_j"] < 0.5  # a valid, strongly distorted state
    # Same formulas in another summation order: round-off (1e-13 as for neo-Hooke).
    assert compiled["energy"] == pytest.approx(reference["energy"], rel=1e-13)
    scale_f = np.abs(reference["forces"]).max()
    assert np.abs(compiled["forces"] - reference["forces"]).max() <= 1e-13 * scale_f
    scale_k = np.abs(reference["stiffness"]).max()
    assert np.abs(compiled["stiffness"] - reference["stiffness"]).max() <= 1e-13 * scale_k
    kernels, body._compiled = body._compiled, None
    convex_numpy = body.element_stiffness(u, convex=True)
    body._compiled = kernels
    convex = body.element_stiffness(u, convex=True)
    # The PSD projection: two LAPACK eigen-decompositions of the same matrices.
    assert np.abs(convex - convex_numpy).max() <= 1e-12 * scale_k
    assert np.linalg.eigvalsh(convex).min() >= -1e-12 * scale_k


def test_the_hook_picks_the_kernels_and_a_subclass_gets_numpy() -> None:
    body, _ = _distorted_body(Axisymmetric())
    assert type(body._compiled).__name__ == "CompiledNeoHooke"

    @dataclasses.dataclass(frozen=True)
    class Stiffer(Ogden):
        pass

    law = LAWS["ogden_3_terms"]
    body.material = Stiffer(law.mu, law.alpha, law.lmbda)
    assert not body.compiled  # the subclass may change the energy: numpy path
    body.material = NeoHooke.from_youngs(1.0, 0.45)
    assert body.compiled


def test_pointwise_psd_projection_matches_lapack() -> None:
    """Cholesky test + Jacobi rotations == eigh, clip, reassemble (random 4x4, 5x5)."""
    from confiner.fem._compiled_laws import _project_psd

    rng = np.random.default_rng(11)
    for m in (4, 5):
        for _ in range(50):
            M = rng.normal(size=(m, m))
            A = M + M.T + rng.uniform(-2, 4) * np.eye(m)
            w, V = np.linalg.eigh(A)
            expected = (V * np.maximum(w, 0.0)) @ V.T
            got = A.copy()
            _project_psd(got, m, np.zeros((m, m)), np.zeros((m, m)))
            assert np.abs(got - expected).max() < 1e-13 * np.abs(A).max()
