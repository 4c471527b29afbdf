// Contact detection against an independent oracle.
//
// The detector keeps a stale triangulation between rebuilds (rebuild when the two grains that moved most have moved
// 0.2 r_min together, relative to the container); whether that misses contacts in a dense polydisperse bed is an empirical question, so this test
// pours one (2000 grains, diameters uniform in 1–5 mm, in a cylinder), then taps it, and at EVERY step compares the
// engine's set of touching grain pairs with a plain cell list written here. Tolerance: none — the two sets must be
// identical (a missed contact is a grain passing through another; a spurious one a force from nowhere).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <utility>
#include <vector>

#include "vtap/contact_detector.hpp"
#include "vtap/rng.hpp"
#include "vtap/world.hpp"

namespace {

using Pair = std::pair<std::uint32_t, std::uint32_t>;

// Oracle: uniform cell grid (flat arrays) with cell edge = largest diameter; every touching pair (d < ri + rj),
// i < j, found by testing each grain against the grains of its 27 neighbouring cells.
std::vector<Pair> oracle_touching_pairs(const std::vector<double>& x, const std::vector<double>& r) {
    const std::size_t n = r.size();
    const double cell = 2.0 * *std::max_element(r.begin(), r.end());
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], x[3 * i + k]);
            hi[k] = std::max(hi[k], x[3 * i + k]);
        }
    long dims[3];
    for (int k = 0; k < 3; ++k) dims[k] = static_cast<long>((hi[k] - lo[k]) / cell) + 1;
    std::vector<long> cell_of(n);
    std::vector<std::uint32_t> start(dims[0] * dims[1] * dims[2] + 1, 0), members(n);
    for (std::size_t i = 0; i < n; ++i) {
        long c[3];
        for (int k = 0; k < 3; ++k) c[k] = std::min(dims[k] - 1, static_cast<long>((x[3 * i + k] - lo[k]) / cell));
        cell_of[i] = (c[2] * dims[1] + c[1]) * dims[0] + c[0];
        ++start[cell_of[i] + 1];
    }
    for (std::size_t c = 0; c + 1 < start.size(); ++c) start[c + 1] += start[c];
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) members[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
    // Each unordered pair of cells once: the cell itself and its 13 "forward" neighbours.
    std::vector<Pair> out;
    auto touching = [&](std::uint32_t i, std::uint32_t j) {
        const double dx = x[3 * i] - x[3 * j], dy = x[3 * i + 1] - x[3 * j + 1], dz = x[3 * i + 2] - x[3 * j + 2];
        const double s = r[i] + r[j];
        return dx * dx + dy * dy + dz * dz < s * s;
    };
    for (long cz = 0; cz < dims[2]; ++cz)
        for (long cy = 0; cy < dims[1]; ++cy)
            for (long cx = 0; cx < dims[0]; ++cx) {
                const long c = (cz * dims[1] + cy) * dims[0] + cx;
                for (std::uint32_t p = start[c]; p < start[c + 1]; ++p)
                    for (std::uint32_t q = p + 1; q < start[c + 1]; ++q)
                        if (touching(members[p], members[q]))
                            out.emplace_back(std::min(members[p], members[q]), std::max(members[p], members[q]));
                for (long az = cz; az <= cz + 1; ++az)
                    for (long ay = cy - 1; ay <= cy + 1; ++ay)
                        for (long ax = cx - 1; ax <= cx + 1; ++ax) {
                            // forward half: (dz, dy, dx) lexicographically > (0, 0, 0)
                            const long dz = az - cz, dy = ay - cy, dx = ax - cx;
                            if (dz == 0 && (dy < 0 || (dy == 0 && dx <= 0))) continue;
                            if (ax < 0 || ay < 0 || ax >= dims[0] || ay >= dims[1] || az >= dims[2]) continue;
                            const long d = (az * dims[1] + ay) * dims[0] + ax;
                            for (std::uint32_t p = start[c]; p < start[c + 1]; ++p)
                                for (std::uint32_t q = start[d]; q < start[d + 1]; ++q)
                                    if (touching(members[p], members[q]))
                                        out.emplace_back(std::min(members[p], members[q]),
                                                         std::max(members[p], members[q]));
                        }
            }
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<Pair> engine_touching_pairs(const vtap::World& w) {
    std::vector<Pair> out;
    for (const auto& c : w.contacts()) out.emplace_back(c.i, c.j);
    std::sort(out.begin(), out.end());
    return out;
}

// Random sequential placement without overlap in a cylinder (largest first), brute force: setup only.
std::vector<double> place_in_cylinder(const std::vector<double>& radii, double cyl_radius, double z0, double z1,
                                      vtap::Rng& rng) {
    std::vector<double> xyz;
    for (std::size_t i = 0; i < radii.size(); ++i) {
        const double r = radii[i];
        for (int attempt = 0;; ++attempt) {
            if (attempt > 200000) ADD_FAILURE() << "could not place grain " << i;
            const double rho_max = cyl_radius - r * 1.01;
            const double px = rng.uniform(-rho_max, rho_max), py = rng.uniform(-rho_max, rho_max);
            if (px * px + py * py > rho_max * rho_max) continue;
            const double pz = rng.uniform(z0 + r * 1.01, z1 - r);
            bool free = true;
            for (std::size_t j = 0; j < i && free; ++j) {
                const double dx = px - xyz[3 * j], dy = py - xyz[3 * j + 1], dz = pz - xyz[3 * j + 2];
                const double s = r + radii[j] + 1e-5;
                free = dx * dx + dy * dy + dz * dz >= s * s;
            }
            if (free) {
                xyz.insert(xyz.end(), {px, py, pz});
                break;
            }
        }
    }
    return xyz;
}

struct OracleRun {
    std::size_t checked_steps = 0, max_contacts = 0;
    vtap::DetectorStats stats;
};

// Pours the grains (placed loosely in the cylinder) under gravity, then one tap (the container rises 1 mm and comes
// back at 0.2 m/s), comparing the engine's touching pairs with the oracle's after every step.
OracleRun pour_and_tap_checked(const std::vector<double>& radii, double cyl_radius, double column_height_m,
                               double pour_time_s, vtap::Rng& rng, const char* label, int threads = 1,
                               std::size_t min_grains_per_slab = vtap::DetectorPolicy{}.min_grains_per_slab) {
    const auto wall_clock0 = std::chrono::steady_clock::now();
    const std::size_t n = radii.size();
    const std::vector<double> xyz = place_in_cylinder(radii, cyl_radius, 0.0, column_height_m, rng);
    // One thread unless the build's slabs are under test: this test is about detection (thread invariance is tested
    // elsewhere), and the CI machine is shared.
    vtap::World world(vtap::ContactModel::hertz_mindlin, vtap::Vec3(0, 0, -9.81), 7, threads);
    vtap::DetectorPolicy policy = world.detector_policy();
    policy.min_grains_per_slab = min_grains_per_slab;
    world.set_detector_policy(policy);
    // e = 0.7 keeps the step large (the stable limit needs more steps per contact for stronger damping).
    vtap::Material grain{2500.0, 1e7, 0.3, 0.7, 0.5, 0.0};
    const int m = world.add_material(grain);
    world.add_cylinder(cyl_radius, 0.0, 0.2, true, m);
    world.add_spheres(xyz.data(), radii.data(), n, m, 0, nullptr);
    world.set_dt_s(world.critical_dt_s());
    const double dt = world.dt_s();

    OracleRun run;
    std::size_t total_contacts = 0;
    auto run_checked = [&](std::size_t steps) {
        for (std::size_t s = 0; s < steps; ++s) {
            world.step(1);
            const auto engine = engine_touching_pairs(world);
            const auto oracle = oracle_touching_pairs(world.particles().position_m, world.particles().radius_m);
            if (engine != oracle) {
                std::vector<Pair> missed, spurious;
                std::set_difference(oracle.begin(), oracle.end(), engine.begin(), engine.end(),
                                    std::back_inserter(missed));
                std::set_difference(engine.begin(), engine.end(), oracle.begin(), oracle.end(),
                                    std::back_inserter(spurious));
                ADD_FAILURE() << label << ", step " << world.step_count() << ": " << missed.size() << " missed, "
                              << spurious.size() << " spurious contacts (of " << oracle.size() << ")"
                              << (missed.empty() ? "" : "; first missed " + std::to_string(missed[0].first) + "-" +
                                                            std::to_string(missed[0].second));
                return false;
            }
            ++run.checked_steps;
            total_contacts += oracle.size();
            run.max_contacts = std::max(run.max_contacts, oracle.size());
        }
        return true;
    };
    if (run_checked(static_cast<std::size_t>(pour_time_s / dt))) {
        const double t0 = world.time_s();
        world.set_container_trajectory({t0, t0 + 0.01, t0 + 0.015, t0 + 0.0151}, {0.0, 0.001, 0.0, 0.0},
                                       {0.0, 0.0, -0.2, 0.0});
        run_checked(static_cast<std::size_t>(0.02 / dt));
    }
    run.stats = world.detector().stats();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_clock0).count();
    std::printf("oracle (%s): %zu grains, %zu steps checked, mean %.0f / max %zu touching pairs, %llu rebuilds "
                "(%llu with the equal-sphere budget), %.2f candidates per grain, %zu hidden (total), dt %.3g s, "
                "%.1f s\n",
                label, n, run.checked_steps, double(total_contacts) / double(std::max<std::size_t>(run.checked_steps, 1)),
                run.max_contacts, static_cast<unsigned long long>(run.stats.rebuilds),
                static_cast<unsigned long long>(run.stats.wide_builds), run.stats.candidates_per_grain(n),
                run.stats.hidden_total, dt, seconds);
    return run;
}

}  // namespace

TEST(ContactDetectorOracle, DensePolydisperseBedEveryStepMatchesCellList) {
    const std::size_t n = 2000;
    vtap::Rng rng(12345);
    std::vector<double> radii(n);
    for (auto& r : radii) r = 0.5 * rng.uniform(0.001, 0.005);  // diameters 1–5 mm: size ratio 5:1
    std::sort(radii.begin(), radii.end(), std::greater<double>());
    // Loose random packing (solid fraction ~0.38) that collapses to ~0.6 under gravity.
    const OracleRun run = pour_and_tap_checked(radii, 0.025, 0.052, 0.065, rng, "polydisperse 1-5 mm");
    // The test must exercise what it claims: a dense bed (many contacts) and many rebuilds with stale steps between.
    EXPECT_GT(run.max_contacts, 3 * n / 2) << "the bed never became dense (coordination number > 3)";
    EXPECT_GT(run.stats.rebuilds, 20u);
    EXPECT_LT(run.stats.rebuilds, run.checked_steps / 3) << "rebuilt nearly every step: the stale list was never tested";
    EXPECT_EQ(run.stats.wide_builds, 0u) << "mixed sizes must keep the base budget";
}

// The same bed with every build cut into three slabs (three threads, slabs of >= 256 grains; see slab_members):
// the slabs' lists must be as complete as one triangulation's.
TEST(ContactDetectorOracle, DensePolydisperseBedBuiltInSlabsEveryStepMatchesCellList) {
    const std::size_t n = 2000;
    vtap::Rng rng(12345);
    std::vector<double> radii(n);
    for (auto& r : radii) r = 0.5 * rng.uniform(0.001, 0.005);
    std::sort(radii.begin(), radii.end(), std::greater<double>());
    const OracleRun run = pour_and_tap_checked(radii, 0.025, 0.052, 0.065, rng, "polydisperse 1-5 mm, 3 slabs", 3, 256);
    EXPECT_EQ(run.stats.slabs_last_build, 3u);
    EXPECT_GT(run.max_contacts, 3 * n / 2) << "the bed never became dense (coordination number > 3)";
    EXPECT_GT(run.stats.rebuilds, 20u);
}

// Equal spheres: while the pour rebuilds often, the detector takes the wider budget whose safety is proven (not
// measured) in contact_detector.hpp; the oracle checks the proof's consequence at every step, with grains landing
// at up to ~1 m/s and the overlap guard's full margin in play.
TEST(ContactDetectorOracle, EqualSpheresWithTheWideBudgetEveryStepMatchCellList) {
    const std::size_t n = 2000;
    vtap::Rng rng(2024);
    const std::vector<double> radii(n, 1.25e-3);
    const OracleRun run = pour_and_tap_checked(radii, 0.02, 0.09, 0.12, rng, "equal 2.5 mm");
    EXPECT_GT(run.max_contacts, 3 * n / 2) << "the bed never became dense (coordination number > 3)";
    EXPECT_GT(run.stats.wide_builds, 10u) << "the wide budget was never used";
    EXPECT_LT(run.stats.rebuilds, run.checked_steps / 10) << "rebuilt nearly every step: the stale list was never tested";
}

// A hidden vertex (a weighted point with an empty power cell, not a vertex of the triangulation) made on purpose.
// A grain p can only be hidden if some q has |p - q|^2 < r_q^2 - r_p^2 (p loses even at its own centre), so the
// small grain's centre must lie inside the big one: big (R = 5) at the origin, small (r = 0.5) at z = 4 — it beats
// the big grain only above z = 5.09 — and a third grain (r = 0.5) at z = 4.9, which beats the small one everywhere
// above z = 4.45: the small grain's power cell is empty. Its contacts (with the big and the third grain) are not
// triangulation edges; the exact fallback must find them. Far grains make the triangulation 3-D.
TEST(ContactDetectorHidden, HiddenGrainContactsAreFound) {
    std::vector<double> xyz = {0, 0, 0, 0, 0, 4.0, 0, 0, 4.9};
    std::vector<double> radii = {5.0, 0.5, 0.5};
    for (int k = 0; k < 8; ++k) {
        const double a = k * 0.785398;
        xyz.insert(xyz.end(), {12 * std::cos(a), 12 * std::sin(a), (k % 2 ? 3.0 : -3.0)});
        radii.push_back(1.0);
    }
    vtap::ContactDetector detector;
    detector.rebuild(xyz.data(), radii.data(), radii.size(), vtap::Vec3::Zero());
    ASSERT_EQ(detector.stats().hidden_last_build, 1u);
    ASSERT_EQ(detector.hidden_last_build().at(0), 1u);
    const auto& pairs = detector.pairs();
    auto has = [&](std::uint32_t i, std::uint32_t j) {
        return std::find(pairs.begin(), pairs.end(), vtap::CandidatePair{i, j}) != pairs.end();
    };
    EXPECT_TRUE(has(0, 1)) << "hidden grain's contact with the big grain missing";
    EXPECT_TRUE(has(1, 2)) << "hidden grain's contact with the third grain missing";
    EXPECT_TRUE(has(0, 2));

    // Same through the World (overlap check relaxed: a hidden grain overlaps its neighbour by more than its radius).
    vtap::World world(vtap::ContactModel::linear_spring_dashpot, vtap::Vec3::Zero(), 1, 1);
    const int m = world.add_material(vtap::Material{2500.0, 1e7, 0.3, 0.5, 0.5, 0.0});
    std::vector<double> xyz_m(xyz.size()), radii_m(radii.size());
    for (std::size_t k = 0; k < xyz.size(); ++k) xyz_m[k] = 1e-3 * xyz[k];
    for (std::size_t k = 0; k < radii.size(); ++k) radii_m[k] = 1e-3 * radii[k];
    world.add_spheres(xyz_m.data(), radii_m.data(), radii_m.size(), m, 0, nullptr);
    world.set_max_overlap_ratio(10.0);
    world.set_dt_s(0.01 * world.critical_dt_s());
    world.step(1);
    std::vector<Pair> touching;
    for (const auto& c : world.contacts()) touching.emplace_back(c.i, c.j);
    std::sort(touching.begin(), touching.end());
    EXPECT_EQ(touching, (std::vector<Pair>{{0, 1}, {0, 2}, {1, 2}}));
    EXPECT_EQ(world.detector().stats().hidden_last_build, 1u);
}

// A rigid translation of the whole bed (riding on the container) must not trigger rebuilds.
TEST(ContactDetectorPolicy, RigidTranslationWithContainerDoesNotRebuild) {
    std::vector<double> xyz, radii;
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j)
            for (int k = 0; k < 5; ++k) {
                xyz.insert(xyz.end(), {i * 2.1e-3, j * 2.1e-3 + 1e-4 * i, k * 2.1e-3 + 1e-4 * j});
                radii.push_back(1e-3);
            }
    vtap::ContactDetector detector;
    detector.rebuild(xyz.data(), radii.data(), radii.size(), vtap::Vec3(0, 0, 0.01));
    const auto rebuilds = detector.stats().rebuilds;
    std::vector<double> moved = xyz;
    for (std::size_t i = 0; i < radii.size(); ++i) moved[3 * i + 2] += 0.005;  // 5 r: far beyond the budget
    EXPECT_FALSE(detector.update(moved.data(), radii.data(), radii.size(), vtap::Vec3(0, 0, 0.015)));
    EXPECT_EQ(detector.stats().rebuilds, rebuilds);
    // ... but grains moving relative to the rest do, once the two that moved most have moved more than 2 x the
    // budget (0.1 r) together: a lone grain up to 0.2 r, or two grains beyond 0.1 r each.
    ASSERT_DOUBLE_EQ(detector.displacement_budget_m(), 0.1e-3);
    moved[2] += 0.19e-3;
    EXPECT_FALSE(detector.update(moved.data(), radii.data(), radii.size(), vtap::Vec3(0, 0, 0.015)));
    moved[3 * 7] += 0.011e-3;  // a second grain: 0.19 + 0.011 > 0.2
    EXPECT_TRUE(detector.update(moved.data(), radii.data(), radii.size(), vtap::Vec3(0, 0, 0.015)));
    std::vector<double> two = moved;  // from the new build: two grains at 0.11 r each
    two[3 * 3] -= 0.11e-3;
    two[3 * 9 + 1] += 0.105e-3;
    EXPECT_TRUE(detector.update(two.data(), radii.data(), radii.size(), vtap::Vec3(0, 0, 0.015)));
    std::vector<double> lone = two;  // from that build: one grain at 0.21 r
    lone[3 * 4 + 2] += 0.21e-3;
    EXPECT_TRUE(detector.update(lone.data(), radii.data(), radii.size(), vtap::Vec3(0, 0, 0.015)));
    EXPECT_DOUBLE_EQ(detector.max_displacement_m(), 0.2e-3);
    // and a changed grain count always rebuilds
    EXPECT_TRUE(detector.update(moved.data(), radii.data(), radii.size() - 1, vtap::Vec3(0, 0, 0.015)));
}

// The trigger's reduction: the two largest values whatever the order and the split between threads.
TEST(ContactDetectorPolicy, LargestTwoIsOrderAndSplitIndependent) {
    const std::vector<double> v = {0.3, 4.0, 1.0, 4.0, 2.5, 0.0, 3.9};
    vtap::LargestTwo all;
    for (double x : v) all.add(x);
    EXPECT_EQ(all.first, 4.0);
    EXPECT_EQ(all.second, 4.0);  // a tie counts twice: two grains at the same distance
    for (std::size_t cut = 0; cut <= v.size(); ++cut) {
        vtap::LargestTwo a, b;
        for (std::size_t k = 0; k < v.size(); ++k) (k < cut ? a : b).add(v[k]);
        b.merge(a);
        EXPECT_EQ(b.first, 4.0);
        EXPECT_EQ(b.second, 4.0);
    }
    vtap::LargestTwo lone;
    for (double x : {0.5, 9.0, 0.25}) lone.add(x);
    EXPECT_EQ(lone.first, 9.0);
    EXPECT_EQ(lone.second, 0.5);
}
