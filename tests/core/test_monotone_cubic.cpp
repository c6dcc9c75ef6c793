// core/monotone_cubic: exact on quadratics where the filter is idle, monotone where the data
// are, third-order convergence on a smooth curve, and its input checks.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/monotone_cubic.h"

using sssval::MonotoneCubic;

namespace {

std::vector<double> Range(double a, double b, int n) {
    std::vector<double> x;
    for (int i = 0; i < n; ++i) x.push_back(a + (b - a) * i / (n - 1));
    return x;
}

}  // namespace

TEST_CASE("monotone cubic: the nodes, straight lines and increasing quadratics exactly",
          "[monotone_cubic]") {
    // Uneven spacing: the three-point slopes are exact for a parabola on any spacing.
    const std::vector<double> x = {0.5, 0.7, 1.3, 1.4, 2.0, 3.1};
    std::vector<double> line, parabola;
    for (double v : x) {
        line.push_back(2.0 - 3.0 * v);
        parabola.push_back(v * v);
    }
    const MonotoneCubic l(x, line), p(x, parabola);
    for (size_t i = 0; i < x.size(); ++i) CHECK(p(x[i]) == parabola[i]);
    for (double t = 0.5; t <= 3.1; t += 0.0137) {
        CHECK(l(t) == Approx(2.0 - 3.0 * t).epsilon(1e-14).margin(1e-14));
        CHECK(p(t) == Approx(t * t).epsilon(1e-13));
    }
    // Two nodes: the straight line; outside the nodes: clamped to the end values.
    const MonotoneCubic two({1.0, 2.0}, {3.0, 5.0});
    CHECK(two(1.25) == Approx(3.5).epsilon(1e-15));
    CHECK(two(0.0) == 3.0);
    CHECK(two(9.0) == 5.0);
}

TEST_CASE("monotone cubic: no overshoot on a step", "[monotone_cubic]") {
    // An unfiltered cubic spline rings around a step; the filter keeps every interval monotone.
    const std::vector<double> x = Range(0.0, 10.0, 11);
    std::vector<double> y;
    for (double v : x) y.push_back(v < 4.5 ? 0.0 : 1.0);
    const MonotoneCubic step(x, y);
    double previous = step(0.0);
    for (double t = 0.0; t <= 10.0; t += 0.001) {
        const double v = step(t);
        CHECK(v >= previous);  // non-decreasing, as the data
        CHECK(v >= 0.0);
        CHECK(v <= 1.0);
        previous = v;
    }
}

TEST_CASE("monotone cubic: third-order convergence on a smooth monotone curve",
          "[monotone_cubic]") {
    // exp(-3t) on [0, 2]: halving the spacing divides the largest error by about 2^3.
    auto max_error = [](int nodes) {
        std::vector<double> x = Range(0.0, 2.0, nodes), y;
        for (double v : x) y.push_back(std::exp(-3.0 * v));
        const MonotoneCubic f(x, y);
        double worst = 0;
        for (double t = 0.0; t <= 2.0; t += 1e-4)
            worst = std::max(worst, std::abs(f(t) - std::exp(-3.0 * t)) / std::exp(-3.0 * t));
        return worst;
    };
    const double coarse = max_error(41), fine = max_error(81);
    INFO("coarse " << coarse << ", fine " << fine);
    CHECK(coarse / fine > 6.0);  // third order gives 8; second order would give 4
    CHECK(fine < 5e-5);          // measured 2.8e-5 (41 nodes: 2.3e-4)
}

TEST_CASE("monotone cubic: bad nodes are refused", "[monotone_cubic]") {
    CHECK_THROWS_AS(MonotoneCubic({1.0}, {1.0}), std::invalid_argument);
    CHECK_THROWS_AS(MonotoneCubic({1.0, 2.0}, {1.0}), std::invalid_argument);
    CHECK_THROWS_AS(MonotoneCubic({1.0, 1.0}, {1.0, 2.0}), std::invalid_argument);
    CHECK_THROWS_AS(MonotoneCubic({2.0, 1.0}, {1.0, 2.0}), std::invalid_argument);
    CHECK_THROWS_AS(MonotoneCubic({1.0, NAN}, {1.0, 2.0}), std::invalid_argument);
    CHECK_THROWS_AS(MonotoneCubic({1.0, 2.0}, {INFINITY, 2.0}), std::invalid_argument);
}
