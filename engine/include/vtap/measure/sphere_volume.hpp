// Exact volumes of a sphere cut by horizontal slabs and by a vertical cylinder.
// These are the building blocks of every solid-volume measurement (no sampling).
#pragma once

namespace vtap::measure {

// Volume of the sphere (centre height zc_m, radius r_m) between the planes z0_m <= z <= z1_m.
// Closed form (difference of two spherical caps); 0 when the slab misses the sphere.
// Throws std::invalid_argument for r_m < 0 or z1_m < z0_m or non-finite input.
double sphere_slab_volume(double zc_m, double r_m, double z0_m, double z1_m);

// Area of the intersection of two discs of radii r1_m and r2_m whose centres are distance_m apart
// (closed form: full disc, empty, or a circular lens).
double disc_intersection_area(double r1_m, double r2_m, double distance_m);

// Volume of sphere ∩ {x² + y² <= R²} ∩ {z0 <= z <= z1}, the sphere centred at (dx_m, dy_m, zc_m) relative to
// the cylinder axis (x = y = 0).
//  - Sphere wholly inside or outside the cylinder: closed form (caps).
//  - Otherwise: ∫ A(z) dz where A is the disc–disc (lens) area of the cross-section, split at every height where the
//    cross-section circle becomes tangent to the cylinder (the integrand is smooth between those), each piece mapped by
//    z = mid + half·sin(phi) (which removes the square-root behaviour of A at the tangency heights and the poles), and
//    integrated by adaptive Gauss–Kronrod (7/15), bisecting until |K15 - G7| of every sub-interval is below its
//    share of 1e-14 × (4/3 π r³), or at the integrand's rounding floor (1e-15 relative), at most 30 levels deep.
//    Since |K15 - G7| overestimates the K15 error by orders of magnitude for these analytic integrands, the error
//    bound is |V - V_exact| <= 1e-14 × (4/3 π r³) + rounding of the inputs (the cut geometry depends on d - R,
//    whose rounding is eps × R: conditioning, not quadrature). Measured against an independent long-double
//    tanh–sinh reference over 400 configurations (generic, near-tangent, poles on the wall, r ≈ R + d):
//    worst 1e-14 × (4/3 π r³), tested < 1e-12 (tests/cpp/test_volume.cpp). Cost ≈ 10 µs for a grain cut by the wall,
//    ≈ 65 ns when wholly inside or outside (validation and hypot included).
// Throws std::invalid_argument for r_m < 0, R_m < 0, z1_m < z0_m or non-finite input.
double sphere_cylinder_slab_volume(double dx_m, double dy_m, double zc_m, double r_m, double R_m,
                                   double z0_m, double z1_m);

}  // namespace vtap::measure
