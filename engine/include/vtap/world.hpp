// The World: grains, materials, the rigid container (walls + prescribed motion), contact detection, forces and
// velocity-Verlet integration.
//
// Step (velocity Verlet, translation and rotation; the rotational update is exact for spheres, whose inertia tensor
// is isotropic):  v += dt/2 F/m, w += dt/2 T/I;  x += dt v;  t += dt;  detect;  F, T = forces(x, v, w);
//                 v += dt/2 F/m, w += dt/2 T/I.
// The damping and friction forces therefore see the half-step velocities (helper C's laws are calibrated for that).
//
// Determinism: pair forces are computed in parallel (OpenMP, static schedule) into one result slot per candidate
// pair, then every grain sums its pairs in a fixed order (a per-grain CSR of incident pairs built at each rebuild)
// followed by its wall contacts in (wall, feature) order. Nothing depends on the thread count, so results are
// bit-identical for any number of threads.
//
// Lever arm: the contact point is taken at the middle of the overlap, a_i = r_i − δ/2 from i's centre along −n
// (for walls too); the same arm is used for the surface velocity in v_rel and for the torque, so the tangential force
// does no spurious work.
//
// Blow-up: NaN/Inf in any state, or an overlap above max_overlap_ratio × (the smaller radius) stops the batch with
// BlowUpError naming the particle, the time and the value; the state is rolled back to the last good step.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "vtap/contact_detector.hpp"
#include "vtap/contact_laws/contact_model.hpp"
#include "vtap/container_trajectory.hpp"
#include "vtap/material.hpp"
#include "vtap/material_pair.hpp"
#include "vtap/particles.hpp"
#include "vtap/rng.hpp"
#include "vtap/vec3.hpp"
#include "vtap/walls/wall.hpp"

namespace vtap {

class BlowUpError : public std::runtime_error {
public:
    BlowUpError(const std::string& what, std::size_t particle, double time_s, double value)
        : std::runtime_error(what), particle(particle), time_s(time_s), value(value) {}
    std::size_t particle;
    double time_s;
    double value;
};

// How a wall was made (kept for checkpoints and introspection; the Wall object itself is helper C's).
struct WallSpec {
    enum class Kind : std::int32_t { plane = 0, cylinder = 1, cone = 2 };
    Kind kind = Kind::plane;
    // plane: point xyz, normal xyz; cylinder: radius, z_bottom, height, axis_x, axis_y;
    // cone: z_bottom, radius_bottom, z_top, radius_top, axis_x, axis_y
    double p[6] = {0, 0, 0, 0, 0, 0};
    bool closed_bottom = false;
    std::int32_t material = 0;
};

// One touching grain-grain contact of the last force evaluation.
struct PairContactInfo {
    std::uint32_t i, j;
    double overlap_m, normal_force_n;
};

// One touching grain-wall contact of the last force evaluation; also the wall history record.
struct WallContactRecord {
    std::uint32_t particle;
    std::int32_t wall;
    std::int32_t feature;
    Vec3 history_m;  // tangential spring
    double overlap_m;
    double normal_force_n;
};

// Per-grain offsets of wall records sorted by particle: grain i's records are [start[i], start[i + 1]).
inline void wall_record_offsets(const std::vector<WallContactRecord>& records, std::size_t n,
                                std::vector<std::uint32_t>& start) {
    start.assign(n + 1, 0);
    for (const WallContactRecord& r : records) ++start[r.particle + 1];
    for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
}

struct FluxPlane {
    double z_m;               // container frame
    std::int64_t count = 0;   // net number of grains that crossed downwards (down +1, up −1)
    double mass_kg = 0.0;     // net mass, same sign convention
};

class World {
public:
    World(ContactModel model, const Vec3& gravity_mps2, std::uint64_t seed, int threads);

    // ---- setup ----
    int add_material(const Material& material);  // validates; returns its id (shared by grains and walls)
    std::size_t add_sphere(const Vec3& position_m, double radius_m, int material, const Vec3& velocity_mps,
                           const Vec3& angular_velocity_radps, int species);
    // Batch insertion (n grains, xyz / velocities N×3, velocities may be null). Validates all before adding any.
    std::size_t add_spheres(const double* xyz, const double* radii, std::size_t n, int material, int species,
                            const double* velocities);
    int add_plane(const Vec3& point_m, const Vec3& normal, int material);
    int add_cylinder(double radius_m, double z_bottom_m, double height_m, bool closed_bottom, int material,
                     double axis_x_m = 0.0, double axis_y_m = 0.0);
    int add_cone(double z_bottom_m, double radius_bottom_m, double z_top_m, double radius_top_m, int material,
                 double axis_x_m = 0.0, double axis_y_m = 0.0);
    void set_container_trajectory(std::vector<double> t_s, std::vector<double> z_m, std::vector<double> vz_mps);
    int add_flux_plane(double z_m);
    // Renumbers the grains: new grain k is old grain order[k] (order: a permutation of 0 .. N-1). All per-grain and
    // per-contact state moves with its grain (the springs of grain and wall contacts, the last forces, contacts()),
    // so stepping on continues the same trajectory up to rounding: each grain then sums its contacts in the new
    // order. For locality: numbered along a space-filling curve, touching grains lie close in memory and few pairs
    // cross the threads' blocks (World.sort_spatially() in Python). Throws std::invalid_argument, changing nothing,
    // if order is not a permutation.
    void reorder(const std::vector<std::uint32_t>& order);

    // ---- parameters ----
    ContactModel contact_model() const { return model_; }
    const Vec3& gravity_mps2() const { return gravity_; }
    void set_gravity_mps2(const Vec3& g);
    double dt_s() const { return dt_s_; }
    void set_dt_s(double dt);  // throws std::invalid_argument above critical_dt_s() (naming both) or if <= 0
    // Helper C's stable_dt_s for the materials in use (grains and walls) and the smallest radius.
    double critical_dt_s() const;
    double max_impact_speed_mps() const { return max_impact_speed_mps_; }
    void set_max_impact_speed_mps(double v);
    double max_overlap_ratio() const { return max_overlap_ratio_; }
    void set_max_overlap_ratio(double r);
    int threads() const { return threads_; }
    void set_threads(int threads);  // 0: all cores
    int effective_threads() const;
    const DetectorPolicy& detector_policy() const { return detector_.policy(); }
    void set_detector_policy(const DetectorPolicy& p) { detector_.set_policy(p); }

    // ---- run ----
    void step(std::uint64_t n);

    // ---- state ----
    double time_s() const { return time_s_; }
    std::uint64_t step_count() const { return step_count_; }
    std::size_t n_particles() const { return particles_.size(); }
    Particles& particles() { return particles_; }
    const Particles& particles() const { return particles_; }
    const std::vector<Material>& materials() const { return materials_; }
    const std::vector<WallSpec>& wall_specs() const { return wall_specs_; }
    const ContainerTrajectory& trajectory() const { return trajectory_; }
    Vec3 container_offset_m() const { return trajectory_.offset_m(time_s_); }
    Vec3 container_velocity_mps() const { return trajectory_.velocity_mps(time_s_); }
    const std::vector<FluxPlane>& flux_planes() const { return flux_planes_; }
    Rng& rng() { return rng_; }
    const ContactDetector& detector() const { return detector_; }

    // ---- observables (of the last force evaluation / current state) ----
    std::vector<PairContactInfo> contacts() const;
    const std::vector<WallContactRecord>& wall_contacts() const { return wall_records_; }
    double kinetic_energy_j() const;  // translational + rotational
    double max_speed_mps() const;
    double coordination_number() const;  // 2 × (touching grain pairs) / N
    std::vector<double> packing_profile(const std::vector<double>& z_edges_m, double radius_m, double axis_x_m = 0.0,
                                        double axis_y_m = 0.0) const;
    // Tangential spring of a touching pair (i < j), zero if none (tests).
    Vec3 pair_history_m(std::uint32_t i, std::uint32_t j) const;

    // ---- checkpoint (checkpoint.cpp) ----
    void save(const std::string& path) const;
    static std::unique_ptr<World> load(const std::string& path);

private:
    // Registers a validated wall with its checkpoint description; the common tail of add_plane/cylinder/cone.
    int attach_wall(std::unique_ptr<Wall> wall, WallSpec spec, int material);
    struct PairLoad {  // what a touching pair adds to its grains (j gets −force_on_i_n)
        Vec3 force_on_i_n;
        Vec3 torque_on_i_nm;
        Vec3 torque_on_j_nm;
        bool touching = false;  // set for the slots of pairs crossing thread blocks (the others are used at once)
    };
    // How an evaluation on `blocks` threads splits the work (see compute_forces): each thread's contiguous grain
    // range, and the pairs whose loads wait in slots (phase 1) with, per grain, the slots it receives (phase 2).
    struct SlotPlan {
        int blocks = 0;                            // 0: not made for the current pair list
        bool all_pairs = false;                    // every pair through a slot (grains numbered at random)
        std::vector<std::size_t> bounds;           // block b holds grains [bounds[b], bounds[b + 1])
        std::vector<std::uint32_t> slot_pair;      // pair of each slot; block b's: [slot_start[b], slot_start[b + 1])
        std::vector<std::uint32_t> slot_start;
        std::vector<std::uint32_t> incoming;       // slots with j = g, ascending i: [incoming_start[g], ... [g + 1])
        std::vector<std::uint32_t> incoming_start;
    };

    struct BatchStart {  // what a step batch changes, as it was before the batch (see run_steps)
        std::vector<double> position_m, velocity_mps, angular_velocity_radps, force_n, torque_nm;
        std::vector<Vec3> history;
        std::vector<WallContactRecord> wall_records;
        std::vector<std::uint32_t> wall_start;
        std::vector<FluxPlane> flux_planes;
        double time_s;
        std::uint64_t step_count;
    };

    template <class Law> void run_steps(std::uint64_t n);
    // Back to a batch's start; start_pairs: the pair list before the batch's first rebuild (nullptr if none).
    void restore_batch_start(const BatchStart& start, std::vector<CandidatePair>* start_pairs);
    // record_pair_results: also store each pair's overlap and normal force for contacts(); only the last evaluation
    // of a step batch does (two fewer per-pair arrays streamed through memory on every other step).
    template <class Law> bool compute_forces(double history_dt_s, bool record_pair_results, std::string* failure,
                                             std::size_t* bad_particle, double* bad_value);
    void rebuild_pair_structures();  // after a detector build: merge histories, then build_pair_csr()
    void build_pair_csr();           // per-grain incident-pair lists of pairs_, fresh result slots
    const SlotPlan& slot_plan(int blocks);  // made once per pair list and thread count
    void build_wall_candidates();    // per grain, the walls it can touch before the next rebuild
    void rebuild_pair_table();
    void invalidate_contacts();
    void index_added_grains(std::size_t first);  // grains first.. were just added: extend the wall-record index
    void check_ready_to_step() const;
    void validate_material_id(int material, const char* field) const;
    double min_radius_m() const;

    ContactModel model_;
    Vec3 gravity_;
    int threads_ = 0;
    double dt_s_ = 0.0;
    double max_impact_speed_mps_ = kDefaultCharacteristicSpeedMps;
    double max_overlap_ratio_ = 0.1;
    double time_s_ = 0.0;
    std::uint64_t step_count_ = 0;
    Rng rng_;

    Particles particles_;
    std::vector<Material> materials_;
    std::vector<MaterialPair> pair_table_;  // materials_.size()² entries, [a * M + b]
    std::vector<WallSpec> wall_specs_;
    std::vector<std::unique_ptr<Wall>> walls_;
    ContainerTrajectory trajectory_;
    std::vector<FluxPlane> flux_planes_;

    ContactDetector detector_;
    // Candidate pairs (copy of the detector's list) and the tangential history aligned with them.
    std::vector<CandidatePair> pairs_;
    std::vector<Vec3> history_;
    std::vector<Vec3> history_next_;
    std::vector<double> pair_overlap_m_;       // per pair, of the last recording evaluation: > 0 touching, else 0
    std::vector<double> pair_normal_force_n_;  // per pair, of the last recording evaluation
    std::vector<PairLoad> pair_loads_;         // per slot of slot_plan_ (several threads only)
    SlotPlan slot_plan_;
    std::vector<std::vector<WallContactRecord>> thread_wall_records_;  // per thread, reused between evaluations
    std::vector<std::uint32_t> first_start_;    // pairs with i as first index: [first_start_[i], first_start_[i+1])
    // Walls each grain may touch until the next rebuild: wall_candidates_[wall_candidate_start_[i] ...].
    std::vector<std::uint32_t> wall_candidate_start_;
    std::vector<std::uint32_t> wall_candidates_;
    // Wall contacts of the last evaluation, sorted by (particle, wall, feature) with per-grain offsets.
    std::vector<WallContactRecord> wall_records_;
    std::vector<std::uint32_t> wall_start_;
    std::vector<WallContactRecord> wall_records_prev_;  // the evaluation before (rollback of a failed step)
    std::vector<std::uint32_t> wall_start_prev_;
    bool forces_valid_ = false;   // force_n / torque_nm hold the forces of the current state
    bool results_valid_ = false;  // pair_overlap_m_ / wall_records_ belong to the current state (contacts())

    friend struct CheckpointAccess;
};

}  // namespace vtap
