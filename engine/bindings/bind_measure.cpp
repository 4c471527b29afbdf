// Python bindings of the measurement free functions (vtap::measure) on numpy arrays.
// Arrays are checked, not converted: positions (N, 3) float64 C-contiguous, radii (N,) float64, species (N,) int32;
// a wrong one raises ValueError naming the argument. The friendly wrappers in vtap_engine.measure convert first.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "vtap/measure/measure.hpp"

namespace py = pybind11;
namespace vm = vtap::measure;

namespace {

std::string shape_of(const py::array& a) {
    std::ostringstream s;
    s << "(";
    for (py::ssize_t k = 0; k < a.ndim(); ++k) s << (k ? ", " : "") << a.shape(k);
    s << (a.ndim() == 1 ? ",)" : ")");
    return s.str();
}

void require_c_array(const py::array& a, const char* name, const char* dtype_name, bool dtype_ok) {
    if (!dtype_ok)
        throw std::invalid_argument(std::string(name) + ": dtype " + std::string(py::str(a.dtype())) +
                                    "; allowed: " + dtype_name);
    if (!(a.flags() & py::array::c_style))
        throw std::invalid_argument(std::string(name) + ": array is not C-contiguous; allowed: a C-contiguous array "
                                                        "(numpy.ascontiguousarray)");
}

// Checks (N, 3) float64 positions and (N,) float64 radii; returns N.
std::size_t check_grains(const py::array& positions_m, const py::array& radii_m) {
    require_c_array(positions_m, "positions_m", "float64", positions_m.dtype().is(py::dtype::of<double>()));
    require_c_array(radii_m, "radii_m", "float64", radii_m.dtype().is(py::dtype::of<double>()));
    if (positions_m.ndim() != 2 || positions_m.shape(1) != 3)
        throw std::invalid_argument("positions_m: shape " + shape_of(positions_m) + "; allowed: (N, 3)");
    if (radii_m.ndim() != 1 || radii_m.shape(0) != positions_m.shape(0))
        throw std::invalid_argument("radii_m: shape " + shape_of(radii_m) + "; allowed: (" +
                                    std::to_string(positions_m.shape(0)) + ",) to match positions_m");
    return static_cast<std::size_t>(positions_m.shape(0));
}

const std::int32_t* check_species(const py::array& species, std::size_t n) {
    require_c_array(species, "species", "int32", species.dtype().is(py::dtype::of<std::int32_t>()));
    if (species.ndim() != 1 || static_cast<std::size_t>(species.shape(0)) != n)
        throw std::invalid_argument("species: shape " + shape_of(species) + "; allowed: (" + std::to_string(n) +
                                    ",) to match positions_m");
    return static_cast<const std::int32_t*>(species.data());
}

const double* data(const py::array& a) { return static_cast<const double*>(a.data()); }

py::array_t<double> to_numpy(std::vector<double>&& values) {
    auto* owned = new std::vector<double>(std::move(values));
    py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
    return py::array_t<double>({static_cast<py::ssize_t>(owned->size())}, {sizeof(double)}, owned->data(),
                               free_when_done);
}

}  // namespace

void bind_measure(py::module_& m) {
    m.def("sphere_slab_volume", &vm::sphere_slab_volume, py::arg("zc_m"), py::arg("r_m"), py::arg("z0_m"),
          py::arg("z1_m"), "Exact volume of a sphere between two horizontal planes (m^3).");
    m.def("disc_intersection_area", &vm::disc_intersection_area, py::arg("r1_m"), py::arg("r2_m"),
          py::arg("distance_m"), "Area of the intersection of two discs (m^2).");
    m.def("sphere_cylinder_slab_volume", &vm::sphere_cylinder_slab_volume, py::arg("dx_m"), py::arg("dy_m"),
          py::arg("zc_m"), py::arg("r_m"), py::arg("R_m"), py::arg("z0_m"), py::arg("z1_m"),
          "Volume of sphere (centre (dx, dy, zc) relative to the axis) ∩ cylinder of radius R ∩ slab [z0, z1] (m^3).");

    m.def(
        "slab_solid_volumes_m3",
        [](const py::array& positions_m, const py::array& radii_m, const std::vector<double>& z_edges_m,
           double radius_m, double axis_x_m, double axis_y_m) {
            const std::size_t n = check_grains(positions_m, radii_m);
            std::vector<double> v;
            {
                py::gil_scoped_release release;
                v = vm::slab_solid_volumes_m3(data(positions_m), data(radii_m), n, z_edges_m, radius_m, axis_x_m,
                                              axis_y_m);
            }
            return to_numpy(std::move(v));
        },
        py::arg("positions_m"), py::arg("radii_m"), py::arg("z_edges_m"), py::arg("radius_m"),
        py::arg("axis_x_m") = 0.0, py::arg("axis_y_m") = 0.0, "Exact solid volume per slab inside the cylinder (m^3).");

    m.def(
        "packing_profile",
        [](const py::array& positions_m, const py::array& radii_m, const std::vector<double>& z_edges_m,
           double radius_m, double axis_x_m, double axis_y_m) {
            const std::size_t n = check_grains(positions_m, radii_m);
            std::vector<double> v;
            {
                py::gil_scoped_release release;
                v = vm::packing_profile(data(positions_m), data(radii_m), n, z_edges_m, radius_m, axis_x_m, axis_y_m);
            }
            return to_numpy(std::move(v));
        },
        py::arg("positions_m"), py::arg("radii_m"), py::arg("z_edges_m"), py::arg("radius_m"),
        py::arg("axis_x_m") = 0.0, py::arg("axis_y_m") = 0.0, "Packing fraction per slab (solid / (pi R^2 dz)).");

    m.def(
        "free_surface_level_m",
        [](const py::array& positions_m, const py::array& radii_m, double radius_m, double axis_x_m,
           double axis_y_m, double base_z_m, double column_width_m, double wall_exclusion_m) {
            const std::size_t n = check_grains(positions_m, radii_m);
            vm::FreeSurfaceOptions options;
            options.column_width_m = column_width_m;
            options.wall_exclusion_m = wall_exclusion_m;
            py::gil_scoped_release release;
            return vm::free_surface_level_m(data(positions_m), data(radii_m), n, radius_m, axis_x_m, axis_y_m,
                                            base_z_m, options);
        },
        py::arg("positions_m"), py::arg("radii_m"), py::arg("radius_m"), py::arg("axis_x_m") = 0.0,
        py::arg("axis_y_m") = 0.0, py::arg("base_z_m") = 0.0, py::arg("column_width_m") = 0.0,
        py::arg("wall_exclusion_m") = 0.0, "Free-surface level (absolute z, m): mean over square columns of the highest grain top (z + r) reaching each "
        "column; column_width_m 0 = the median diameter.");

    m.def(
        "bulk_packing_fraction",
        [](const py::array& positions_m, const py::array& radii_m, double radius_m, double axis_x_m,
           double axis_y_m, double base_z_m, double free_surface_z_m, double wall_gap_m, double bottom_gap_m,
           double top_gap_m) {
            const std::size_t n = check_grains(positions_m, radii_m);
            py::gil_scoped_release release;
            return vm::bulk_packing_fraction(data(positions_m), data(radii_m), n, radius_m, axis_x_m, axis_y_m,
                                             base_z_m, free_surface_z_m, wall_gap_m, bottom_gap_m, top_gap_m);
        },
        py::arg("positions_m"), py::arg("radii_m"), py::arg("radius_m"), py::arg("axis_x_m"), py::arg("axis_y_m"),
        py::arg("base_z_m"), py::arg("free_surface_z_m"), py::arg("wall_gap_m"), py::arg("bottom_gap_m"),
        py::arg("top_gap_m"), "Exact solid fraction of the bulk region away from wall, floor and surface.");

    m.def("apparent_density_kgpm3", &vm::apparent_density_kgpm3, py::arg("mass_kg"), py::arg("radius_m"),
          py::arg("fill_height_m"), "mass / (pi R^2 h) (kg/m^3).");

    m.def(
        "species_profiles_m3",
        [](const py::array& positions_m, const py::array& radii_m, const py::array& species, int num_species,
           const std::vector<double>& z_edges_m, double radius_m, double axis_x_m, double axis_y_m) {
            const std::size_t n = check_grains(positions_m, radii_m);
            const std::int32_t* s = check_species(species, n);
            std::vector<double> v;
            {
                py::gil_scoped_release release;
                v = vm::species_profiles_m3(data(positions_m), data(radii_m), s, n, num_species, z_edges_m, radius_m,
                                            axis_x_m, axis_y_m);
            }
            const py::ssize_t slabs = static_cast<py::ssize_t>(z_edges_m.size()) - 1;
            return to_numpy(std::move(v)).reshape({static_cast<py::ssize_t>(num_species), slabs});
        },
        py::arg("positions_m"), py::arg("radii_m"), py::arg("species"), py::arg("num_species"), py::arg("z_edges_m"),
        py::arg("radius_m"), py::arg("axis_x_m") = 0.0, py::arg("axis_y_m") = 0.0,
        "Exact solid volume per species per slab, shape (num_species, slabs) (m^3).");

    m.def(
        "species_mean_heights_m",
        [](const py::array& positions_m, const py::array& radii_m, const py::array& species, int num_species,
           double base_z_m) {
            const std::size_t n = check_grains(positions_m, radii_m);
            const std::int32_t* s = check_species(species, n);
            return to_numpy(vm::species_mean_heights_m(data(positions_m), data(radii_m), s, n, num_species, base_z_m));
        },
        py::arg("positions_m"), py::arg("radii_m"), py::arg("species"), py::arg("num_species"),
        py::arg("base_z_m") = 0.0, "Volume-weighted mean centre height above base_z_m per species (m).");

    m.def(
        "segregation_index",
        [](const py::array& positions_m, const py::array& radii_m, const py::array& species, int small_species,
           int large_species, double base_z_m) {
            const std::size_t n = check_grains(positions_m, radii_m);
            const std::int32_t* s = check_species(species, n);
            return vm::segregation_index(data(positions_m), data(radii_m), s, n, small_species, large_species,
                                         base_z_m);
        },
        py::arg("positions_m"), py::arg("radii_m"), py::arg("species"), py::arg("small_species"),
        py::arg("large_species"), py::arg("base_z_m") = 0.0,
        "S = 2 (h_large - h_small) / (h_large + h_small) of volume-weighted mean heights above base_z_m.");
}
