// The radial profile table against direct evaluation (render/profile_table.h): exact at the
// nodes, and within the stated interpolation error between them.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/errors.h"
#include "diffusion/profile.h"
#include "diffusion/single_scattering.h"
#include "render/profile_table.h"

namespace sssval::render {
namespace {

struct Medium {
    double sigma_a, sigma_s, eta;
};

double WorstMidpointError(const ProfileSet::Function& f, double r_min, double r_max) {
    const ProfileSet table({f}, r_min, r_max, ProfileEval::kTable);
    const double step = std::log(r_max / r_min) / static_cast<double>(table.GridNodes() - 1);
    double worst = 0.0;
    for (std::size_t j = 0; j + 1 < table.GridNodes(); j += 3) {
        const double r = r_min * std::exp((static_cast<double>(j) + 0.5) * step);
        double v;
        table.Evaluate(r, &v);
        const double exact = f(r);
        worst = std::max(worst, std::abs(v - exact) / std::abs(exact));
    }
    return worst;
}

}  // namespace

TEST_CASE("profile table: within the stated error of direct evaluation between nodes",
          "[profile_table]") {
    // The stated bounds (profile_table.h): 1e-5 relative (QD 5e-4), r in [1e-3, 60] mfp.
    const Medium media[] = {{0.5, 0.5, 1.3}, {0.01, 0.99, 1.4}, {0.001, 0.999, 1.5}};
    const char* models[] = {"dipole", "bd", "qd", "pbd", "burley"};
    for (const Medium& m : media) {
        OpticalParams p;
        p.sigma_a = m.sigma_a;
        p.sigma_s = m.sigma_s;
        p.eta = m.eta;
        for (const char* model : models) {
            std::shared_ptr<const Profile> profile = MakeProfile(model, p);
            const double err = WorstMidpointError(
                [profile](double r) { return profile->Reflectance(r).value; }, 1e-3, 60.0);
            INFO(model << " sigma_a " << m.sigma_a << " eta " << m.eta << ": " << err);
            // QD's finite sum of Gaussians bends its far tail at high absorption: 3.2e-4 there.
            CHECK(err < (std::string(model) == "qd" ? 5e-4 : 1e-5));
        }
    }
}

TEST_CASE("profile table: the exact single-scattering profile", "[profile_table]") {
    OpticalParams p;
    p.sigma_a = 0.05;
    p.sigma_s = 0.95;
    p.eta = 1.3;
    const double err = WorstMidpointError(
        [p](double r) { return RdSingleScatteringExact(p, r, 1e-10).value; }, 1e-3, 60.0);
    INFO(err);
    CHECK(err < 2e-5);
}

TEST_CASE("profile table: exact at the nodes, held below r_min, direct above r_max",
          "[profile_table]") {
    auto f = [](double r) { return std::exp(-r) / r; };
    const ProfileSet table({f}, 0.01, 10.0, ProfileEval::kTable);
    const ProfileSet direct({f}, 0.01, 10.0, ProfileEval::kDirect);
    double v, d;
    table.Evaluate(0.001, &v);
    CHECK(v == f(0.01));
    table.Evaluate(20.0, &v);
    CHECK(v == f(20.0));
    direct.Evaluate(1.234, &d);
    CHECK(d == f(1.234));
    const double node = 0.01 * std::exp(10 * std::log(1000.0) / (table.GridNodes() - 1));
    table.Evaluate(node, &v);
    CHECK(v == Approx(f(node)).epsilon(1e-13));
    CHECK_THROWS_AS(ProfileSet({f}, 0.0, 1.0, ProfileEval::kTable), std::invalid_argument);
}

}  // namespace sssval::render

namespace sssval::render {

TEST_CASE("sample kernel: the disc mean, tabulated against direct, and its limits",
          "[profile_table]") {
    OpticalParams p;
    p.sigma_a = 0.1;
    p.sigma_s = 0.9;
    p.eta = 1.3;
    std::shared_ptr<const Profile> dipole = MakeProfile("dipole", p);
    auto f = [dipole](double r) { return dipole->Reflectance(r).value; };
    auto ss = [p](double r) { return RdSingleScatteringExact(p, r, 1e-10).value; };
    const double radius = 0.14;  // a 0.25 mfp spacing
    const ProfileSet table({f, ss}, 1e-5, 60.0, ProfileEval::kTable, radius);
    const ProfileSet direct({f, ss}, 1e-5, 60.0, ProfileEval::kDirect, radius);
    double worst = 0.0;
    for (double d : {0.0, 0.002, 0.05, 0.1, 0.14, 0.2, 0.5, 1.0, 3.0, 4.4}) {
        double t[2], e[2];
        table.Kernel(d, t);
        direct.Kernel(d, e);
        for (int k = 0; k < 2; ++k) {
            UNSCOPED_INFO("d " << d << " k " << k << ": " << t[k] << " vs " << e[k]);
            worst = std::max(worst, std::abs(t[k] / e[k] - 1.0));
        }
    }
    INFO(worst);
    // Measured: below 2e-4 for the dipole; single scattering 4.2e-3 at d = R (where the disc's
    // rim crosses the profile's 1/r peak, a kink in K that the cubic rounds) and 7.6e-4 near
    // 32 R; 5e-3 bounds it.
    CHECK(worst < 5e-3);
    // At d = 0 the kernel is the mean over the disc, Phi(R) / (pi R^2).
    double k0[2], mass[2];
    direct.Kernel(0.0, k0);
    // Mass(rho) is windowed; the plain disc mass by its own quadrature:
    const double disc = [&] {
        double sum = 0.0;
        const int n = 200000;
        for (int i = 0; i < n; ++i) {
            const double r = radius * (i + 0.5) / n;
            sum += f(r) * 2.0 * 3.141592653589793 * r * radius / n;
        }
        return sum / (3.141592653589793 * radius * radius);
    }();
    // (The kernel is held at d = R / 100 below it: (d / R)^2 ~ 1e-4 times the profile's
    // curvature, 3e-6 here.)
    CHECK(k0[0] == Approx(disc).epsilon(1e-5));
    // Far away it is the profile itself.
    double far[2], rd[2];
    table.Kernel(40.0 * radius, far);
    table.Evaluate(40.0 * radius, rd);
    CHECK(far[0] == rd[0]);
    table.Mass(0.5, mass);
    CHECK(mass[0] > 0.0);
}

}  // namespace sssval::render

namespace sssval::render {

TEST_CASE("sample kernel: a profile that is 0 beyond its radii is tabulated in K",
          "[profile_table]") {
    // An oracle table (compare/oracle_model.h) is 0 beyond its last radius, so its disc mean
    // is 0 within the kernel's range [R / 100, 32 R]: no ln K there, so that profile's kernel
    // is interpolated in K (it used to refuse the table), and still matches direct.
    const double radius = 0.25;
    const ProfileSet::Function f = [](double r) { return r < 2.0 ? std::exp(-r) : 0.0; };
    const ProfileSet table({f}, 1e-4, 50.0, ProfileEval::kTable, radius);
    const ProfileSet direct({f}, 1e-4, 50.0, ProfileEval::kDirect, radius);
    for (double d : {0.01, 0.3, 1.0, 1.5, 3.0, 7.0}) {
        double t, x;
        table.Kernel(d, &t);
        direct.Kernel(d, &x);
        INFO("d = " << d << ": table " << t << ", direct " << x);
        CHECK(std::isfinite(t));
        CHECK(std::abs(t - x) <= 1e-3 * std::exp(-1.5));
    }
    double beyond;
    table.Kernel(3.0, &beyond);
    CHECK(std::abs(beyond) <= 1e-6);
}

}  // namespace sssval::render

namespace sssval::render {

TEST_CASE("profile table: built on several threads, bitwise the one of one thread",
          "[profile_table]") {
    // Every node (and kernel node) is its own item of the parallel loop: the values, hence
    // every interpolated value, are the same for any thread count; a non-finite value is
    // reported at the same radius (the lowest failing node, core/parallel_loop.h).
    OpticalParams p;
    p.sigma_a = 0.032;
    p.sigma_s = 0.74;
    p.eta = 1.3;
    std::vector<ProfileSet::Function> f;
    for (const char* model : {"bd", "qd"}) {
        std::shared_ptr<const Profile> profile = MakeProfile(model, p);
        f.push_back([profile](double r) { return profile->Reflectance(r).value; });
    }
    f.push_back([p](double r) { return RdSingleScatteringExact(p, r, 1e-9).value; });
    const double radius = 0.3;
    const ProfileSet one(f, 1e-5, 30.0, ProfileEval::kTable, radius, 1);
    const ProfileSet three(f, 1e-5, 30.0, ProfileEval::kTable, radius, 3);
    REQUIRE(one.GridNodes() == three.GridNodes());
    for (double r = 1.1e-5; r < 30.0; r *= 1.37) {
        double a[3], b[3], ka[3], kb[3];
        one.Evaluate(r, a);
        three.Evaluate(r, b);
        one.Kernel(r, ka);
        three.Kernel(r, kb);
        for (int k = 0; k < 3; ++k) {
            INFO("profile " << k << " at r = " << r);
            REQUIRE(a[k] == b[k]);
            REQUIRE(ka[k] == kb[k]);
        }
    }
    // A profile that fails beyond 1 mm fails at the same node for 1 and 3 threads.
    const ProfileSet::Function failing = [](double r) {
        return r > 1.0 ? std::numeric_limits<double>::quiet_NaN() : 1.0 / r;
    };
    std::string message[2];
    for (int i = 0; i < 2; ++i) {
        try {
            ProfileSet({failing}, 1e-3, 30.0, ProfileEval::kTable, 0.0, i == 0 ? 1 : 3);
        } catch (const BadInput& e) {
            message[i] = e.what();
        }
    }
    CHECK(message[0].find("not finite at r = 1.0") != std::string::npos);
    CHECK(message[0] == message[1]);
}

}  // namespace sssval::render
