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

__all__ = ["CylinderRegion", "BoxRegion", "place_without_overlap", "fill_from_below", "region_height_for",
           "spatial_order"]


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


# Nearest-neighbour distance of fill_from_below's lattice over one grain diameter: 1.10 puts equal spheres at a
# packing fraction of 0.74 / 1.10**3 = 0.56 before the jitter (random loose packing is ~0.56-0.60), so a fill
# settles by a small compaction, not by a flow.
FILL_LATTICE_SPACING = 1.10


def fill_from_below(radius_m: float, count: int, region: CylinderRegion, obstacle_positions_m=None,
                    obstacle_radii_m=None, seed: int = 0, spacing: float = FILL_LATTICE_SPACING) -> np.ndarray:
    """Centres (count, 3) in metres of equal grains of radius radius_m that fill the space the obstacles leave in
    a vertical cylinder, from its base up: the sites of a face-centred cubic lattice (nearest neighbours spacing x
    one diameter apart), each moved by a random offset small enough that no two grains touch, the lowest sites that
    overlap neither an obstacle nor the region's boundary taken first (ties between the sites of one lattice layer
    broken at random). Random insertion cannot do this: it jams near a packing fraction of 0.38, so fines rained
    into the pores of a coarse bed leave them half empty and settle by flowing for a long time; a lattice fill
    reaches every pore at ~0.56 and settles by a small compaction. Deterministic for a given seed.

    Raises ValueError for bad input, or when the region holds fewer than count free sites (make it taller)."""
    r = float(radius_m)
    if not (np.isfinite(r) and r > 0):
        raise ValueError(f"radius_m = {radius_m!r}; allowed: > 0")
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 0:
        raise ValueError(f"count = {count!r}; allowed: an integer >= 0")
    if not (np.isfinite(spacing) and 1.0 < spacing <= 2.0):
        raise ValueError(f"spacing = {spacing!r}; allowed: (1, 2] (nearest-neighbour distance / diameter)")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= seed < 2**64:
        raise ValueError(f"seed = {seed!r}; allowed: an integer in [0, 2**64)")
    if not isinstance(region, CylinderRegion):
        raise ValueError(f"region = {region!r}; allowed: insertion.CylinderRegion")
    free_radius = float(region.radius_m) - r
    if not free_radius > 0 or not region.z_max_m - region.z_min_m >= 2 * r:
        raise ValueError(f"region = {region!r}; allowed: a cylinder wider and taller than one grain diameter "
                         f"({2 * r:g} m)")
    if (obstacle_positions_m is None) != (obstacle_radii_m is None):
        raise ValueError("obstacle_positions_m and obstacle_radii_m: give both or neither")
    obs_xyz = np.zeros((0, 3)) if obstacle_positions_m is None else np.asarray(obstacle_positions_m, dtype=np.float64)
    obs_r = np.zeros(0) if obstacle_radii_m is None else _radii(obstacle_radii_m)
    if obs_xyz.ndim != 2 or obs_xyz.shape[1] != 3 or obs_xyz.shape[0] != obs_r.shape[0]:
        raise ValueError(f"obstacle_positions_m has shape {obs_xyz.shape} for {obs_r.shape[0]} obstacle radii; "
                         "allowed: (M, 3) with M = len(obstacle_radii_m)")
    if count == 0:
        return np.zeros((0, 3))

    rng = np.random.default_rng(int(seed))
    cube = 2.0 * r * spacing * np.sqrt(2.0)  # FCC cube edge for that nearest-neighbour distance
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]]) * cube
    n_xy = int(np.ceil(2 * free_radius / cube)) + 1
    n_z = int(np.floor((region.z_max_m - region.z_min_m - 2 * r) / cube)) + 1
    origin = np.array([-free_radius, -free_radius, region.z_min_m + r])
    # site (i, j, k, b) is number ((i n_xy + j) n_z + k) 4 + b: cell indices give the sites near a point directly
    i, j, k = np.meshgrid(np.arange(n_xy), np.arange(n_xy), np.arange(n_z), indexing="ij")
    cells = np.stack([i.ravel(), j.ravel(), k.ravel()], axis=1) * cube
    sites = (cells[:, None, :] + basis[None, :, :]).reshape(-1, 3) + origin
    layer = np.round((sites[:, 2] - origin[2]) / (0.5 * cube)).astype(np.int64)
    # a uniform offset in a ball of radius r (spacing - 1): two sites are >= 2 r spacing apart, so grains never touch
    jitter = rng.normal(size=sites.shape)
    jitter *= (r * (spacing - 1.0) * rng.random(len(sites)) ** (1 / 3) / np.linalg.norm(jitter, axis=1))[:, None]
    xyz = sites + jitter
    inside = ((np.hypot(xyz[:, 0], xyz[:, 1]) <= free_radius) & (xyz[:, 2] >= region.z_min_m + r)
              & (xyz[:, 2] <= region.z_max_m - r))
    upper = np.array([n_xy, n_xy, n_z]) - 1
    for centre, obstacle_r in zip(obs_xyz, obs_r, strict=True):
        reach = obstacle_r + r  # a grain at a site closer than this to the centre overlaps the obstacle
        lo = np.clip(np.floor((centre - reach - origin) / cube).astype(np.int64) - 1, 0, upper)
        hi = np.clip(np.floor((centre + reach - origin) / cube).astype(np.int64) + 1, 0, upper)
        if np.any(centre + reach < origin) or np.any(centre - reach > origin + upper * cube + cube):
            continue
        ci, cj, ck = np.meshgrid(*(np.arange(lo[d], hi[d] + 1) for d in range(3)), indexing="ij")
        near = (((ci.ravel() * n_xy + cj.ravel()) * n_z + ck.ravel())[:, None] * 4 + np.arange(4)).ravel()
        hit = near[np.einsum("ij,ij->i", xyz[near] - centre, xyz[near] - centre) < reach * reach]
        inside[hit] = False
    free = np.flatnonzero(inside)
    if len(free) < count:
        raise ValueError(f"count = {count}; allowed: at most {len(free)} grains of radius {r:g} m fit in {region!r} "
                         "around the obstacles (make the region taller)")
    chosen = free[np.lexsort((rng.random(len(free)), layer[free]))[:count]]
    return xyz[np.sort(chosen)]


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
