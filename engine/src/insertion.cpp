// Random sequential addition with a uniform hash grid (see insertion.hpp).
#include "vtap/insertion.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "vtap/rng.hpp"

namespace vtap {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Random sequential addition of equal spheres jams near 0.38; mixtures go higher, but a fill asking for more than
// this cannot be reached by insertion at all.
constexpr double kMaxFillFraction = 0.5;
// Upper bound on grid cells, so that a huge region with tiny grains does not exhaust memory (cells grow instead).
constexpr double kMaxCells = 1.0e7;

[[noreturn]] void fail(const std::string& field, double value, const std::string& allowed) {
    std::ostringstream msg;
    msg << field << " = " << value << "; allowed: " << allowed;
    throw std::invalid_argument(msg.str());
}

struct Box {
    double lo[3], hi[3];
};

// The region as the insertion loop sees it.
struct Region {
    bool cylinder = false;
    double radius = 0.0;  // cylinder only
    Box bounds{};
    double volume = 0.0;
    std::string description;
};

// Hierarchical grid: level l has cubic cells of size cell0 × 2^l, and a grain lives (by its centre only) in the
// first level whose cell is at least its diameter + gap. A query visits, on each non-empty level, the cells within
// (candidate radius + largest radius on that level + gap) of the candidate: a few cells per level whatever the size
// ratio, and one entry per grain (a 35:5:1 mix does not register a big grain in thousands of small cells).
class HierarchicalGrid {
public:
    HierarchicalGrid(const Box& bounds, double cell0, double largest_extent, std::size_t num_grains)
        : next_(num_grains, -1) {
        for (int a = 0; a < 3; ++a) lo_[a] = bounds.lo[a];
        double cell = cell0;
        for (;;) {
            Level level;
            level.cell = cell;
            for (int a = 0; a < 3; ++a)
                level.dims[a] = std::max<long>(1, static_cast<long>(std::ceil((bounds.hi[a] - bounds.lo[a]) / cell)));
            level.head.assign(static_cast<std::size_t>(level.dims[0] * level.dims[1] * level.dims[2]), -1);
            levels_.push_back(std::move(level));
            if (cell >= largest_extent) break;
            cell *= 2.0;
        }
    }

    // extent = diameter + gap of the grain.
    int level_for(double extent) const {
        int l = 0;
        while (l + 1 < static_cast<int>(levels_.size()) && levels_[l].cell < extent) ++l;
        return l;
    }

    void insert(int grain, const double* c, double radius, double extent) {
        Level& level = levels_[level_for(extent)];
        long idx[3];
        for (int a = 0; a < 3; ++a) idx[a] = index(level, a, c[a]);
        const std::size_t cell = flat(level, idx[0], idx[1], idx[2]);
        next_[grain] = level.head[cell];
        level.head[cell] = grain;
        level.max_radius = std::max(level.max_radius, radius);
        ++level.count;
    }

    // Calls test(grain) for every grain whose centre may lie within reach_extra + its radius of c; stops early
    // (returns false) as soon as test returns false.
    template <class Test>
    bool all_of_near(const double* c, double reach_extra, const Test& test) const {
        for (const Level& level : levels_) {
            if (level.count == 0) continue;
            const double reach = reach_extra + level.max_radius;
            long r0[3], r1[3];
            for (int a = 0; a < 3; ++a) {
                r0[a] = index(level, a, c[a] - reach);
                r1[a] = index(level, a, c[a] + reach);
            }
            for (long k = r0[2]; k <= r1[2]; ++k)
                for (long j = r0[1]; j <= r1[1]; ++j)
                    for (long i = r0[0]; i <= r1[0]; ++i)
                        for (int g = level.head[flat(level, i, j, k)]; g >= 0; g = next_[g])
                            if (!test(g)) return false;
        }
        return true;
    }

private:
    struct Level {
        double cell = 0.0;
        long dims[3] = {1, 1, 1};
        std::vector<int> head;  // first grain of each cell, -1 if none; the rest are chained through next_
        double max_radius = 0.0;
        std::size_t count = 0;
    };

    long index(const Level& level, int axis, double x) const {
        const double i = std::floor((x - lo_[axis]) / level.cell);
        return static_cast<long>(std::clamp(i, 0.0, static_cast<double>(level.dims[axis] - 1)));
    }
    static std::size_t flat(const Level& level, long i, long j, long k) {
        return static_cast<std::size_t>((k * level.dims[1] + j) * level.dims[0] + i);
    }

    double lo_[3];
    std::vector<Level> levels_;
    std::vector<int> next_;
};

std::vector<double> place(const std::vector<double>& radii, const Region& region, std::uint64_t seed,
                          const InsertionOptions& options) {
    const double gap = options.min_gap_m;
    if (!std::isfinite(gap) || gap < 0.0) fail("min_gap_m", gap, "finite and >= 0");
    if (options.max_attempts_per_grain < 1) fail("max_attempts_per_grain", options.max_attempts_per_grain, ">= 1");
    const std::size_t n = radii.size();
    if (n == 0) return {};
    if (n > 2000000000u) fail("number of grains", static_cast<double>(n), "at most 2e9");  // int grain ids

    double solid = 0.0, r_min = radii[0], r_max = radii[0];
    for (std::size_t i = 0; i < n; ++i) {
        const double r = radii[i];
        if (!std::isfinite(r) || r <= 0.0) fail("radii_m[" + std::to_string(i) + "]", r, "finite and > 0");
        solid += 4.0 / 3.0 * kPi * r * r * r;
        r_min = std::min(r_min, r);
        r_max = std::max(r_max, r);
    }
    double region_min_half_width = 0.5 * std::min(region.bounds.hi[2] - region.bounds.lo[2],
                                                  region.cylinder ? 2.0 * region.radius
                                                                  : std::min(region.bounds.hi[0] - region.bounds.lo[0],
                                                                             region.bounds.hi[1] - region.bounds.lo[1]));
    if (r_max > region_min_half_width) {
        std::ostringstream msg;
        msg << "largest grain radius " << r_max << " m does not fit in region " << region.description
            << "; allowed: radii up to " << region_min_half_width << " m";
        throw std::invalid_argument(msg.str());
    }
    const double fill_fraction = solid / region.volume;
    auto too_full_message = [&](const std::string& head) {
        std::ostringstream msg;
        msg << head << " in region " << region.description << ": fill needs packing fraction " << fill_fraction
            << " of the region, random insertion reaches about 0.3 — make the region taller";
        return msg.str();
    };
    if (fill_fraction > kMaxFillFraction)
        throw std::invalid_argument(too_full_message("cannot place " + std::to_string(n) + " grains"));

    double cell = 2.0 * r_min + gap;
    const double box_volume = (region.bounds.hi[0] - region.bounds.lo[0]) * (region.bounds.hi[1] - region.bounds.lo[1]) *
                              (region.bounds.hi[2] - region.bounds.lo[2]);
    cell = std::max(cell, std::cbrt(box_volume / kMaxCells));
    HierarchicalGrid grid(region.bounds, cell, 2.0 * r_max + gap, n);

    // Largest first; ties keep the input order (stable), so the result does not depend on the sort implementation.
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return radii[a] > radii[b]; });

    Rng rng(seed);
    std::vector<double> xyz(3 * n, 0.0);
    for (std::size_t placed = 0; placed < n; ++placed) {
        const std::size_t i = order[placed];
        const double r = radii[i];
        bool ok = false;
        double c[3];
        for (int attempt = 0; attempt < options.max_attempts_per_grain && !ok; ++attempt) {
            if (region.cylinder) {
                const double reach = region.radius - r;  // centre within this radius keeps the grain inside
                do {
                    c[0] = rng.uniform(-reach, reach);
                    c[1] = rng.uniform(-reach, reach);
                } while (c[0] * c[0] + c[1] * c[1] > reach * reach);
            } else {
                c[0] = rng.uniform(region.bounds.lo[0] + r, region.bounds.hi[0] - r);
                c[1] = rng.uniform(region.bounds.lo[1] + r, region.bounds.hi[1] - r);
            }
            c[2] = rng.uniform(region.bounds.lo[2] + r, region.bounds.hi[2] - r);
            // A placed grain j too close has |c - x_j| < r + r_j + gap: its centre is within r + gap + (the largest
            // radius of its level) of c along every axis.
            ok = grid.all_of_near(c, r + gap, [&](int j) {
                const double dx = c[0] - xyz[3 * j], dy = c[1] - xyz[3 * j + 1], dz = c[2] - xyz[3 * j + 2];
                const double reach_j = r + radii[j] + gap;
                return dx * dx + dy * dy + dz * dz >= reach_j * reach_j;
            });
        }
        if (!ok) {
            std::ostringstream head;
            head << "cannot place grain " << placed << " of " << n << " (diameter " << 2.0 * r << " m) after "
                 << options.max_attempts_per_grain << " attempts";
            throw std::runtime_error(too_full_message(head.str()));
        }
        for (int a = 0; a < 3; ++a) xyz[3 * i + a] = c[a];
        grid.insert(static_cast<int>(i), c, r, 2.0 * r + gap);
    }
    return xyz;
}

}  // namespace

std::vector<double> place_without_overlap(const std::vector<double>& radii_m, const CylinderRegion& region,
                                          std::uint64_t seed, const InsertionOptions& options) {
    if (!std::isfinite(region.radius_m) || region.radius_m <= 0.0)
        fail("region.radius_m", region.radius_m, "finite and > 0");
    if (!std::isfinite(region.z_min_m)) fail("region.z_min_m", region.z_min_m, "finite");
    if (!std::isfinite(region.z_max_m) || !(region.z_max_m > region.z_min_m))
        fail("region.z_max_m", region.z_max_m, "finite and > z_min_m = " + std::to_string(region.z_min_m));
    Region r;
    r.cylinder = true;
    r.radius = region.radius_m;
    r.bounds = Box{{-region.radius_m, -region.radius_m, region.z_min_m},
                   {region.radius_m, region.radius_m, region.z_max_m}};
    r.volume = kPi * region.radius_m * region.radius_m * (region.z_max_m - region.z_min_m);
    std::ostringstream d;
    d << "cylinder(radius_m=" << region.radius_m << ", z_min_m=" << region.z_min_m << ", z_max_m=" << region.z_max_m
      << ")";
    r.description = d.str();
    return place(radii_m, r, seed, options);
}

std::vector<double> place_without_overlap(const std::vector<double>& radii_m, const BoxRegion& region,
                                          std::uint64_t seed, const InsertionOptions& options) {
    static const char* names[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(region.lo_m[a])) fail(std::string("region.lo_m.") + names[a], region.lo_m[a], "finite");
        if (!std::isfinite(region.hi_m[a]) || !(region.hi_m[a] > region.lo_m[a]))
            fail(std::string("region.hi_m.") + names[a], region.hi_m[a],
                 "finite and > lo_m." + std::string(names[a]) + " = " + std::to_string(region.lo_m[a]));
    }
    Region r;
    r.cylinder = false;
    r.bounds = Box{{region.lo_m[0], region.lo_m[1], region.lo_m[2]}, {region.hi_m[0], region.hi_m[1], region.hi_m[2]}};
    r.volume = (region.hi_m[0] - region.lo_m[0]) * (region.hi_m[1] - region.lo_m[1]) * (region.hi_m[2] - region.lo_m[2]);
    std::ostringstream d;
    d << "box(lo_m=(" << region.lo_m[0] << ", " << region.lo_m[1] << ", " << region.lo_m[2] << "), hi_m=("
      << region.hi_m[0] << ", " << region.hi_m[1] << ", " << region.hi_m[2] << "))";
    r.description = d.str();
    return place(radii_m, r, seed, options);
}

double region_height_for_m(const std::vector<double>& radii_m, double radius_m, double packing_fraction) {
    if (!std::isfinite(radius_m) || radius_m <= 0.0) fail("radius_m", radius_m, "finite and > 0");
    if (!std::isfinite(packing_fraction) || packing_fraction <= 0.0 || packing_fraction > kMaxFillFraction)
        fail("packing_fraction", packing_fraction, "0 < packing_fraction <= 0.5");
    double solid = 0.0, r_max = 0.0;
    for (std::size_t i = 0; i < radii_m.size(); ++i) {
        const double r = radii_m[i];
        if (!std::isfinite(r) || r <= 0.0) fail("radii_m[" + std::to_string(i) + "]", r, "finite and > 0");
        solid += 4.0 / 3.0 * kPi * r * r * r;
        r_max = std::max(r_max, r);
    }
    return solid / (packing_fraction * kPi * radius_m * radius_m) + 2.0 * r_max;
}

}  // namespace vtap
