// The restitution-to-damping maps of the contact laws, for users who set up other codes to match vtap's physics
// (the peers benchmark writes LAMMPS/LIGGGHTS decks from them).
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "vtap/contact_laws/restitution_damping.hpp"

namespace py = pybind11;

void bind_contact_laws(py::module_& m) {
    m.def("hertz_damping_beta", &vtap::hertz_damping_beta_for_restitution, py::arg("restitution"),
          "beta of the Hertz-Mindlin dashpot (2 sqrt(5/6) beta sqrt(S m*)) that gives this restitution with the "
          "tension-free force; 0 < restitution <= 1.");
    m.def("hertz_effective_restitution", &vtap::hertz_effective_restitution, py::arg("damping_beta"),
          "Restitution of a Hertz impact with this beta (independent integration of the impact ODE).");
    m.def("linear_damping_ratio", &vtap::linear_damping_ratio_for_restitution, py::arg("restitution"),
          "Damping ratio zeta of the linear spring-dashpot that gives this restitution; 0 < restitution <= 1.");
}
