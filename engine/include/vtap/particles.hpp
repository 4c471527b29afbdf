// Particle storage: structure of arrays. Each per-particle vector field is one contiguous N×3 row-major array
// (x0,y0,z0,x1,...) so Python sees it as an (N,3) numpy view without a copy, and loops over one field stream
// through memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "vtap/vec3.hpp"

namespace vtap {

struct Particles {
    std::vector<double> position_m;              // N×3
    std::vector<double> velocity_mps;            // N×3
    std::vector<double> angular_velocity_radps;  // N×3
    std::vector<double> force_n;                 // N×3, total force of the last force evaluation
    std::vector<double> torque_nm;               // N×3
    std::vector<double> radius_m;                // N
    std::vector<double> mass_kg;                 // N
    std::vector<double> inverse_mass_pkg;        // N, 1/m
    std::vector<double> moment_of_inertia_kgm2;  // N, solid sphere: 2/5 m r²
    std::vector<std::int32_t> material;          // N, index into the world's materials
    std::vector<std::int32_t> species;           // N, user label (e.g. size class), not used by the physics

    std::size_t size() const { return radius_m.size(); }

    Vec3 position(std::size_t i) const { return {position_m[3 * i], position_m[3 * i + 1], position_m[3 * i + 2]}; }
    Vec3 velocity(std::size_t i) const {
        return {velocity_mps[3 * i], velocity_mps[3 * i + 1], velocity_mps[3 * i + 2]};
    }
    Vec3 angular_velocity(std::size_t i) const {
        return {angular_velocity_radps[3 * i], angular_velocity_radps[3 * i + 1], angular_velocity_radps[3 * i + 2]};
    }

    // Appends one grain; density is the grain's material density. Returns its index.
    std::size_t add(const Vec3& position, const Vec3& velocity, const Vec3& angular_velocity, double radius,
                    double density_kgpm3, std::int32_t material_id, std::int32_t species_id) {
        const std::size_t index = size();
        for (int k = 0; k < 3; ++k) {
            position_m.push_back(position[k]);
            velocity_mps.push_back(velocity[k]);
            angular_velocity_radps.push_back(angular_velocity[k]);
            force_n.push_back(0.0);
            torque_nm.push_back(0.0);
        }
        const double mass = density_kgpm3 * (4.0 / 3.0) * 3.14159265358979323846 * radius * radius * radius;
        radius_m.push_back(radius);
        mass_kg.push_back(mass);
        inverse_mass_pkg.push_back(1.0 / mass);
        moment_of_inertia_kgm2.push_back(0.4 * mass * radius * radius);
        material.push_back(material_id);
        species.push_back(species_id);
        return index;
    }

    void reserve(std::size_t n) {
        for (auto* v : {&position_m, &velocity_mps, &angular_velocity_radps, &force_n, &torque_nm}) v->reserve(3 * n);
        for (auto* v : {&radius_m, &mass_kg, &inverse_mass_pkg, &moment_of_inertia_kgm2}) v->reserve(n);
        material.reserve(n);
        species.reserve(n);
    }
};

}  // namespace vtap
