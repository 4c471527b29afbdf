"""Place grains without overlap in a region (random sequential addition): the loose cloud a pour starts from.

Largest grains are placed first, each at uniformly random positions until it overlaps nothing (a hash grid keeps
that fast for very polydisperse mixes; 1e5 grains take well under a second). Random insertion of equal spheres jams
near a packing fraction of 0.38 and is slow well before; ask for about 0.25 (region_height_for does).

    >>> from vtap_engine import insertion
    >>> h = insertion.region_height_for(radii, radius_m=0.018)
    >>> xyz = insertion.place_without_overlap(radii, insertion.CylinderRegion(0.018, 0.0, h), seed=3)
    >>> order = insertion.spatial_order(xyz)          # number the grains along a space-filling curve
    >>> w.add_spheres(xyz[order], radii[order], material=m)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from . import _core

__all__ = ["CylinderRegion", "BoxRegion", "place_without_overlap", "region_height_for", "spatial_order"]


@dataclass(frozen=True)
class CylinderRegion:
    """Vertical cylinder around the z axis (x = y = 0), grains fully inside."""

    radius_m: float
    z_min_m: float
    z_max_m: float


@dataclass(frozen=True)
class BoxRegion:
    """Axis-aligned box [lo_m, hi_m], grains fully inside."""

    lo_m: Sequence[float]
    hi_m: Sequence[float]


def _radii(radii_m: Sequence[float] | np.ndarray) -> np.ndarray:
    r = np.ascontiguousarray(np.asarray(radii_m, dtype=np.float64))
    if r.ndim != 1:
        raise ValueError(f"radii_m: shape {r.shape}; allowed: (N,)")
    return r


def _vec3(name: str, v: Sequence[float]) -> tuple[float, float, float]:
    a = np.asarray(v, dtype=np.float64)
    if a.shape != (3,):
        raise ValueError(f"{name} = {v!r}; allowed: three coordinates (m)")
    return (float(a[0]), float(a[1]), float(a[2]))


def place_without_overlap(radii_m: Sequence[float] | np.ndarray, region: CylinderRegion | BoxRegion, seed: int = 0,
                          min_gap_m: float = 0.0, max_attempts_per_grain: int = 20000) -> np.ndarray:
    """Centres (N, 3) in metres, in the order of radii_m, of grains that overlap neither each other nor the region's
    boundary (surface gaps at least min_gap_m between grains).

    Raises ValueError for bad input or a fill that needs a packing fraction above 0.5 of the region (checked up
    front), RuntimeError when a grain cannot be placed after max_attempts_per_grain trials (make the region taller).
    """
    r = _radii(radii_m)
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= seed < 2**64:
        raise ValueError(f"seed = {seed!r}; allowed: an integer in [0, 2**64)")
    if isinstance(region, CylinderRegion):
        return _core.place_without_overlap_cylinder(r, float(region.radius_m), float(region.z_min_m),
                                                    float(region.z_max_m), int(seed), float(min_gap_m),
                                                    int(max_attempts_per_grain))
    if isinstance(region, BoxRegion):
        return _core.place_without_overlap_box(r, _vec3("region.lo_m", region.lo_m), _vec3("region.hi_m", region.hi_m),
                                               int(seed), float(min_gap_m), int(max_attempts_per_grain))
    raise ValueError(f"region = {region!r}; allowed: insertion.CylinderRegion or insertion.BoxRegion")


def region_height_for(radii_m: Sequence[float] | np.ndarray, radius_m: float, packing_fraction: float = 0.25) -> float:
    """Height (m) of a cylinder of radius radius_m holding these grains at packing_fraction, plus one largest
    diameter (so the biggest grains fit fully inside): the column a pour needs. packing_fraction in (0, 0.5]."""
    return float(_core.region_height_for_m(_radii(radii_m), float(radius_m), float(packing_fraction)))


_MORTON_BITS = 21  # per axis: 3 x 21 bits fill a uint64 key; 2**21 cells per axis resolve 1e7 grains easily


def _spread_bits(v: np.ndarray) -> np.ndarray:
    """The low 21 bits of v moved to every third bit position (the Morton interleave, vectorised)."""
    v = v & np.uint64(0x1FFFFF)
    for shift, mask in ((32, 0x1F00000000FFFF), (16, 0x1F0000FF0000FF), (8, 0x100F00F00F00F00F),
                        (4, 0x10C30C30C30C30C3), (2, 0x1249249249249249)):
        v = (v | (v << np.uint64(shift))) & np.uint64(mask)
    return v


def spatial_order(positions_m: Sequence[Sequence[float]] | np.ndarray) -> np.ndarray:
    """The permutation that numbers points along a Morton (Z-order) curve over their bounding box.

    Grains that are neighbours in space then sit near each other in the engine's arrays, so the contact loop reads
    memory that is already in cache once a bed outgrows the cache (LAMMPS and LIGGGHTS sort their atoms spatially
    for the same reason; docs/performance.md has the measured effect). Apply it to every per-grain
    array before add_spheres; a freshly sampled PSD has no meaningful order, so nothing is lost. Deterministic
    (ties keep their input order)."""
    xyz = np.asarray(positions_m, dtype=np.float64)
    if xyz.ndim != 2 or xyz.shape[1] != 3:
        raise ValueError(f"positions_m has shape {xyz.shape}; allowed: (N, 3)")
    if xyz.shape[0] == 0:
        return np.zeros(0, dtype=np.int64)
    if not np.all(np.isfinite(xyz)):
        raise ValueError("positions_m has non-finite entries; allowed: finite coordinates")
    lo = xyz.min(axis=0)
    span = float((xyz.max(axis=0) - lo).max())
    scale = (2**_MORTON_BITS - 1) / span if span > 0 else 0.0
    cells = np.floor((xyz - lo) * scale).astype(np.uint64)
    key = _spread_bits(cells[:, 0]) | (_spread_bits(cells[:, 1]) << np.uint64(1)) | \
        (_spread_bits(cells[:, 2]) << np.uint64(2))
    return np.argsort(key, kind="stable")
