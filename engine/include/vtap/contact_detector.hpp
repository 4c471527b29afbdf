// Contact detection by a regular (weighted Delaunay) triangulation of the grain centres, weight = radius².
//
// Why a regular triangulation: two spheres can only touch across a face of their power cells, i.e. touching pairs
// are edges of the regular triangulation (except in degenerate configurations handled below). Unlike a cell list,
// its cost does not depend on the size ratio (35:5:1 mixes put hundreds of fines in one cell of the largest size).
//
// What one build produces: ONE flat, sorted (i < j) list of candidate pairs, taken from the finite edges and kept
// only if their gap |ci − cj| − ri − rj at build time is below 2 × displacement_budget. Between builds the two grains
// that moved most (relative to the common translation) have moved ≤ 2 × displacement_budget together (that is the
// rebuild trigger), so any pair's centre distance changes by at most 2 × budget: a pair whose gap was ≥ 2 × budget
// cannot touch before the next build. Testing the stored list costs tens of ns per grain; re-walking CGAL's
// structure would cost µs.
// Extraction walks CGAL's finite-cell container once (each cell's six edges, gap-filtered on the spot) and removes
// the duplicates (an edge is shared by ~5 cells) with a counting sort by first index: a linear pass with no
// per-vertex neighbourhood search. Measured here: ~0.2 × the build time (CGAL's edge iterator or a vertex-by-vertex
// adjacency walk cost about one build, performance-facts.md).
//
// Hidden vertices: a weighted point whose power cell is empty is not a vertex of the triangulation. Its contacts are
// not edges. (A grain p can only be hidden if it loses even at its own centre, i.e. some grain q has
// |p − q|² < r_q² − r_p²: p's centre lies inside q and their overlap exceeds r_p. So a state that passes the world's
// overlap check, max_overlap_ratio < 1, has none; they arise from overlapping initial placements or coincident
// grains — the fallback keeps detection exact there too.) After every build the detector marks which grains are
// vertices (via the vertex info); each unmarked ("hidden") grain gets every grain within reach (gap < 2 × budget)
// as a candidate by an exact brute-force search (O(N) each; they are ~1 per 50k grains in 35:5:1 packings).
//
// Rebuild policy: rebuild when |d_a − T| + |d_b − T| > 2 × displacement_budget, where a and b are the two grains
// that moved most, d_i is grain i's displacement since the last build, T the common translation since then (the
// world passes the rigid container displacement: a rigid translation of all grains leaves the regular triangulation
// unchanged, so a bed riding on the tapping plate must not trigger rebuilds), and displacement_budget =
// rebuild_fraction × r_min. A pair's gap closes by at most the sum of its grains' displacements, which the two
// largest bound: the same guarantee as "every grain within the budget", without waiting for the second-fastest grain
// to catch up with a lone rattler (in a settled 1e4 bed the old per-grain trigger fired at ~0.6 budget for the
// runner-up: ~1.2x longer intervals, performance.md). With the default fraction 0.1 any pair's relative
// displacement stays < 0.2 r_min, the stale-triangulation margin measured safe (no missed contact while every grain
// moved up to 0.2 r_min at random, i.e. pairs up to 0.4 r_min; notes, performance-facts.md). The margin is empirical
// for mixed sizes: the oracle test (tests/cpp/test_contact_detector_oracle.cpp) checks it against an independent
// search on a dense polydisperse bed at every step. A single grain may move up to 2 × budget (max_displacement_m()),
// which is what the world's wall-contact lists allow for. Also rebuild when grains are added or removed (the caller
// calls invalidate(), and a changed count forces a build).
//
// Equal spheres get a wider budget when it pays, and it is provably safe: for equal weights the triangulation is the
// Delaunay one, and a pair closer than sqrt(2) x (the smallest centre distance d_min) is always a Delaunay edge (a
// third centre inside the ball on its diameter would be closer than d_min to one of the two). The world's overlap
// guard g (max_overlap_ratio) keeps d_min >= (2 - g) r at every build (the closest pair is a Delaunay edge, so a
// deeper overlap is seen and stops the step). A pair that can touch before the next build was closer than
// 2 r + 2 b at the build, an edge if 2 r + 2 b <= sqrt(2) (2 - g) r: b <= (sqrt(2) (2 - g) - 2) r / 2, 0.343 r for
// g = 0.1 (equal_sphere_budget_fraction keeps 2 % of it as margin). A wider budget keeps more candidates (a settled
// 2 mm bed: 5.3 instead of 3.6 pairs per grain), which costs every step, so it is taken only while rebuilds come
// often: when the last interval, scaled to the base budget (as if displacements grew linearly in time), was shorter
// than kWideBudgetBelowSteps steps. The
// schedule never changes results (a candidate out of contact adds nothing), only the cost.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "vtap/vec3.hpp"

namespace vtap {

// The two largest of a set of squared displacements (first >= second), the rebuild trigger's input; an OpenMP
// reduction (largest_two) merges the threads' pairs, whose result does not depend on the split.
struct LargestTwo {
    double first = 0.0;
    double second = 0.0;
    void add(double v) {
        if (v > second) {
            if (v > first) {
                second = first;
                first = v;
            } else {
                second = v;
            }
        }
    }
    void merge(const LargestTwo& o) {
        add(o.first);
        add(o.second);
    }
};
#pragma omp declare reduction(largest_two : vtap::LargestTwo : omp_out.merge(omp_in)) initializer(omp_priv = vtap::LargestTwo())

struct CandidatePair {
    std::uint32_t i;  // i < j
    std::uint32_t j;
    bool operator==(const CandidatePair& o) const { return i == o.i && j == o.j; }
    bool operator<(const CandidatePair& o) const { return i < o.i || (i == o.i && j < o.j); }
};

// Largest displacement budget / r that is provably safe for equal spheres under an overlap guard of
// max_overlap_ratio (see above); 0 when the guard is too loose for any (g >= 2 - sqrt(2)).
double equal_sphere_budget_fraction(double max_overlap_ratio);
// Measured (performance.md, session 8): a pour of 1e4 grains rebuilding every ~56 steps at the base budget ran at
// 0.62x the time per step with the wide one (2.3x fewer builds); a settled 5e4 bed rebuilding every ~330 steps ran
// 1.03x slower with it (its rattling grains wander diffusively: only 1.5x fewer builds, for 33 % more candidates).
inline constexpr double kWideBudgetBelowSteps = 150.0;

// A slab holding more than this share of all grains (a cut next to a grain much larger than the rest: its halo
// spans that grain's reach) leaves too little to gain: one triangulation instead. Two 2-thread builds of the
// tri-modal 1e4 bed (one 21 mm grain in a 28 mm cylinder) ran no faster cut in two than whole.
inline constexpr double kMaxSlabShare = 0.7;

// A build on several threads triangulates slabs of the grains, one per thread, instead of all of them (CGAL's own
// parallel insertion gained nothing at these sizes, performance-facts.md). Slab s holds the grains at home in it
// (centre between two cuts along the longest side of the bounding box, cut at quantiles: equal home counts) and every
// grain that can reach one of them (gap < limit). A pair with a gap below the limit then lies wholly in its lower
// grain's home slab, and an edge of the triangulation of all grains is an edge of the triangulation of any subset
// holding both ends (removing points keeps an empty power sphere empty), so the slabs' edges, gap-filtered, are a
// superset of the single build's list. Extra candidates never change results (a pair apart adds nothing), so any
// thread count gives the same forces. Slabs of fewer than DetectorPolicy::min_grains_per_slab home grains are not
// worth a thread. Returns `slabs` member lists (ascending indices; one list of all grains for slabs <= 1) and, in
// home_of if given, each grain's home slab. Each slab keeps the pairs whose lower grain is at home in it: no pair is
// extracted twice, and the slabs sort their lists in parallel.
std::vector<std::vector<std::uint32_t>> slab_members(const double* xyz, const double* radii, std::size_t n,
                                                     int slabs, double limit,
                                                     std::vector<std::uint16_t>* home_of = nullptr);

struct DetectorPolicy {
    // displacement budget = rebuild_fraction × smallest radius (see the header comment for why 0.1).
    double rebuild_fraction = 0.1;
    // a build on T threads cuts the grains into min(T, n / min_grains_per_slab) slabs (see slab_members)
    std::size_t min_grains_per_slab = 4096;
    void validate() const;
};

struct DetectorStats {
    std::uint64_t rebuilds = 0;
    std::uint64_t steps_since_rebuild = 0;
    double build_s = 0.0;    // total wall time in triangulation builds
    double extract_s = 0.0;  // total wall time extracting / filtering pairs (incl. hidden-vertex search)
    std::size_t candidates = 0;         // pairs in the current list
    std::size_t hidden_last_build = 0;  // grains that were not vertices of the last triangulation
    std::size_t hidden_total = 0;       // summed over all builds
    std::uint64_t wide_builds = 0;      // builds that took the equal-sphere budget (see above)
    std::size_t slabs_last_build = 0;   // triangulations the last build was cut into (see slab_members)
    std::size_t triangulated_last_build = 0;  // grains in them (n for one; more with the slabs' halos)
    double candidates_per_grain(std::size_t n) const { return n ? double(candidates) / double(n) : 0.0; }
};

class ContactDetector {
public:
    explicit ContactDetector(DetectorPolicy policy = {});

    const DetectorPolicy& policy() const { return policy_; }
    void set_policy(const DetectorPolicy& p);

    // OpenMP threads for the per-step displacement check (the world passes its own count; 0 = OpenMP default).
    void set_threads(int threads) { threads_ = threads; }

    // Forces the next update() to rebuild (grains added / removed, radii changed, state loaded).
    void invalidate() { valid_ = false; }

    // The world's overlap guard (max_overlap_ratio), which the equal-sphere budget relies on; 0 (the default of a
    // detector used on its own) never widens the budget.
    void set_overlap_guard(double max_overlap_ratio) { overlap_guard_ = max_overlap_ratio; }

    // Call once per step with the current centres; common_translation_m is the container's total displacement
    // (any frame: only its change since the last build is used). Rebuilds when the policy says so.
    // Returns true when a build happened. Positions must be finite (the world checks before calling).
    bool update(const double* xyz, const double* radii, std::size_t n, const Vec3& common_translation_m);

    // Same, for a caller that already measured the two largest |d_i - T|^2 while moving the grains (saves a pass over
    // them): computed against reference_xyz() and reference_translation_m().
    bool update_with_displacement(const LargestTwo& worst_displacement_sq, const double* xyz, const double* radii,
                                  std::size_t n, const Vec3& common_translation_m);
    bool valid_for(std::size_t n) const { return valid_ && reference_xyz_.size() == 3 * n; }
    const double* reference_xyz() const { return reference_xyz_.data(); }
    const Vec3& reference_translation_m() const { return reference_translation_; }

    // Always rebuild now.
    void rebuild(const double* xyz, const double* radii, std::size_t n, const Vec3& common_translation_m);

    const std::vector<CandidatePair>& pairs() const { return pairs_; }
    const std::vector<std::uint32_t>& hidden_last_build() const { return hidden_; }
    const DetectorStats& stats() const { return stats_; }
    double displacement_budget_m() const { return budget_m_; }
    // The farthest a single grain can move (relative to the common translation) before the trigger fires.
    double max_displacement_m() const { return 2.0 * budget_m_; }
    // True when the two largest displacements (squared) exceed the budget together.
    bool exceeds_budget(const LargestTwo& worst_displacement_sq) const {
        return std::sqrt(worst_displacement_sq.first) + std::sqrt(worst_displacement_sq.second) > 2.0 * budget_m_;
    }

private:
    bool needs_rebuild(const double* xyz, std::size_t n, const Vec3& translation) const;

    DetectorPolicy policy_;
    int threads_ = 0;
    bool valid_ = false;
    std::vector<double> reference_xyz_;  // centres at the last build
    Vec3 reference_translation_ = Vec3::Zero();
    double budget_m_ = 0.0;
    double budget_fraction_ = 0.0;  // budget_m_ / r of the last build
    double overlap_guard_ = 0.0;
    std::vector<CandidatePair> pairs_;
    std::vector<std::uint32_t> hidden_;
    DetectorStats stats_;
};

}  // namespace vtap
