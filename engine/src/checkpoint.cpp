// World::save / World::load: the binary checkpoint format of checkpoint.hpp.
#include "vtap/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "vtap/world.hpp"

namespace vtap {

struct CheckpointAccess {
    static void save(const World& w, const std::string& path);
    static std::unique_ptr<World> load(const std::string& path);
};

namespace {

class Writer {
public:
    explicit Writer(const std::string& path) : out_(path, std::ios::binary | std::ios::trunc) {
        if (!out_) throw std::invalid_argument("save: path = '" + path + "' cannot be opened for writing");
    }
    template <class T> void put(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        out_.write(reinterpret_cast<const char*>(&v), sizeof(T));
    }
    template <class T> void put_vector(const std::vector<T>& v) {
        put<std::uint64_t>(v.size());
        if (!v.empty()) out_.write(reinterpret_cast<const char*>(v.data()), std::streamsize(sizeof(T) * v.size()));
    }
    void put_vec3(const Vec3& v) {
        for (int k = 0; k < 3; ++k) put<double>(v[k]);
    }
    void finish(const std::string& path) {
        out_.flush();
        if (!out_) throw std::runtime_error("save: writing '" + path + "' failed");
    }

private:
    std::ofstream out_;
};

class Reader {
public:
    explicit Reader(const std::string& path) : in_(path, std::ios::binary), path_(path) {
        if (!in_) throw std::invalid_argument("load: path = '" + path + "' cannot be opened");
    }
    template <class T> T get() {
        static_assert(std::is_trivially_copyable_v<T>);
        T v;
        in_.read(reinterpret_cast<char*>(&v), sizeof(T));
        if (!in_) truncated();
        return v;
    }
    template <class T> std::vector<T> get_vector(std::uint64_t max_count) {
        const auto n = get<std::uint64_t>();
        if (n > max_count) corrupt("a vector length of " + std::to_string(n));
        std::vector<T> v(n);
        if (n) in_.read(reinterpret_cast<char*>(v.data()), std::streamsize(sizeof(T) * n));
        if (!in_) truncated();
        return v;
    }
    Vec3 get_vec3() {
        Vec3 v;
        for (int k = 0; k < 3; ++k) v[k] = get<double>();
        return v;
    }
    [[noreturn]] void truncated() { throw std::invalid_argument("load: '" + path_ + "' is truncated"); }
    [[noreturn]] void corrupt(const std::string& what) {
        throw std::invalid_argument("load: '" + path_ + "' is corrupt (" + what + ")");
    }
    void expect_end() {
        in_.peek();
        if (!in_.eof()) corrupt("trailing bytes after the end of the checkpoint");
    }

private:
    std::ifstream in_;
    std::string path_;
};

constexpr std::uint64_t kMaxCount = 1ull << 34;  // sanity bound on stored vector lengths

}  // namespace

void CheckpointAccess::save(const World& w, const std::string& path) {
    Writer out(path);
    for (char c : checkpoint::kMagic) out.put<char>(c);
    out.put<std::uint32_t>(checkpoint::kFormatVersion);

    out.put<std::int32_t>(static_cast<std::int32_t>(w.model_));
    out.put_vec3(w.gravity_);
    out.put<std::int32_t>(w.threads_);
    out.put<double>(w.dt_s_);
    out.put<double>(w.max_impact_speed_mps_);
    out.put<double>(w.max_overlap_ratio_);
    out.put<double>(w.time_s_);
    out.put<std::uint64_t>(w.step_count_);
    const RngState rng = w.rng_.full_state();
    for (std::uint64_t s : rng.s) out.put<std::uint64_t>(s);
    out.put<std::uint8_t>(rng.has_cached ? 1 : 0);
    out.put<double>(rng.cached);
    out.put<double>(w.detector_.policy().rebuild_fraction);

    out.put<std::uint64_t>(w.materials_.size());
    for (const Material& m : w.materials_) {
        out.put<double>(m.density_kgpm3);
        out.put<double>(m.youngs_modulus_pa);
        out.put<double>(m.poisson_ratio);
        out.put<double>(m.restitution);
        out.put<double>(m.friction);
        out.put<double>(m.rolling_friction);
    }
    out.put<std::uint64_t>(w.wall_specs_.size());
    for (const WallSpec& s : w.wall_specs_) {
        out.put<std::int32_t>(static_cast<std::int32_t>(s.kind));
        for (double p : s.p) out.put<double>(p);
        out.put<std::uint8_t>(s.closed_bottom ? 1 : 0);
        out.put<std::int32_t>(s.material);
    }
    out.put_vector(w.trajectory_.knot_times_s());
    out.put_vector(w.trajectory_.knot_positions_m());
    out.put_vector(w.trajectory_.knot_velocities_mps());
    out.put<std::uint64_t>(w.flux_planes_.size());
    for (const FluxPlane& f : w.flux_planes_) {
        out.put<double>(f.z_m);
        out.put<std::int64_t>(f.count);
        out.put<double>(f.mass_kg);
    }

    const Particles& P = w.particles_;
    out.put_vector(P.position_m);
    out.put_vector(P.velocity_mps);
    out.put_vector(P.angular_velocity_radps);
    out.put_vector(P.force_n);
    out.put_vector(P.torque_nm);
    out.put_vector(P.radius_m);
    out.put_vector(P.mass_kg);
    out.put_vector(P.inverse_mass_pkg);
    out.put_vector(P.moment_of_inertia_kgm2);
    out.put_vector(P.material);
    out.put_vector(P.species);
    out.put<std::uint8_t>(w.forces_valid_ ? 1 : 0);

    // Tangential springs of the pairs that carry one (touching pairs; every other pair's spring is zero).
    std::vector<CandidatePair> pairs;
    std::vector<double> springs;
    for (std::size_t k = 0; k < w.pairs_.size(); ++k)
        if (w.history_[k] != Vec3::Zero()) {
            pairs.push_back(w.pairs_[k]);
            for (int c = 0; c < 3; ++c) springs.push_back(w.history_[k][c]);
        }
    out.put_vector(pairs);
    out.put_vector(springs);
    out.put<std::uint64_t>(w.wall_records_.size());
    for (const WallContactRecord& r : w.wall_records_) {
        out.put<std::uint32_t>(r.particle);
        out.put<std::int32_t>(r.wall);
        out.put<std::int32_t>(r.feature);
        out.put_vec3(r.history_m);
        out.put<double>(r.overlap_m);
        out.put<double>(r.normal_force_n);
    }
    out.finish(path);
}

std::unique_ptr<World> CheckpointAccess::load(const std::string& path) {
    Reader in(path);
    char magic[8];
    for (char& c : magic) c = in.get<char>();
    if (std::memcmp(magic, checkpoint::kMagic, 8) != 0)
        throw std::invalid_argument("load: '" + path + "' is not a vtap world checkpoint (bad magic)");
    const auto version = in.get<std::uint32_t>();
    if (version != checkpoint::kFormatVersion)
        throw std::invalid_argument("load: '" + path + "' has checkpoint format version " + std::to_string(version) +
                                    "; this engine reads only version " + std::to_string(checkpoint::kFormatVersion));

    const auto model_id = in.get<std::int32_t>();
    if (model_id < 0 || model_id > static_cast<std::int32_t>(ContactModel::hertz_mindlin)) in.corrupt("contact model");
    const Vec3 gravity = in.get_vec3();
    const auto threads = in.get<std::int32_t>();
    auto w = std::make_unique<World>(static_cast<ContactModel>(model_id), gravity, 0, threads);
    w->dt_s_ = in.get<double>();
    w->max_impact_speed_mps_ = in.get<double>();
    w->max_overlap_ratio_ = in.get<double>();
    w->time_s_ = in.get<double>();
    w->step_count_ = in.get<std::uint64_t>();
    RngState rng;
    for (auto& s : rng.s) s = in.get<std::uint64_t>();
    rng.has_cached = in.get<std::uint8_t>() != 0;
    rng.cached = in.get<double>();
    w->rng_.set_full_state(rng);
    DetectorPolicy policy;
    policy.rebuild_fraction = in.get<double>();
    w->detector_.set_policy(policy);
    w->detector_.set_overlap_guard(w->max_overlap_ratio_);

    const auto n_materials = in.get<std::uint64_t>();
    if (n_materials > (1u << 20)) in.corrupt("material count");
    for (std::uint64_t k = 0; k < n_materials; ++k) {
        Material m{};
        m.density_kgpm3 = in.get<double>();
        m.youngs_modulus_pa = in.get<double>();
        m.poisson_ratio = in.get<double>();
        m.restitution = in.get<double>();
        m.friction = in.get<double>();
        m.rolling_friction = in.get<double>();
        w->add_material(m);
    }
    const auto n_walls = in.get<std::uint64_t>();
    if (n_walls > (1u << 20)) in.corrupt("wall count");
    for (std::uint64_t k = 0; k < n_walls; ++k) {
        WallSpec s;
        const auto kind = in.get<std::int32_t>();
        for (double& p : s.p) p = in.get<double>();
        s.closed_bottom = in.get<std::uint8_t>() != 0;
        s.material = in.get<std::int32_t>();
        switch (kind) {
            case 0: w->add_plane(Vec3(s.p[0], s.p[1], s.p[2]), Vec3(s.p[3], s.p[4], s.p[5]), s.material); break;
            case 1: w->add_cylinder(s.p[0], s.p[1], s.p[2], s.closed_bottom, s.material, s.p[3], s.p[4]); break;
            case 2: w->add_cone(s.p[0], s.p[1], s.p[2], s.p[3], s.material, s.p[4], s.p[5]); break;
            default: in.corrupt("wall kind " + std::to_string(kind));
        }
    }
    auto t = in.get_vector<double>(kMaxCount);
    auto z = in.get_vector<double>(kMaxCount);
    auto vz = in.get_vector<double>(kMaxCount);
    if (!t.empty()) w->trajectory_.set_knots(std::move(t), std::move(z), std::move(vz));
    const auto n_flux = in.get<std::uint64_t>();
    if (n_flux > (1u << 20)) in.corrupt("flux plane count");
    for (std::uint64_t k = 0; k < n_flux; ++k) {
        FluxPlane f;
        f.z_m = in.get<double>();
        f.count = in.get<std::int64_t>();
        f.mass_kg = in.get<double>();
        w->flux_planes_.push_back(f);
    }

    Particles& P = w->particles_;
    P.position_m = in.get_vector<double>(kMaxCount);
    P.velocity_mps = in.get_vector<double>(kMaxCount);
    P.angular_velocity_radps = in.get_vector<double>(kMaxCount);
    P.force_n = in.get_vector<double>(kMaxCount);
    P.torque_nm = in.get_vector<double>(kMaxCount);
    P.radius_m = in.get_vector<double>(kMaxCount);
    P.mass_kg = in.get_vector<double>(kMaxCount);
    P.inverse_mass_pkg = in.get_vector<double>(kMaxCount);
    P.moment_of_inertia_kgm2 = in.get_vector<double>(kMaxCount);
    P.material = in.get_vector<std::int32_t>(kMaxCount);
    P.species = in.get_vector<std::int32_t>(kMaxCount);
    const std::size_t n = P.radius_m.size();
    for (const auto* v : {&P.position_m, &P.velocity_mps, &P.angular_velocity_radps, &P.force_n, &P.torque_nm})
        if (v->size() != 3 * n) in.corrupt("particle field length");
    for (const auto* v : {&P.mass_kg, &P.inverse_mass_pkg, &P.moment_of_inertia_kgm2})
        if (v->size() != n) in.corrupt("particle field length");
    if (P.material.size() != n || P.species.size() != n) in.corrupt("particle field length");
    for (std::int32_t m : P.material)
        if (m < 0 || static_cast<std::uint64_t>(m) >= n_materials) in.corrupt("particle material id");
    const bool forces_valid = in.get<std::uint8_t>() != 0;

    auto pairs = in.get_vector<CandidatePair>(kMaxCount);
    auto springs = in.get_vector<double>(kMaxCount);
    if (springs.size() != 3 * pairs.size()) in.corrupt("spring count");
    for (std::size_t k = 0; k < pairs.size(); ++k)
        if (pairs[k].i >= pairs[k].j || pairs[k].j >= n || (k > 0 && !(pairs[k - 1] < pairs[k])))
            in.corrupt("pair list");
    w->pairs_ = std::move(pairs);
    w->history_.resize(w->pairs_.size());
    for (std::size_t k = 0; k < w->pairs_.size(); ++k)
        w->history_[k] = Vec3(springs[3 * k], springs[3 * k + 1], springs[3 * k + 2]);
    w->build_pair_csr();
    const auto n_records = in.get<std::uint64_t>();
    if (n_records > kMaxCount) in.corrupt("wall record count");
    w->wall_records_.resize(n_records);
    for (auto& r : w->wall_records_) {
        r.particle = in.get<std::uint32_t>();
        r.wall = in.get<std::int32_t>();
        r.feature = in.get<std::int32_t>();
        r.history_m = in.get_vec3();
        r.overlap_m = in.get<double>();
        r.normal_force_n = in.get<double>();
        if (r.particle >= n || r.wall < 0 || static_cast<std::uint64_t>(r.wall) >= n_walls) in.corrupt("wall record");
    }
    for (std::size_t k = 1; k < w->wall_records_.size(); ++k)
        if (w->wall_records_[k].particle < w->wall_records_[k - 1].particle) in.corrupt("wall record order");
    wall_record_offsets(w->wall_records_, n, w->wall_start_);
    in.expect_end();

    w->detector_.invalidate();
    w->forces_valid_ = forces_valid;
    w->results_valid_ = false;
    return w;
}

void World::save(const std::string& path) const { CheckpointAccess::save(*this, path); }
std::unique_ptr<World> World::load(const std::string& path) { return CheckpointAccess::load(path); }

}  // namespace vtap
