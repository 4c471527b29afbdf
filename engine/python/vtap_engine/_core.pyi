"""Type stub of vtap_engine._core: the World engine (helper A) plus the measurement / PSD / insertion functions
(helper D, documented in measure.py, psd.py and insertion.py). SI units throughout; every name carries its unit.

Errors: bad input raises ValueError naming the field, its value and the allowed range. World.step raises
BlowUpError (a RuntimeError) when a position, velocity or spin becomes non-finite or an overlap exceeds
max_overlap_ratio of the smaller radius; the world is then rolled back to its last good step.

numpy views: positions, velocities, ... are views of the engine's own arrays (no copy) and keep the World alive.
Adding grains reallocates those arrays: take fresh views after add_sphere / add_spheres (an old view then shows
stale memory). positions, forces, radii, masses, species and materials are read-only; velocities and
angular_velocities are writeable (edits take effect at the next step).
"""

from typing import Any

import numpy as np
import numpy.typing as npt

__version__: str

def build_info() -> dict[str, str]: ...  # versions of CGAL, Eigen, OpenMP, compiler, pybind11; march; source_digest
def hertz_damping_beta(restitution: float) -> float: ...  # Hertz-Mindlin dashpot beta for e (0 < e <= 1)
def hertz_effective_restitution(damping_beta: float) -> float: ...
def linear_damping_ratio(restitution: float) -> float: ...  # linear spring-dashpot zeta for e

class BlowUpError(RuntimeError):
    particle: int  # index of the offending grain (the lower index of an overlapping pair)
    time_s: float  # simulated time of the failed step
    value: float   # the non-finite value, or the overlap as a fraction of the smaller radius

Vec3 = tuple[float, float, float]

class World:
    def __init__(self, contact_model: str = "hertz_mindlin", gravity_mps2: Vec3 = (0.0, 0.0, -9.81), seed: int = 1,
                 threads: int = 0) -> None:
        """contact_model: "hertz_mindlin" or "linear". seed: the world's RNG (insertion seeds; saved in
        checkpoints). threads: OpenMP threads for step(), 0 = all cores; results are bit-identical for any count."""

    # ---- setup ----
    def add_material(self, *, density_kgpm3: float, youngs_modulus_pa: float, poisson_ratio: float,
                     restitution: float, friction: float, rolling_friction: float = 0.0) -> int:
        """Returns the material id (used for grains and walls). Ranges: density > 0, E > 0, -1 < nu < 0.5,
        0 < restitution <= 1, friction >= 0, rolling_friction >= 0."""
    def add_sphere(self, position_m: Vec3, radius_m: float, *, material: int, velocity_mps: Vec3 = (0, 0, 0),
                   angular_velocity_radps: Vec3 = (0, 0, 0), species: int = 0) -> int:
        """Returns the grain index. Mass = density * 4/3 pi r^3, moment of inertia 2/5 m r^2 (solid sphere)."""
    def add_spheres(self, positions_m: npt.ArrayLike, radii_m: npt.ArrayLike, *, material: int, species: int = 0,
                    velocities_mps: npt.ArrayLike | None = None) -> npt.NDArray[np.int64]:
        """(N,3) centres, (N,) radii, optional (N,3) velocities; all validated before any grain is added.
        Returns the new indices."""
    def add_plane(self, *, point_m: Vec3, normal: Vec3, material: int) -> int:
        """Half-space wall (the normal points into the free side), container frame. Returns the wall id."""
    def add_cylinder(self, *, radius_m: float, z_bottom_m: float, height_m: float, closed_bottom: bool = True,
                     material: int, axis_x_m: float = 0.0, axis_y_m: float = 0.0) -> int:
        """Vertical cylinder (inner surface, optional bottom disc, rims), container frame. Returns the wall id."""
    def add_cone(self, *, z_bottom_m: float, radius_bottom_m: float, z_top_m: float, radius_top_m: float,
                 material: int, axis_x_m: float = 0.0, axis_y_m: float = 0.0) -> int:
        """Conical funnel / hourglass half (surface + rims), container frame. Returns the wall id."""
    def set_container_trajectory(self, t_s: npt.ArrayLike, z_m: npt.ArrayLike, vz_mps: npt.ArrayLike) -> None:
        """Knots of the container's vertical motion (cubic Hermite between knots; before the first / after the last
        knot the container holds still). All walls move with the container."""
    def add_flux_plane(self, z_m: float) -> int:
        """Horizontal counting plane at z_m (container frame); counts net downward crossings. Returns its id."""
    def flux_count(self, plane: int = 0) -> int:
        """Net number of grains that crossed the plane downwards (down +1, up -1)."""
    def flux_mass_kg(self, plane: int = 0) -> float:
        """Net mass (kg) that crossed the plane downwards."""
    def reorder(self, order: npt.ArrayLike) -> None:
        """Renumber the grains: new grain k is old grain order[k] (a permutation of 0 .. n_particles - 1). Springs,
        forces and contacts() move with their grains; stepping on continues the same trajectory up to rounding.
        Views from positions etc. stay valid and show the new order. ValueError if order is not a permutation."""

    # ---- parameters ----
    @property
    def contact_model(self) -> str: ...
    gravity_mps2: Vec3
    dt_s: float  # assigning a value above critical_dt_s() raises ValueError naming both
    def critical_dt_s(self) -> float:
        """The largest dt the world accepts: the contact law's stable step for the materials in use and the
        smallest radius (see contact_laws/stable_time_step.hpp)."""
    max_impact_speed_mps: float  # impact speed the Hertz time-step limit is evaluated at (default 1 m/s)
    max_overlap_ratio: float     # blow-up threshold: overlap / smaller radius (default 0.1)
    threads: int                 # 0 = all cores
    rebuild_fraction: float      # detector displacement budget / smallest radius (default 0.1; equal spheres may
                                 # get a wider one, see contact_detector.hpp)
    min_grains_per_slab: int     # a build on T threads triangulates min(T, n / this) slabs in parallel (default 4096;
                                 # any value gives the same results, contact_detector.hpp)

    # ---- run ----
    def step(self, n: int = 1) -> None:
        """Advance n steps of velocity Verlet (releases the GIL). Raises BlowUpError (the state is then that of the
        last good step, bit for bit, with its contacts(): the batch's start is restored and the good steps replayed,
        which costs up to n steps) or ValueError (dt not set / above the limit, no grains)."""

    # ---- state ----
    @property
    def time_s(self) -> float: ...
    @property
    def step_count(self) -> int: ...
    @property
    def n_particles(self) -> int: ...
    @property
    def n_walls(self) -> int: ...
    @property
    def container_offset_m(self) -> Vec3: ...
    @property
    def container_velocity_mps(self) -> Vec3: ...
    @property
    def positions(self) -> npt.NDArray[np.float64]: ...           # (N,3) m, read-only view
    @property
    def velocities(self) -> npt.NDArray[np.float64]: ...          # (N,3) m/s, writeable view
    @property
    def angular_velocities(self) -> npt.NDArray[np.float64]: ...  # (N,3) rad/s, writeable view
    @property
    def forces(self) -> npt.NDArray[np.float64]: ...              # (N,3) N, total force of the last evaluation
    @property
    def radii(self) -> npt.NDArray[np.float64]: ...               # (N,) m
    @property
    def masses(self) -> npt.NDArray[np.float64]: ...              # (N,) kg
    @property
    def species(self) -> npt.NDArray[np.int32]: ...               # (N,)
    @property
    def materials(self) -> npt.NDArray[np.int32]: ...             # (N,) material id per grain
    def material(self, id: int) -> dict[str, float]: ...

    # ---- observables ----
    def contacts(self) -> dict[str, npt.NDArray[Any]]:
        """Touching grain pairs of the last force evaluation: i < j (int64), overlap_m, normal_force_n.
        Empty before the first step and right after a BlowUpError."""
    def wall_contacts(self) -> dict[str, npt.NDArray[Any]]:
        """Touching grain-wall contacts: particle, wall, feature (int64), overlap_m, normal_force_n."""
    def kinetic_energy_j(self) -> float:
        """Translational + rotational."""
    def max_speed_mps(self) -> float: ...
    def coordination_number(self) -> float:
        """2 x touching grain pairs / N (walls not counted)."""
    def packing_profile(self, z_edges_m: npt.ArrayLike, radius_m: float, axis_x_m: float = 0.0,
                        axis_y_m: float = 0.0) -> npt.NDArray[np.float64]:
        """Exact solid fraction per slab [z_k, z_k+1] of the cylinder of radius_m about (axis_x_m, axis_y_m),
        lab frame (vtap_engine.measure.packing_profile on the current positions)."""
    def pair_history_m(self, i: int, j: int) -> Vec3:
        """Tangential spring of the pair (zero when the pair is not in contact)."""
    def detector_stats(self) -> dict[str, float | int]:
        """rebuilds, build_s, extract_s (totals), candidates, candidates_per_grain, hidden_last_build,
        hidden_total, steps_since_rebuild, wide_builds (builds that took the wider, provably safe budget of equal
        spheres), slabs_last_build (triangulations the last build was cut into, one per thread for large beds),
        triangulated_last_build (grains in them: n, or more with the slabs' halos),
        displacement_budget_m (of the last build)."""
    def _draw_seed(self) -> int: ...

    # ---- checkpoint ----
    def save(self, path: str) -> None:
        """Versioned binary checkpoint (magic VTAPWRLD + format version). Loading and continuing is bit-identical
        to never stopping."""
    def _load_into(self, path: str) -> None: ...
    @staticmethod
    def load(path: str) -> "World":
        """Raises ValueError for another format version, a non-checkpoint or a truncated file.
        (vtap_engine.World.load returns the Python subclass.)"""

# helper D's functions (place_without_overlap_cylinder, slab_solid_volumes_m3, ParticleSizeDistribution, ...) are
# wrapped and documented in vtap_engine.insertion, vtap_engine.measure and vtap_engine.psd.
def __getattr__(name: str) -> Any: ...
