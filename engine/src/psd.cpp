// Particle-size distributions: validation, moments, deterministic sampling.
#include "vtap/psd.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace vtap {
namespace {

constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void fail(const std::string& field, double value, const std::string& allowed) {
    std::ostringstream msg;
    msg << field << " = " << value << "; allowed: " << allowed;
    throw std::invalid_argument(msg.str());
}

void require_positive(const char* field, double value) {
    if (!std::isfinite(value) || value <= 0.0) fail(field, value, "finite and > 0");
}

void require_range(const char* min_field, double min_m, const char* max_field, double max_m) {
    require_positive(min_field, min_m);
    require_positive(max_field, max_m);
    if (!(max_m > min_m))
        fail(max_field, max_m, std::string("> ") + min_field + " = " + std::to_string(min_m));
}

double standard_normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// Gauss–Legendre nodes/weights on [-1, 1] (Newton on P_n), computed once.
constexpr int kGaussOrder = 32;
struct GaussLegendre {
    std::array<double, kGaussOrder> x{}, w{};
    GaussLegendre() {
        const int n = kGaussOrder;
        for (int i = 0; i < n; ++i) {
            double z = std::cos(kPi * (i + 0.75) / (n + 0.5));
            double dp = 0.0;
            for (int iter = 0; iter < 100; ++iter) {
                double p0 = 1.0, p1 = z;
                for (int k = 2; k <= n; ++k) {
                    const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n * (z * p1 - p0) / (z * z - 1.0);
                const double step = p1 / dp;
                z -= step;
                if (std::abs(step) < 1e-16) break;
            }
            x[i] = z;
            w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
        }
    }
};
const GaussLegendre& gauss_legendre() {
    static const GaussLegendre rule;
    return rule;
}

// ∫_a^b f, composite Gauss–Legendre on 64 panels (the densities integrated here are smooth on [a, b]).
template <class F>
double integrate(const F& f, double a, double b) {
    const GaussLegendre& gl = gauss_legendre();
    const int panels = 64;
    const double width = (b - a) / panels;
    double sum = 0.0;
    for (int p = 0; p < panels; ++p) {
        const double centre = a + (p + 0.5) * width;
        for (int i = 0; i < kGaussOrder; ++i) sum += gl.w[i] * f(centre + 0.5 * width * gl.x[i]);
    }
    return 0.5 * width * sum;
}

using Class = ParticleSizeDistribution::Class;

constexpr double kTailSigmas = 40.0;

double class_moment(const Class& c, int k) {
    switch (c.shape) {
        case Class::Shape::discrete:
            return std::pow(c.centre_m, k);
        case Class::Shape::uniform:
            return (std::pow(c.max_m, k + 1) - std::pow(c.min_m, k + 1)) / ((k + 1) * (c.max_m - c.min_m));
        case Class::Shape::normal: {
            // In the standard variable t = (x - mean) / std (so that x - mean is never formed from nearly equal
            // numbers); beyond 40 standard deviations the density is below e^-800, so the panels stay on the peak
            // however wide the window.
            const double lo = std::max((c.min_m - c.centre_m) / c.spread, -kTailSigmas);
            const double hi = std::min((c.max_m - c.centre_m) / c.spread, kTailSigmas);
            auto f = [&](double t) { return std::pow(c.centre_m + c.spread * t, k) * std::exp(-0.5 * t * t); };
            return hi > lo ? integrate(f, lo, hi) / (std::sqrt(2.0 * kPi) * c.kept_mass) : 0.0;
        }
        case Class::Shape::lognormal: {
            // ln x = ln median + s t: x^k = median^k e^{k s t}, whose weight moves the integrand's peak to t = k s.
            const double s = c.spread;
            const double lo = std::max(std::log(c.min_m / c.centre_m) / s, k * s - kTailSigmas);
            const double hi = std::min(std::log(c.max_m / c.centre_m) / s, k * s + kTailSigmas);
            auto f = [&](double t) { return std::exp(k * s * t - 0.5 * t * t); };
            return hi > lo ? std::pow(c.centre_m, k) * integrate(f, lo, hi) / (std::sqrt(2.0 * kPi) * c.kept_mass)
                           : 0.0;
        }
    }
    return 0.0;
}

Class normal_class(double mean_m, double std_m, double min_m, double max_m, const char* what) {
    Class c;
    c.shape = Class::Shape::normal;
    c.centre_m = mean_m;
    c.spread = std_m;
    c.min_m = min_m;
    c.max_m = max_m;
    c.kept_mass = standard_normal_cdf((max_m - mean_m) / std_m) - standard_normal_cdf((min_m - mean_m) / std_m);
    if (!(c.kept_mass >= 1e-3))
        fail(std::string(what) + " probability kept in [min_m, max_m]", c.kept_mass,
             ">= 1e-3 (the truncation window must hold a reasonable part of the distribution)");
    return c;
}

}  // namespace

ParticleSizeDistribution ParticleSizeDistribution::normal_truncated(double mean_m, double std_m, double min_m,
                                                                    double max_m) {
    require_positive("mean_m", mean_m);
    require_positive("std_m", std_m);
    require_range("min_m", min_m, "max_m", max_m);
    ParticleSizeDistribution psd;
    psd.kind_ = PsdKind::normal_truncated;
    psd.classes_.push_back(normal_class(mean_m, std_m, min_m, max_m, "normal"));
    psd.cumulative_ = {1.0};
    return psd;
}

ParticleSizeDistribution ParticleSizeDistribution::uniform(double min_m, double max_m) {
    require_range("min_m", min_m, "max_m", max_m);
    ParticleSizeDistribution psd;
    psd.kind_ = PsdKind::uniform;
    Class c;
    c.shape = Class::Shape::uniform;
    c.min_m = min_m;
    c.max_m = max_m;
    c.centre_m = 0.5 * (min_m + max_m);
    psd.classes_.push_back(c);
    psd.cumulative_ = {1.0};
    return psd;
}

ParticleSizeDistribution ParticleSizeDistribution::lognormal(double median_m, double geometric_std, double min_m,
                                                             double max_m) {
    require_positive("median_m", median_m);
    // Above 20 the spread covers many decades and <d^6> overflows a double.
    if (!std::isfinite(geometric_std) || !(geometric_std > 1.0) || geometric_std > 20.0)
        fail("geometric_std", geometric_std, "1 < geometric_std <= 20 (1 would be a single size)");
    require_range("min_m", min_m, "max_m", max_m);
    ParticleSizeDistribution psd;
    psd.kind_ = PsdKind::lognormal;
    Class c;
    c.shape = Class::Shape::lognormal;
    c.centre_m = median_m;
    c.spread = std::log(geometric_std);
    c.min_m = min_m;
    c.max_m = max_m;
    c.kept_mass = standard_normal_cdf(std::log(max_m / median_m) / c.spread) -
                  standard_normal_cdf(std::log(min_m / median_m) / c.spread);
    if (!(c.kept_mass >= 1e-3))
        fail("lognormal probability kept in [min_m, max_m]", c.kept_mass,
             ">= 1e-3 (the truncation window must hold a reasonable part of the distribution)");
    psd.classes_.push_back(c);
    psd.cumulative_ = {1.0};
    return psd;
}

void ParticleSizeDistribution::set_mass_fractions(const std::vector<double>& mass_fractions, const char* field) {
    double total = 0.0;
    for (std::size_t k = 0; k < mass_fractions.size(); ++k) {
        const double w = mass_fractions[k];
        if (!std::isfinite(w) || w < 0.0) fail(std::string(field) + "[" + std::to_string(k) + "]", w, "finite and >= 0");
        total += w;
    }
    if (!(total > 0.0)) fail(std::string("sum of ") + field, total, "> 0");
    // Number fraction ∝ mass fraction / mean grain volume of the class.
    std::vector<double> numbers(classes_.size());
    for (std::size_t k = 0; k < classes_.size(); ++k) numbers[k] = mass_fractions[k] / class_moment(classes_[k], 3);
    const double number_total = std::accumulate(numbers.begin(), numbers.end(), 0.0);
    cumulative_.assign(classes_.size(), 0.0);
    double running = 0.0;
    for (std::size_t k = 0; k < classes_.size(); ++k) {
        classes_[k].number_fraction = numbers[k] / number_total;
        running += classes_[k].number_fraction;
        cumulative_[k] = running;
    }
    cumulative_.back() = 1.0;
}

ParticleSizeDistribution ParticleSizeDistribution::multimodal(std::vector<double> diameters_m,
                                                              std::vector<double> mass_fractions,
                                                              std::vector<double> relative_std) {
    if (diameters_m.empty()) fail("diameters_m size", 0, ">= 1 mode");
    if (mass_fractions.size() != diameters_m.size())
        fail("mass_fractions size", static_cast<double>(mass_fractions.size()),
             "the size of diameters_m (" + std::to_string(diameters_m.size()) + ")");
    if (relative_std.empty()) relative_std.assign(diameters_m.size(), 0.0);
    if (relative_std.size() != diameters_m.size())
        fail("relative_std size", static_cast<double>(relative_std.size()),
             "0 or the size of diameters_m (" + std::to_string(diameters_m.size()) + ")");
    ParticleSizeDistribution psd;
    psd.kind_ = PsdKind::multimodal;
    for (std::size_t k = 0; k < diameters_m.size(); ++k) {
        const std::string index = "[" + std::to_string(k) + "]";
        const double d = diameters_m[k], s = relative_std[k];
        if (!std::isfinite(d) || d <= 0.0) fail("diameters_m" + index, d, "finite and > 0");
        if (!std::isfinite(s) || s < 0.0 || s > 0.3) fail("relative_std" + index, s, "0 to 0.3");
        if (s == 0.0) {
            Class c;
            c.shape = Class::Shape::discrete;
            c.centre_m = c.min_m = c.max_m = d;
            psd.classes_.push_back(c);
        } else {
            psd.classes_.push_back(normal_class(d, s * d, d * (1.0 - 3.0 * s), d * (1.0 + 3.0 * s), "mode"));
        }
    }
    psd.set_mass_fractions(mass_fractions, "mass_fractions");
    return psd;
}

ParticleSizeDistribution ParticleSizeDistribution::sieve(std::vector<double> edges_m,
                                                         std::vector<double> mass_fractions) {
    if (edges_m.size() < 2) fail("edges_m size", static_cast<double>(edges_m.size()), ">= 2 (one class)");
    if (mass_fractions.size() + 1 != edges_m.size())
        fail("mass_fractions size", static_cast<double>(mass_fractions.size()),
             "one less than the size of edges_m (" + std::to_string(edges_m.size() - 1) + ")");
    for (std::size_t k = 0; k < edges_m.size(); ++k) {
        const std::string name = "edges_m[" + std::to_string(k) + "]";
        if (!std::isfinite(edges_m[k]) || edges_m[k] <= 0.0) fail(name, edges_m[k], "finite and > 0");
        if (k > 0 && !(edges_m[k] > edges_m[k - 1]))
            fail(name, edges_m[k], "> edges_m[" + std::to_string(k - 1) + "] = " + std::to_string(edges_m[k - 1]));
    }
    ParticleSizeDistribution psd;
    psd.kind_ = PsdKind::sieve;
    for (std::size_t k = 0; k + 1 < edges_m.size(); ++k) {
        Class c;
        c.shape = Class::Shape::uniform;
        c.min_m = edges_m[k];
        c.max_m = edges_m[k + 1];
        c.centre_m = 0.5 * (c.min_m + c.max_m);
        psd.classes_.push_back(c);
    }
    psd.set_mass_fractions(mass_fractions, "mass_fractions");
    return psd;
}

std::vector<double> ParticleSizeDistribution::number_fractions() const {
    std::vector<double> out;
    for (const Class& c : classes_) out.push_back(c.number_fraction);
    return out;
}

std::vector<double> ParticleSizeDistribution::mass_fractions() const {
    std::vector<double> out;
    for (const Class& c : classes_) out.push_back(c.number_fraction * class_moment(c, 3));
    const double total = std::accumulate(out.begin(), out.end(), 0.0);
    for (double& w : out) w /= total;
    return out;
}

double ParticleSizeDistribution::moment(int k) const {
    if (k < 1 || k > 6) fail("moment order k", k, "1 to 6");
    double sum = 0.0;
    for (const Class& c : classes_) sum += c.number_fraction * class_moment(c, k);
    return sum;
}

double ParticleSizeDistribution::min_diameter_m() const {
    double m = classes_.front().min_m;
    for (const Class& c : classes_) m = std::min(m, c.min_m);
    return m;
}

double ParticleSizeDistribution::max_diameter_m() const {
    double m = classes_.front().max_m;
    for (const Class& c : classes_) m = std::max(m, c.max_m);
    return m;
}

double ParticleSizeDistribution::sample_diameter_m(Rng& rng, int* class_index) const {
    std::size_t k = 0;
    if (classes_.size() > 1) {
        const double u = rng.uniform01();
        k = static_cast<std::size_t>(std::upper_bound(cumulative_.begin(), cumulative_.end(), u) - cumulative_.begin());
        if (k >= classes_.size()) k = classes_.size() - 1;
    }
    if (class_index) *class_index = static_cast<int>(k);
    const Class& c = classes_[k];
    switch (c.shape) {
        case Class::Shape::discrete:
            return c.centre_m;
        case Class::Shape::uniform:
            return rng.uniform(c.min_m, c.max_m);
        case Class::Shape::normal:
            for (;;) {  // rejection; acceptance >= 1e-3 was checked at construction
                const double x = c.centre_m + c.spread * rng.normal();
                if (x >= c.min_m && x <= c.max_m) return x;
            }
        case Class::Shape::lognormal:
            for (;;) {
                const double x = c.centre_m * std::exp(c.spread * rng.normal());
                if (x >= c.min_m && x <= c.max_m) return x;
            }
    }
    return c.centre_m;
}

std::vector<double> ParticleSizeDistribution::sample_count(std::size_t count, std::uint64_t seed,
                                                           std::vector<int>* classes) const {
    if (count > 100000000u) fail("count", static_cast<double>(count), "0 to 1e8");
    Rng rng(seed);
    std::vector<double> d(count);
    if (classes) classes->assign(count, 0);
    for (std::size_t i = 0; i < count; ++i) d[i] = sample_diameter_m(rng, classes ? &(*classes)[i] : nullptr);
    return d;
}

std::vector<double> ParticleSizeDistribution::sample_mass(double mass_kg, double density_kgpm3, std::uint64_t seed,
                                                          std::vector<int>* classes) const {
    if (!std::isfinite(mass_kg) || mass_kg < 0.0) fail("mass_kg", mass_kg, "finite and >= 0");
    require_positive("density_kgpm3", density_kgpm3);
    const double grain_mass_factor = density_kgpm3 * kPi / 6.0;
    const double expected = mass_kg / (grain_mass_factor * moment(3));
    if (expected > 1e8) fail("mass_kg", mass_kg, "at most about 1e8 grains of this PSD (this needs " +
                                                      std::to_string(expected) + ")");
    Rng rng(seed);
    std::vector<double> d;
    if (classes) classes->clear();
    d.reserve(static_cast<std::size_t>(expected * 1.05) + 16);
    double total = 0.0;
    for (;;) {
        int k = 0;
        const double diameter = sample_diameter_m(rng, &k);
        const double grain = grain_mass_factor * diameter * diameter * diameter;
        if (total + 0.5 * grain > mass_kg) break;  // it would overshoot by more than half of itself
        total += grain;
        d.push_back(diameter);
        if (classes) classes->push_back(k);
    }
    return d;
}

}  // namespace vtap
