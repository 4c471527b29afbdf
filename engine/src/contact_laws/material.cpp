#include "vtap/material.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vtap {
namespace {

[[noreturn]] void fail(const std::string& name, const char* field, double value, const char* range) {
    std::ostringstream msg;
    msg.precision(17);
    msg << "material";
    if (!name.empty()) msg << " '" << name << "'";
    msg << ": " << field << " = " << value << " is outside the allowed range " << range;
    throw std::invalid_argument(msg.str());
}

}  // namespace

void Material::validate(const std::string& name) const {
    // Each check is written so that NaN fails it.
    if (!(std::isfinite(density_kgpm3) && density_kgpm3 > 0.0))
        fail(name, "density_kgpm3", density_kgpm3, "0 < density_kgpm3 < inf");
    if (!(std::isfinite(youngs_modulus_pa) && youngs_modulus_pa > 0.0))
        fail(name, "youngs_modulus_pa", youngs_modulus_pa, "0 < youngs_modulus_pa < inf");
    if (!(poisson_ratio > -1.0 && poisson_ratio < 0.5))
        fail(name, "poisson_ratio", poisson_ratio, "-1 < poisson_ratio < 0.5");
    if (!(restitution > 0.0 && restitution <= 1.0))
        fail(name, "restitution", restitution, "0 < restitution <= 1");
    if (!(std::isfinite(friction) && friction >= 0.0))
        fail(name, "friction", friction, "0 <= friction < inf");
    if (!(std::isfinite(rolling_friction) && rolling_friction >= 0.0))
        fail(name, "rolling_friction", rolling_friction, "0 <= rolling_friction < inf");
}

}  // namespace vtap
