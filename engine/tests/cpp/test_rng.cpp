// vtap::Rng: reference streams (splitmix64 seeding, xoshiro256** output), ranges, moments, state round trips.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "vtap/rng.hpp"

using vtap::Rng;

TEST(Rng, SeedingIsSplitmix64) {
    // splitmix64 from 0: the published first outputs (Vigna's reference splitmix64.c).
    Rng rng(0);
    const std::array<std::uint64_t, 4> expected = {0xe220a8397b1dcdafull, 0x6e789e6aa1b965f4ull,
                                                   0x06c45d188009454full, 0xf88bb8a8724c81ecull};
    EXPECT_EQ(rng.state(), expected);
}

TEST(Rng, Xoshiro256StarStarReferenceStream) {
    // Reference outputs of xoshiro256** from the state {1, 2, 3, 4} (as in the rand_xoshiro test vectors).
    Rng rng(0);
    rng.set_state({1, 2, 3, 4});
    const std::uint64_t expected[10] = {11520ull, 0ull, 1509978240ull, 1215971899390074240ull,
                                        1216172134540287360ull, 607988272756665600ull, 16172922978634559625ull,
                                        8476171486693032832ull, 10595114339597558777ull, 2904607092377533576ull};
    for (std::uint64_t e : expected) EXPECT_EQ(rng.next_u64(), e);
}

TEST(Rng, UniformRangeAndMoments) {
    Rng rng(7);
    const int n = 200000;
    double sum = 0.0, sum2 = 0.0;
    for (int i = 0; i < n; ++i) {
        const double u = rng.uniform01();
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        sum += u;
        sum2 += u * u;
    }
    // Mean 1/2 with standard error sqrt(1/12 / n) = 6.5e-4: 5 sigma.
    EXPECT_NEAR(sum / n, 0.5, 5 * std::sqrt(1.0 / 12.0 / n));
    EXPECT_NEAR(sum2 / n - std::pow(sum / n, 2), 1.0 / 12.0, 2e-3);
    for (int i = 0; i < 1000; ++i) {
        const double x = rng.uniform(-3.0, 2.0);
        ASSERT_GE(x, -3.0);
        ASSERT_LT(x, 2.0);
    }
}

TEST(Rng, NormalMoments) {
    Rng rng(11);
    const int n = 200000;
    double s1 = 0, s2 = 0, s4 = 0;
    for (int i = 0; i < n; ++i) {
        const double x = rng.normal();
        ASSERT_TRUE(std::isfinite(x));
        s1 += x;
        s2 += x * x;
        s4 += x * x * x * x;
    }
    // Standard errors: mean 1/sqrt(n) = 2.2e-3, variance sqrt(2/n) = 3.2e-3, 4th moment sqrt(96/n) = 2.2e-2; 5 sigma.
    EXPECT_NEAR(s1 / n, 0.0, 5 / std::sqrt(n));
    EXPECT_NEAR(s2 / n, 1.0, 5 * std::sqrt(2.0 / n));
    EXPECT_NEAR(s4 / n, 3.0, 5 * std::sqrt(96.0 / n));
}

TEST(Rng, SameSeedSameStreamDifferentSeedDifferentStream) {
    Rng a(123), b(123), c(124);
    bool differs = false;
    for (int i = 0; i < 100; ++i) {
        const std::uint64_t x = a.next_u64();
        EXPECT_EQ(x, b.next_u64());
        differs |= x != c.next_u64();
    }
    EXPECT_TRUE(differs);
}

TEST(Rng, FullStateRestoresTheCachedNormal) {
    Rng rng(5);
    rng.normal();  // leaves the second Box–Muller value cached
    const vtap::RngState saved = rng.full_state();
    EXPECT_TRUE(saved.has_cached);
    const double next1 = rng.normal(), next2 = rng.normal(), next3 = rng.normal();
    Rng other(999);
    other.set_full_state(saved);
    EXPECT_EQ(other.normal(), next1);
    EXPECT_EQ(other.normal(), next2);
    EXPECT_EQ(other.normal(), next3);
    // set_state drops the cache: the next normal is a fresh pair, not the cached value.
    Rng third(1);
    third.set_state(saved.s);
    EXPECT_NE(third.normal(), next1);
}

TEST(Rng, AllZeroStateIsRejected) {
    Rng rng(1);
    EXPECT_THROW(rng.set_state({0, 0, 0, 0}), std::invalid_argument);
}
