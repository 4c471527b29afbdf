"""Measurements on a bed of spheres in a cylindrical container (exact solid volumes, no sampling).

Positions are (N, 3) arrays in metres, radii (N,) in metres; inputs are converted to contiguous float64 first.
The container's axis is vertical through axis_xy_m; heights are absolute z in the positions' frame.

- slab_solid_volumes_m3 / packing_profile: exact sphere ∩ cylinder ∩ slab volumes summed per slab.
- free_surface_level_m: the level a person reads: the mean over columns of the highest grain top in each.
- bulk_packing_fraction: solid fraction away from the wall, the floor and the surface layer.
- apparent_density_kgpm3: mass / (pi R^2 h), what the instrument reports.
- species_profiles / species_mean_heights_m / segregation_index: where each species sits;
  S = 2 (h_large - h_small) / (h_large + h_small) of volume-weighted mean heights (0 mixed, > 0 large on top).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from . import _core

__all__ = [
    "sphere_slab_volume", "sphere_cylinder_slab_volume", "disc_intersection_area",
    "slab_solid_volumes_m3", "packing_profile", "free_surface_level_m", "bulk_packing_fraction",
    "apparent_density_kgpm3", "species_profiles", "species_mean_heights_m", "segregation_index",
]

sphere_slab_volume = _core.sphere_slab_volume
sphere_cylinder_slab_volume = _core.sphere_cylinder_slab_volume
disc_intersection_area = _core.disc_intersection_area

ArrayLike = Sequence | np.ndarray


def _grains(positions_m: ArrayLike, radii_m: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    xyz = np.ascontiguousarray(np.asarray(positions_m, dtype=np.float64))
    r = np.ascontiguousarray(np.asarray(radii_m, dtype=np.float64))
    if xyz.ndim == 1 and xyz.size == 0:
        xyz = xyz.reshape(0, 3)
    return xyz, r


def _species(species: ArrayLike) -> np.ndarray:
    s = np.asarray(species)
    if s.size and not np.issubdtype(s.dtype, np.integer):
        raise ValueError(f"species: dtype {s.dtype}; allowed: integers")
    return np.ascontiguousarray(s, dtype=np.int32)


def _axis(axis_xy_m: Sequence[float]) -> tuple[float, float]:
    a = np.asarray(axis_xy_m, dtype=np.float64)
    if a.shape != (2,):
        raise ValueError(f"axis_xy_m = {axis_xy_m!r}; allowed: (x, y) in metres")
    return float(a[0]), float(a[1])


def _edges(z_edges_m: ArrayLike) -> list[float]:
    e = np.asarray(z_edges_m, dtype=np.float64)
    if e.ndim != 1:
        raise ValueError(f"z_edges_m: shape {e.shape}; allowed: (K + 1,) increasing heights")
    return [float(v) for v in e]


def slab_solid_volumes_m3(positions_m: ArrayLike, radii_m: ArrayLike, z_edges_m: ArrayLike, radius_m: float,
                          axis_xy_m: Sequence[float] = (0.0, 0.0)) -> np.ndarray:
    """Exact solid volume (m^3) of the grains inside the cylinder in each slab [z_edges_m[k], z_edges_m[k+1]]."""
    xyz, r = _grains(positions_m, radii_m)
    ax, ay = _axis(axis_xy_m)
    return _core.slab_solid_volumes_m3(xyz, r, _edges(z_edges_m), float(radius_m), ax, ay)


def packing_profile(positions_m: ArrayLike, radii_m: ArrayLike, z_edges_m: ArrayLike, radius_m: float,
                    axis_xy_m: Sequence[float] = (0.0, 0.0)) -> np.ndarray:
    """Packing fraction per slab: solid volume / (pi radius_m^2 dz)."""
    xyz, r = _grains(positions_m, radii_m)
    ax, ay = _axis(axis_xy_m)
    return _core.packing_profile(xyz, r, _edges(z_edges_m), float(radius_m), ax, ay)


def free_surface_level_m(positions_m: ArrayLike, radii_m: ArrayLike, radius_m: float,
                         axis_xy_m: Sequence[float] = (0.0, 0.0), base_z_m: float = 0.0,
                         column_width_m: float = 0.0, wall_exclusion_m: float = 0.0) -> float:
    """Free-surface level (absolute z, m), what a person reads on a graduated cylinder: the cross-section is cut into
    square columns (column_width_m, 0 = the median grain diameter); each column reads the highest grain top z + r
    among the grains whose disc overlaps it (base_z_m where the floor shows); the level is the mean over the columns
    centred within radius_m - wall_exclusion_m. A flat lattice bed reads its top-layer centres + r exactly; a tilted
    plane reads its height on the axis (plus at most slope * (column width / 2 + r)); one grain sticking up moves it
    by only its share of the columns."""
    xyz, r = _grains(positions_m, radii_m)
    ax, ay = _axis(axis_xy_m)
    return float(_core.free_surface_level_m(xyz, r, float(radius_m), ax, ay, float(base_z_m),
                                            float(column_width_m), float(wall_exclusion_m)))


def bulk_packing_fraction(positions_m: ArrayLike, radii_m: ArrayLike, radius_m: float, *, wall_gap_m: float,
                          bottom_gap_m: float, top_gap_m: float, free_surface_z_m: float | None = None,
                          axis_xy_m: Sequence[float] = (0.0, 0.0), base_z_m: float = 0.0) -> float:
    """Exact solid fraction of {distance to axis <= radius_m - wall_gap_m,
    base_z_m + bottom_gap_m <= z <= free_surface_z_m - top_gap_m}. free_surface_z_m None: free_surface_level_m."""
    xyz, r = _grains(positions_m, radii_m)
    ax, ay = _axis(axis_xy_m)
    if free_surface_z_m is None:
        free_surface_z_m = free_surface_level_m(xyz, r, radius_m, axis_xy_m, base_z_m)
    return float(_core.bulk_packing_fraction(xyz, r, float(radius_m), ax, ay, float(base_z_m),
                                             float(free_surface_z_m), float(wall_gap_m), float(bottom_gap_m),
                                             float(top_gap_m)))


def apparent_density_kgpm3(mass_kg: float, radius_m: float, fill_height_m: float) -> float:
    """Apparent (instrument) density mass_kg / (pi radius_m^2 fill_height_m), fill_height_m = level above floor."""
    return float(_core.apparent_density_kgpm3(float(mass_kg), float(radius_m), float(fill_height_m)))


def species_profiles(positions_m: ArrayLike, radii_m: ArrayLike, species: ArrayLike, z_edges_m: ArrayLike,
                     radius_m: float, axis_xy_m: Sequence[float] = (0.0, 0.0),
                     num_species: int | None = None) -> np.ndarray:
    """Exact solid volume (m^3) of each species in each slab, shape (num_species, slabs).
    num_species None: max(species) + 1."""
    xyz, r = _grains(positions_m, radii_m)
    s = _species(species)
    if num_species is None:
        num_species = int(s.max()) + 1 if s.size else 1
    ax, ay = _axis(axis_xy_m)
    return _core.species_profiles_m3(xyz, r, s, int(num_species), _edges(z_edges_m), float(radius_m), ax, ay)


def species_mean_heights_m(positions_m: ArrayLike, radii_m: ArrayLike, species: ArrayLike,
                           num_species: int | None = None, base_z_m: float = 0.0) -> np.ndarray:
    """Volume-weighted mean centre height above base_z_m of each species (m); NaN for an absent species."""
    xyz, r = _grains(positions_m, radii_m)
    s = _species(species)
    if num_species is None:
        num_species = int(s.max()) + 1 if s.size else 1
    return _core.species_mean_heights_m(xyz, r, s, int(num_species), float(base_z_m))


def segregation_index(positions_m: ArrayLike, radii_m: ArrayLike, species: ArrayLike, small_species: int = 0,
                      large_species: int = 1, base_z_m: float = 0.0) -> float:
    """S = 2 (h_large - h_small) / (h_large + h_small) with h the volume-weighted mean centre height above base_z_m
    of each species: 0 for a mix, > 0 when the large grains rise (Brazil-nut effect), < 0 when they sink; |S| <= 2."""
    xyz, r = _grains(positions_m, radii_m)
    return float(_core.segregation_index(xyz, r, _species(species), int(small_species), int(large_species),
                                         float(base_z_m)))
