// Particle-size distributions: moments against closed forms, sample statistics against theory (tolerances from the
// sampling error), mass -> number conversion (the paper's 35:5:1 at 70:20:10), sampling by mass, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "vtap/psd.hpp"

using vtap::ParticleSizeDistribution;

namespace {

constexpr double kPi = 3.14159265358979323846;

double sample_mean(const std::vector<double>& d) { return std::accumulate(d.begin(), d.end(), 0.0) / d.size(); }

// 5 standard errors of the mean of d for a distribution with number moments m1, m2.
double mean_tolerance(const ParticleSizeDistribution& psd, std::size_t n) {
    const double var = psd.moment(2) - psd.moment(1) * psd.moment(1);
    return 5.0 * std::sqrt(var / n);
}

std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(Psd, NormalTruncatedMomentsAndSamples) {
    const double mu = 2e-3, sigma = 0.4e-3, a = 1.5e-3, b = 3e-3;
    const auto psd = ParticleSizeDistribution::normal_truncated(mu, sigma, a, b);
    // Closed-form mean of a truncated normal: mu + sigma (phi(alpha) - phi(beta)) / Z.
    auto phi = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * kPi); };
    auto cdf = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
    const double alpha = (a - mu) / sigma, beta = (b - mu) / sigma;
    const double z = cdf(beta) - cdf(alpha);
    EXPECT_NEAR(psd.mean_diameter_m() / (mu + sigma * (phi(alpha) - phi(beta)) / z), 1.0, 1e-13);
    const double var = sigma * sigma * (1 + (alpha * phi(alpha) - beta * phi(beta)) / z -
                                        std::pow((phi(alpha) - phi(beta)) / z, 2));
    EXPECT_NEAR((psd.moment(2) - std::pow(psd.moment(1), 2)) / var, 1.0, 1e-10);
    const std::size_t n = 200000;
    const std::vector<double> d = psd.sample_count(n, 1);
    for (double x : d) {
        ASSERT_GE(x, a);
        ASSERT_LE(x, b);
    }
    EXPECT_NEAR(sample_mean(d), psd.mean_diameter_m(), mean_tolerance(psd, n));
}

TEST(Psd, NarrowNormalInAWideWindow) {
    // The window spans 10^4 standard deviations: the moments must still see the peak.
    const auto psd = ParticleSizeDistribution::normal_truncated(1e-3, 1e-7, 1e-4, 2e-3);
    EXPECT_NEAR(psd.mean_diameter_m() / 1e-3, 1.0, 1e-13);
    // Variance std² = 1e-14 from moments of size 1e-6: 1e-13 relative error in <d²> would be 1e-19.
    EXPECT_NEAR(psd.moment(2) - std::pow(psd.moment(1), 2), 1e-14, 1e-16);
}

TEST(Psd, UniformAndLognormal) {
    const auto u = ParticleSizeDistribution::uniform(2e-3, 6e-3);
    EXPECT_NEAR(u.mean_diameter_m(), 4e-3, 1e-18);
    EXPECT_NEAR(u.moment(3), (std::pow(6e-3, 4) - std::pow(2e-3, 4)) / (4 * 4e-3), 1e-22);
    const std::vector<double> du = u.sample_count(100000, 2);
    EXPECT_NEAR(sample_mean(du), 4e-3, mean_tolerance(u, du.size()));
    // A lognormal with a window far out in the tails has the untruncated moments: <d^k> = m^k exp(k² s² / 2).
    const double median = 1e-4, gsd = 1.5, s = std::log(gsd);
    const auto ln = ParticleSizeDistribution::lognormal(median, gsd, median / 1000, median * 1000);
    EXPECT_NEAR(ln.mean_diameter_m() / (median * std::exp(0.5 * s * s)), 1.0, 1e-12);
    EXPECT_NEAR(ln.moment(3) / (std::pow(median, 3) * std::exp(4.5 * s * s)), 1.0, 1e-12);
    const std::vector<double> dl = ln.sample_count(200000, 3);
    EXPECT_NEAR(sample_mean(dl), ln.mean_diameter_m(), mean_tolerance(ln, dl.size()));
}

TEST(Psd, PaperTrimodalMassToNumber) {
    // 35:5:1 diameters at 70:20:10 by mass: number fractions ∝ w / d³.
    const auto psd = ParticleSizeDistribution::multimodal({3.5e-3, 0.5e-3, 0.1e-3}, {70, 20, 10});
    const double raw[3] = {0.7 / std::pow(35.0, 3), 0.2 / std::pow(5.0, 3), 0.1};
    const double total = raw[0] + raw[1] + raw[2];
    const std::vector<double> nf = psd.number_fractions();
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(nf[k], raw[k] / total, 1e-15);
    EXPECT_GT(nf[2], 0.98);  // ≈ 98 % fines by count
    const std::vector<double> mf = psd.mass_fractions();
    EXPECT_NEAR(mf[0], 0.7, 1e-14);
    EXPECT_NEAR(mf[1], 0.2, 1e-14);
    EXPECT_NEAR(mf[2], 0.1, 1e-14);

    const std::size_t n = 1000000;
    std::vector<int> classes;
    const std::vector<double> d = psd.sample_count(n, 4, &classes);
    std::vector<double> count(3, 0.0), mass(3, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        count[classes[i]] += 1;
        mass[classes[i]] += d[i] * d[i] * d[i];
    }
    const double mass_total = mass[0] + mass[1] + mass[2];
    for (int k = 0; k < 3; ++k) {
        // Binomial count: sigma = sqrt(n p (1 - p)); 5 sigma.
        const double p = nf[k];
        EXPECT_NEAR(count[k], n * p, 5 * std::sqrt(n * p * (1 - p))) << "class " << k;
    }
    // Sample mass fraction of the coarse class: its relative error is that of its count (sqrt((1-p)/(n p)) ≈ 8 %),
    // the other classes' counts are much more precise; 5 sigma.
    const double rel = std::sqrt((1 - nf[0]) / (n * nf[0]));
    EXPECT_NEAR(mass[0] / mass_total, 0.7, 5 * rel * 0.7 * 0.3);
}

TEST(Psd, BroadModesUseTheirOwnThirdMoment) {
    const auto psd = ParticleSizeDistribution::multimodal({3.5e-3, 0.5e-3, 0.1e-3}, {70, 20, 10}, {0.2, 0.2, 0.2});
    EXPECT_NEAR(psd.mass_fractions()[0], 0.7, 1e-13);
    // A mode of relative std s truncated at ±3 s has <d³> = d³ (1 + 3 s² c) with c slightly below 1: fewer grains
    // per unit mass than the discrete mode, so the coarse number fraction is below the discrete value.
    const auto discrete = ParticleSizeDistribution::multimodal({3.5e-3, 0.5e-3, 0.1e-3}, {70, 20, 10});
    EXPECT_LT(psd.number_fractions()[0], discrete.number_fractions()[0]);
    std::vector<int> classes;
    const std::vector<double> d = psd.sample_count(200000, 5, &classes);
    for (std::size_t i = 0; i < d.size(); ++i) {
        const double centre = psd.classes()[classes[i]].centre_m;
        ASSERT_GE(d[i], centre * 0.4 - 1e-18);
        ASSERT_LE(d[i], centre * 1.6 + 1e-18);
    }
}

TEST(Psd, SieveTableUniformInsideClasses) {
    const std::vector<double> edges = {1e-4, 2e-4, 4e-4, 8e-4};
    const auto psd = ParticleSizeDistribution::sieve(edges, {0.2, 0.3, 0.5});
    const std::vector<double> mf = psd.mass_fractions();
    EXPECT_NEAR(mf[0], 0.2, 1e-14);
    EXPECT_NEAR(mf[2], 0.5, 1e-14);
    std::vector<int> classes;
    const std::size_t n = 200000;
    const std::vector<double> d = psd.sample_count(n, 6, &classes);
    std::vector<double> sum(3, 0.0), count(3, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        ASSERT_GE(d[i], edges[classes[i]]);
        ASSERT_LT(d[i], edges[classes[i] + 1]);
        sum[classes[i]] += d[i];
        count[classes[i]] += 1;
    }
    const std::vector<double> nf = psd.number_fractions();
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(count[k], n * nf[k], 5 * std::sqrt(n * nf[k] * (1 - nf[k])));
        const double width = edges[k + 1] - edges[k];
        // Uniform in d: mean at the class midpoint, standard error width / sqrt(12 count).
        EXPECT_NEAR(sum[k] / count[k], 0.5 * (edges[k] + edges[k + 1]), 5 * width / std::sqrt(12 * count[k]));
    }
}

TEST(Psd, SamplingByMassStopsWithinHalfAGrain) {
    const auto psd = ParticleSizeDistribution::multimodal({3.5e-3, 0.5e-3}, {80, 20});
    const double density = 1800.0, target = 0.02;
    const std::vector<double> d = psd.sample_mass(target, density, 7);
    double total = 0.0;
    for (double x : d) total += density * kPi / 6 * x * x * x;
    const double largest = density * kPi / 6 * std::pow(3.5e-3, 3);
    EXPECT_GT(total, target - 0.5 * largest);
    EXPECT_LE(total, target + 0.5 * largest);
    EXPECT_EQ(d, psd.sample_mass(target, density, 7));
    EXPECT_TRUE(psd.sample_mass(0.0, density, 7).empty());
    EXPECT_THROW(psd.sample_mass(1e6, density, 7), std::invalid_argument);  // > 1e8 grains
}

TEST(Psd, DeterministicForASeed) {
    const auto psd = ParticleSizeDistribution::lognormal(1e-4, 1.6, 2e-5, 5e-4);
    EXPECT_EQ(psd.sample_count(1000, 42), psd.sample_count(1000, 42));
    EXPECT_NE(psd.sample_count(1000, 42), psd.sample_count(1000, 43));
}

TEST(Psd, ValidationNamesTheField) {
    EXPECT_NE(message_of([] { ParticleSizeDistribution::normal_truncated(1e-3, -1, 0.5e-3, 2e-3); }).find("std_m"),
              std::string::npos);
    EXPECT_NE(message_of([] { ParticleSizeDistribution::uniform(2e-3, 1e-3); }).find("max_m"), std::string::npos);
    EXPECT_NE(message_of([] { ParticleSizeDistribution::lognormal(1e-3, 1.0, 1e-4, 1e-2); }).find("geometric_std"),
              std::string::npos);
    EXPECT_NE(message_of([] { ParticleSizeDistribution::multimodal({1e-3, 2e-3}, {1}); }).find("mass_fractions"),
              std::string::npos);
    EXPECT_NE(message_of([] { ParticleSizeDistribution::multimodal({1e-3}, {1}, {0.5}); }).find("relative_std[0]"),
              std::string::npos);
    EXPECT_NE(message_of([] { ParticleSizeDistribution::sieve({1e-3, 1e-3}, {1}); }).find("edges_m[1]"),
              std::string::npos);
    EXPECT_NE(message_of([] { ParticleSizeDistribution::multimodal({1e-3}, {-1}); }).find("mass_fractions[0]"),
              std::string::npos);
    // A truncation window in the far tail keeps almost no probability: refused rather than sampled forever.
    EXPECT_THROW(ParticleSizeDistribution::normal_truncated(1e-3, 1e-5, 2e-3, 3e-3), std::invalid_argument);
}
