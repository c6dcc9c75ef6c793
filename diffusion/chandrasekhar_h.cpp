// Chandrasekhar H-function by its integral representation [Chandrasekhar1960].
#include "diffusion/chandrasekhar_h.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "core/format.h"
#include "core/quadrature.h"

namespace sssval {
namespace {

void CheckUnitInterval(const char* name, double value) {
    if (!(value >= 0.0 && value <= 1.0)) RejectValue(name, value, "must be in [0, 1]");
}

// 1 - theta cot theta for theta in (0, pi/2]. Near 0 the direct form cancels (it is ~ theta^2/3),
// so use theta cot theta = 1 - sum_n 2^{2n} |B_2n| theta^{2n} / (2n)!; at theta = 0.5 the
// 10-term truncation error is below 1e-17.
double OneMinusThetaCotTheta(double theta) {
    if (theta >= 0.5) return 1.0 - theta / std::tan(theta);
    static constexpr double kCoefficients[10] = {1.0 / 3.0,
                                                 1.0 / 45.0,
                                                 2.0 / 945.0,
                                                 1.0 / 4725.0,
                                                 2.0 / 93555.0,
                                                 1382.0 / 638512875.0,
                                                 4.0 / 18243225.0,
                                                 3617.0 / 162820783125.0,
                                                 87734.0 / 38979295480125.0,
                                                 349222.0 / 1531329465290625.0};
    const double t2 = theta * theta;
    double sum = 0.0;
    for (int n = 9; n >= 0; --n) sum = sum * t2 + kCoefficients[n];
    return sum * t2;
}

}  // namespace

double ChandrasekharH(double mu, double omega) {
    CheckUnitInterval("mu", mu);
    CheckUnitInterval("omega", omega);
    if (mu == 0.0 || omega == 0.0) return 1.0;
    const double quarter_pi = 0.25 * std::numbers::pi, half_pi = 0.5 * std::numbers::pi;
    const double mu2 = mu * mu;
    // theta in [0, pi/4]: 1 - omega theta cot theta may be tiny (omega = 1, theta -> 0: an
    // integrable log singularity), so form it as (1 - omega) + omega (1 - theta cot theta).
    auto near_zero = [&](double theta) {
        if (theta <= 0.0) return 0.0;
        const double s = std::sin(theta), c = std::cos(theta);
        return std::log((1.0 - omega) + omega * OneMinusThetaCotTheta(theta)) /
               (c * c + mu2 * s * s);
    };
    // theta = pi/2 - eps, eps in [0, pi/4]: cot theta = tan eps exactly (computing it from a
    // rounded theta near pi/2 would lose digits), omega theta cot theta <= pi/4, so log1p; the
    // denominator sin^2 eps + mu^2 cos^2 eps peaks at eps ~ mu: break at mu 4^k.
    auto near_half_pi = [&](double eps) {
        const double s = std::sin(eps), c = std::cos(eps);
        return std::log1p(-omega * (half_pi - eps) * std::tan(eps)) / (s * s + mu2 * c * c);
    };
    std::vector<double> points{0.0};
    for (double x = mu / 16.0; x < quarter_pi; x *= 4.0) points.push_back(x);
    points.push_back(quarter_pi);
    double integral = Integrate(near_zero, 0.0, quarter_pi, 1e-14, 1e-300, 50000).value;
    for (size_t i = 0; i + 1 < points.size(); ++i)
        integral += Integrate(near_half_pi, points[i], points[i + 1], 1e-14, 1e-300, 50000).value;
    return std::exp(-mu / std::numbers::pi * integral);
}

double ChandrasekharHMoment0(double omega) {
    CheckUnitInterval("omega", omega);
    return 2.0 / (1.0 + std::sqrt(1.0 - omega));
}

double IsotropicHalfSpaceReflectance(double mu0, double omega) {
    // Energy balance of the half-space [Chandrasekhar1960]: the escaping fraction of a beam at
    // mu0 is 1 - H(mu0) sqrt(1 - omega); at omega = 1 nothing is absorbed and R = 1.
    return 1.0 - ChandrasekharH(mu0, omega) * std::sqrt(1.0 - omega);
}

}  // namespace sssval
