#include "vtap/contact_laws/contact_model.hpp"

#include <stdexcept>

namespace vtap {

const std::vector<std::string>& contact_model_names() {
    static const std::vector<std::string> names{"linear", "hertz_mindlin"};
    return names;
}

ContactModel parse_contact_model(const std::string& name) {
    const auto& names = contact_model_names();
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (names[i] == name) return static_cast<ContactModel>(i);
    }
    std::string allowed;
    for (const auto& n : names) allowed += (allowed.empty() ? "'" : ", '") + n + "'";
    throw std::invalid_argument("contact model '" + name + "' is unknown; allowed: " + allowed);
}

const std::string& contact_model_name(ContactModel model) {
    const auto index = static_cast<std::size_t>(model);
    const auto& names = contact_model_names();
    if (index >= names.size()) throw std::invalid_argument("contact_model_name: unknown ContactModel value");
    return names[index];
}

}  // namespace vtap
