"""A cell made of two bonded regions with two laws, composed from the public API.

A stiff cortex (the ring of cell elements on the surface, E = 5 E_gel, neo-Hooke)
around a soft interior (E = 0.2 E_gel, Mooney-Rivlin), pressed by the gel as in
``simulate``: mesh -> regions -> bodies -> contact pairs and supports -> model ->
solve. Computes at import (the test suite checks it); ``python
examples/two_region_cell.py`` prints the answer.
"""

import numpy as np

from confiner import Config
from confiner.fem import Region, SolidBody, kinematics_from_name
from confiner.materials import MooneyRivlin, NeoHooke
from confiner.model import Model, config_mesh, confiner_contacts, confiner_supports, solve

# Small gel and coarse mesh: a few seconds.
config = Config().with_updates(
    {"mesh.preset": "coarse", "geometry.gel_radius": 10.0, "geometry.gel_height": 10.0}
)
mesh = config_mesh(config)
cell = mesh.regions["cell"]
on_surface = np.isin(cell, mesh.cell_surface).sum(axis=1) >= 3  # an edge on the surface
mesh = mesh.split_region("cell", {"cortex": on_surface, "interior": ~on_surface})

kinematics = kinematics_from_name("axisymmetric")
laws = {
    "cortex": NeoHooke.from_youngs(5.0, 0.49),
    "interior": MooneyRivlin.from_youngs(0.2, 0.49, c01_fraction=0.25),
    "gel": NeoHooke.from_youngs(1.0, 0.49),
}
bodies = {
    name: SolidBody(Region(mesh.points, mesh.regions[name], name=name), kinematics, law)
    for name, law in laws.items()
}
contacts = confiner_contacts(mesh, kinematics, config.contact.penalty, stiffness=5.0)
model = Model.assemble(config, mesh, kinematics, bodies, contacts, confiner_supports(mesh))
result = solve(model)

summary = (
    f"{result.status}: lambda_d = {result.lambda_d:.4f}, height = {result.height:.4f} D0, "
    f"cortex {len(mesh.regions['cortex'])} + interior {len(mesh.regions['interior'])} elements"
)

if __name__ == "__main__":
    print(summary)
