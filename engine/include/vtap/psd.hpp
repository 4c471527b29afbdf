// Particle-size distributions (PSD) and deterministic sampling of grain diameters from them.
//
// Every kind is a NUMBER distribution of diameters (what one grain drawn at random looks like). Kinds given by mass
// (multimodal mass fractions, sieve tables) are converted to number fractions: class k's number fraction is
// ∝ w_k / <d³>_k, with <d³>_k the number-mean of d³ inside class k, because a class's mass is its count times its mean
// grain volume. Sampling uses vtap::Rng only (same diameters on every platform for a seed).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "vtap/rng.hpp"

namespace vtap {

enum class PsdKind { normal_truncated, uniform, lognormal, multimodal, sieve };

class ParticleSizeDistribution {
public:
    // Normal N(mean_m, std_m) restricted to [min_m, max_m] (rejection; the kept probability mass must be >= 1e-3).
    static ParticleSizeDistribution normal_truncated(double mean_m, double std_m, double min_m, double max_m);
    // Uniform in diameter on [min_m, max_m).
    static ParticleSizeDistribution uniform(double min_m, double max_m);
    // ln d ~ N(ln median_m, ln geometric_std) restricted to [min_m, max_m] (1 < geometric_std <= 20).
    static ParticleSizeDistribution lognormal(double median_m, double geometric_std, double min_m, double max_m);
    // Modes of diameters diameters_m with MASS fractions mass_fractions (normalised; need not sum to 1).
    // relative_std (empty = all 0): per mode, 0 = every grain exactly d_k; s in (0, 0.3] = a normal of standard
    // deviation s·d_k truncated to d_k·[1 - 3s, 1 + 3s] (a broad fraction, as in the paper's tri-modal mixes).
    static ParticleSizeDistribution multimodal(std::vector<double> diameters_m, std::vector<double> mass_fractions,
                                               std::vector<double> relative_std = {});
    // Sieve table: class k holds diameters in [edges_m[k], edges_m[k+1]) with MASS fraction mass_fractions[k];
    // inside a class the number density is uniform in d (so <d³>_k = (b⁴ - a⁴) / (4 (b - a))).
    static ParticleSizeDistribution sieve(std::vector<double> edges_m, std::vector<double> mass_fractions);

    PsdKind kind() const { return kind_; }
    // Number of classes: modes (multimodal), sieve classes, or 1 for the continuous kinds.
    std::size_t num_classes() const { return classes_.size(); }
    // Number fraction of each class (sums to 1).
    std::vector<double> number_fractions() const;
    // Mass (= volume) fraction of each class (sums to 1).
    std::vector<double> mass_fractions() const;

    // Number-weighted raw moment <d^k> of the distribution, k in 1..6 (exact for discrete modes and uniform pieces;
    // for the truncated normal/lognormal densities 32-point Gauss–Legendre on 64 panels in the standardised variable,
    // clipped at 40 standard deviations around the integrand's peak: tested to 1e-13 relative against closed forms).
    double moment(int k) const;
    double mean_diameter_m() const { return moment(1); }
    // Mass-weighted (De Brouckere, D[4,3]) mean diameter <d⁴>/<d³>.
    double mass_mean_diameter_m() const { return moment(4) / moment(3); }
    double min_diameter_m() const;
    double max_diameter_m() const;

    // One diameter; when class_index is not null it receives the class the grain was drawn from.
    double sample_diameter_m(Rng& rng, int* class_index = nullptr) const;
    // count diameters from Rng(seed).
    std::vector<double> sample_count(std::size_t count, std::uint64_t seed, std::vector<int>* classes = nullptr) const;
    // Diameters whose total mass (density_kgpm3 × π d³ / 6 each) is closest to mass_kg: draw grains in order and stop
    // at the first grain that would make the total exceed mass_kg by more than half of that grain's mass (it is not
    // kept). Throws when the expected count exceeds 1e8 grains.
    std::vector<double> sample_mass(double mass_kg, double density_kgpm3, std::uint64_t seed,
                                    std::vector<int>* classes = nullptr) const;

    // Parameters as given (for round trips and reports).
    struct Class {
        double min_m = 0.0, max_m = 0.0;      // support of the class
        double centre_m = 0.0, spread = 0.0;  // normal: mean/std; lognormal: median/ln(gsd); discrete: d/0
        enum class Shape { discrete, uniform, normal, lognormal } shape = Shape::discrete;
        double number_fraction = 1.0;
        double kept_mass = 1.0;  // probability mass of the untruncated normal/lognormal kept in [min, max]
    };
    const std::vector<Class>& classes() const { return classes_; }

private:
    ParticleSizeDistribution() = default;
    void set_mass_fractions(const std::vector<double>& mass_fractions, const char* field);

    PsdKind kind_ = PsdKind::uniform;
    std::vector<Class> classes_;
    std::vector<double> cumulative_;  // cumulative number fractions, for class selection
};

}  // namespace vtap
