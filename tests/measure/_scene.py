"""The synthetic before/after scene of the acceptance tests (known diameters in px)."""

from __future__ import annotations

from confiner.measure import SyntheticCell, synthetic_image

SHAPE = (280, 320)
PIXEL_UM = 0.1
DRIFT = (5.0, -3.0)  # after - before (px, x, y)
BLUR_PX = 2.0

#: name -> (before cell, widening lambda_d); the touching pair stays tangent when widened.
BEFORE = {
    "disc": (SyntheticCell(60, 60, 20), 1.20),
    "ellipse": (SyntheticCell(170, 70, 26, 16, 0.5), 1.15),
    "disc34": (SyntheticCell(255, 150, 17), 1.25),
    "small30": (SyntheticCell(200, 232, 15), 1.10),
    "pair_left": (SyntheticCell(80, 190, 18), 1.15),
    "pair_right": (SyntheticCell(116, 190, 18), 1.15),
    "border": (SyntheticCell(305, 235, 20), 1.20),
}


def after_cells() -> dict[str, SyntheticCell]:
    """The widened, drifted cells (the pair's centres move apart to stay tangent)."""
    out = {}
    for name, (cell, lam) in BEFORE.items():
        dx, dy = DRIFT
        if name == "pair_left":
            dx -= 18 * (lam - 1)
        elif name == "pair_right":
            dx += 18 * (lam - 1)
        out[name] = cell.shifted(dx, dy, lam)
    return out


def images(noise: float = 0.02, illumination: float = 0.4, blur_px: float = BLUR_PX):
    """The before and after images (float, background 0.2, cells 0.8)."""
    kw = {"blur_px": blur_px, "noise": noise, "illumination": illumination}
    before = synthetic_image([c for c, _ in BEFORE.values()], SHAPE, seed=1, **kw)
    after = synthetic_image(list(after_cells().values()), SHAPE, seed=2, **kw)
    return before, after
