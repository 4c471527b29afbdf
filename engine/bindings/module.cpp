// The pybind11 module vtap_engine._core: the World plus the measurement, PSD and insertion functions.
#include <CGAL/version.h>
#include <Eigen/Core>
#include <pybind11/pybind11.h>

#include <string>

#include "bindings.hpp"
#include "vtap_source_digest.hpp"

namespace {

// What this module was built with, for `vtap doctor` and for the provenance of recorded experiments.
pybind11::dict build_info() {
    pybind11::dict info;
    info["CGAL"] = CGAL_VERSION_STR;
    info["Eigen"] = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                    std::to_string(EIGEN_MINOR_VERSION);
#ifdef _OPENMP
    info["OpenMP"] = std::to_string(_OPENMP);
#endif
    info["compiler"] = __VERSION__;
    info["march"] = VTAP_ENGINE_MARCH[0] != '\0' ? VTAP_ENGINE_MARCH : "generic";  // CMake option VTAP_ENGINE_ARCH
    info["source_digest"] = VTAP_ENGINE_SOURCE_DIGEST;  // engine/cmake/source_digest.cmake
    info["pybind11"] = std::to_string(PYBIND11_VERSION_MAJOR) + "." + std::to_string(PYBIND11_VERSION_MINOR) + "." +
                       std::to_string(PYBIND11_VERSION_PATCH);
    return info;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
    m.doc() = "vtap DEM engine core (C++17, CGAL regular-triangulation contact detection)";
#ifdef VTAP_ENGINE_VERSION
    m.attr("__version__") = VTAP_ENGINE_VERSION;
#endif
    m.def("build_info", &build_info, "Versions of the libraries and compiler this module was built with.");
    bind_world(m);
    bind_measure(m);
    bind_psd(m);
    bind_contact_laws(m);
}
