// Exact sphere ∩ slab and sphere ∩ cylinder ∩ slab volumes (see the header for the method and its accuracy).
#include "vtap/measure/sphere_volume.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace vtap::measure {
namespace {

constexpr double kPi = 3.14159265358979323846264338327950288;

void require_finite(const char* name, double value) {
    if (!std::isfinite(value)) {
        std::ostringstream msg;
        msg << name << " = " << value << " is not finite; allowed: any finite number";
        throw std::invalid_argument(msg.str());
    }
}

void require_non_negative(const char* name, double value) {
    require_finite(name, value);
    if (value < 0.0) {
        std::ostringstream msg;
        msg << name << " = " << value << " is negative; allowed: >= 0";
        throw std::invalid_argument(msg.str());
    }
}

void require_slab(double z0_m, double z1_m) {
    require_finite("z0_m", z0_m);
    require_finite("z1_m", z1_m);
    if (z1_m < z0_m) {
        std::ostringstream msg;
        msg << "z1_m = " << z1_m << " is below z0_m = " << z0_m << "; allowed: z1_m >= z0_m";
        throw std::invalid_argument(msg.str());
    }
}

// π ∫_{u0}^{u1} (r² - u²) du for -r <= u0 <= u1 <= r, factored so that thin slabs keep full relative precision.
double sphere_section_volume(double r, double u0, double u1) {
    return kPi * (u1 - u0) * (r * r - (u1 * u1 + u1 * u0 + u0 * u0) / 3.0);
}

// Area of a circular segment of unit radius with half-angle alpha: alpha - sin(alpha) cos(alpha) = (x - sin x) / 2,
// x = 2 alpha; a series for small x avoids the cancellation.
double unit_segment_area(double alpha) {
    const double x = 2.0 * alpha;
    if (x < 0.1) {
        const double x2 = x * x;
        return 0.5 * x * x2 * (1.0 / 6.0 - x2 * (1.0 / 120.0 - x2 * (1.0 / 5040.0 - x2 / 362880.0)));
    }
    return 0.5 * (x - std::sin(x));
}

// Area of the section disc (radius rho, centre at distance d from the axis) inside the cylinder of radius R, with
// delta = d - R computed once by the caller: every difference of nearly equal large lengths is then formed from
// delta, so the integrand is smooth (not rounding noise) even for a grain much smaller than the container.
double section_area_in_cylinder(double rho, double R, double d, double delta) {
    if (rho <= 0.0) return 0.0;
    if (rho + delta <= 0.0) return kPi * rho * rho;  // rho <= R - d: the section lies inside the cylinder
    if (rho <= delta) return 0.0;                    // rho <= d - R: disjoint
    if (rho - R >= d) return kPi * R * R;            // the cylinder lies inside the section
    // Lens; all four factors are positive here.
    const double k = std::sqrt((rho - delta) * (rho + delta) * (d + R - rho) * (d + R + rho));
    const double alpha_rho = std::atan2(k, delta * (d + R) + rho * rho);  // d² + rho² - R²
    const double alpha_R = std::atan2(k, (R - rho) * (R + rho) + d * d);  // d² + R² - rho²
    return rho * rho * unit_segment_area(alpha_rho) + R * R * unit_segment_area(alpha_R);
}

// Gauss–Kronrod 7/15 nodes and weights (QUADPACK qk15).
constexpr std::array<double, 8> kXgk = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                                        0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                                        0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                                        0.207784955007898467600689403773245, 0.0};
constexpr std::array<double, 8> kWgk = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                                        0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                                        0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                                        0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr std::array<double, 4> kWg = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                                       0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

// Adaptive Gauss–Kronrod on [a, b]: bisect until |K15 - G7| <= tol_per_length × (b - a).
template <class F>
double adaptive_gk15(const F& f, double a, double b, double tol_per_length, int depth) {
    const double centre = 0.5 * (a + b);
    const double half = 0.5 * (b - a);
    const double fc = f(centre);
    double kronrod = fc * kWgk[7];
    double gauss = fc * kWg[3];
    for (int j = 0; j < 7; ++j) {
        const double dx = half * kXgk[j];
        const double pair = f(centre - dx) + f(centre + dx);
        kronrod += kWgk[j] * pair;
        if (j % 2 == 1) gauss += kWg[j / 2] * pair;
    }
    kronrod *= half;
    gauss *= half;
    // Converged, or at the rounding floor of the integrand (further bisection could not improve the estimate).
    const double error = std::abs(kronrod - gauss);
    if (depth <= 0 || error <= tol_per_length * (b - a) || error <= 1e-15 * std::abs(kronrod)) return kronrod;
    return adaptive_gk15(f, a, centre, tol_per_length, depth - 1) +
           adaptive_gk15(f, centre, b, tol_per_length, depth - 1);
}

}  // namespace

double sphere_slab_volume(double zc_m, double r_m, double z0_m, double z1_m) {
    require_finite("zc_m", zc_m);
    require_non_negative("r_m", r_m);
    require_slab(z0_m, z1_m);
    const double u0 = std::max(z0_m - zc_m, -r_m);
    const double u1 = std::min(z1_m - zc_m, r_m);
    if (u1 <= u0) return 0.0;
    return sphere_section_volume(r_m, u0, u1);
}

double disc_intersection_area(double r1_m, double r2_m, double distance_m) {
    const double d = distance_m;
    if (r1_m <= 0.0 || r2_m <= 0.0 || d >= r1_m + r2_m) return 0.0;
    const double r_small = std::min(r1_m, r2_m);
    if (d <= std::abs(r1_m - r2_m)) return kPi * r_small * r_small;
    // Lens. k = 4 × area of the triangle (d, r1, r2) = 2 d × half-chord; half-angles from atan2 stay accurate near
    // tangency, where acos would lose half the digits.
    const double k = std::sqrt((r1_m + r2_m - d) * (d + r1_m - r2_m) * (d - r1_m + r2_m) * (d + r1_m + r2_m));
    const double alpha1 = std::atan2(k, d * d + r1_m * r1_m - r2_m * r2_m);
    const double alpha2 = std::atan2(k, d * d + r2_m * r2_m - r1_m * r1_m);
    return r1_m * r1_m * unit_segment_area(alpha1) + r2_m * r2_m * unit_segment_area(alpha2);
}

double sphere_cylinder_slab_volume(double dx_m, double dy_m, double zc_m, double r_m, double R_m, double z0_m,
                                   double z1_m) {
    require_finite("dx_m", dx_m);
    require_finite("dy_m", dy_m);
    require_finite("zc_m", zc_m);
    require_non_negative("r_m", r_m);
    require_non_negative("R_m", R_m);
    require_slab(z0_m, z1_m);

    const double r = r_m;
    const double R = R_m;
    const double d = std::hypot(dx_m, dy_m);
    const double delta = d - R;
    const double u_lo = std::max(z0_m - zc_m, -r);  // slab ∩ sphere in u = z - zc
    const double u_hi = std::min(z1_m - zc_m, r);
    if (u_hi <= u_lo || R == 0.0 || r == 0.0) return 0.0;
    if (d + r <= R) return sphere_section_volume(r, u_lo, u_hi);  // wholly inside
    if (d >= R + r) return 0.0;                                   // wholly outside

    // Cross-section radius rho(u) = sqrt(r² - u²). Regimes in rho: below rho1 = |R - d| the section disc is inside
    // the cylinder (d < R) or outside it (d > R); between rho1 and rho2 = R + d it is a lens; above rho2 the cylinder
    // disc is inside the section (area π R²). In u these are |u| > s1, s2 < |u| < s1, |u| < s2.
    const double rho1 = std::abs(R - d);
    const double rho2 = R + d;
    const double s1 = rho1 < r ? std::sqrt((r - rho1) * (r + rho1)) : 0.0;
    const double s2 = rho2 < r ? std::sqrt((r - rho2) * (r + rho2)) : 0.0;
    const bool inner_disc_inside = d < R;

    double volume = 0.0;
    // Outer regime: |u| >= s1.
    auto add_outer = [&](double a, double b) {
        if (b > a && inner_disc_inside) volume += sphere_section_volume(r, a, b);
    };
    add_outer(u_lo, std::min(u_hi, -s1));
    add_outer(std::max(u_lo, s1), u_hi);
    // Central regime: |u| <= s2 (cylinder inside the section).
    {
        const double a = std::max(u_lo, -s2), b = std::min(u_hi, s2);
        if (b > a) volume += kPi * R * R * (b - a);
    }
    // Lens regime, one natural piece [p, q] in u at a time (one piece through the equator when s2 == 0).
    const double sphere_volume = 4.0 / 3.0 * kPi * r * r * r;
    auto add_lens = [&](double p, double q) {
        const double a = std::max(u_lo, p), b = std::min(u_hi, q);
        if (!(b > a)) return;
        // u = m + h sin(phi) over the natural piece: A(u) behaves like a power series in sqrt(u - p) and sqrt(q - u)
        // at its ends (tangency and poles), which this map makes analytic in phi.
        const double m = 0.5 * (p + q), h = 0.5 * (q - p);
        const double phi_a = std::asin(std::clamp((a - m) / h, -1.0, 1.0));
        const double phi_b = std::asin(std::clamp((b - m) / h, -1.0, 1.0));
        auto integrand = [&](double phi) {
            const double u = m + h * std::sin(phi);
            const double rho_sq = std::max((r - u) * (r + u), 0.0);
            return section_area_in_cylinder(std::sqrt(rho_sq), R, d, delta) * h * std::cos(phi);
        };
        const double tol_per_length = 1e-14 * sphere_volume / (2.0 * kPi);  // all pieces span at most 2π in phi
        volume += adaptive_gk15(integrand, phi_a, phi_b, tol_per_length, 30);
    };
    if (s2 > 0.0) {
        add_lens(-s1, -s2);
        add_lens(s2, s1);
    } else {
        add_lens(-s1, s1);
    }
    return volume;
}

}  // namespace vtap::measure
