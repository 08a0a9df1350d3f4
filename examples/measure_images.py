"""From micrographs to stiffness: measure a synthetic before/after pair, then identify.

Runs at import (the test suite checks it): a synthetic pair with known diameters
(blur, noise, uneven illumination, a touching pair, a border cell, 5 px drift) is
measured and the table identified with the shipped master curve. Run as a script,
``python examples/measure_images.py`` writes the overlay of the confined frame to
docs/img/measure_overlay.png (the figure of docs/measuring_images.md).
"""

import pandas as pd

from confiner.identify import identify_frame
from confiner.measure import (
    MeasureOptions,
    SyntheticCell,
    as_micrograph,
    measure_pair,
    synthetic_image,
)

PIXEL_UM = 0.4  # µm per pixel (a 20x objective): cells of 14-19 µm
E_GEL_KPA = 5.0
DRIFT = (5.0, -3.0)  # stage drift between the frames (px)

# Cells (px) and how much each widens under the gel; the pair stays tangent.
CELLS = [
    (SyntheticCell(55, 55, 20), 1.20),
    (SyntheticCell(160, 60, 24, 17, 0.5), 1.15),
    (SyntheticCell(60, 150, 17), 1.30),
    (SyntheticCell(96, 150, 17), 1.30),
    (SyntheticCell(232, 150, 20), 1.20),  # cut by the right edge
]
_pair_dx = {2: -17 * 0.30, 3: +17 * 0.30}
BEFORE = [c for c, _ in CELLS]
AFTER = [
    c.shifted(DRIFT[0] + _pair_dx.get(k, 0.0), DRIFT[1], lam) for k, (c, lam) in enumerate(CELLS)
]

_kw = {"blur_px": 2.0, "noise": 0.02, "illumination": 0.4}
before = as_micrograph(synthetic_image(BEFORE, (200, 240), seed=1, **_kw), PIXEL_UM)
after = as_micrograph(synthetic_image(AFTER, (200, 240), seed=2, **_kw), PIXEL_UM)

measured = measure_pair(before, after)
table = pd.DataFrame(measured.rows).assign(e_gel_kpa=E_GEL_KPA)
results = identify_frame(table)  # the measured table is identify's input as it is

# The oval cell (2, aspect 1.4) is flagged ``elongated``: read by one diameter, as a
# round cell, its widening misses the elongation's correction. Measured by its axes,
# identify reads it through the area-equivalent diameter with that correction.
by_axes = measure_pair(before, after, MeasureOptions(diameter="axes"))
axes_results = identify_frame(pd.DataFrame(by_axes.rows).assign(e_gel_kpa=E_GEL_KPA))

if __name__ == "__main__":
    from pathlib import Path

    from confiner.measure import overlay_figure

    columns = ["cell_id", "d0_um", "df_um", "sigma_d_um", "measure_flag", "e_cell_pa", "status"]
    print(results[columns].to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    columns = ["cell_id", "d0_um", "lambda_d", "elongation_factor", "e_cell_pa", "status"]
    print(axes_results[columns].to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    out = Path(__file__).resolve().parents[1] / "docs" / "img" / "measure_overlay.png"
    out.parent.mkdir(parents=True, exist_ok=True)
    overlay_figure(measured.frames[1], width_in=4.0).savefig(out, dpi=80)
    print(f"wrote {out}")
