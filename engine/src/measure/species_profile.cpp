// Per-species slab volumes, mean heights and the segregation index.
#include "vtap/measure/species_profile.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "slab_accumulate.hpp"

namespace vtap::measure {
namespace {

void validate_species(const std::int32_t* species, std::size_t n, int num_species) {
    if (num_species < 1) {
        std::ostringstream msg;
        msg << "num_species = " << num_species << "; allowed: >= 1";
        throw std::invalid_argument(msg.str());
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (species[i] < 0 || species[i] >= num_species) {
            std::ostringstream msg;
            msg << "grain " << i << ": species " << species[i] << "; allowed: 0 to " << num_species - 1;
            throw std::invalid_argument(msg.str());
        }
    }
}

}  // namespace

std::vector<double> species_profiles_m3(const double* xyz, const double* radii, const std::int32_t* species,
                                        std::size_t n, int num_species, const std::vector<double>& z_edges_m,
                                        double radius_m, double axis_x_m, double axis_y_m) {
    validate_species(species, n, num_species);
    detail::validate_edges(z_edges_m);
    const std::size_t num_slabs = z_edges_m.size() - 1;
    std::vector<double> volumes(num_slabs * static_cast<std::size_t>(num_species), 0.0);
    detail::for_each_grain_slab_volume(
        xyz, radii, n, z_edges_m, radius_m, axis_x_m, axis_y_m,
        [&](std::size_t i, std::size_t k, double v) { volumes[static_cast<std::size_t>(species[i]) * num_slabs + k] += v; });
    return volumes;
}

std::vector<double> species_mean_heights_m(const double* xyz, const double* radii, const std::int32_t* species,
                                           std::size_t n, int num_species, double base_z_m) {
    validate_species(species, n, num_species);
    if (!std::isfinite(base_z_m)) {
        std::ostringstream msg;
        msg << "base_z_m = " << base_z_m << "; allowed: finite";
        throw std::invalid_argument(msg.str());
    }
    std::vector<double> weighted(num_species, 0.0), volume(num_species, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        detail::validate_grain(xyz, radii, i);
        const double v = radii[i] * radii[i] * radii[i];  // ∝ volume; the common 4π/3 cancels
        weighted[species[i]] += v * (xyz[3 * i + 2] - base_z_m);
        volume[species[i]] += v;
    }
    std::vector<double> mean(num_species);
    for (int s = 0; s < num_species; ++s)
        mean[s] = volume[s] > 0.0 ? weighted[s] / volume[s] : std::numeric_limits<double>::quiet_NaN();
    return mean;
}

double segregation_index(const double* xyz, const double* radii, const std::int32_t* species, std::size_t n,
                         int small_species, int large_species, double base_z_m) {
    if (small_species < 0 || large_species < 0 || small_species == large_species) {
        std::ostringstream msg;
        msg << "small_species = " << small_species << ", large_species = " << large_species
            << "; allowed: two different species indices >= 0";
        throw std::invalid_argument(msg.str());
    }
    // Grains of other species are simply not counted: check only the two of interest.
    std::vector<double> weighted(2, 0.0), volume(2, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const int s = species[i];
        if (s < 0) {
            std::ostringstream msg;
            msg << "grain " << i << ": species " << s << "; allowed: >= 0";
            throw std::invalid_argument(msg.str());
        }
        if (s != small_species && s != large_species) continue;
        detail::validate_grain(xyz, radii, i);
        const int slot = s == small_species ? 0 : 1;
        const double v = radii[i] * radii[i] * radii[i];
        weighted[slot] += v * (xyz[3 * i + 2] - base_z_m);
        volume[slot] += v;
    }
    for (int slot = 0; slot < 2; ++slot) {
        if (!(volume[slot] > 0.0)) {
            std::ostringstream msg;
            msg << (slot == 0 ? "small_species " : "large_species ") << (slot == 0 ? small_species : large_species)
                << " has no grain of positive radius; allowed: species present in the sample";
            throw std::invalid_argument(msg.str());
        }
    }
    const double h_small = weighted[0] / volume[0], h_large = weighted[1] / volume[1];
    if (!(h_small + h_large > 0.0)) {
        std::ostringstream msg;
        msg << "mean heights above base_z_m = " << base_z_m << " are " << h_small << " (small) and " << h_large
            << " (large); allowed: a positive sum (grains above the floor)";
        throw std::invalid_argument(msg.str());
    }
    return 2.0 * (h_large - h_small) / (h_large + h_small);
}

}  // namespace vtap::measure
