// Hard cases through the model registry (issue 2, section 4): every model, over
//   alpha' from 1e-6 to 1 - 1e-9 and exactly 1 (sigma_a = 0),
//   eta from 0.5 to 2.5 including exactly 1,
//   thickness from 1e-4 to 1e4 mean free paths and semi-infinite,
//   r from 1e-8 to 1e4 mean free paths (and r = 0),
// must give for Rd(r), T(r), Rd_tot and T_tot a finite value that is >= 0, or is flagged;
// only a kOutsideDomain value may be negative; NaN and Inf never appear. The sweep prints how
// many values it checked. The fast test runs a coarse grid; the [slow] one the full grid with
// extra length scales, anisotropy and the moment fits (about 1.35e5 values).
//
// Each (model, medium) case runs in a forked child with a time limit, so that a model that
// hangs or crashes on one corner is reported as such and the sweep still checks the others.
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "diffusion/profile.h"

using namespace sssval;

namespace {

// A generous bound for 30 evaluations of one model on one medium, on a shared machine; a
// case beyond it is reported as a hang (a usable model answers in milliseconds).
constexpr double kCaseTimeLimitSeconds = 10.0;
// After this many hangs a model's remaining cases are skipped (and reported), to keep the
// sweep's run time bounded while a model is broken.
constexpr int kMaxHangsPerModel = 3;

struct Grid {
    std::vector<double> alphas;       // reduced albedo alpha'
    std::vector<double> etas;         // n_medium / n_outside (and n_medium / n_below)
    std::vector<double> thicknesses;  // in mean free paths 1/sigma_t'; inf = semi-infinite
    std::vector<double> radii;        // in mean free paths
    std::vector<double> sigma_t_primes = {1.0};  // mm^-1: the length scale
    std::vector<double> gs = {0.0};
    std::vector<MomentMethod> moments = {MomentMethod::Exact};
};

struct Outcome {
    long long values = 0, flagged = 0, rejected = 0;
    bool hung = false;
    std::vector<std::string> problems;  // one line each
};

std::string Describe(const OpticalParams& p) {
    std::ostringstream out;
    out.precision(17);
    out << "alpha'=" << p.AlbedoReduced() << " sigma_t'=" << p.SigmaTReduced() << "/mm g=" << p.g
        << " eta=" << p.eta << " d=" << p.thickness << "mm";
    return out.str();
}

// The rule of the issue: finite always; negative only when flagged kOutsideDomain.
const char* Violation(const Evaluation& e) {
    if (std::isnan(e.value)) return "NaN";
    if (std::isinf(e.value)) return "Inf";
    if (e.value < 0 && !(e.flags & kOutsideDomain)) return "negative without kOutsideDomain";
    return nullptr;
}

// One model on one medium, in this process.
Outcome RunCase(const ModelInfo& model, const OpticalParams& p, const ModelOptions& options,
                const std::vector<double>& radii_mfp) {
    Outcome outcome;
    std::unique_ptr<Profile> profile;
    try {
        profile = MakeProfile(model.name, p, options);
    } catch (const std::invalid_argument& e) {
        // The moment fits are stated for eta in [0.5, 2] (docs/formulas.md#61-fresnel-fits);
        // beyond, refusing to build is an honest answer. With exact moments every valid medium must
        // be accepted.
        if (options.moments == MomentMethod::Fit && (p.eta < 0.5 || p.eta > 2.0))
            outcome.rejected = 1;
        else
            outcome.problems.push_back(std::string("construction threw: ") + e.what());
        return outcome;
    }
    auto check = [&](const char* quantity, double r, const Evaluation& e) {
        ++outcome.values;
        if (e.flags != kValid) ++outcome.flagged;
        if (const char* violation = Violation(e)) {
            std::ostringstream line;
            line.precision(17);
            line << violation << ": " << quantity << "(r=" << r << "mm) = " << e.value
                 << " flags=" << DescribeFlags(e.flags);
            outcome.problems.push_back(line.str());
        }
    };
    const double mfp = p.MeanFreePath();
    for (double r_mfp : radii_mfp) {
        check("Rd", r_mfp * mfp, profile->Reflectance(r_mfp * mfp));
        check("T", r_mfp * mfp, profile->Transmittance(r_mfp * mfp));
    }
    check("Rd_tot", 0, profile->TotalReflectance());
    check("T_tot", 0, profile->TotalTransmittance());
    return outcome;
}

std::string OneLine(std::string s) {
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    return s;
}

// RunCase in a forked child that reports through a pipe; a hang past the time limit or a
// crash becomes a problem line instead of stopping the sweep.
Outcome RunCaseIsolated(const ModelInfo& model, const OpticalParams& p, const ModelOptions& options,
                        const std::vector<double>& radii_mfp) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
    std::cout.flush();
    std::cerr.flush();
    const pid_t child = fork();
    if (child < 0) throw std::runtime_error("fork failed");
    if (child == 0) {
        close(fds[0]);
        std::string text;
        try {
            const Outcome o = RunCase(model, p, options, radii_mfp);
            text = std::to_string(o.values) + " " + std::to_string(o.flagged) + " " +
                   std::to_string(o.rejected) + "\n";
            for (const std::string& problem : o.problems) text += OneLine(problem) + "\n";
        } catch (const std::exception& e) {
            text = "0 0 0\n" + OneLine(std::string("threw: ") + e.what()) + "\n";
        }
        for (size_t done = 0; done < text.size();) {
            const ssize_t n = write(fds[1], text.data() + done, text.size() - done);
            if (n <= 0) break;
            done += static_cast<size_t>(n);
        }
        _exit(0);  // skip the parent's atexit handlers (Catch's reporters)
    }
    close(fds[1]);
    std::string text;
    bool timed_out = false;
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(kCaseTimeLimitSeconds);
    while (true) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                              deadline - std::chrono::steady_clock::now())
                              .count();
        if (left <= 0) {
            timed_out = true;
            break;
        }
        pollfd poll_fd{fds[0], POLLIN, 0};
        if (poll(&poll_fd, 1, static_cast<int>(left)) <= 0) continue;
        char buffer[4096];
        const ssize_t n = read(fds[0], buffer, sizeof buffer);
        if (n <= 0) break;  // EOF: the child is done
        text.append(buffer, static_cast<size_t>(n));
    }
    close(fds[0]);
    if (timed_out) kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);

    Outcome outcome;
    if (timed_out) {
        outcome.hung = true;
        outcome.problems.push_back("no answer within " + std::to_string(kCaseTimeLimitSeconds) +
                                   " s (hang or far too slow)");
        return outcome;
    }
    if (WIFSIGNALED(status)) {
        outcome.problems.push_back("crashed with signal " + std::to_string(WTERMSIG(status)));
        return outcome;
    }
    std::istringstream in(text);
    in >> outcome.values >> outcome.flagged >> outcome.rejected;
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line))
        if (!line.empty()) outcome.problems.push_back(line);
    return outcome;
}

struct SweepResult {
    long long values = 0, flagged = 0, cases = 0, rejected = 0;
    std::map<std::string, std::vector<std::string>> problems;       // by model, with the medium
    std::map<std::string, double> seconds;                          // by model
    std::map<std::string, std::pair<double, std::string>> slowest;  // by model: time, medium
    std::map<std::string, int> hangs, skipped;                      // by model
};

struct Medium {
    OpticalParams params;
    ModelOptions options;
};

// Every medium of the grid: alpha' and the scale sigma_t' fix sigma_a and sigma_s', g fixes
// sigma_s, and thicknesses are in mean free paths.
std::vector<Medium> Media(const Grid& grid) {
    std::vector<Medium> media;
    for (MomentMethod moments : grid.moments)
        for (double sigma_t : grid.sigma_t_primes)
            for (double g : grid.gs)
                for (double alpha : grid.alphas)
                    for (double eta : grid.etas)
                        for (double d : grid.thicknesses) {
                            Medium m;
                            m.params.sigma_a = (1.0 - alpha) * sigma_t;  // exactly 0 at alpha' = 1
                            m.params.sigma_s = alpha * sigma_t / (1.0 - g);
                            m.params.g = g;
                            m.params.eta = eta;
                            m.params.thickness = d / sigma_t;
                            if (!m.params.IsSemiInfinite()) m.params.eta_below = eta;
                            m.options.moments = moments;
                            media.push_back(m);
                        }
    return media;
}

void Sweep(const Grid& grid, SweepResult& result) {
    for (const Medium& m : Media(grid))
        for (const ModelInfo& model : AllModels()) {
            const std::string name(model.name);
            if (result.hangs[name] >= kMaxHangsPerModel) {
                ++result.skipped[name];
                continue;
            }
            const auto start = std::chrono::steady_clock::now();
            const Outcome o = RunCaseIsolated(model, m.params, m.options, grid.radii);
            const double seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            result.seconds[name] += seconds;
            if (seconds > result.slowest[name].first)
                result.slowest[name] = {seconds, Describe(m.params)};
            if (o.hung) ++result.hangs[name];
            ++result.cases;
            result.values += o.values;
            result.flagged += o.flagged;
            result.rejected += o.rejected;
            for (const std::string& problem : o.problems)
                result.problems[name].push_back(problem + " -- " + Describe(m.params) +
                                                " moments=" + ToString(m.options.moments));
        }
}

void Report(const char* name, const SweepResult& result) {
    std::cout << name << ": " << result.values << " values checked (" << result.flagged
              << " flagged) in " << result.cases << " model/medium cases; " << result.rejected
              << " constructions refused with the fits outside [0.5, 2]\n";
    for (const auto& [model, t] : result.seconds)
        std::cout << "  " << model << ": " << t << " s, slowest case "
                  << result.slowest.at(model).first << " s (" << result.slowest.at(model).second
                  << ")\n";
    for (const ModelInfo& model : AllModels()) {
        const auto it = result.problems.find(std::string(model.name));
        const size_t count = it == result.problems.end() ? 0 : it->second.size();
        const auto skipped = result.skipped.find(std::string(model.name));
        if (skipped != result.skipped.end())
            std::cout << "  " << model.name << ": " << skipped->second << " cases skipped after "
                      << kMaxHangsPerModel << " hangs\n";
        // The first ten in the failure message; all of them with SSSVAL_HARD_CASES_ALL=1.
        const size_t shown =
            std::getenv("SSSVAL_HARD_CASES_ALL") ? count : std::min<size_t>(count, 10);
        std::ostringstream examples;
        for (size_t i = 0; i < shown; ++i) examples << "\n  " << it->second[i];
        INFO("model " << model.name << ": " << count << " violations" << examples.str());
        CHECK(count == 0);
    }
}

}  // namespace

TEST_CASE("Hard cases: coarse sweep of every model") {
    Grid grid;
    grid.alphas = {1e-6, 0.5, 0.99, 1.0 - 1e-9, 1.0};
    grid.etas = {0.5, 1.0, 1.3, 2.5};
    grid.thicknesses = {kInfinity, 1e-4, 1.0, 1e4};
    grid.radii = {0.0, 1e-8, 1e-3, 1.0, 10.0, 1e4};
    SweepResult result;
    Sweep(grid, result);
    Report("hard cases (coarse)", result);
    // every case of every registered model answered all 14 questions
    CHECK(result.values == 5 * 4 * 4 * static_cast<int>(AllModels().size()) * 14);
}

TEST_CASE("Hard cases: full sweep of every model", "[slow]") {
    Grid grid;
    grid.alphas = {1e-6, 1e-3, 0.1, 0.5, 0.9, 0.99, 0.999, 1.0 - 1e-5, 1.0 - 1e-7, 1.0 - 1e-9, 1.0};
    grid.etas = {0.5, 0.8, 1.0, 1.0 + 1e-6, 1.3, 1.5, 2.0, 2.5};
    grid.thicknesses = {kInfinity, 1e-4, 1e-2, 1.0, 1e2, 1e4};
    grid.radii = {0.0, 1e-8, 1e-4, 1e-2, 0.1, 1.0, 3.0, 10.0, 100.0, 1e4};
    SweepResult result;
    Sweep(grid, result);
    // Other length scales, strong anisotropy and the moment fits, on a thinner grid.
    Grid variants = grid;
    variants.alphas = {1e-6, 0.99, 1.0};
    variants.etas = {0.5, 1.0, 1.3, 2.5};
    variants.thicknesses = {kInfinity, 1e-4, 1.0, 1e4};
    variants.sigma_t_primes = {1e-3, 1e3};
    Sweep(variants, result);
    variants.sigma_t_primes = {1.0};
    variants.gs = {0.9, -0.5};
    Sweep(variants, result);
    variants.gs = {0.0};
    variants.moments = {MomentMethod::Fit};
    Sweep(variants, result);
    Report("hard cases (full)", result);
    CHECK(result.values >= 100000);  // the aim
}
