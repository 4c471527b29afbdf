// World::reorder: renumber the grains, carrying every per-grain and per-contact state along.
#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "vtap/world.hpp"

namespace vtap {
namespace {

// In place, in the field's own buffer: numpy views of it (World.positions, ...) stay valid and show the new order.
template <class T> void permute(std::vector<T>& field, const std::vector<std::uint32_t>& order, std::size_t width) {
    const std::vector<T> old = field;
    for (std::size_t k = 0; k < order.size(); ++k)
        std::copy_n(old.begin() + static_cast<std::ptrdiff_t>(width * order[k]), width,
                    field.begin() + static_cast<std::ptrdiff_t>(width * k));
}

}  // namespace

void World::reorder(const std::vector<std::uint32_t>& order) {
    const std::size_t n = particles_.size();
    if (order.size() != n)
        throw std::invalid_argument("order: length " + std::to_string(order.size()) +
                                    " is invalid; allowed: a permutation of 0 .. n_particles - 1 (length " +
                                    std::to_string(n) + ")");
    constexpr std::uint32_t kUnset = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> new_index(n, kUnset);
    for (std::size_t k = 0; k < n; ++k) {
        const std::uint32_t old = order[k];
        if (old >= n || new_index[old] != kUnset)
            throw std::invalid_argument("order[" + std::to_string(k) + "] = " + std::to_string(old) +
                                        (old >= n ? " is out of range" : " repeats an earlier entry") +
                                        "; allowed: a permutation of 0 .. " + std::to_string(n - 1) +
                                        " (each index once)");
        new_index[old] = static_cast<std::uint32_t>(k);
    }

    Particles& P = particles_;
    for (auto* f : {&P.position_m, &P.velocity_mps, &P.angular_velocity_radps, &P.force_n, &P.torque_nm})
        permute(*f, order, 3);
    for (auto* f : {&P.radius_m, &P.mass_kg, &P.inverse_mass_pkg, &P.moment_of_inertia_kgm2}) permute(*f, order, 1);
    permute(P.material, order, 1);
    permute(P.species, order, 1);

    // Pairs keep i < j: a pair whose ends swap sees its normal and relative velocity reversed, so its tangential
    // spring (in the frame of i) changes sign.
    const std::size_t n_pairs = pairs_.size();
    std::vector<CandidatePair> pairs(n_pairs);
    std::vector<Vec3> history(n_pairs);
    for (std::size_t k = 0; k < n_pairs; ++k) {
        const std::uint32_t i = new_index[pairs_[k].i], j = new_index[pairs_[k].j];
        pairs[k] = i < j ? CandidatePair{i, j} : CandidatePair{j, i};
        history[k] = i < j ? history_[k] : Vec3(-history_[k]);
    }
    std::vector<std::size_t> by_pair(n_pairs);
    std::iota(by_pair.begin(), by_pair.end(), std::size_t{0});
    std::sort(by_pair.begin(), by_pair.end(), [&](std::size_t a, std::size_t b) { return pairs[a] < pairs[b]; });
    const bool results_valid = results_valid_;
    const std::vector<double> overlap = pair_overlap_m_, normal_force = pair_normal_force_n_;
    pairs_.resize(n_pairs);
    history_.resize(n_pairs);
    for (std::size_t k = 0; k < n_pairs; ++k) {
        pairs_[k] = pairs[by_pair[k]];
        history_[k] = history[by_pair[k]];
    }
    build_pair_csr();  // (clears the per-pair results: refilled below)
    if (overlap.size() == n_pairs) {
        for (std::size_t k = 0; k < n_pairs; ++k) {
            pair_overlap_m_[k] = overlap[by_pair[k]];
            pair_normal_force_n_[k] = normal_force[by_pair[k]];
        }
        results_valid_ = results_valid;
    }

    // Wall records stay sorted by (particle, wall, feature): a stable sort by the new index keeps each grain's
    // (wall, feature) order.
    for (WallContactRecord& r : wall_records_) r.particle = new_index[r.particle];
    std::stable_sort(wall_records_.begin(), wall_records_.end(),
                     [](const WallContactRecord& a, const WallContactRecord& b) { return a.particle < b.particle; });
    wall_record_offsets(wall_records_, n, wall_start_);
    wall_records_prev_.clear();
    wall_start_prev_.clear();

    // The triangulation's vertex numbering and the per-grain wall candidates are rebuilt by the next step (the
    // merge there keeps the springs of pairs_, as after loading a checkpoint).
    detector_.invalidate();
}

}  // namespace vtap
