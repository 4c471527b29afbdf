// A build cut into slabs (contact_detector.hpp, slab_members): every pair within reach lies wholly in some slab,
// and the slabs' candidate list holds the single triangulation's, whatever the slab count. Checked by brute force on
// a wide size mix (21 : 3 : 0.6 mm, the paper's 35:5:1 blend), where the halo at a cut is set by the coarse grains.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <cstdint>
#include <vector>

#include "vtap/contact_detector.hpp"
#include "vtap/rng.hpp"

namespace {

struct Cloud {
    std::vector<double> xyz, radii;
};

// Grains at random in a box (overlaps allowed: membership is geometry only), a few coarse among many fines.
Cloud trimodal_cloud(std::size_t n, std::uint64_t seed) {
    vtap::Rng rng(seed);
    Cloud c;
    for (std::size_t i = 0; i < n; ++i) {
        const double u = rng.uniform(0.0, 1.0);
        c.radii.push_back(u < 0.003 ? 10.5e-3 : u < 0.05 ? 1.5e-3 : 0.3e-3);
        c.xyz.insert(c.xyz.end(), {rng.uniform(0.0, 0.03), rng.uniform(0.0, 0.03), rng.uniform(0.0, 0.08)});
    }
    return c;
}

bool within(const Cloud& c, std::size_t a, std::size_t b, double limit) {
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) d2 += (c.xyz[3 * a + k] - c.xyz[3 * b + k]) * (c.xyz[3 * a + k] - c.xyz[3 * b + k]);
    const double reach = c.radii[a] + c.radii[b] + limit;
    return d2 < reach * reach;
}

}  // namespace

TEST(ContactDetectorSlabs, EveryPairWithinReachLiesInItsLowerGrainsHomeSlab) {
    const Cloud c = trimodal_cloud(3000, 7);
    const std::size_t n = c.radii.size();
    const double limit = 2.0 * 0.1 * 0.3e-3;
    for (int slabs : {1, 2, 3, 5}) {
        std::vector<std::uint16_t> home;
        const auto members = vtap::slab_members(c.xyz.data(), c.radii.data(), n, slabs, limit, &home);
        ASSERT_EQ(members.size(), std::size_t(slabs));
        ASSERT_EQ(home.size(), n);
        std::vector<std::vector<char>> in(members.size(), std::vector<char>(n, 0));
        std::size_t total = 0;
        for (std::size_t s = 0; s < members.size(); ++s) {
            EXPECT_TRUE(std::is_sorted(members[s].begin(), members[s].end()));
            EXPECT_GT(members[s].size(), n / std::size_t(slabs) / 2) << "slab " << s << " of " << slabs;
            for (std::uint32_t i : members[s]) in[s][i] = 1;
            total += members[s].size();
        }
        std::vector<std::size_t> homes(members.size(), 0);
        for (std::size_t i = 0; i < n; ++i) {
            ASSERT_LT(home[i], members.size());
            EXPECT_TRUE(in[home[i]][i]) << "grain " << i << " is not a member of its home slab";
            ++homes[home[i]];
        }
        for (std::size_t h : homes) EXPECT_NEAR(double(h), double(n) / slabs, 1.0 + 0.01 * n);  // cut at quantiles
        if (slabs == 1) EXPECT_EQ(total, n);
        if (slabs > 1) EXPECT_LT(total, std::size_t(slabs) * n) << "every grain in every slab: no cut at all";
        std::size_t uncovered = 0;
        for (std::size_t a = 0; a < n; ++a)
            for (std::size_t b = a + 1; b < n; ++b) {
                if (!within(c, a, b, limit)) continue;
                uncovered += !(in[home[a]][a] && in[home[a]][b]);  // a < b: a is the lower grain
            }
        EXPECT_EQ(uncovered, 0u) << slabs << " slabs";
    }
}

TEST(ContactDetectorSlabs, SlabBuildHoldsTheSingleBuildsCandidates) {
    const Cloud c = trimodal_cloud(3000, 11);
    const std::size_t n = c.radii.size();
    vtap::DetectorPolicy policy;
    policy.min_grains_per_slab = 200;
    vtap::ContactDetector single(policy);
    single.set_threads(1);
    single.rebuild(c.xyz.data(), c.radii.data(), n, vtap::Vec3::Zero());
    ASSERT_EQ(single.stats().slabs_last_build, 1u);
    const auto& one = single.pairs();
    ASSERT_GT(one.size(), n / 4);  // a loose cloud: ~0.5 candidates per grain
    for (int threads : {2, 3, 4}) {
        vtap::ContactDetector cut(policy);
        cut.set_threads(threads);
        cut.rebuild(c.xyz.data(), c.radii.data(), n, vtap::Vec3::Zero());
        EXPECT_EQ(cut.stats().slabs_last_build, std::size_t(threads));
        EXPECT_GT(cut.stats().triangulated_last_build, n);  // the halos
        EXPECT_LT(cut.stats().triangulated_last_build, std::size_t(threads) * n);
        const auto& many = cut.pairs();
        EXPECT_TRUE(std::is_sorted(many.begin(), many.end()));
        EXPECT_TRUE(std::adjacent_find(many.begin(), many.end()) == many.end()) << "duplicate pairs";
        EXPECT_TRUE(std::includes(many.begin(), many.end(), one.begin(), one.end())) << threads << " slabs";
        // every extra candidate is within reach (the same gap filter), so extras are few
        for (const auto& p : many) EXPECT_TRUE(within(c, p.i, p.j, 2.0 * cut.displacement_budget_m()));
        EXPECT_LT(many.size(), one.size() + one.size() / 10);
    }
    // too few grains for two slabs of min_grains_per_slab: one triangulation
    policy.min_grains_per_slab = 2000;
    vtap::ContactDetector small(policy);
    small.set_threads(2);
    small.rebuild(c.xyz.data(), c.radii.data(), n, vtap::Vec3::Zero());
    EXPECT_EQ(small.stats().slabs_last_build, 1u);
    EXPECT_TRUE(small.pairs() == one);
}

// A grain much larger than the rest next to the cut: its reach puts most grains in both slabs, so the build stays
// whole (kMaxSlabShare), with the same list.
TEST(ContactDetectorSlabs, AHugeGrainAtTheCutKeepsTheBuildWhole) {
    vtap::Rng rng(5);
    Cloud c;
    c.radii.push_back(0.02);
    c.xyz.insert(c.xyz.end(), {0.015, 0.015, 0.03});
    while (c.radii.size() < 3000) {
        const double x = rng.uniform(0.0, 0.03), y = rng.uniform(0.0, 0.03), z = rng.uniform(0.0, 0.06);
        const double dx = x - 0.015, dy = y - 0.015, dz = z - 0.03;
        if (dx * dx + dy * dy + dz * dz < 0.0205 * 0.0205) continue;  // outside the big grain
        c.radii.push_back(0.3e-3);
        c.xyz.insert(c.xyz.end(), {x, y, z});
    }
    const std::size_t n = c.radii.size();
    vtap::DetectorPolicy policy;
    policy.min_grains_per_slab = 200;
    const std::vector<std::vector<std::uint32_t>> cut =
        vtap::slab_members(c.xyz.data(), c.radii.data(), n, 2, 2.0 * 0.1 * 0.3e-3);
    ASSERT_EQ(cut.size(), 2u);
    EXPECT_GT(double(std::max(cut[0].size(), cut[1].size())), vtap::kMaxSlabShare * double(n));
    vtap::ContactDetector whole(policy), two(policy);
    whole.set_threads(1);
    two.set_threads(2);
    whole.rebuild(c.xyz.data(), c.radii.data(), n, vtap::Vec3::Zero());
    two.rebuild(c.xyz.data(), c.radii.data(), n, vtap::Vec3::Zero());
    EXPECT_EQ(two.stats().slabs_last_build, 1u);
    EXPECT_EQ(two.stats().triangulated_last_build, n);
    EXPECT_TRUE(two.pairs() == whole.pairs());
}

TEST(ContactDetectorSlabs, BadMinGrainsPerSlabIsRefused) {
    vtap::DetectorPolicy policy;
    policy.min_grains_per_slab = 0;
    EXPECT_THROW(vtap::ContactDetector{policy}, std::invalid_argument);
}
