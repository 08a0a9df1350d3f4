"""A fully commented default configuration (``confiner config template``).

Values come from the configuration classes themselves, so the template is the
defaults; the comments say what each key means and what it allows (the long
form is docs/configuration.md). A test checks that every key is described and
that the template reads back as ``Config()``.
"""

from __future__ import annotations

import dataclasses
import json
from typing import Any

from confiner.config._schema import _SECTIONS

SECTION_NOTES: dict[str, str] = {
    "geometry": "cell shape and gel size; lengths in initial cell diameters D0",
    "cell": "cell material; stresses in the gel's Young's modulus E_gel",
    "gel": "gel material",
    "model": "2D model of the 3D problem",
    "load": "what the piston does",
    "mesh": "resolution",
    "contact": "frictionless contact (augmented Lagrangian); the answer does not depend on it",
    "solver": "Newton and load stepping",
}

KEY_NOTES: dict[str, str] = {
    "geometry.cell_shape": "attached_hemisphere | suspended_sphere",
    "geometry.cell_base": "bonded | sliding (attached cell: glued to the glass or frictionless)",
    "geometry.gel_height": "gel slab height / D0, 0.1-1000 (seed: 39)",
    "geometry.gel_radius": "gel radius (plane strain: half-width) / D0, 2-1000",
    "geometry.lateral": "free | roller (gel's outer side traction-free, or u_r = 0: a symmetry "
    "plane; with a large gel_radius the laterally infinite gel)",
    "geometry.cell_spacing": "centre distance of the cells of a culture (square array) / D0, "
    "(1, 2000]; set: the unit cell, radius spacing/sqrt(pi) (plane strain spacing/2), "
    "the outer side is then a roller",
    "geometry.symmetry": "quarter | half | none (3D models: the symmetry planes x = 0 and "
    "y = 0, only y = 0, or the whole cell; the 2D models ignore it)",
    "geometry.cell_height": (
        "attached cell's height at its centre / footprint diameter D0, 0.2-0.5 "
        "(0.5: hemisphere; below: spherical cap; 3D from 0.25)"
    ),
    "geometry.cell_aspect": (
        "3D only: the attached cell's footprint aspect ratio, 1-3 (1: hemisphere; above: a "
        "half-ellipsoid, footprint area that of a D0 disc, long axis along x)"
    ),
    "geometry.neighbour_distance": (
        "3D only, with symmetry = half: centre distance / D0 of one neighbouring cell along "
        "+x, 1.2-20 (unset: an isolated cell)"
    ),
    "cell.modulus_ratio": "E_cell / E_gel, > 0 (unset: 1, or cell.E_pa / gel.E_pa)",
    "cell.nu": "Poisson's ratio, [0, 0.5)",
    "cell.E_pa": "physical cell modulus in Pa (give gel.E_pa too), > 0",
    "cell.formulation": "displacement | mixed (locking-free volumetric term for nu near 0.5)",
    "cell.material": "neo_hooke | mooney_rivlin | ogden (small-strain E and nu as given)",
    "cell.mooney_rivlin_c01_fraction": "Mooney-Rivlin C01 / (C10 + C01), [0, 0.9]",
    "cell.ogden_alpha": "Ogden exponents alpha_p, a list of non-zero numbers in [-30, 30]",
    "cell.ogden_mu_fractions": "each Ogden term's share of the shear modulus, sums to 1",
    "cell.volume_penalty": "p of (p/2) E V0 (V/V0 - 1)^2 on the cell volume, [0, 1e6], 0: off",
    "cell.prony_fractions": "viscoelastic cell: Prony fractions g_i of the instantaneous "
    "isochoric modulus, each in (0, 1), sum < 1; [] (default): elastic",
    "cell.prony_times": "relaxation times tau_i / t_s (t_s: the load program's time unit; the "
    "default ramp lasts 1 t_s), each in (0, 1e12], one per fraction",
    "cell.model": "homogeneous | cortex_shell (a cortex layer bonded around an interior; "
    "docs/cortex.md)",
    "cell.cortex_thickness": "cortex_shell: cortex thickness / D0, [0.005, 0.1] (0.013: ~190 nm "
    "on a 15 um cell, Clark et al. 2013)",
    "cell.cortex_modulus_ratio": "cortex_shell: E_cortex / E_gel, > 0 (10: a placeholder, set "
    "your own; the cortex takes cell.nu and cell.material)",
    "cell.cortex_tension": "cortex_shell: active cortical tension T / (E_gel D0), [0, 1] (0.2-1.6 "
    "mN/m: 0.003-0.02 on a 15 um cell and a 5 kPa gel)",
    "cell.interior": "cortex_shell: solid | fluid (incompressible Newtonian liquid)",
    "cell.interior_modulus_ratio": "cortex_shell, solid interior: E_interior / E_gel, > 0 "
    "(unset: the cell's modulus_ratio)",
    "cell.interior_viscosity": "cortex_shell, fluid interior: eta / (E_gel t_s), (0, 1e6] (0.04: "
    "200 Pa s, Evans & Yeung 1989, on a 5 kPa gel with t_s = 1 s)",
    "gel.nu": "Poisson's ratio, [0, 0.5)",
    "gel.E_pa": "physical gel modulus in Pa, > 0",
    "gel.formulation": "displacement | mixed",
    "gel.material": "neo_hooke | mooney_rivlin | ogden",
    "gel.mooney_rivlin_c01_fraction": "Mooney-Rivlin C01 / (C10 + C01), [0, 0.9]",
    "gel.ogden_alpha": "Ogden exponents (list)",
    "gel.ogden_mu_fractions": "Ogden shares of the shear modulus (list, sums to 1)",
    "gel.volume_penalty": "the same on the gel slab's volume, [0, 1e6], 0: off",
    "gel.prony_fractions": "viscoelastic gel: Prony fractions (list, sum < 1); []: elastic",
    "gel.prony_times": "relaxation times tau_i / t_s (list, one per fraction)",
    "model.kinematics": "axisymmetric | plane_strain | 3d (docs/3d.md; geometry.symmetry)",
    "load.mode": "displacement (piston travel) | pressure",
    "load.displacement": "piston travel / D0, (0, 2]",
    "load.pressure_ratio": "piston pressure / E_gel, (0, 10] (pressure mode)",
    "load.program": "the load in time: [[time, value], ...] pairs, times increasing (units of "
    "time_scale_s), values the travel / D0 (or P / E_gel), linear between; [0, 0] may be left "
    "out; []: a ramp over unit time",
    "load.speed": "ramp speed, value (travel / D0 or P / E_gel) per unit time, > 0; "
    "unset: the ramp takes unit time",
    "load.hold": "time held at the peak after the ramp, >= 0",
    "load.release": "true: back to 0 at the ramp's speed after the hold (displacement mode)",
    "load.rest": "time at zero load after the release, >= 0",
    "load.time_scale_s": "seconds per unit of time (program, speed, hold, rest, "
    "solver.max_time_step; viscosities are given as eta / (E_gel t_s)), > 0",
    "mesh.preset": "coarse | default | fine | seed (~1.8k, 3.2k, 10.9k, 16.4k nodes)",
    "mesh.refinement": "extra factor on element counts, 0.25-4",
    "mesh.gel_layout": "transition (coarsening 3:1 away from the cell) | tensor",
    "contact.penalty": "penalty x E/h, > 0",
    "contact.gap_tolerance": "largest contact residual at the result / D0, (0, 0.01]",
    "contact.max_augmentations": "multiplier updates at the final load, 1-1000",
    "contact.ramp_penalty": "factor on the penalty during the load ramp, (0, 1]",
    "contact.glass": (
        "edges | nodes (the glass holds points along the quadratic edges, or the nodes "
        "only as in confiner <= 0.3)"
    ),
    "contact.master_curve": (
        "quartic | consistent (the gel-cell master curve: confiner <= 0.3's, which the "
        "shipped tables use, or one that loads corners and mid nodes 1:4:1)"
    ),
    "solver.linear_solver": "auto | superlu | pardiso (auto: PARDISO if installed)",
    "solver.residual_rtol": "Newton: residual / internal-force norm, (0, 1e-3]",
    "solver.increment_atol": "Newton: last increment / D0, (0, 1e-2]",
    "solver.max_iterations": "Newton iterations per load-step attempt, 1-500",
    "solver.initial_step": "first increment as a fraction of a program segment (the load "
    "of a ramp), (0, 1]",
    "solver.min_step": "smallest increment, fraction of a segment, (0, 0.5]",
    "solver.max_step": "largest increment, fraction of a segment, (0, 1]",
    "solver.max_time_step": "largest step in time (units of load.time_scale_s), > 0; unset: "
    "steps are fractions of each program segment only",
}


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return repr(value)


def config_template() -> str:
    """The default configuration as commented TOML.

    Keys without a default value (unset) are written commented out.

    Examples
    --------
    >>> import tomllib
    >>> from confiner.config import Config
    >>> Config.from_dict(tomllib.loads(config_template())) == Config()
    True
    """
    lines = [
        "# confiner configuration: every key with its default value.",
        "# Dimensionless: lengths in initial cell diameters D0, stresses in E_gel.",
        "# Check a file with `confiner config check FILE.toml`; details in docs/configuration.md.",
    ]
    for section, cls in _SECTIONS.items():
        lines += ["", f"[{section}]  # {SECTION_NOTES[section]}"]
        for f in dataclasses.fields(cls):
            key = f"{section}.{f.name}"
            default = f.default if f.default is not dataclasses.MISSING else None
            note = KEY_NOTES[key]
            if default is None:
                lines.append(f"# {f.name} =   # {note}; unset by default")
            else:
                lines.append(f"{f.name} = {_toml_value(default)}  # {note}")
    return "\n".join(lines) + "\n"
