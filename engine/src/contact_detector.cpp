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

// The finite edges of one triangulation whose gap is below `limit`, as keys (with duplicates: an edge is shared by
// ~5 cells). Cell by cell (each finite cell's 6 edges): a linear walk over CGAL's cell container, no per-vertex
// neighbourhood search.
// With several slabs (home given), a slab keeps only the pairs whose lower grain is at home in it (`owner`): every
// such pair lies wholly in that slab (see slab_members), so no pair is lost and none is kept twice across slabs.
void extract_pairs(const cgal::RegularTriangulation& rt, const double* xyz, const double* radii, double limit,
                   const std::uint16_t* home, std::uint16_t owner, std::vector<std::uint64_t>& keys) {
    auto keep = [&](std::uint32_t a, std::uint32_t b) {
        return (home == nullptr || home[std::min(a, b)] == owner) && within_reach(xyz, radii, a, b, limit);
    };
    if (rt.dimension() == 3) {
        keys.reserve(8 * rt.number_of_vertices());
        static constexpr int kEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
        for (auto c = rt.finite_cells_begin(); c != rt.finite_cells_end(); ++c) {
            std::uint32_t id[4];
            for (int k = 0; k < 4; ++k) id[k] = c->vertex(k)->info();
            for (const auto& e : kEdge) {
                const std::uint32_t a = id[e[0]], b = id[e[1]];
                if (keep(a, b)) keys.push_back(pair_key(a, b));
            }
        }
    } else {
        // Flat or collinear sets (a single layer on a plane, 2–3 grains): few grains, the edge iterator is fine.
        for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
            const std::uint32_t a = e->first->vertex(e->second)->info();
            const std::uint32_t b = e->first->vertex(e->third)->info();
            if (keep(a, b)) keys.push_back(pair_key(a, b));
        }
    }
}

// The slabs' sorted pair lists (each holding the pairs of its own home grains) interleaved into one sorted list: grain
// i's pairs all come from the slab i is at home in.
std::vector<CandidatePair> merge_by_home(std::vector<std::vector<CandidatePair>>&& lists,
                                         const std::vector<std::uint16_t>& home) {
    if (lists.size() == 1) return std::move(lists[0]);
    std::size_t total = 0;
    for (const auto& l : lists) total += l.size();
    std::vector<CandidatePair> out;
    out.reserve(total);
    std::vector<std::size_t> at(lists.size(), 0);
    for (std::size_t i = 0; i < home.size(); ++i) {
        const auto& l = lists[home[i]];
        std::size_t& k = at[home[i]];
        while (k < l.size() && l[k].i == i) out.push_back(l[k++]);
    }
    return out;
}

// The members of a slab that are not vertices of its triangulation.
std::vector<std::uint32_t> hidden_grains(const cgal::RegularTriangulation& rt, const std::vector<std::uint32_t>& members,
                                         std::size_t n) {
    std::vector<unsigned char> present(n, 0);
    for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) present[v->info()] = 1;
    std::vector<std::uint32_t> hidden;
    for (std::uint32_t i : members)
        if (!present[i]) hidden.push_back(i);
    return hidden;
}

}  // namespace

std::vector<std::vector<std::uint32_t>> slab_members(const double* xyz, const double* radii, std::size_t n,
                                                     int slabs, double limit, std::vector<std::uint16_t>* home_of) {
    std::vector<std::vector<std::uint32_t>> members;
    slabs = std::min(slabs, int(std::numeric_limits<std::uint16_t>::max()));
    if (home_of) home_of->assign(n, 0);
    if (slabs <= 1 || n < 2) {
        members.emplace_back(n);
        for (std::size_t i = 0; i < n; ++i) members[0][i] = std::uint32_t(i);
        return members;
    }
    // cut along the longest side of the bounding box, at quantiles of the centres (equal home counts)
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a) lo[a] = std::numeric_limits<double>::infinity(), hi[a] = -lo[a];
    double r_max = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], xyz[3 * i + a]), hi[a] = std::max(hi[a], xyz[3 * i + a]);
        r_max = std::max(r_max, radii[i]);
    }
    int axis = 0;
    for (int a = 1; a < 3; ++a)
        if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
    std::vector<double> c(n);
    for (std::size_t i = 0; i < n; ++i) c[i] = xyz[3 * i + axis];
    std::vector<double> cut(slabs + 1);
    cut[0] = -std::numeric_limits<double>::infinity();
    cut[slabs] = std::numeric_limits<double>::infinity();
    {
        std::vector<double> sorted = c;
        for (int s = 1; s < slabs; ++s) {
            auto q = sorted.begin() + std::ptrdiff_t(n * std::size_t(s) / std::size_t(slabs));
            std::nth_element(sorted.begin(), q, sorted.end());
            cut[s] = *q;
        }
        std::sort(cut.begin(), cut.end());
    }
    auto home = [&](double x) {
        return int(std::upper_bound(cut.begin() + 1, cut.end() - 1, x) - (cut.begin() + 1));
    };
    std::vector<std::uint16_t> local_home;
    std::vector<std::uint16_t>& home_slab = home_of ? *home_of : local_home;
    home_slab.resize(n);
    for (std::size_t i = 0; i < n; ++i) home_slab[i] = std::uint16_t(home(c[i]));
    // The largest home grain within reach of each cut (2 r_max + limit), from either side: a pair (i, j) with i at
    // home in slab s and j across the cut below it is closer than r_i + r_j + limit, so i lies within
    // 2 r_max + limit of the cut and j within r_i + r_j + limit <= near_r + r_j + limit of it.
    std::vector<double> near_below(slabs + 1, 0.0), near_above(slabs + 1, 0.0);  // per cut: largest r just below / above
    const double band = 2.0 * r_max + limit;
    for (std::size_t i = 0; i < n; ++i) {
        const int s = home_slab[i];
        if (s > 0 && c[i] < cut[s] + band) near_above[s] = std::max(near_above[s], radii[i]);
        if (s + 1 < slabs && c[i] >= cut[s + 1] - band) near_below[s + 1] = std::max(near_below[s + 1], radii[i]);
    }
    members.resize(slabs);
    for (auto& m : members) m.reserve(n / std::size_t(slabs) + n / 8);
    for (std::size_t i = 0; i < n; ++i) {
        const int s = home_slab[i];
        members[s].push_back(std::uint32_t(i));
        // also a member of every other slab whose near-cut grains it can reach
        for (int t = s - 1; t >= 0 && c[i] - radii[i] - near_below[t + 1] - limit < cut[t + 1]; --t)
            members[t].push_back(std::uint32_t(i));
        for (int t = s + 1; t < slabs && c[i] + radii[i] + near_above[t] + limit >= cut[t]; ++t)
            members[t].push_back(std::uint32_t(i));
    }
    return members;
}

double equal_sphere_budget_fraction(double max_overlap_ratio) {
    if (!(max_overlap_ratio > 0.0)) return 0.0;  // no guard: no bound on d_min
    return std::max(0.0, 0.98 * 0.5 * (std::sqrt(2.0) * (2.0 - max_overlap_ratio) - 2.0));
}

void DetectorPolicy::validate() const {
    if (!(rebuild_fraction > 0.0 && rebuild_fraction <= 0.5))
        throw std::invalid_argument("rebuild_fraction = " + std::to_string(rebuild_fraction) +
                                    " is out of range; allowed: 0 < rebuild_fraction <= 0.5 (of the smallest radius)");
    if (min_grains_per_slab < 1)
        throw std::invalid_argument("min_grains_per_slab = 0 is out of range; allowed: >= 1");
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
    const double* ref = reference_xyz_.data();
    const long long count = static_cast<long long>(n);
    LargestTwo worst;
    const int threads = threads_ > 0 ? threads_ : omp_get_max_threads();
#pragma omp parallel for schedule(static) num_threads(threads) reduction(largest_two : worst)
    for (long long i = 0; i < count; ++i) {
        const double dx = xyz[3 * i] - ref[3 * i] - shift[0];
        const double dy = xyz[3 * i + 1] - ref[3 * i + 1] - shift[1];
        const double dz = xyz[3 * i + 2] - ref[3 * i + 2] - shift[2];
        worst.add(dx * dx + dy * dy + dz * dz);
    }
    return exceeds_budget(worst);
}

bool ContactDetector::update(const double* xyz, const double* radii, std::size_t n, const Vec3& translation) {
    if (needs_rebuild(xyz, n, translation)) {
        rebuild(xyz, radii, n, translation);
        return true;
    }
    ++stats_.steps_since_rebuild;
    return false;
}

bool ContactDetector::update_with_displacement(const LargestTwo& worst_displacement_sq, const double* xyz,
                                               const double* radii, std::size_t n, const Vec3& translation) {
    if (!valid_for(n) || exceeds_budget(worst_displacement_sq)) {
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

    // ---- build: one triangulation per slab, the slabs in parallel ----
    const int threads = threads_ > 0 ? threads_ : omp_get_max_threads();
    const std::size_t fit = n / policy_.min_grains_per_slab;
    const int wanted = static_cast<int>(std::min<std::size_t>(std::size_t(std::max(threads, 1)), fit));
    std::vector<std::uint16_t> home;
    std::vector<std::vector<std::uint32_t>> slabs = slab_members(xyz, radii, n, wanted, limit, &home);
    std::size_t largest = 0;
    for (const auto& m : slabs) largest = std::max(largest, m.size());
    if (slabs.size() > 1 && double(largest) > kMaxSlabShare * double(n))
        slabs = slab_members(xyz, radii, n, 1, limit, &home);  // the halos would eat the parallel gain
    stats_.triangulated_last_build = 0;
    for (const auto& m : slabs) stats_.triangulated_last_build += m.size();
    const int pieces = static_cast<int>(slabs.size());
    std::vector<std::unique_ptr<cgal::RegularTriangulation>> rts(slabs.size());
    std::vector<std::string> errors(slabs.size());
    auto guarded = [&errors](int s, auto&& work) {  // no exception may leave an OpenMP region
        try {
            work();
        } catch (const std::exception& e) {
            errors[s] = e.what();
        }
    };
    auto rethrow = [&errors]() {
        for (const std::string& e : errors)
            if (!e.empty()) throw std::runtime_error("triangulation build failed: " + e);
    };
    const auto t_build = Clock::now();
#pragma omp parallel for schedule(static, 1) num_threads(pieces) if (pieces > 1)
    for (int s = 0; s < pieces; ++s)
        guarded(s, [&] {
            auto rt = std::make_unique<cgal::RegularTriangulation>();
            std::vector<std::pair<cgal::WeightedPoint3, std::uint32_t>> points;
            points.reserve(slabs[s].size());
            for (std::uint32_t i : slabs[s])
                points.emplace_back(cgal::WeightedPoint3(cgal::Point3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]),
                                                         radii[i] * radii[i]),
                                    i);
            rt->insert(points.begin(), points.end());  // range insertion: spatial sort, then Delaunay-style insertion
            rts[s] = std::move(rt);
        });
    rethrow();
    stats_.build_s += seconds_since(t_build);

    // ---- extract: each slab's edges within reach (those of its home grains), sorted and deduplicated, and its
    // hidden grains; then the slabs' lists interleaved ----
    const auto t_extract = Clock::now();
    std::vector<std::vector<CandidatePair>> lists(slabs.size());
    std::vector<std::vector<std::uint32_t>> hidden(slabs.size());
#pragma omp parallel for schedule(static, 1) num_threads(pieces) if (pieces > 1)
    for (int s = 0; s < pieces; ++s)
        guarded(s, [&] {
            std::vector<std::uint64_t> keys;
            extract_pairs(*rts[s], xyz, radii, limit, pieces > 1 ? home.data() : nullptr, std::uint16_t(s), keys);
            lists[s] = dedupe_keys(keys, n);
            hidden[s] = hidden_grains(*rts[s], slabs[s], n);
        });
    rethrow();
    pairs_ = merge_by_home(std::move(lists), home);
    // A grain hidden in any slab: every grain within reach (brute force, O(N) per hidden grain), merged in.
    hidden_.clear();
    for (const auto& h : hidden) hidden_.insert(hidden_.end(), h.begin(), h.end());
    std::sort(hidden_.begin(), hidden_.end());
    hidden_.erase(std::unique(hidden_.begin(), hidden_.end()), hidden_.end());
    if (!hidden_.empty()) {
        std::vector<std::uint64_t> keys;
        keys.reserve(pairs_.size() + 64 * hidden_.size());
        for (const auto& pr : pairs_) keys.push_back(pair_key(pr.i, pr.j));
        for (std::uint32_t h : hidden_)
            for (std::size_t j = 0; j < n; ++j)
                if (j != h && within_reach(xyz, radii, h, std::uint32_t(j), limit))
                    keys.push_back(pair_key(h, std::uint32_t(j)));
        pairs_ = dedupe_keys(keys, n);
    }
    stats_.extract_s += seconds_since(t_extract);
    const auto t_free = Clock::now();
#pragma omp parallel for schedule(static, 1) num_threads(pieces) if (pieces > 1)
    for (int s = 0; s < pieces; ++s) rts[s].reset();  // freeing CGAL's cells is part of what a build costs
    stats_.build_s += seconds_since(t_free);
    stats_.slabs_last_build = slabs.size();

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
