#include "core/special_functions.h"

#include <cerf.h>

#include <cmath>

namespace sssval {

double Erfcx(double x) {
    return ::erfcx(x);
}

double ExpTimesErfc(double log_scale, double x) {
    if (x >= 0) return ::erfcx(x) * std::exp(log_scale - x * x);
    return std::exp(log_scale) * std::erfc(x);
}

double LogErfc(double x) {
    if (x < 0) return std::log(std::erfc(x));
    return std::log(::erfcx(x)) - x * x;
}

}  // namespace sssval
