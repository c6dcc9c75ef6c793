#include "core/format.h"

#include <sstream>

namespace sssval {

std::string FormatSignificant(double v, int digits) {
    std::ostringstream out;
    out.precision(digits);
    out << v;
    return out.str();
}

}  // namespace sssval
