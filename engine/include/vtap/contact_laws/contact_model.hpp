// Registry of the contact laws: the enum the step loop is templated on and its name <-> enum mapping.
// Adding a law: add an enumerator here, its name in contact_model_names(), its header in contact_laws/, one case in
// compute_contact() (contact_law.hpp), combine_materials() and stable_dt_s().
#pragma once

#include <string>
#include <vector>

namespace vtap {

enum class ContactModel {
    linear_spring_dashpot,  // name "linear"        : Cundall & Strack (1979) spring-dashpot + Coulomb friction
    hertz_mindlin,          // name "hertz_mindlin" : Hertz normal + Mindlin no-slip tangential + Tsuji damping
};

// All registered names, in enum order: {"linear", "hertz_mindlin"}.
const std::vector<std::string>& contact_model_names();

// "linear" -> linear_spring_dashpot, "hertz_mindlin" -> hertz_mindlin; anything else throws std::invalid_argument
// listing the allowed names.
ContactModel parse_contact_model(const std::string& name);

// Inverse of parse_contact_model.
const std::string& contact_model_name(ContactModel model);

}  // namespace vtap
