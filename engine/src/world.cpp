// The World: setup, validation, the step loop (templated on the contact law), observables.
#include "vtap/world.hpp"

#include <omp.h>

#include <Eigen/Geometry>  // cross products

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "vtap/contact_laws/contact_law.hpp"
#include "vtap/contact_laws/stable_time_step.hpp"
#include "vtap/measure/slab_profile.hpp"
#include "vtap/walls/cone_wall.hpp"
#include "vtap/walls/cylinder_wall.hpp"
#include "vtap/walls/plane_wall.hpp"

namespace vtap {
namespace {

std::string fmt(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}

bool finite3(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

[[noreturn]] void bad(const std::string& field, const std::string& value, const std::string& allowed) {
    throw std::invalid_argument(field + " = " + value + " is invalid; allowed: " + allowed);
}

std::string fmt3(const Vec3& v) { return "(" + fmt(v[0]) + ", " + fmt(v[1]) + ", " + fmt(v[2]) + ")"; }

constexpr std::uint32_t kNoPair = std::numeric_limits<std::uint32_t>::max();

// Above this share of pairs crossing thread blocks, all pairs go through slots (see compute_forces).
constexpr double kMaxCrossingPairFraction = 0.25;

}  // namespace

// ------------------------------------------------------------------------------------------------------------
// setup

World::World(ContactModel model, const Vec3& gravity_mps2, std::uint64_t seed, int threads)
    : model_(model), gravity_(gravity_mps2), rng_(seed) {
    if (!finite3(gravity_mps2)) bad("gravity_mps2", fmt3(gravity_mps2), "finite components");
    set_threads(threads);
    wall_start_.assign(1, 0);
    detector_.set_overlap_guard(max_overlap_ratio_);
}

void World::set_threads(int threads) {
    if (threads < 0) bad("threads", std::to_string(threads), "0 (all cores) or a positive count");
    threads_ = threads;
}

int World::effective_threads() const { return threads_ > 0 ? threads_ : std::max(1, omp_get_num_procs()); }

void World::set_gravity_mps2(const Vec3& g) {
    if (!finite3(g)) bad("gravity_mps2", fmt3(g), "finite components");
    gravity_ = g;
}

void World::set_max_impact_speed_mps(double v) {
    if (!(std::isfinite(v) && v >= 0.0)) bad("max_impact_speed_mps", fmt(v), "finite, >= 0");
    max_impact_speed_mps_ = v;
}

void World::set_max_overlap_ratio(double r) {
    if (!(std::isfinite(r) && r > 0.0)) bad("max_overlap_ratio", fmt(r), "finite, > 0 (fraction of the smaller radius)");
    max_overlap_ratio_ = r;
    detector_.set_overlap_guard(r);  // the equal-sphere budget's bound depends on it (contact_detector.hpp)
}

int World::add_material(const Material& material) {
    material.validate("material " + std::to_string(materials_.size()));
    materials_.push_back(material);
    rebuild_pair_table();
    return static_cast<int>(materials_.size()) - 1;
}

void World::rebuild_pair_table() {
    const std::size_t m = materials_.size();
    pair_table_.assign(m * m, MaterialPair{});
    for (std::size_t a = 0; a < m; ++a)
        for (std::size_t b = 0; b < m; ++b) pair_table_[a * m + b] = combine_materials(materials_[a], materials_[b], model_);
}

void World::validate_material_id(int material, const char* field) const {
    if (material < 0 || static_cast<std::size_t>(material) >= materials_.size())
        bad(field, std::to_string(material),
            materials_.empty() ? std::string("an id from add_material (no material added yet)")
                               : "0 .. " + std::to_string(materials_.size() - 1) + " (ids from add_material)");
}

std::size_t World::add_sphere(const Vec3& position_m, double radius_m, int material, const Vec3& velocity_mps,
                              const Vec3& angular_velocity_radps, int species) {
    if (!finite3(position_m)) bad("position_m", fmt3(position_m), "finite components");
    if (!(std::isfinite(radius_m) && radius_m > 0.0)) bad("radius_m", fmt(radius_m), "finite, > 0");
    validate_material_id(material, "material");
    if (!finite3(velocity_mps)) bad("velocity_mps", fmt3(velocity_mps), "finite components");
    if (!finite3(angular_velocity_radps))
        bad("angular_velocity_radps", fmt3(angular_velocity_radps), "finite components");
    if (particles_.size() >= std::numeric_limits<std::uint32_t>::max() - 1)
        bad("n_particles", std::to_string(particles_.size()), "< 2^32 - 1");
    const std::size_t index = particles_.add(position_m, velocity_mps, angular_velocity_radps, radius_m,
                                             materials_[material].density_kgpm3, material, species);
    index_added_grains(index);
    invalidate_contacts();
    return index;
}

std::size_t World::add_spheres(const double* xyz, const double* radii, std::size_t n, int material, int species,
                               const double* velocities) {
    validate_material_id(material, "material");
    for (std::size_t k = 0; k < n; ++k) {
        const Vec3 p(xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]);
        if (!finite3(p)) bad("positions_m[" + std::to_string(k) + "]", fmt3(p), "finite components");
        if (!(std::isfinite(radii[k]) && radii[k] > 0.0))
            bad("radii_m[" + std::to_string(k) + "]", fmt(radii[k]), "finite, > 0");
        if (velocities) {
            const Vec3 v(velocities[3 * k], velocities[3 * k + 1], velocities[3 * k + 2]);
            if (!finite3(v)) bad("velocities_mps[" + std::to_string(k) + "]", fmt3(v), "finite components");
        }
    }
    const std::size_t first = particles_.size();
    particles_.reserve(first + n);
    for (std::size_t k = 0; k < n; ++k) {
        const Vec3 p(xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]);
        const Vec3 v = velocities ? Vec3(velocities[3 * k], velocities[3 * k + 1], velocities[3 * k + 2]) : Vec3::Zero();
        particles_.add(p, v, Vec3::Zero(), radii[k], materials_[material].density_kgpm3, material, species);
    }
    index_added_grains(first);
    invalidate_contacts();
    return first;
}

void World::index_added_grains(std::size_t first) {
    // The grains from `first` on have no wall contacts yet; the per-grain index of the last evaluation's wall
    // records must cover them, or the next evaluation finds it stale and drops the tangential springs of every
    // grain's wall contacts (a checkpoint, whose loader rebuilds the index, would keep them).
    if (wall_start_.size() == first + 1) wall_start_.resize(particles_.size() + 1, wall_start_.back());
}

int World::attach_wall(std::unique_ptr<Wall> wall, WallSpec spec, int material) {
    wall->material = material;
    spec.material = material;
    wall_specs_.push_back(spec);  // what a checkpoint needs to rebuild the wall
    walls_.push_back(std::move(wall));
    invalidate_contacts();
    return static_cast<int>(walls_.size()) - 1;
}

int World::add_plane(const Vec3& point_m, const Vec3& normal, int material) {
    validate_material_id(material, "material");
    auto wall = std::make_unique<PlaneWall>(point_m, normal);  // validates
    WallSpec spec;
    spec.kind = WallSpec::Kind::plane;
    for (int k = 0; k < 3; ++k) {
        spec.p[k] = point_m[k];
        spec.p[3 + k] = normal[k];
    }
    return attach_wall(std::move(wall), spec, material);
}

int World::add_cylinder(double radius_m, double z_bottom_m, double height_m, bool closed_bottom, int material,
                        double axis_x_m, double axis_y_m) {
    validate_material_id(material, "material");
    auto wall = std::make_unique<CylinderWall>(radius_m, z_bottom_m, height_m, closed_bottom, axis_x_m, axis_y_m);
    WallSpec spec;
    spec.kind = WallSpec::Kind::cylinder;
    const double p[6] = {radius_m, z_bottom_m, height_m, axis_x_m, axis_y_m, 0.0};
    std::copy(p, p + 6, spec.p);
    spec.closed_bottom = closed_bottom;
    return attach_wall(std::move(wall), spec, material);
}

int World::add_cone(double z_bottom_m, double radius_bottom_m, double z_top_m, double radius_top_m, int material,
                    double axis_x_m, double axis_y_m) {
    validate_material_id(material, "material");
    auto wall = std::make_unique<ConeWall>(z_bottom_m, radius_bottom_m, z_top_m, radius_top_m, axis_x_m, axis_y_m);
    WallSpec spec;
    spec.kind = WallSpec::Kind::cone;
    const double p[6] = {z_bottom_m, radius_bottom_m, z_top_m, radius_top_m, axis_x_m, axis_y_m};
    std::copy(p, p + 6, spec.p);
    return attach_wall(std::move(wall), spec, material);
}

void World::set_container_trajectory(std::vector<double> t_s, std::vector<double> z_m, std::vector<double> vz_mps) {
    trajectory_.set_knots(std::move(t_s), std::move(z_m), std::move(vz_mps));
    // The container may have jumped at the current time: the stored forces no longer match the walls.
    forces_valid_ = false;
}

int World::add_flux_plane(double z_m) {
    if (!std::isfinite(z_m)) bad("z_m", fmt(z_m), "finite");
    flux_planes_.push_back(FluxPlane{z_m, 0, 0.0});
    return static_cast<int>(flux_planes_.size()) - 1;
}

void World::invalidate_contacts() {
    detector_.invalidate();
    forces_valid_ = false;
}

double World::min_radius_m() const {
    double r = std::numeric_limits<double>::infinity();
    for (double x : particles_.radius_m) r = std::min(r, x);
    return r;
}

double World::critical_dt_s() const {
    if (particles_.size() == 0)
        throw std::invalid_argument("critical_dt_s: n_particles = 0; add grains first (the limit depends on the radii)");
    std::vector<bool> used(materials_.size(), false), wall_used(materials_.size(), false);
    for (std::int32_t m : particles_.material) used[m] = true;
    for (const auto& w : walls_) wall_used[w->material] = true;
    std::vector<Material> grain_materials, wall_materials;
    for (std::size_t m = 0; m < materials_.size(); ++m) {
        if (used[m]) grain_materials.push_back(materials_[m]);
        if (wall_used[m]) wall_materials.push_back(materials_[m]);
    }
    return stable_dt_s(model_, grain_materials, min_radius_m(), max_impact_speed_mps_, wall_materials);
}

void World::set_dt_s(double dt) {
    if (!(std::isfinite(dt) && dt > 0.0)) bad("dt_s", fmt(dt), "finite, > 0");
    const double limit = critical_dt_s();
    if (dt > limit)
        throw std::invalid_argument("dt_s = " + fmt(dt) + " is above the stable limit critical_dt_s() = " + fmt(limit) +
                                    "; allowed: 0 < dt_s <= " + fmt(limit));
    dt_s_ = dt;
}

void World::check_ready_to_step() const {
    if (particles_.size() == 0) throw std::invalid_argument("step: n_particles = 0; add grains first");
    if (!(dt_s_ > 0.0))
        throw std::invalid_argument("step: dt_s = 0 is not set; assign dt_s (<= critical_dt_s()) before stepping");
    const double limit = critical_dt_s();  // grains may have been added since dt was set
    if (dt_s_ > limit)
        throw std::invalid_argument("dt_s = " + fmt(dt_s_) + " is above the stable limit critical_dt_s() = " +
                                    fmt(limit) + " (grains or materials were added after dt_s was set)");
}

// ------------------------------------------------------------------------------------------------------------
// contact bookkeeping

void World::rebuild_pair_structures() {
    const std::vector<CandidatePair>& fresh = detector_.pairs();
    // Sorted merge: a pair present in both lists keeps its tangential spring; new pairs start at zero. Pairs that
    // dropped out of the list are not touching (their gap exceeds the margin), so their history is rightly lost.
    std::vector<Vec3> merged(fresh.size(), Vec3::Zero());
    std::size_t a = 0;
    for (std::size_t k = 0; k < fresh.size(); ++k) {
        while (a < pairs_.size() && pairs_[a] < fresh[k]) ++a;
        if (a < pairs_.size() && pairs_[a] == fresh[k]) merged[k] = history_[a];
    }
    pairs_ = fresh;
    history_.swap(merged);
    build_pair_csr();
    build_wall_candidates();
}

void World::build_wall_candidates() {
    // A grain can only touch a wall before the next rebuild if it is within r + d of it now, d the farthest a grain
    // moves relative to the container between rebuilds (max_displacement_m, the detector's trigger), the walls being
    // fixed in the container frame. 1.5 d is used, for margin. Walls are tested in id order, so the per-grain order
    // of wall contacts (and of the force sum) is fixed.
    const std::size_t n = particles_.size();
    wall_candidate_start_.assign(n + 1, 0);
    wall_candidates_.clear();
    const double reach = 1.5 * detector_.max_displacement_m();
    const Vec3 offset = trajectory_.offset_m(time_s_);
    int max_out = 1;
    for (const auto& wall : walls_) max_out = std::max(max_out, wall->max_contacts_per_sphere());
    std::vector<WallContact> buffer(max_out);
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 centre = particles_.position(i) - offset;
        for (std::size_t wall_id = 0; wall_id < walls_.size(); ++wall_id)
            if (walls_[wall_id]->find_contacts(centre, particles_.radius_m[i] + reach, buffer.data(), max_out) > 0)
                wall_candidates_.push_back(static_cast<std::uint32_t>(wall_id));
        wall_candidate_start_[i + 1] = static_cast<std::uint32_t>(wall_candidates_.size());
    }
}

// Contiguous ascending grain ranges, one per thread, of about equal work: a grain's candidate pairs plus one for
// the grain itself (gravity, the kicks). Splitting by grain count instead left the lower half of a settling tri-modal
// bed with 61 % of the touching pairs. Any split gives the same results (see compute_forces); this one only
// balances the threads. The slots: the pairs reaching into a later block (or all pairs, when more than
// kMaxCrossingPairFraction of them do), block by block in pair order; and for every grain the slots of its pairs
// (a, g), ascending a, so that phase 2 reads only those instead of scanning every grain's pairs. Remade after every
// pair-list change.
const World::SlotPlan& World::slot_plan(int blocks) {
    SlotPlan& plan = slot_plan_;
    if (plan.blocks == blocks) return plan;
    const std::size_t n = particles_.size();
    plan.bounds.assign(static_cast<std::size_t>(blocks) + 1, n);
    plan.bounds[0] = 0;
    const bool have_pairs = first_start_.size() == n + 1;
    auto work_before = [&](std::size_t g) {  // of grains [0, g)
        return (have_pairs ? static_cast<double>(first_start_[g]) : 0.0) + static_cast<double>(g);
    };
    const double total = work_before(n);
    std::size_t g = 0;
    for (int b = 1; b < blocks; ++b) {
        const double target = total * b / blocks;
        while (g < n && work_before(g) < target) ++g;
        plan.bounds[b] = g;
    }
    plan.slot_pair.clear();
    plan.slot_start.assign(static_cast<std::size_t>(blocks) + 1, 0);
    plan.incoming.clear();
    plan.incoming_start.clear();
    plan.all_pairs = false;
    if (blocks > 1) {
        std::size_t crossing = 0;
        for (int b = 0; b < blocks; ++b)
            for (std::size_t k = first_start_[plan.bounds[b]]; k < first_start_[plan.bounds[b + 1]]; ++k)
                crossing += pairs_[k].j >= plan.bounds[b + 1];
        plan.all_pairs = !pairs_.empty() &&
                         static_cast<double>(crossing) > kMaxCrossingPairFraction * static_cast<double>(pairs_.size());
        plan.slot_pair.reserve(plan.all_pairs ? pairs_.size() : crossing);
        for (int b = 0; b < blocks; ++b) {
            const std::size_t g1 = plan.bounds[b + 1];
            for (std::size_t k = first_start_[plan.bounds[b]]; k < first_start_[g1]; ++k)
                if (plan.all_pairs || pairs_[k].j >= g1) plan.slot_pair.push_back(static_cast<std::uint32_t>(k));
            plan.slot_start[b + 1] = static_cast<std::uint32_t>(plan.slot_pair.size());
        }
        // slots sorted by j; for equal j in ascending slot order, which is ascending i
        plan.incoming_start.assign(n + 1, 0);
        for (const std::uint32_t k : plan.slot_pair) ++plan.incoming_start[pairs_[k].j + 1];
        for (std::size_t i = 0; i < n; ++i) plan.incoming_start[i + 1] += plan.incoming_start[i];
        plan.incoming.resize(plan.slot_pair.size());
        std::vector<std::uint32_t> fill(plan.incoming_start.begin(), plan.incoming_start.end() - 1);
        for (std::size_t s = 0; s < plan.slot_pair.size(); ++s)
            plan.incoming[fill[pairs_[plan.slot_pair[s]].j]++] = static_cast<std::uint32_t>(s);
    }
    pair_loads_.resize(plan.slot_pair.size());
    plan.blocks = blocks;
    return plan;
}

void World::build_pair_csr() {
    const std::size_t n = particles_.size();
    slot_plan_.blocks = 0;  // the blocks and slots are planned again for the new pairs
    history_next_.assign(pairs_.size(), Vec3::Zero());
    pair_overlap_m_.assign(pairs_.size(), 0.0);
    pair_normal_force_n_.assign(pairs_.size(), 0.0);
    results_valid_ = false;
    first_start_.assign(n + 1, 0);
    for (const auto& p : pairs_) ++first_start_[p.i + 1];
    for (std::size_t i = 0; i < n; ++i) first_start_[i + 1] += first_start_[i];
}

std::vector<PairContactInfo> World::contacts() const {
    std::vector<PairContactInfo> out;
    if (!results_valid_) return out;
    for (std::size_t k = 0; k < pairs_.size(); ++k)
        if (pair_overlap_m_[k] > 0.0)
            out.push_back({pairs_[k].i, pairs_[k].j, pair_overlap_m_[k], pair_normal_force_n_[k]});
    return out;
}

Vec3 World::pair_history_m(std::uint32_t i, std::uint32_t j) const {
    if (i > j) std::swap(i, j);
    const CandidatePair key{i, j};
    auto it = std::lower_bound(pairs_.begin(), pairs_.end(), key);
    if (it != pairs_.end() && *it == key) return history_[it - pairs_.begin()];
    return Vec3::Zero();
}

// ------------------------------------------------------------------------------------------------------------
// forces

// flatten: inline the contact law (and its helpers) into the per-pair and per-grain loops.
//
// Each thread owns a contiguous block of grains and the pairs (i, j) with i in it. A pair inside the block is computed
// once and its load added to both grains at once; a pair reaching into a later block is computed first (phase 1) and
// its load kept in a slot, which the later block adds before its own pairs. Every grain so gets the same sum in the
// same order — gravity, the pairs (a, i) by ascending a, the pairs (i, b) by ascending b, then its walls in (wall,
// feature) order — whatever the number of blocks: results are bit-identical for any thread count. Grains numbered
// along a space-filling curve (insertion.spatial_order) keep the pairs crossing blocks few.
template <class Law>
__attribute__((flatten)) bool World::compute_forces(double history_dt_s, bool record_pair_results, std::string* failure,
                                                    std::size_t* bad_particle, double* bad_value) {
    Particles& P = particles_;
    const std::size_t n = P.size();
    const int threads = effective_threads();
    const double* x = P.position_m.data();
    const double* v = P.velocity_mps.data();
    const double* w = P.angular_velocity_radps.data();
    const double* r = P.radius_m.data();
    const double* m = P.mass_kg.data();
    const std::int32_t* mat = P.material.data();
    const std::size_t n_materials = materials_.size();
    const MaterialPair* table = pair_table_.data();
    const double max_ratio = max_overlap_ratio_;
    const CandidatePair* pairs = pairs_.data();
    const Vec3* history_in = history_.data();
    Vec3* history_out = history_next_.data();
    double* overlap_out = pair_overlap_m_.data();
    double* normal_force_out = pair_normal_force_n_.data();
    double* force = P.force_n.data();
    double* torque = P.torque_nm.data();

    // The load of candidate pair k: kApart (the spring is forgotten), kTouching, or kOverloaded (touching with an
    // overlap above max_overlap_ratio). Captures by value: the pointers are then known not to change under the
    // stores, so they are not reloaded for every contact.
    enum PairState { kApart = 0, kTouching, kOverloaded };
    auto pair_load = [=](std::size_t k, PairLoad& load) -> PairState {
        const std::uint32_t i = pairs[k].i, j = pairs[k].j;
        const Vec3 d(x[3 * i] - x[3 * j], x[3 * i + 1] - x[3 * j + 1], x[3 * i + 2] - x[3 * j + 2]);
        const double r_i = r[i], r_j = r[j];
        const double sum_r = r_i + r_j;
        const double d2 = d.squaredNorm();
        if (!(d2 < sum_r * sum_r)) {
            if (record_pair_results) {
                overlap_out[k] = 0.0;
                normal_force_out[k] = 0.0;
            }
            history_out[k].setZero();
            return kApart;
        }
        const double dist = std::sqrt(d2);
        const Vec3 normal = dist > 0.0 ? Vec3((1.0 / dist) * d) : Vec3(0.0, 0.0, 1.0);  // one division, not three
        const double overlap = sum_r - dist;
        const double arm_i = r_i - 0.5 * overlap, arm_j = r_j - 0.5 * overlap;
        const Vec3 wi(w[3 * i], w[3 * i + 1], w[3 * i + 2]), wj(w[3 * j], w[3 * j + 1], w[3 * j + 2]);
        ContactKinematics kin;
        kin.normal = normal;
        kin.overlap_m = overlap;
        kin.v_rel_mps = Vec3(v[3 * i] - v[3 * j], v[3 * i + 1] - v[3 * j + 1], v[3 * i + 2] - v[3 * j + 2]) -
                        (arm_i * wi + arm_j * wj).cross(normal);
        kin.w_rel_radps = wi - wj;
        // R* = r_i r_j / (r_i + r_j) and m* = m_i m_j / (m_i + m_j) from one division
        const double sum_m = m[i] + m[j];
        const double inv_sums = 1.0 / (sum_r * sum_m);
        kin.r_eff_m = r_i * r_j * sum_m * inv_sums;
        kin.m_eff_kg = m[i] * m[j] * sum_r * inv_sums;
        kin.dt_s = history_dt_s;
        Vec3 hist = history_in[k];
        const ContactForce f = Law::compute(table[mat[i] * n_materials + mat[j]], kin, hist);
        history_out[k] = hist;
        const Vec3 lever_torque_dir = normal.cross(f.tangential_force_n);
        load.force_on_i_n = f.force_on_i_n;
        load.torque_on_i_nm = -arm_i * lever_torque_dir + f.rolling_torque_on_i_nm;
        load.torque_on_j_nm = -arm_j * lever_torque_dir - f.rolling_torque_on_i_nm;
        const bool overloaded = overlap > max_ratio * std::min(r_i, r_j);
        if (record_pair_results || overloaded) {  // (the failure report reads an overloaded pair's overlap)
            overlap_out[k] = overlap;
            normal_force_out[k] = f.normal_force_n;
        }
        return overloaded ? kOverloaded : kTouching;
    };

    // Grain i's wall contacts added to (f, t); their records appended to `records`. True if one overlaps too much.
    const Vec3 offset = trajectory_.offset_m(time_s_);
    const Vec3 wall_velocity = trajectory_.velocity_mps(time_s_);
    int max_wall_contacts = 1;
    for (const auto& wall : walls_) max_wall_contacts = std::max(max_wall_contacts, wall->max_contacts_per_sphere());
    const std::vector<WallContactRecord>& old_records = wall_records_;
    const std::vector<std::uint32_t>& old_start = wall_start_;
    const bool old_wall_valid = old_start.size() == n + 1;
    auto add_wall_contacts = [&](std::uint32_t i, Vec3& f, Vec3& t, std::vector<WallContactRecord>& records,
                                 WallContact* buffer) -> bool {
        bool overloaded = false;
        const Vec3 centre(x[3 * i] - offset[0], x[3 * i + 1] - offset[1], x[3 * i + 2] - offset[2]);
        const Vec3 vi(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
        const Vec3 wi(w[3 * i], w[3 * i + 1], w[3 * i + 2]);
        for (std::uint32_t q = wall_candidate_start_[i]; q < wall_candidate_start_[i + 1]; ++q) {
            const std::size_t wall_id = wall_candidates_[q];
            const Wall& wall = *walls_[wall_id];
            const int found = wall.find_contacts(centre, r[i], buffer, max_wall_contacts);
            for (int c = 0; c < found; ++c) {
                const WallContact& wc = buffer[c];
                const double arm = r[i] - 0.5 * wc.overlap_m;
                ContactKinematics kin;
                kin.normal = wc.normal;
                kin.overlap_m = wc.overlap_m;
                kin.v_rel_mps = vi - wall_velocity - arm * wi.cross(wc.normal);
                kin.w_rel_radps = wi;
                kin.r_eff_m = r[i];
                kin.m_eff_kg = m[i];
                kin.dt_s = history_dt_s;
                Vec3 hist = Vec3::Zero();
                if (old_wall_valid)
                    for (std::uint32_t o = old_start[i]; o < old_start[i + 1]; ++o)
                        if (old_records[o].wall == static_cast<std::int32_t>(wall_id) &&
                            old_records[o].feature == wc.feature) {
                            hist = old_records[o].history_m;
                            break;
                        }
                const ContactForce cf = Law::compute(table[mat[i] * n_materials + wall.material], kin, hist);
                f += cf.force_on_i_n;
                t += -arm * wc.normal.cross(cf.tangential_force_n) + cf.rolling_torque_on_i_nm;
                records.push_back(WallContactRecord{i, static_cast<std::int32_t>(wall_id), wc.feature, hist,
                                                    wc.overlap_m, cf.normal_force_n});
                overloaded = overloaded || wc.overlap_m > max_ratio * r[i];
            }
        }
        return overloaded;
    };

    // The new wall records go to the buffer of the evaluation before last (its content is no longer needed).
    std::vector<WallContactRecord>& records = wall_records_prev_;
    records.clear();
    const SlotPlan& plan = slot_plan(threads);
    PairLoad* loads = pair_loads_.data();
    const std::uint32_t* slot_pair = plan.slot_pair.data();
    const std::uint32_t* incoming = plan.incoming.data();
    const std::uint32_t* incoming_start = plan.incoming_start.data();
    thread_wall_records_.resize(threads);
    std::uint32_t first_bad_pair = kNoPair;
    std::uint32_t first_bad_wall_grain = kNoPair;
    int blocks_used = 1;
#pragma omp parallel num_threads(threads) reduction(min : first_bad_pair, first_bad_wall_grain)
    {
        // One contiguous block of grains (and so of pairs, sorted by i) per thread. Should OpenMP give fewer threads
        // than planned for, the first one does all the work as one block (the same results, see above).
        const int blocks = omp_get_num_threads() == threads ? threads : 1;
        const int block = omp_get_thread_num();
        if (block == 0) blocks_used = blocks;
        const bool working = block < blocks;
        const std::size_t g0 = !working ? n : blocks > 1 ? plan.bounds[block] : 0;
        const std::size_t g1 = !working ? n : blocks > 1 ? plan.bounds[block + 1] : n;
        const bool slots_for_all = plan.all_pairs && blocks > 1;
        auto overload = [&](std::size_t k) {
            if (static_cast<std::uint32_t>(k) < first_bad_pair) first_bad_pair = static_cast<std::uint32_t>(k);
        };
        // Phase 1: the block's slotted pairs (reaching into a later block, or all); their loads wait in slots.
        if (blocks > 1)
            for (std::uint32_t s = plan.slot_start[block]; s < plan.slot_start[block + 1]; ++s) {
                const PairState state = pair_load(slot_pair[s], loads[s]);
                loads[s].touching = state != kApart;
                if (state == kOverloaded) overload(slot_pair[s]);
            }
#pragma omp barrier
        // Phase 2: every grain starts with gravity and its loads from slots (pairs (a, g), ascending a: from earlier
        // blocks, or all of them); then the block's own pairs in order, each added to both grains; a grain is
        // complete once its own pairs are done, and its wall contacts come last.
        for (std::size_t g = g0; g < g1; ++g) {
            Vec3 f = m[g] * gravity_;
            Vec3 t = Vec3::Zero();
            if (blocks > 1 && incoming_start[g] != incoming_start[g + 1]) {
                // m g rounded before the first load is subtracted, as on one thread (where the loads arrive through
                // memory): contracted into a fused multiply-add it would differ in the last bit
                __asm__ __volatile__("" : "+m"(f));
                for (std::uint32_t q = incoming_start[g]; q < incoming_start[g + 1]; ++q) {
                    const PairLoad& load = loads[incoming[q]];
                    if (load.touching) {
                        f -= load.force_on_i_n;
                        t += load.torque_on_j_nm;
                    }
                }
            }
            #pragma GCC unroll 3
            for (int c = 0; c < 3; ++c) {
                force[3 * g + c] = f[c];
                torque[3 * g + c] = t[c];
            }
        }
        std::vector<WallContactRecord>& mine = thread_wall_records_[block];
        mine.clear();
        std::vector<WallContact> buffer(max_wall_contacts);
        std::uint32_t slot = blocks > 1 ? plan.slot_start[block] : 0;  // the block's slots come in pair order
        for (std::size_t i = g0; i < g1; ++i) {
            // Grain i's sum stays in registers while its pairs are added (pairs (i, j) have j > i, so the
            // scatter to j never touches it); same order of additions as through memory.
            Vec3 f(force[3 * i], force[3 * i + 1], force[3 * i + 2]);
            Vec3 t(torque[3 * i], torque[3 * i + 1], torque[3 * i + 2]);
            const std::size_t k_end = first_start_[i + 1];
            for (std::size_t k = first_start_[i]; k < k_end; ++k) {
                const std::uint32_t j = pairs[k].j;
                if (slots_for_all || j >= g1) {  // computed in phase 1
                    const PairLoad& load = loads[slot++];
                    if (load.touching) {
                        f += load.force_on_i_n;
                        t += load.torque_on_i_nm;
                    }
                    continue;
                }
                PairLoad load;
                const PairState state = pair_load(k, load);
                if (state == kApart) continue;
                f += load.force_on_i_n;
                t += load.torque_on_i_nm;
                double* __restrict force_j = force + 3 * j;  // written out: GCC -O2 keeps a loop here
                double* __restrict torque_j = torque + 3 * j;
                force_j[0] -= load.force_on_i_n[0];
                force_j[1] -= load.force_on_i_n[1];
                force_j[2] -= load.force_on_i_n[2];
                torque_j[0] += load.torque_on_j_nm[0];
                torque_j[1] += load.torque_on_j_nm[1];
                torque_j[2] += load.torque_on_j_nm[2];
                if (state == kOverloaded) overload(k);
            }
            if (wall_candidate_start_[i] != wall_candidate_start_[i + 1] &&
                add_wall_contacts(static_cast<std::uint32_t>(i), f, t, mine, buffer.data()) &&
                i < first_bad_wall_grain)
                first_bad_wall_grain = static_cast<std::uint32_t>(i);
            #pragma GCC unroll 3
            for (int c = 0; c < 3; ++c) {
                force[3 * i + c] = f[c];
                torque[3 * i + c] = t[c];
            }
        }
    }
    // Blocks are contiguous and ascending, so concatenating in block order keeps the records sorted by grain.
    for (int block = 0; block < blocks_used; ++block)
        records.insert(records.end(), thread_wall_records_[block].begin(), thread_wall_records_[block].end());
    wall_record_offsets(records, n, wall_start_prev_);
    // The previous evaluation's springs and wall records stay in the *_next_ / *_prev_ buffers until the next
    // evaluation: a failed step swaps them back (undo_last_force_evaluation) instead of copying every step.
    wall_records_prev_.swap(wall_records_);
    wall_start_prev_.swap(wall_start_);
    history_.swap(history_next_);
    results_valid_ = record_pair_results;

    if (first_bad_pair != kNoPair || first_bad_wall_grain != kNoPair) {
        // Report the pair overlap if any (lowest pair index), else the wall overlap (lowest grain index).
        if (first_bad_pair != kNoPair) {
            const auto& p = pairs_[first_bad_pair];
            const double overlap = pair_overlap_m_[first_bad_pair];
            const double ratio = overlap / std::min(r[p.i], r[p.j]);
            *bad_particle = p.i;
            *bad_value = ratio;
            *failure = "overlap of particles " + std::to_string(p.i) + " and " + std::to_string(p.j) + " = " +
                       fmt(overlap) + " m is " + fmt(ratio) + " of the smaller radius, above max_overlap_ratio = " +
                       fmt(max_ratio);
        } else {
            const std::uint32_t i = first_bad_wall_grain;
            double worst = 0.0;
            for (std::uint32_t q = wall_start_[i]; q < wall_start_[i + 1]; ++q)
                worst = std::max(worst, wall_records_[q].overlap_m);
            *bad_particle = i;
            *bad_value = worst / r[i];
            *failure = "wall overlap of particle " + std::to_string(i) + " = " + fmt(worst) + " m is " +
                       fmt(worst / r[i]) + " of its radius, above max_overlap_ratio = " + fmt(max_ratio);
        }
        return false;
    }
    return true;
}

// ------------------------------------------------------------------------------------------------------------
// stepping

namespace {

// Lowest index whose field has a non-finite component, or n.
std::size_t first_non_finite(const std::vector<double>& field, std::size_t n, int threads, double* value) {
    std::size_t first = n;
    const long long count = static_cast<long long>(n);
#pragma omp parallel for schedule(static) num_threads(threads) reduction(min : first)
    for (long long i = 0; i < count; ++i)
        if (!(std::isfinite(field[3 * i]) && std::isfinite(field[3 * i + 1]) && std::isfinite(field[3 * i + 2])))
            first = std::min(first, static_cast<std::size_t>(i));
    if (first < n)
        for (int k = 0; k < 3; ++k)
            if (!std::isfinite(field[3 * first + k])) *value = field[3 * first + k];
    return first;
}

}  // namespace

void World::restore_batch_start(const BatchStart& start, std::vector<CandidatePair>* start_pairs) {
    Particles& P = particles_;
    // Copied back into the same storage (not assigned or swapped): numpy views point at it.
    std::copy(start.position_m.begin(), start.position_m.end(), P.position_m.begin());
    std::copy(start.velocity_mps.begin(), start.velocity_mps.end(), P.velocity_mps.begin());
    std::copy(start.angular_velocity_radps.begin(), start.angular_velocity_radps.end(),
              P.angular_velocity_radps.begin());
    std::copy(start.force_n.begin(), start.force_n.end(), P.force_n.begin());
    std::copy(start.torque_nm.begin(), start.torque_nm.end(), P.torque_nm.begin());
    if (start_pairs) pairs_.swap(*start_pairs);
    history_ = start.history;
    wall_records_ = start.wall_records;
    wall_start_ = start.wall_start;
    flux_planes_ = start.flux_planes;
    time_s_ = start.time_s;
    step_count_ = start.step_count;
    build_pair_csr();        // (also: no per-pair results until the next evaluation)
    detector_.invalidate();  // its reference state is a later step's; the next step rebuilds
    forces_valid_ = true;    // the restored forces belong to the restored state
}

void World::step(std::uint64_t n) {
    if (n == 0) return;
    check_ready_to_step();
    with_contact_law(model_, [&](auto law) { run_steps<decltype(law)>(n); });
}

template <class Law>
void World::run_steps(std::uint64_t n_steps) {
    Particles& P = particles_;
    const std::size_t n = P.size();
    const int threads = effective_threads();
    const long long count = static_cast<long long>(n);
    const double dt = dt_s_;
    const double half = 0.5 * dt;
    detector_.set_threads(threads);
    std::string failure;
    std::size_t bad_particle = 0;
    double bad_value = 0.0;

    // First evaluation after setup / a state change: forces of the current state; the springs are not advanced
    // (history dt = 0) since no time passes.
    if (!forces_valid_) {
        double value = 0.0;
        const std::size_t bad_x = first_non_finite(P.position_m, n, threads, &value);
        if (bad_x < n)
            throw BlowUpError("non-finite position of particle " + std::to_string(bad_x) + " at t = " + fmt(time_s_) +
                                  " s: " + fmt(value),
                              bad_x, time_s_, value);
        if (detector_.update(P.position_m.data(), P.radius_m.data(), n, trajectory_.offset_m(time_s_)))
            rebuild_pair_structures();
        if (!compute_forces<Law>(0.0, true, &failure, &bad_particle, &bad_value))
            throw BlowUpError(failure + " at t = " + fmt(time_s_) + " s (initial state)", bad_particle, time_s_,
                              bad_value);
        forces_valid_ = true;
    }

    // The batch's starting state. A failing step restores it and replays the good steps before the failure: the same
    // code from the same state gives the same bits, and the detector's rebuild schedule does not enter the results
    // (a pair out of contact carries no spring; World::load relies on the same). So the world ends at its last good
    // step without a copy of the state on every step, which cost up to ~10 % of a settled 5e4-grain step.
    const BatchStart start{P.position_m, P.velocity_mps, P.angular_velocity_radps, P.force_n, P.torque_nm,
                           history_, wall_records_, wall_start_, flux_planes_, time_s_, step_count_};
    std::vector<CandidatePair> start_pairs;  // pairs_ before the batch's first rebuild (rebuilds only)
    bool pairs_replaced = false;
    std::vector<double> old_z;
    if (!flux_planes_.empty()) old_z.resize(n);

    for (std::uint64_t s = 0; s < n_steps; ++s) {
        const double saved_time = time_s_;

        const Vec3 offset_before = trajectory_.offset_m(time_s_);
        if (!old_z.empty())
            for (std::size_t i = 0; i < n; ++i) old_z[i] = P.position_m[3 * i + 2] - offset_before[2];

        // half kick + drift; on the way: the lowest grain with a non-finite position, and the two largest
        // displacements relative to the container since the last detector build (the rebuild trigger, see
        // contact_detector.hpp)
        std::size_t bad_x = n;
        LargestTwo worst2;
        const bool track = detector_.valid_for(n);
        const Vec3 offset_after = trajectory_.offset_m(saved_time + dt);
        const Vec3 shift = offset_after - detector_.reference_translation_m();
        {
            double* x = P.position_m.data();
            double* v = P.velocity_mps.data();
            double* w = P.angular_velocity_radps.data();
            const double* f = P.force_n.data();
            const double* t = P.torque_nm.data();
            const double* inv_m = P.inverse_mass_pkg.data();
            const double* inertia = P.moment_of_inertia_kgm2.data();
            const double* ref = track ? detector_.reference_xyz() : nullptr;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(min : bad_x) reduction(largest_two : worst2)
            for (long long i = 0; i < count; ++i) {
                const double a = half * inv_m[i];
                const double b = half / inertia[i];
                #pragma GCC unroll 3
                for (int k = 0; k < 3; ++k) {
                    v[3 * i + k] += a * f[3 * i + k];
                    w[3 * i + k] += b * t[3 * i + k];
                    x[3 * i + k] += dt * v[3 * i + k];
                }
                if (!(std::isfinite(x[3 * i]) && std::isfinite(x[3 * i + 1]) && std::isfinite(x[3 * i + 2])))
                    bad_x = std::min(bad_x, static_cast<std::size_t>(i));
                if (ref) {
                    const double dx = x[3 * i] - ref[3 * i] - shift[0];
                    const double dy = x[3 * i + 1] - ref[3 * i + 1] - shift[1];
                    const double dz = x[3 * i + 2] - ref[3 * i + 2] - shift[2];
                    worst2.add(dx * dx + dy * dy + dz * dz);
                }
            }
        }
        time_s_ = saved_time + dt;

        auto fail = [&](const std::string& what, std::size_t particle, double value) {
            const double t_fail = time_s_;
            const std::string where =
                what + " at t = " + fmt(t_fail) + " s (step " + std::to_string(step_count_ + 1) + ")";
            restore_batch_start(start, pairs_replaced ? &start_pairs : nullptr);
            if (s > 0) run_steps<Law>(s);  // back to the last good step
            throw BlowUpError(where + "; state rolled back to t = " + fmt(time_s_) + " s", particle, t_fail, value);
        };

        double value = 0.0;
        if (bad_x < n) {
            first_non_finite(P.position_m, n, 1, &value);
            fail("non-finite position of particle " + std::to_string(bad_x) + ": " + fmt(value), bad_x, value);
        }

        if (detector_.update_with_displacement(worst2, P.position_m.data(), P.radius_m.data(), n, offset_after)) {
            if (!pairs_replaced) start_pairs = pairs_;  // rare (rebuilds only): the batch's list, for a rollback
            pairs_replaced = true;
            rebuild_pair_structures();
        }
        if (!compute_forces<Law>(dt, s + 1 == n_steps, &failure, &bad_particle, &bad_value))
            fail(failure, bad_particle, bad_value);

        // second half kick; the lowest grain with a non-finite velocity or spin is found on the way
        std::size_t bad_v = n;
        {
            double* v = P.velocity_mps.data();
            double* w = P.angular_velocity_radps.data();
            const double* f = P.force_n.data();
            const double* t = P.torque_nm.data();
            const double* inv_m = P.inverse_mass_pkg.data();
            const double* inertia = P.moment_of_inertia_kgm2.data();
#pragma omp parallel for schedule(static) num_threads(threads) reduction(min : bad_v)
            for (long long i = 0; i < count; ++i) {
                const double a = half * inv_m[i];
                const double b = half / inertia[i];
                bool finite = true;
                #pragma GCC unroll 3
                for (int k = 0; k < 3; ++k) {
                    v[3 * i + k] += a * f[3 * i + k];
                    w[3 * i + k] += b * t[3 * i + k];
                    finite = finite && std::isfinite(v[3 * i + k]) && std::isfinite(w[3 * i + k]);
                }
                if (!finite) bad_v = std::min(bad_v, static_cast<std::size_t>(i));
            }
        }
        if (bad_v < n) {
            const Vec3 vb = P.velocity(bad_v), wb = P.angular_velocity(bad_v);
            const bool v_bad = !finite3(vb);
            const Vec3& field = v_bad ? vb : wb;
            for (int k = 0; k < 3; ++k)
                if (!std::isfinite(field[k])) value = field[k];
            fail(std::string(v_bad ? "non-finite velocity" : "non-finite angular velocity") + " of particle " +
                     std::to_string(bad_v) + ": " + fmt(value),
                 bad_v, value);
        }

        // flux planes (serial: the mass sum must not depend on the thread count)
        if (!old_z.empty()) {
            for (auto& plane : flux_planes_)
                for (std::size_t i = 0; i < n; ++i) {
                    const double z_new = P.position_m[3 * i + 2] - offset_after[2];
                    if (old_z[i] >= plane.z_m && z_new < plane.z_m) {
                        ++plane.count;
                        plane.mass_kg += P.mass_kg[i];
                    } else if (old_z[i] < plane.z_m && z_new >= plane.z_m) {
                        --plane.count;
                        plane.mass_kg -= P.mass_kg[i];
                    }
                }
        }
        ++step_count_;
    }
}

// ------------------------------------------------------------------------------------------------------------
// observables

double World::kinetic_energy_j() const {
    const Particles& P = particles_;
    double e = 0.0;
    for (std::size_t i = 0; i < P.size(); ++i) {
        const Vec3 v = P.velocity(i), w = P.angular_velocity(i);
        e += 0.5 * P.mass_kg[i] * v.squaredNorm() + 0.5 * P.moment_of_inertia_kgm2[i] * w.squaredNorm();
    }
    return e;
}

double World::max_speed_mps() const {
    double s2 = 0.0;
    for (std::size_t i = 0; i < particles_.size(); ++i) s2 = std::max(s2, particles_.velocity(i).squaredNorm());
    return std::sqrt(s2);
}

double World::coordination_number() const {
    if (particles_.size() == 0) return 0.0;
    return 2.0 * static_cast<double>(contacts().size()) / static_cast<double>(particles_.size());
}

std::vector<double> World::packing_profile(const std::vector<double>& z_edges_m, double radius_m, double axis_x_m,
                                           double axis_y_m) const {
    return measure::packing_profile(particles_.position_m.data(), particles_.radius_m.data(), particles_.size(),
                                    z_edges_m, radius_m, axis_x_m, axis_y_m);
}

}  // namespace vtap
