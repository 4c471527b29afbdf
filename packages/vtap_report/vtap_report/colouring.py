"""Grain colours for the rerun recording: by species, by speed, or by mobility.

species   a fixed palette (tab10), species k -> colour k mod 10
speed     |v| [m/s] on the viridis map from 0 to `speed_max_mps` (one scale for the whole recording)
mobility  the paper's picture (grains still moving among immobile ones, light grey): a grain is MOBILE when its
          displacement since the previous particle frame, relative to the container (the container's own motion
          subtracted), exceeds `mobility_fraction` of its radius; or, for the first frame or when the grain set
          changed (count differs), when its speed relative to the container exceeds
          `mobility_fraction * radius / frame_period_s`. Mobile: light grey; immobile: dark slate blue.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

MODES = ("species", "speed", "mobility")

_TAB10 = np.array([[31, 119, 180], [255, 127, 14], [44, 160, 44], [214, 39, 40], [148, 103, 189],
                   [140, 86, 75], [227, 119, 194], [127, 127, 127], [188, 189, 34], [23, 190, 207]], dtype=np.uint8)
MOBILE_RGB = np.array([215, 215, 215], dtype=np.uint8)
IMMOBILE_RGB = np.array([47, 62, 96], dtype=np.uint8)

DEFAULT_MOBILITY_FRACTION = 0.05
DEFAULT_FRAME_PERIOD_S = 0.05


def species_colours(species: np.ndarray) -> np.ndarray:
    return _TAB10[np.asarray(species, dtype=np.int64) % len(_TAB10)]


def speed_colours(speed_mps: np.ndarray, speed_max_mps: float) -> np.ndarray:
    from matplotlib import colormaps

    scale = speed_max_mps if speed_max_mps > 0 else 1.0
    rgba = colormaps["viridis"](np.clip(np.asarray(speed_mps) / scale, 0.0, 1.0))
    return (rgba[:, :3] * 255).astype(np.uint8)


@dataclass
class MobilityTracker:
    """Keeps the previous frame to classify grains as mobile or immobile (see the module docstring)."""
    mobility_fraction: float = DEFAULT_MOBILITY_FRACTION
    frame_period_s: float = DEFAULT_FRAME_PERIOD_S
    _prev_xyz: Optional[np.ndarray] = None
    _prev_container_z: float = 0.0

    def mobile(self, xyz: np.ndarray, vel: Optional[np.ndarray], radius: np.ndarray, container_z_m: float,
               container_vz_mps: float = 0.0) -> np.ndarray:
        """Boolean per grain; remembers this frame for the next call."""
        threshold = self.mobility_fraction * np.asarray(radius, dtype=np.float64)
        if self._prev_xyz is not None and self._prev_xyz.shape == xyz.shape:
            d = xyz.astype(np.float64) - self._prev_xyz
            d[:, 2] -= container_z_m - self._prev_container_z
            moved = np.linalg.norm(d, axis=1) > threshold
        elif vel is not None:
            v = vel.astype(np.float64).copy()
            v[:, 2] -= container_vz_mps
            moved = np.linalg.norm(v, axis=1) * self.frame_period_s > threshold
        else:
            moved = np.zeros(xyz.shape[0], dtype=bool)
        self._prev_xyz = xyz.astype(np.float64).copy()
        self._prev_container_z = container_z_m
        return moved


def mobility_colours(mobile: np.ndarray) -> np.ndarray:
    return np.where(mobile[:, None], MOBILE_RGB[None, :], IMMOBILE_RGB[None, :]).astype(np.uint8)
