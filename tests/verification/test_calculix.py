"""Independent code: the small model in CalculiX (slow; skipped without ``ccx``).

Same mesh (quad9 -> CAX8), CalculiX's neo-Hooke (isochoric I1, (J-1)^2/D1
volumetric term: same small-strain moduli), frictionless penalty
surface-to-surface contact, a thin fixed glass block. Measured at E_cell/E_gel = 1
on the coarse small model: lambda_d 1.09311 (CalculiX) vs 1.09380 (confiner),
-0.06 %; piston force 0.3500 vs 0.3489 (+0.3 %); surface displacements agree to
~1e-3 D0 except at the pole on the axis (CalculiX 0.065 vs 0.112 down), so the
height is not compared. CalculiX took 308 s, confiner 8 s, on 2 busy cores.
"""

from __future__ import annotations

import pytest

from confiner import simulate
from confiner.verify import ccx_available, run_calculix
from tests.conftest import small_config


@pytest.mark.slow
@pytest.mark.skipif(not ccx_available(), reason="CalculiX (ccx) is not installed")
def test_calculix_agrees_at_ratio_one(tmp_path):
    config = small_config()
    ours = simulate(config)
    theirs = run_calculix(config, tmp_path)
    assert theirs.converged, theirs.message
    # Different volumetric law and contact method: agreement to 0.2 % / 1 % expected.
    assert theirs.lambda_d == pytest.approx(ours.lambda_d, rel=2e-3)
    assert theirs.piston_force == pytest.approx(ours.piston_force, rel=1e-2)
