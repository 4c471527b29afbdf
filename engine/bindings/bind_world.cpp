// Python bindings of vtap::World (module vtap_engine._core). Per-particle fields are exposed as numpy views of the
// engine's own arrays (no copy); each view keeps the World alive. std::invalid_argument becomes ValueError,
// vtap::BlowUpError becomes vtap_engine.BlowUpError (a RuntimeError).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "bindings.hpp"
#include "vtap/contact_laws/contact_model.hpp"
#include "vtap/world.hpp"

namespace py = pybind11;
using vtap::Vec3;
using vtap::World;

namespace {

Vec3 to_vec3(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }
std::array<double, 3> from_vec3(const Vec3& v) { return {v[0], v[1], v[2]}; }

// (N,3) or (N,) view of a vector owned by the World `owner`.
template <class T>
py::array view(std::vector<T>& data, std::size_t rows, std::size_t cols, py::handle owner, bool writeable) {
    std::vector<py::ssize_t> shape, strides;
    if (cols == 1) {
        shape = {static_cast<py::ssize_t>(rows)};
        strides = {static_cast<py::ssize_t>(sizeof(T))};
    } else {
        shape = {static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)};
        strides = {static_cast<py::ssize_t>(cols * sizeof(T)), static_cast<py::ssize_t>(sizeof(T))};
    }
    py::array_t<T> a(shape, strides, data.data(), owner);
    if (!writeable) py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return std::move(a);
}

py::array_t<double> xyz_array(const py::handle& obj, const char* field) {
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
    if (!a || a.ndim() != 2 || a.shape(1) != 3)
        throw std::invalid_argument(std::string(field) + " must be an (N, 3) array of floats");
    return a;
}

py::array_t<double> vector_array(const py::handle& obj, const char* field) {
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
    if (!a || a.ndim() != 1) throw std::invalid_argument(std::string(field) + " must be a 1-D array of floats");
    return a;
}

template <class T> py::array_t<T> to_numpy(const std::vector<T>& v) {
    py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
}

}  // namespace

void bind_world(py::module_& m) {
    // Never destroyed: a static py::object must not be released after the interpreter has shut down.
    static auto* blow_up_error = new py::exception<vtap::BlowUpError>(m, "BlowUpError", PyExc_RuntimeError);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const vtap::BlowUpError& e) {
            py::object err = py::reinterpret_borrow<py::object>(blow_up_error->ptr());
            py::object instance = err(e.what());
            instance.attr("particle") = e.particle;
            instance.attr("time_s") = e.time_s;
            instance.attr("value") = e.value;
            PyErr_SetObject(blow_up_error->ptr(), instance.ptr());
        }
    });

    py::class_<World>(m, "World", R"doc(A DEM world of spherical grains in a rigid, moving container (SI units).)doc")
        .def(py::init([](const std::string& contact_model, std::array<double, 3> gravity_mps2, std::uint64_t seed,
                         int threads) {
                 return std::make_unique<World>(vtap::parse_contact_model(contact_model), to_vec3(gravity_mps2), seed,
                                                threads);
             }),
             py::arg("contact_model") = "hertz_mindlin", py::arg("gravity_mps2") = std::array<double, 3>{0, 0, -9.81},
             py::arg("seed") = 1, py::arg("threads") = 0)
        // ---- setup ----
        .def(
            "add_material",
            [](World& w, double density_kgpm3, double youngs_modulus_pa, double poisson_ratio, double restitution,
               double friction, double rolling_friction) {
                return w.add_material(vtap::Material{density_kgpm3, youngs_modulus_pa, poisson_ratio, restitution,
                                                     friction, rolling_friction});
            },
            py::kw_only(), py::arg("density_kgpm3"), py::arg("youngs_modulus_pa"), py::arg("poisson_ratio"),
            py::arg("restitution"), py::arg("friction"), py::arg("rolling_friction") = 0.0)
        .def(
            "add_sphere",
            [](World& w, std::array<double, 3> position_m, double radius_m, int material,
               std::array<double, 3> velocity_mps, std::array<double, 3> angular_velocity_radps, int species) {
                return w.add_sphere(to_vec3(position_m), radius_m, material, to_vec3(velocity_mps),
                                    to_vec3(angular_velocity_radps), species);
            },
            py::arg("position_m"), py::arg("radius_m"), py::kw_only(), py::arg("material"),
            py::arg("velocity_mps") = std::array<double, 3>{0, 0, 0},
            py::arg("angular_velocity_radps") = std::array<double, 3>{0, 0, 0}, py::arg("species") = 0)
        .def(
            "add_spheres",
            [](World& w, py::object positions_m, py::object radii_m, int material, int species,
               py::object velocities_mps) {
                auto x = xyz_array(positions_m, "positions_m");
                auto r = vector_array(radii_m, "radii_m");
                if (r.shape(0) != x.shape(0))
                    throw std::invalid_argument("radii_m has " + std::to_string(r.shape(0)) +
                                                " entries but positions_m has " + std::to_string(x.shape(0)) + " rows");
                py::array_t<double> v;
                const double* vp = nullptr;
                if (!velocities_mps.is_none()) {
                    v = xyz_array(velocities_mps, "velocities_mps");
                    if (v.shape(0) != x.shape(0))
                        throw std::invalid_argument("velocities_mps has " + std::to_string(v.shape(0)) +
                                                    " rows but positions_m has " + std::to_string(x.shape(0)));
                    vp = v.data();
                }
                const std::size_t n = static_cast<std::size_t>(x.shape(0));
                const std::size_t first = w.add_spheres(x.data(), r.data(), n, material, species, vp);
                py::array_t<std::int64_t> idx(static_cast<py::ssize_t>(n));
                for (std::size_t k = 0; k < n; ++k) idx.mutable_data()[k] = static_cast<std::int64_t>(first + k);
                return idx;
            },
            py::arg("positions_m"), py::arg("radii_m"), py::kw_only(), py::arg("material"), py::arg("species") = 0,
            py::arg("velocities_mps") = py::none())
        .def(
            "add_plane",
            [](World& w, std::array<double, 3> point_m, std::array<double, 3> normal, int material) {
                return w.add_plane(to_vec3(point_m), to_vec3(normal), material);
            },
            py::kw_only(), py::arg("point_m"), py::arg("normal"), py::arg("material"))
        .def("add_cylinder", &World::add_cylinder, py::kw_only(), py::arg("radius_m"), py::arg("z_bottom_m"),
             py::arg("height_m"), py::arg("closed_bottom") = true, py::arg("material"), py::arg("axis_x_m") = 0.0,
             py::arg("axis_y_m") = 0.0)
        .def("add_cone", &World::add_cone, py::kw_only(), py::arg("z_bottom_m"), py::arg("radius_bottom_m"),
             py::arg("z_top_m"), py::arg("radius_top_m"), py::arg("material"), py::arg("axis_x_m") = 0.0,
             py::arg("axis_y_m") = 0.0)
        .def(
            "set_container_trajectory",
            [](World& w, py::object t_s, py::object z_m, py::object vz_mps) {
                auto t = vector_array(t_s, "t_s"), z = vector_array(z_m, "z_m"), v = vector_array(vz_mps, "vz_mps");
                w.set_container_trajectory(std::vector<double>(t.data(), t.data() + t.shape(0)),
                                           std::vector<double>(z.data(), z.data() + z.shape(0)),
                                           std::vector<double>(v.data(), v.data() + v.shape(0)));
            },
            py::arg("t_s"), py::arg("z_m"), py::arg("vz_mps"))
        .def("add_flux_plane", &World::add_flux_plane, py::arg("z_m"))
        .def(
            "flux_count",
            [](const World& w, int plane) {
                if (plane < 0 || static_cast<std::size_t>(plane) >= w.flux_planes().size())
                    throw std::invalid_argument("plane = " + std::to_string(plane) + " is not a flux plane id (" +
                                                std::to_string(w.flux_planes().size()) + " planes)");
                return w.flux_planes()[plane].count;
            },
            py::arg("plane") = 0)
        .def(
            "flux_mass_kg",
            [](const World& w, int plane) {
                if (plane < 0 || static_cast<std::size_t>(plane) >= w.flux_planes().size())
                    throw std::invalid_argument("plane = " + std::to_string(plane) + " is not a flux plane id (" +
                                                std::to_string(w.flux_planes().size()) + " planes)");
                return w.flux_planes()[plane].mass_kg;
            },
            py::arg("plane") = 0)
        // ---- parameters ----
        .def_property_readonly("contact_model", [](const World& w) { return vtap::contact_model_name(w.contact_model()); })
        .def_property(
            "gravity_mps2", [](const World& w) { return from_vec3(w.gravity_mps2()); },
            [](World& w, std::array<double, 3> g) { w.set_gravity_mps2(to_vec3(g)); })
        .def_property("dt_s", &World::dt_s, &World::set_dt_s)
        .def("critical_dt_s", &World::critical_dt_s)
        .def_property("max_impact_speed_mps", &World::max_impact_speed_mps, &World::set_max_impact_speed_mps)
        .def_property("max_overlap_ratio", &World::max_overlap_ratio, &World::set_max_overlap_ratio)
        .def_property("threads", &World::threads, &World::set_threads)
        .def_property(
            "rebuild_fraction", [](const World& w) { return w.detector_policy().rebuild_fraction; },
            [](World& w, double f) {
                vtap::DetectorPolicy p = w.detector_policy();
                p.rebuild_fraction = f;
                w.set_detector_policy(p);
            })
        .def_property(
            "min_grains_per_slab", [](const World& w) { return w.detector_policy().min_grains_per_slab; },
            [](World& w, std::size_t grains) {
                vtap::DetectorPolicy p = w.detector_policy();
                p.min_grains_per_slab = grains;
                w.set_detector_policy(p);
            })
        // ---- run ----
        .def("step", &World::step, py::arg("n") = 1, py::call_guard<py::gil_scoped_release>())
        // ---- state ----
        .def_property_readonly("time_s", &World::time_s)
        .def_property_readonly("step_count", &World::step_count)
        .def_property_readonly("n_particles", &World::n_particles)
        .def_property_readonly("n_walls", [](const World& w) { return w.wall_specs().size(); })
        .def_property_readonly("container_offset_m", [](const World& w) { return from_vec3(w.container_offset_m()); })
        .def_property_readonly("container_velocity_mps",
                               [](const World& w) { return from_vec3(w.container_velocity_mps()); })
        .def_property_readonly("positions",
                               [](py::object self) {
                                   World& w = self.cast<World&>();
                                   return view(w.particles().position_m, w.n_particles(), 3, self, false);
                               })
        .def_property_readonly("velocities",
                               [](py::object self) {
                                   World& w = self.cast<World&>();
                                   return view(w.particles().velocity_mps, w.n_particles(), 3, self, true);
                               })
        .def_property_readonly("angular_velocities",
                               [](py::object self) {
                                   World& w = self.cast<World&>();
                                   return view(w.particles().angular_velocity_radps, w.n_particles(), 3, self, true);
                               })
        .def_property_readonly("forces",
                               [](py::object self) {
                                   World& w = self.cast<World&>();
                                   return view(w.particles().force_n, w.n_particles(), 3, self, false);
                               })
        .def_property_readonly("radii",
                               [](py::object self) {
                                   World& w = self.cast<World&>();
                                   return view(w.particles().radius_m, w.n_particles(), 1, self, false);
                               })
        .def_property_readonly("masses",
                               [](py::object self) {
                                   World& w = self.cast<World&>();
                                   return view(w.particles().mass_kg, w.n_particles(), 1, self, false);
                               })
        .def_property_readonly("species",
                               [](py::object self) {
                                   World& w = self.cast<World&>();
                                   return view(w.particles().species, w.n_particles(), 1, self, false);
                               })
        .def_property_readonly("materials",
                               [](py::object self) {
                                   World& w = self.cast<World&>();
                                   return view(w.particles().material, w.n_particles(), 1, self, false);
                               })
        .def(
            "material",
            [](const World& w, int id) {
                if (id < 0 || static_cast<std::size_t>(id) >= w.materials().size())
                    throw std::invalid_argument("material = " + std::to_string(id) + " is not a material id");
                const auto& m = w.materials()[id];
                py::dict d;
                d["density_kgpm3"] = m.density_kgpm3;
                d["youngs_modulus_pa"] = m.youngs_modulus_pa;
                d["poisson_ratio"] = m.poisson_ratio;
                d["restitution"] = m.restitution;
                d["friction"] = m.friction;
                d["rolling_friction"] = m.rolling_friction;
                return d;
            },
            py::arg("id"))
        // ---- observables ----
        .def("contacts",
             [](const World& w) {
                 const auto c = w.contacts();
                 py::array_t<std::int64_t> i(c.size()), j(c.size());
                 py::array_t<double> overlap(c.size()), fn(c.size());
                 for (std::size_t k = 0; k < c.size(); ++k) {
                     i.mutable_data()[k] = c[k].i;
                     j.mutable_data()[k] = c[k].j;
                     overlap.mutable_data()[k] = c[k].overlap_m;
                     fn.mutable_data()[k] = c[k].normal_force_n;
                 }
                 py::dict d;
                 d["i"] = i;
                 d["j"] = j;
                 d["overlap_m"] = overlap;
                 d["normal_force_n"] = fn;
                 return d;
             })
        .def("wall_contacts",
             [](const World& w) {
                 const auto& c = w.wall_contacts();
                 py::array_t<std::int64_t> p(c.size()), wall(c.size()), feature(c.size());
                 py::array_t<double> overlap(c.size()), fn(c.size());
                 for (std::size_t k = 0; k < c.size(); ++k) {
                     p.mutable_data()[k] = c[k].particle;
                     wall.mutable_data()[k] = c[k].wall;
                     feature.mutable_data()[k] = c[k].feature;
                     overlap.mutable_data()[k] = c[k].overlap_m;
                     fn.mutable_data()[k] = c[k].normal_force_n;
                 }
                 py::dict d;
                 d["particle"] = p;
                 d["wall"] = wall;
                 d["feature"] = feature;
                 d["overlap_m"] = overlap;
                 d["normal_force_n"] = fn;
                 return d;
             })
        .def("kinetic_energy_j", &World::kinetic_energy_j)
        .def("max_speed_mps", &World::max_speed_mps)
        .def("coordination_number", &World::coordination_number)
        .def(
            "packing_profile",
            [](const World& w, py::object z_edges_m, double radius_m, double axis_x_m, double axis_y_m) {
                auto e = vector_array(z_edges_m, "z_edges_m");
                return to_numpy(w.packing_profile(std::vector<double>(e.data(), e.data() + e.shape(0)), radius_m,
                                                  axis_x_m, axis_y_m));
            },
            py::arg("z_edges_m"), py::arg("radius_m"), py::arg("axis_x_m") = 0.0, py::arg("axis_y_m") = 0.0)
        .def(
            "reorder",
            [](World& w, py::object order) {
                const py::array raw = py::array::ensure(order);
                if (!raw || (raw.size() > 0 && raw.dtype().kind() != 'i' && raw.dtype().kind() != 'u'))
                    throw std::invalid_argument("order must be integer grain indices (got " +
                                                (raw ? std::string(py::str(raw.dtype())) : std::string("no array")) +
                                                "); allowed: a permutation of 0 .. n_particles - 1");
                auto a = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(raw);
                if (!a || a.ndim() != 1) throw std::invalid_argument("order must be a 1-D array of grain indices");
                std::vector<std::uint32_t> o(static_cast<std::size_t>(a.shape(0)));
                for (std::size_t k = 0; k < o.size(); ++k) {
                    const std::int64_t v = a.data()[k];
                    if (v < 0 || v > std::numeric_limits<std::uint32_t>::max())  // World::reorder checks the rest
                        throw std::invalid_argument("order[" + std::to_string(k) + "] = " + std::to_string(v) +
                                                    " is out of range; allowed: a permutation of 0 .. n_particles - 1");
                    o[k] = static_cast<std::uint32_t>(v);
                }
                w.reorder(o);
            },
            py::arg("order"))
        .def(
            "pair_history_m",
            [](const World& w, std::uint32_t i, std::uint32_t j) { return from_vec3(w.pair_history_m(i, j)); },
            py::arg("i"), py::arg("j"))
        .def("detector_stats",
             [](const World& w) {
                 const auto& s = w.detector().stats();
                 py::dict d;
                 d["rebuilds"] = s.rebuilds;
                 d["build_s"] = s.build_s;
                 d["extract_s"] = s.extract_s;
                 d["candidates"] = s.candidates;
                 d["candidates_per_grain"] = s.candidates_per_grain(w.n_particles());
                 d["hidden_last_build"] = s.hidden_last_build;
                 d["hidden_total"] = s.hidden_total;
                 d["steps_since_rebuild"] = s.steps_since_rebuild;
                 d["wide_builds"] = s.wide_builds;
                 d["slabs_last_build"] = s.slabs_last_build;
                 d["triangulated_last_build"] = s.triangulated_last_build;
                 d["displacement_budget_m"] = w.detector().displacement_budget_m();
                 return d;
             })
        .def("_draw_seed", [](World& w) { return w.rng().next_u64(); },
             "Next 64-bit value of the world's RNG (seeds for insertion / PSD sampling; saved in checkpoints).")
        // ---- checkpoint ----
        .def("save", &World::save, py::arg("path"), py::call_guard<py::gil_scoped_release>())
        .def(
            "_load_into",
            [](World& self, const std::string& path) {
                std::unique_ptr<World> loaded = World::load(path);
                self = std::move(*loaded);
            },
            py::arg("path"))
        .def_static("load", &World::load, py::arg("path"));
}
