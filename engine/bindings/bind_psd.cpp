// Python bindings of particle-size distributions and of grain insertion (both prepare the grains of a fill).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "vtap/insertion.hpp"
#include "vtap/psd.hpp"

namespace py = pybind11;
using vtap::ParticleSizeDistribution;

namespace {

template <class T>
py::array_t<T> to_numpy(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
    auto* owned = new std::vector<T>(std::move(values));
    py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
    std::vector<py::ssize_t> strides(shape.size(), sizeof(T));
    for (std::size_t k = shape.size(); k-- > 1;) strides[k - 1] = strides[k] * shape[k];
    return py::array_t<T>(shape, strides, owned->data(), free_when_done);
}

std::string kind_name(vtap::PsdKind kind) {
    switch (kind) {
        case vtap::PsdKind::normal_truncated: return "normal";
        case vtap::PsdKind::uniform: return "uniform";
        case vtap::PsdKind::lognormal: return "lognormal";
        case vtap::PsdKind::multimodal: return "multimodal";
        case vtap::PsdKind::sieve: return "sieve";
    }
    return "unknown";
}

py::tuple diameters_and_classes(std::vector<double>&& d, std::vector<int>&& classes) {
    const auto n = static_cast<py::ssize_t>(d.size());
    std::vector<std::int32_t> c(classes.begin(), classes.end());
    return py::make_tuple(to_numpy(std::move(d), {n}), to_numpy(std::move(c), {n}));
}

std::vector<double> radii_from(const py::array& radii_m) {
    if (!radii_m.dtype().is(py::dtype::of<double>()) || radii_m.ndim() != 1)
        throw std::invalid_argument("radii_m: dtype " + std::string(py::str(radii_m.dtype())) + ", " +
                                    std::to_string(radii_m.ndim()) + " dimension(s); allowed: a 1-D float64 array");
    auto r = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(radii_m);
    return std::vector<double>(r.data(), r.data() + r.size());
}

py::array_t<double> positions_to_numpy(std::vector<double>&& xyz) {
    const auto n = static_cast<py::ssize_t>(xyz.size() / 3);
    return to_numpy(std::move(xyz), {n, 3});
}

}  // namespace

void bind_psd(py::module_& m) {
    py::class_<ParticleSizeDistribution>(m, "ParticleSizeDistribution",
                                         "Number distribution of grain diameters (metres) with deterministic sampling.")
        .def_static("normal_truncated", &ParticleSizeDistribution::normal_truncated, py::arg("mean_m"),
                    py::arg("std_m"), py::arg("min_m"), py::arg("max_m"))
        .def_static("uniform", &ParticleSizeDistribution::uniform, py::arg("min_m"), py::arg("max_m"))
        .def_static("lognormal", &ParticleSizeDistribution::lognormal, py::arg("median_m"), py::arg("geometric_std"),
                    py::arg("min_m"), py::arg("max_m"))
        .def_static("multimodal", &ParticleSizeDistribution::multimodal, py::arg("diameters_m"),
                    py::arg("mass_fractions"), py::arg("relative_std") = std::vector<double>{})
        .def_static("sieve", &ParticleSizeDistribution::sieve, py::arg("edges_m"), py::arg("mass_fractions"))
        .def_property_readonly("kind", [](const ParticleSizeDistribution& p) { return kind_name(p.kind()); })
        .def_property_readonly("num_classes", &ParticleSizeDistribution::num_classes)
        .def_property_readonly("number_fractions", &ParticleSizeDistribution::number_fractions)
        .def_property_readonly("mass_fractions", &ParticleSizeDistribution::mass_fractions)
        .def("moment", &ParticleSizeDistribution::moment, py::arg("k"), "Number-weighted <d^k> (m^k), k in 1..6.")
        .def_property_readonly("mean_diameter_m", &ParticleSizeDistribution::mean_diameter_m)
        .def_property_readonly("mass_mean_diameter_m", &ParticleSizeDistribution::mass_mean_diameter_m)
        .def_property_readonly("min_diameter_m", &ParticleSizeDistribution::min_diameter_m)
        .def_property_readonly("max_diameter_m", &ParticleSizeDistribution::max_diameter_m)
        .def(
            "sample_count",
            [](const ParticleSizeDistribution& p, std::size_t count, std::uint64_t seed) {
                std::vector<int> classes;
                std::vector<double> d;
                {
                    py::gil_scoped_release release;
                    d = p.sample_count(count, seed, &classes);
                }
                return diameters_and_classes(std::move(d), std::move(classes));
            },
            py::arg("count"), py::arg("seed"), "(diameters_m, class_index) of count grains.")
        .def(
            "sample_mass",
            [](const ParticleSizeDistribution& p, double mass_kg, double density_kgpm3, std::uint64_t seed) {
                std::vector<int> classes;
                std::vector<double> d;
                {
                    py::gil_scoped_release release;
                    d = p.sample_mass(mass_kg, density_kgpm3, seed, &classes);
                }
                return diameters_and_classes(std::move(d), std::move(classes));
            },
            py::arg("mass_kg"), py::arg("density_kgpm3"), py::arg("seed"),
            "(diameters_m, class_index) of grains totalling mass_kg (within half a grain).");

    m.def(
        "place_without_overlap_cylinder",
        [](const py::array& radii_m, double radius_m, double z_min_m, double z_max_m, std::uint64_t seed,
           double min_gap_m, int max_attempts_per_grain) {
            std::vector<double> radii = radii_from(radii_m);
            vtap::InsertionOptions options{min_gap_m, max_attempts_per_grain};
            std::vector<double> xyz;
            {
                py::gil_scoped_release release;
                xyz = vtap::place_without_overlap(radii, vtap::CylinderRegion{radius_m, z_min_m, z_max_m}, seed,
                                                  options);
            }
            return positions_to_numpy(std::move(xyz));
        },
        py::arg("radii_m"), py::arg("radius_m"), py::arg("z_min_m"), py::arg("z_max_m"), py::arg("seed") = 0,
        py::arg("min_gap_m") = 0.0, py::arg("max_attempts_per_grain") = 20000,
        "Centres (N, 3) of non-overlapping grains in a vertical cylinder around the z axis.");
    m.def(
        "place_without_overlap_box",
        [](const py::array& radii_m, std::array<double, 3> lo_m, std::array<double, 3> hi_m, std::uint64_t seed,
           double min_gap_m, int max_attempts_per_grain) {
            std::vector<double> radii = radii_from(radii_m);
            vtap::InsertionOptions options{min_gap_m, max_attempts_per_grain};
            std::vector<double> xyz;
            {
                py::gil_scoped_release release;
                xyz = vtap::place_without_overlap(radii, vtap::BoxRegion{lo_m, hi_m}, seed, options);
            }
            return positions_to_numpy(std::move(xyz));
        },
        py::arg("radii_m"), py::arg("lo_m"), py::arg("hi_m"), py::arg("seed") = 0, py::arg("min_gap_m") = 0.0,
        py::arg("max_attempts_per_grain") = 20000, "Centres (N, 3) of non-overlapping grains in an axis-aligned box.");
    m.def(
        "region_height_for_m",
        [](const py::array& radii_m, double radius_m, double packing_fraction) {
            return vtap::region_height_for_m(radii_from(radii_m), radius_m, packing_fraction);
        },
        py::arg("radii_m"), py::arg("radius_m"), py::arg("packing_fraction") = 0.25,
        "Height of the cylinder a pour of these grains needs at the given packing fraction (m).");
}
