// Registration functions of the pybind11 module vtap_engine._core; module.cpp calls them all.
#pragma once
#include <pybind11/pybind11.h>

void bind_world(pybind11::module_& m);    // helper A: World, BlowUpError (bind_world.cpp)
void bind_measure(pybind11::module_& m);  // helper D: measurement free functions (bind_measure.cpp)
void bind_psd(pybind11::module_& m);      // helper D: particle-size distributions (bind_psd.cpp)
void bind_contact_laws(pybind11::module_& m);  // restitution -> damping maps (bind_contact_laws.cpp)
