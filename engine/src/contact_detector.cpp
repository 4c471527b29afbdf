// Regular-triangulation contact detection; the policy and its justification are in contact_detector.hpp.
#include "vtap/contact_detector.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "vtap/cgal_types.hpp"

namespace vtap {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// gap = |ci − cj| − ri − rj < limit, evaluated without a square root where possible.
inline bool within_reach(const double* xyz, const double* radii, std::uint32_t a, std::uint32_t b, double limit) {
    const double dx = xyz[3 * a] - xyz[3 * b];
    const double dy = xyz[3 * a + 1] - xyz[3 * b + 1];
    const double dz = xyz[3 * a + 2] - xyz[3 * b + 2];
    const double reach = radii[a] + radii[b] + limit;
    return dx * dx + dy * dy + dz * dz < reach * reach;
}

inline std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) {
    if (a > b) std::swap(a, b);
    return (std::uint64_t(a) << 32) | std::uint64_t(b);
}

// Sorted, duplicate-free pair list from unsorted keys (each edge shows up once per incident cell): a counting
// sort by the first index, then a tiny sort inside each grain's bucket. O(keys) instead of O(keys log keys).
std::vector<CandidatePair> dedupe_keys(const std::vector<std::uint64_t>& keys, std::size_t n) {
    std::vector<std::uint32_t> start(n + 1, 0);
    for (std::uint64_t k : keys) ++start[(k >> 32) + 1];
    for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
    std::vector<std::uint32_t> second(keys.size());
    {
        std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
        for (std::uint64_t k : keys) second[fill[k >> 32]++] = std::uint32_t(k & 0xffffffffu);
    }
    std::vector<CandidatePair> out;
    out.reserve(keys.size() / 3 + 16);
    for (std::size_t i = 0; i < n; ++i) {
        auto b = second.begin() + start[i], e = second.begin() + start[i + 1];
        std::sort(b, e);
        e = std::unique(b, e);
        for (auto it = b; it != e; ++it) out.push_back({std::uint32_t(i), *it});
    }
    return out;
}

}  // namespace

double equal_sphere_budget_fraction(double max_overlap_ratio) {
    if (!(max_overlap_ratio > 0.0)) return 0.0;  // no guard: no bound on d_min
    return std::max(0.0, 0.98 * 0.5 * (std::sqrt(2.0) * (2.0 - max_overlap_ratio) - 2.0));
}

void DetectorPolicy::validate() const {
    if (!(rebuild_fraction > 0.0 && rebuild_fraction <= 0.5))
        throw std::invalid_argument("rebuild_fraction = " + std::to_string(rebuild_fraction) +
                                    " is out of range; allowed: 0 < rebuild_fraction <= 0.5 (of the smallest radius)");
}

ContactDetector::ContactDetector(DetectorPolicy policy) : policy_(policy) { policy_.validate(); }

void ContactDetector::set_policy(const DetectorPolicy& p) {
    p.validate();
    policy_ = p;
    valid_ = false;
}

bool ContactDetector::needs_rebuild(const double* xyz, std::size_t n, const Vec3& translation) const {
    if (!valid_ || n != reference_xyz_.size() / 3) return true;
    const Vec3 shift = translation - reference_translation_;
    const double limit2 = budget_m_ * budget_m_;
    const double* ref = reference_xyz_.data();
    const long long count = static_cast<long long>(n);
    double worst2 = 0.0;
    const int threads = threads_ > 0 ? threads_ : omp_get_max_threads();
#pragma omp parallel for schedule(static) num_threads(threads) reduction(max : worst2)
    for (long long i = 0; i < count; ++i) {
        const double dx = xyz[3 * i] - ref[3 * i] - shift[0];
        const double dy = xyz[3 * i + 1] - ref[3 * i + 1] - shift[1];
        const double dz = xyz[3 * i + 2] - ref[3 * i + 2] - shift[2];
        worst2 = std::max(worst2, dx * dx + dy * dy + dz * dz);
    }
    return worst2 > limit2;
}

bool ContactDetector::update(const double* xyz, const double* radii, std::size_t n, const Vec3& translation) {
    if (needs_rebuild(xyz, n, translation)) {
        rebuild(xyz, radii, n, translation);
        return true;
    }
    ++stats_.steps_since_rebuild;
    return false;
}

bool ContactDetector::update_with_displacement(double worst_displacement_sq, const double* xyz, const double* radii,
                                               std::size_t n, const Vec3& translation) {
    if (!valid_for(n) || worst_displacement_sq > budget_m_ * budget_m_) {
        rebuild(xyz, radii, n, translation);
        return true;
    }
    ++stats_.steps_since_rebuild;
    return false;
}

void ContactDetector::rebuild(const double* xyz, const double* radii, std::size_t n, const Vec3& translation) {
    if (n > std::numeric_limits<std::uint32_t>::max())
        throw std::invalid_argument("n_particles = " + std::to_string(n) + " exceeds the detector limit 2^32-1");
    double r_min = std::numeric_limits<double>::infinity(), r_max = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        r_min = std::min(r_min, radii[i]);
        r_max = std::max(r_max, radii[i]);
    }
    double fraction = policy_.rebuild_fraction;
    const double wide = r_max == r_min ? equal_sphere_budget_fraction(overlap_guard_) : 0.0;
    if (wide > fraction) {
        // The last interval as it would have been at the base budget (displacements grow about linearly in time);
        // a forced build (invalidate(), valid_ false) has no interval and keeps the previous choice.
        const double base_steps = double(stats_.steps_since_rebuild + 1) * fraction / budget_fraction_;
        if (valid_ ? base_steps < kWideBudgetBelowSteps : budget_fraction_ > fraction) fraction = wide;
    }
    if (fraction > policy_.rebuild_fraction) ++stats_.wide_builds;
    budget_fraction_ = fraction;
    budget_m_ = n ? fraction * r_min : 0.0;
    const double limit = 2.0 * budget_m_;  // keep pairs that could close this gap before the next build

    // ---- build ----
    const auto t_build = Clock::now();
    auto rt_owner = std::make_unique<cgal::RegularTriangulation>();
    cgal::RegularTriangulation& rt = *rt_owner;
    {
        std::vector<std::pair<cgal::WeightedPoint3, std::uint32_t>> points;
        points.reserve(n);
        for (std::size_t i = 0; i < n; ++i)
            points.emplace_back(cgal::WeightedPoint3(cgal::Point3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]),
                                                     radii[i] * radii[i]),
                                std::uint32_t(i));
        rt.insert(points.begin(), points.end());  // range insertion: spatial sort, then Delaunay-style insertion
    }
    stats_.build_s += seconds_since(t_build);

    // ---- extract ----
    const auto t_extract = Clock::now();
    std::vector<std::uint64_t> keys;
    if (rt.dimension() == 3) {
        // Cell by cell (each finite cell's 6 edges): a linear walk over CGAL's cell container, no per-vertex
        // neighbourhood search; duplicates (an edge is shared by ~5 cells) are removed by dedupe_keys.
        keys.reserve(8 * n);
        static constexpr int kEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
        for (auto c = rt.finite_cells_begin(); c != rt.finite_cells_end(); ++c) {
            std::uint32_t id[4];
            for (int k = 0; k < 4; ++k) id[k] = c->vertex(k)->info();
            for (const auto& e : kEdge) {
                const std::uint32_t a = id[e[0]], b = id[e[1]];
                if (within_reach(xyz, radii, a, b, limit)) keys.push_back(pair_key(a, b));
            }
        }
    } else {
        // Flat or collinear sets (a single layer on a plane, 2–3 grains): few grains, the edge iterator is fine.
        for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
            const std::uint32_t a = e->first->vertex(e->second)->info();
            const std::uint32_t b = e->first->vertex(e->third)->info();
            if (within_reach(xyz, radii, a, b, limit)) keys.push_back(pair_key(a, b));
        }
    }

    // Hidden vertices: grains that are not vertices of the triangulation.
    std::vector<unsigned char> present(n, 0);
    for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) present[v->info()] = 1;
    hidden_.clear();
    for (std::size_t i = 0; i < n; ++i)
        if (!present[i]) hidden_.push_back(std::uint32_t(i));
    // Exact fallback: everything within reach of a hidden grain (brute force, O(N) per hidden grain).
    for (std::uint32_t h : hidden_)
        for (std::size_t j = 0; j < n; ++j)
            if (j != h && within_reach(xyz, radii, h, std::uint32_t(j), limit)) keys.push_back(pair_key(h, std::uint32_t(j)));

    pairs_ = dedupe_keys(keys, n);
    stats_.extract_s += seconds_since(t_extract);
    const auto t_free = Clock::now();
    rt_owner.reset();  // freeing CGAL's cells is part of what a build costs
    stats_.build_s += seconds_since(t_free);

    reference_xyz_.assign(xyz, xyz + 3 * n);
    reference_translation_ = translation;
    valid_ = true;
    ++stats_.rebuilds;
    stats_.steps_since_rebuild = 0;
    stats_.candidates = pairs_.size();
    stats_.hidden_last_build = hidden_.size();
    stats_.hidden_total += hidden_.size();
}

}  // namespace vtap
