#include "core/format.h"

#include <sstream>
#include <stdexcept>

namespace sssval {

std::string FormatSignificant(double v, int digits) {
    std::ostringstream out;
    out.precision(digits);
    out << v;
    return out.str();
}

void RejectValue(const std::string& field, double value, const std::string& requirement) {
    throw std::invalid_argument(field + " = " + FormatSignificant(value, 17) + ": " + requirement);
}

}  // namespace sssval
