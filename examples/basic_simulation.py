"""One forward simulation: how much wider does a cell as stiff as its gel get?

Computes at import (so the test suite can check the numbers); plotting only when run
as a script: ``python examples/basic_simulation.py``.
"""

from confiner import Config, simulate

# A soft-ish cell (E_cell = 0.5 E_gel) under the default piston travel of 0.5 D0.
# The small 10 x 10 D0 gel and a coarse mesh keep this example to a few seconds; the
# coarse preset's 1.25x refinement resolves the contact edge to the validity bound (the
# cell less than 1e-3 D0 inside the gel: 7.9e-4 here, 1.005e-3 on the plain coarse mesh).
config = Config().with_updates(
    {
        "cell.modulus_ratio": 0.5,
        "mesh.preset": "coarse",
        "mesh.refinement": 1.25,
        "geometry.gel_radius": 10.0,
        "geometry.gel_height": 10.0,
    }
)
result = simulate(config)

summary = (
    f"{result.status}: lambda_d = {result.lambda_d:.4f}, height = {result.height:.4f} D0, "
    f"V/V0 = {result.volume_ratio:.4f}, {result.newton_iterations} Newton iterations"
)

if __name__ == "__main__":
    from confiner.plots import plot_deformed

    print(summary)
    plot_deformed(result, "out/basic_simulation.png")
    print("wrote out/basic_simulation.png")
