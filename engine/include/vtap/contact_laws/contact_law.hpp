// One entry point for every registered contact law. The world's step loop is templated on the law type
// (LinearSpringDashpot / HertzMindlin) and calls Law::compute directly; compute_contact() is the run-time dispatch
// for tests, bindings and cold paths.
#pragma once

#include <stdexcept>

#include "vtap/contact_laws/contact_kinematics.hpp"
#include "vtap/contact_laws/contact_model.hpp"
#include "vtap/contact_laws/hertz_mindlin.hpp"
#include "vtap/contact_laws/linear_spring_dashpot.hpp"
#include "vtap/material_pair.hpp"

namespace vtap {

// history: the tangential spring displacement of this contact, stored by the caller (zero for a new contact,
// dropped when the overlap vanishes), updated in place (rotated into the current tangent plane, Coulomb-capped).
inline ContactForce compute_contact(ContactModel model, const MaterialPair& pair, const ContactKinematics& kin,
                                    Vec3& tangential_history_m) {
    switch (model) {
        case ContactModel::linear_spring_dashpot:
            return LinearSpringDashpot::compute(pair, kin, tangential_history_m);
        case ContactModel::hertz_mindlin:
            return HertzMindlin::compute(pair, kin, tangential_history_m);
    }
    throw std::invalid_argument("compute_contact: unknown ContactModel value");
}

// Calls f(LawType{}) for the law of `model`, so callers can instantiate a template once per law:
//   with_contact_law(model, [&](auto law) { run_steps<decltype(law)>(...); });
template <class F>
decltype(auto) with_contact_law(ContactModel model, F&& f) {
    switch (model) {
        case ContactModel::linear_spring_dashpot:
            return f(LinearSpringDashpot{});
        case ContactModel::hertz_mindlin:
            return f(HertzMindlin{});
    }
    throw std::invalid_argument("with_contact_law: unknown ContactModel value");
}

}  // namespace vtap
