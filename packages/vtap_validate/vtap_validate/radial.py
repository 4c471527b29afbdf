"""The radial packing profile of a bed: how the cylinder's wall orders the grains next to it.

A flat or curved wall makes the first layer of spheres touch it, the second nest in the first, and so on: the packing
fraction oscillates with the distance from the wall, with a period of about one diameter, and the oscillation decays
over a few diameters (Mueller 1992, Powder Technol. 72, 269). Measured exactly (vtap_engine.measure's solid volume
of a coaxial cylinder, no sampling): the solid fraction of annuli STEP_D mean diameters wide, between the floor and the
free surface less the scenario's floor and surface gaps.
"""
from __future__ import annotations

from typing import Dict, List

import numpy as np

STEP_D = 0.5  # annulus width in mean diameters: half the layering's period, so its peaks and troughs show


def annulus_packing(positions_m, radii_m, radius_m: float, *, base_z_m: float, bottom_gap_m: float, top_gap_m: float,
                    diameter_m: float, step_d: float = STEP_D) -> Dict[str, List[float]]:
    """{distance_from_wall_d: annulus midpoints from the wall in diameters, packing_fraction: their solid fraction}."""
    from vtap_engine import measure

    level = measure.free_surface_level_m(positions_m, radii_m, radius_m, base_z_m=base_z_m)
    edges = np.arange(0.0, radius_m + 1e-12, step_d * diameter_m)
    edges[-1] = radius_m  # the last annulus reaches the wall, however wide the remainder
    solid = [0.0]  # solid volume per unit height (pi omitted) inside each edge: fraction x r^2
    for r in edges[1:]:
        solid.append(measure.bulk_packing_fraction(positions_m, radii_m, radius_m, wall_gap_m=radius_m - r,
                                                   bottom_gap_m=bottom_gap_m, top_gap_m=top_gap_m,
                                                   free_surface_z_m=level, base_z_m=base_z_m) * r * r)
    phi = np.diff(solid) / np.diff(edges ** 2)
    middle = radius_m - 0.5 * (edges[1:] + edges[:-1])
    return {"distance_from_wall_d": (middle / diameter_m)[::-1].tolist(), "packing_fraction": phi[::-1].tolist()}


def radial_packing(exp) -> Dict[str, List[float]]:
    """annulus_packing of an Experiment's bed now (its floor and surface gaps); empty lists for an empty world."""
    w, m = exp.world, exp.scenario.measurement
    if not w.n_particles:
        return {"distance_from_wall_d": [], "packing_fraction": []}
    return annulus_packing(w.positions, w.radii, exp.radius_m, base_z_m=exp.container_z_m,
                           bottom_gap_m=m.bottom_exclusion_m, top_gap_m=m.surface_exclusion_m,
                           diameter_m=exp.scenario.psd.mean_diameter_m)
