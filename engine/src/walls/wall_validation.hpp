// Argument checks shared by the wall constructors (private to src/walls).
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vtap::wall_detail {

inline void require(bool ok, const char* wall, const char* field, double value, const char* range) {
    if (ok) return;
    std::ostringstream msg;
    msg.precision(17);
    msg << wall << ": " << field << " = " << value << " is outside the allowed range " << range;
    throw std::invalid_argument(msg.str());
}

inline void require_finite(const char* wall, const char* field, double value) {
    require(std::isfinite(value), wall, field, value, "(finite)");
}

}  // namespace vtap::wall_detail
