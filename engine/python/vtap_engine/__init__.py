"""vtap_engine: DEM of spherical grains for a virtual tapped-density tester.

    import vtap_engine as ve
    w = ve.World(contact_model="hertz_mindlin", gravity_mps2=(0, 0, -9.81), seed=1)
    m = w.add_material(density_kgpm3=2500, youngs_modulus_pa=1e8, poisson_ratio=0.3, restitution=0.5, friction=0.5)
    w.add_cylinder(radius_m=0.018, z_bottom_m=0.0, height_m=0.1, material=m)
    ...

World (the C++ engine, with a friendly Python layer), BlowUpError (raised by World.step when the state becomes
non-finite or an overlap exceeds World.max_overlap_ratio), and the helper modules psd (size distributions),
insertion (non-overlapping placement) and measure (exact packing measurements). SI units everywhere; names carry
the unit (radius_m, dt_s, youngs_modulus_pa).
"""

import os as _os

# Idle OpenMP threads sleep instead of spinning (unless the user chose otherwise). With the default spin policy a
# 2-thread step on a machine shared with other jobs ran 5x slower than on 1 thread (measured: 1980 vs 385 ns per
# particle-step at load 2.3 on 2 cores; 377 with PASSIVE); on an idle machine PASSIVE costs ~1 %. libgomp reads
# the variable when _core (which links it) is first loaded, i.e. on the import below.
_os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

from ._core import (BlowUpError, __version__, build_info, hertz_damping_beta,  # noqa: E402
                    hertz_effective_restitution, linear_damping_ratio)
from .world import World, SettleError  # noqa: E402
from . import insertion, measure, psd  # noqa: E402


def build_id() -> str:
    """version+source digest (e.g. 0.1.0+3f2a...): names the code that computed a result; the version alone does
    not change between releases."""
    digest = build_info().get("source_digest", "")
    return f"{__version__}+{digest}" if digest else str(__version__)


__all__ = ["World", "BlowUpError", "SettleError", "build_id", "build_info", "hertz_damping_beta",
           "hertz_effective_restitution", "linear_damping_ratio", "insertion", "measure", "psd", "__version__"]
