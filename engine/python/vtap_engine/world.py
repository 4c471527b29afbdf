"""The friendly layer of the World: PSD insertion, settling, and a load() that returns this class.

The engine itself is vtap_engine._core.World (C++); this subclass only adds conveniences written in Python.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _core
from . import insertion as _insertion

__all__ = ["World", "SettleError"]

_SEED_MIX = 0x9E3779B97F4A7C15  # golden-ratio increment: a second, independent-looking seed from the first


class SettleError(RuntimeError):
    """settle() reached max_time_s with the kinetic energy per grain still above the threshold."""


class World(_core.World):
    """A DEM world (see vtap_engine._core.World for the engine API and units)."""

    @classmethod
    def load(cls, path: str) -> "World":
        """A world restored from a checkpoint written by save(path); continuing it gives bit-identical results."""
        w = cls.__new__(cls)
        _core.World.__init__(w)
        w._load_into(str(path))
        return w

    def insert_psd(self, spec: Any, count: int | None = None, mass_kg: float | None = None, *, material: int,
                   region: _insertion.CylinderRegion | _insertion.BoxRegion, species: int | str = 0,
                   seed: int | None = None, min_gap_m: float = 0.0, per_class: bool = False) -> np.ndarray:
        """Sample grains from a size distribution and place them without overlap in `region`.

        spec: a vtap_engine.psd distribution; give exactly one of count or mass_kg (mass at the material's density).
        species: an int for every grain, or "classes" to use the distribution's class (mode) index per grain.
        per_class: each class drawn to its own share (psd.Distribution.sample_diameters_m) instead of from the mix.
        seed: None draws seeds from the world's RNG (reproducible for a given World seed, and saved in checkpoints).
        Returns the indices (int64) of the new grains.
        """
        if seed is None:
            sample_seed = int(self._draw_seed())
            place_seed = int(self._draw_seed())
        else:
            if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= seed < 2**64:
                raise ValueError(f"seed = {seed!r}; allowed: None or an integer in [0, 2**64)")
            sample_seed = int(seed)
            place_seed = (int(seed) * _SEED_MIX + 1) % 2**64
        density = self.material(material)["density_kgpm3"]
        by_class = isinstance(species, str)
        if by_class and species != "classes":
            raise ValueError(f"species = {species!r}; allowed: an int or 'classes'")
        if count is not None:
            drawn = spec.sample_diameters_m(count=count, seed=sample_seed, return_classes=True, per_class=per_class)
        else:
            drawn = spec.sample_diameters_m(mass_kg=mass_kg, density_kgpm3=density, seed=sample_seed,
                                            return_classes=True, per_class=per_class)
        diameters, classes = drawn
        radii = 0.5 * np.asarray(diameters, dtype=np.float64)
        if radii.size == 0:
            return np.zeros(0, dtype=np.int64)
        positions = _insertion.place_without_overlap(radii, region, seed=place_seed, min_gap_m=min_gap_m)
        order = _insertion.spatial_order(positions)  # neighbours in space become neighbours in memory
        radii, positions, classes = radii[order], positions[order], np.asarray(classes)[order]
        if not by_class:
            return self.add_spheres(positions, radii, material=material, species=int(species))
        indices = []
        for c in np.unique(classes):
            sel = classes == c
            indices.append(self.add_spheres(positions[sel], radii[sel], material=material, species=int(c)))
        return np.concatenate(indices)

    def settle(self, max_kinetic_energy_per_grain_j: float, max_time_s: float,
               check_every_steps: int = 1000) -> float:
        """Step until the kinetic energy per grain (translational + rotational) is below the threshold, checking
        every check_every_steps steps. Returns the simulated time it took (s); raises SettleError if max_time_s of
        simulated time passes first (the world is left where it got to)."""
        if not (max_kinetic_energy_per_grain_j > 0 and np.isfinite(max_kinetic_energy_per_grain_j)):
            raise ValueError(f"max_kinetic_energy_per_grain_j = {max_kinetic_energy_per_grain_j!r}; allowed: > 0")
        if not (max_time_s > 0 and np.isfinite(max_time_s)):
            raise ValueError(f"max_time_s = {max_time_s!r}; allowed: > 0")
        if isinstance(check_every_steps, bool) or not isinstance(check_every_steps, (int, np.integer)) \
                or check_every_steps < 1:
            raise ValueError(f"check_every_steps = {check_every_steps!r}; allowed: an integer >= 1")
        if self.n_particles == 0:
            raise ValueError("settle: n_particles = 0; add grains first")
        start = self.time_s
        while True:
            self.step(int(check_every_steps))
            per_grain = self.kinetic_energy_j() / self.n_particles
            if per_grain < max_kinetic_energy_per_grain_j:
                return self.time_s - start
            if self.time_s - start >= max_time_s:
                raise SettleError(
                    f"not settled after {self.time_s - start:.6g} s (max_time_s = {max_time_s}): kinetic energy per "
                    f"grain {per_grain:.3e} J, threshold {max_kinetic_energy_per_grain_j:.3e} J")

    def sort_spatially(self) -> np.ndarray:
        """Renumber the grains along a space-filling curve (insertion.spatial_order of the current positions) and
        return the order: new grain k is old grain order[k]. insert_psd numbers new grains so; a pour mixes them,
        and a bed whose touching grains lie far apart in memory steps slower (cache misses) and scales worse on
        several threads (pairs crossing the threads' blocks). The state moves with the grains (see reorder)."""
        order = _insertion.spatial_order(np.asarray(self.positions))
        self.reorder(order)
        return order

    def __repr__(self) -> str:
        return (f"<vtap_engine.World {self.contact_model} n_particles={self.n_particles} walls={self.n_walls} "
                f"t={self.time_s:.6g} s dt={self.dt_s:.3g} s>")
