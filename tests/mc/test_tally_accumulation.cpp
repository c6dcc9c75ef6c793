// The per-photon accumulation of the tallies (issue 28 goal 1: the A(z), A(r, z) tallies made
// cheap) against a direct reference: every absorption deposit of a seeded run is binned again
// by a record written here from the definitions (bin edges searched, cells in a std::map), its
// per-photon totals rounded to fixed point with std::llround and summed in plain 128-bit
// integers. The tally's first and second moments must equal these integers exactly, for every
// cell of A(z) and A(r, z), whatever the thread count. Deterministic: no tolerance.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include "mc/layer_geometry.h"
#include "mc/simulation.h"
#include "mc/source.h"
#include "mc/tally.h"
#include "mc/transport.h"

using namespace sssval;
using namespace sssval::mc;

namespace {

__extension__ typedef unsigned __int128 U128;

// Sums of k and k^2 over photons, with k^2 summed into 128 bits plus a count of the 2^128 carries
// (enough for the runs here: sum k < 2^128, sum k^2 < 2^192).
struct ReferenceSums {
    U128 s1 = 0;
    U128 s2_low = 0;
    std::uint64_t s2_high = 0;

    void Add(double x) {
        REQUIRE(x >= 0.0);
        REQUIRE(x < 0x1p3);  // k < 2^63: llround is exact there
        // x * 2^60 is exact (a power of two); llround rounds half away from zero, as tally.h says.
        const auto k = static_cast<std::uint64_t>(std::llround(x * 0x1p60));
        s1 += k;
        const U128 square = static_cast<U128>(k) * k;
        s2_low += square;
        if (s2_low < square) ++s2_high;
    }

    bool Matches(const CellSums& cell) const {
        return cell.s1[0] == static_cast<std::uint64_t>(s1) &&
               cell.s1[1] == static_cast<std::uint64_t>(s1 >> 64) && cell.s1[2] == 0 &&
               cell.s2[0] == static_cast<std::uint64_t>(s2_low) &&
               cell.s2[1] == static_cast<std::uint64_t>(s2_low >> 64) && cell.s2[2] == s2_high &&
               cell.s2[3] == 0 && cell.s2[4] == 0;
    }
};

// A record for TracePhoton that keeps only the absorption deposits, binned from the definitions
// of TallyOptions::z_bins (bins of width dz from the top, one overflow bin) and RadialBins (the
// edges; one overflow row beyond r_max), each photon's deposits per cell added in the order they
// happen (a std::map, no scratch array, no list of touched cells).
class DirectAbsorptionRecord {
  public:
    DirectAbsorptionRecord(const TallyLayout& layout, const TallyOptions& options)
        : layout_(layout),
          options_(options),
          edges_(options.radial.Edges()),
          absorbed_(static_cast<std::size_t>(layout.layers), 0.0) {}

    void Specular(double) {}
    double& Absorbed(int region) { return absorbed_[static_cast<std::size_t>(region)]; }
    void RouletteGain(double) {}
    void Lost(double) {}
    void Exit(bool, const Vec3&, double, double, int, double) {}

    void AbsorbAt(const Vec3& pos, double dw) {
        // The bin of z: floor(z / dz) (z >= 0 inside flat layers), z_bins beyond the grid.
        const int iz = std::min(static_cast<int>(std::floor(pos.z / options_.dz)), layout_.z_bins);
        REQUIRE(iz >= 0);
        // The bin of r: the last edge <= r (edges[0] = 0), radial_bins at or beyond r_max.
        const double r = std::sqrt(pos.x * pos.x + pos.y * pos.y);
        const int ir =
            static_cast<int>(std::upper_bound(edges_.begin(), edges_.end(), r) - edges_.begin()) -
            1;
        const int row = std::min(ir, layout_.radial_bins);
        photon_[layout_.DepthIndex(iz)] += dw;
        photon_[layout_.RadialDepthIndex(row, iz)] += dw;
    }

    // The photon's totals into the reference sums.
    void Finish(std::map<int, ReferenceSums>& sums) {
        for (const auto& [cell, x] : photon_) sums[cell].Add(x);
        photon_.clear();
    }

  private:
    TallyLayout layout_;
    TallyOptions options_;
    std::vector<double> edges_;
    std::vector<double> absorbed_;
    std::map<int, double> photon_;
};

// Thin layers of very different coefficients, as MCML's 7-layer skin model has (scaled down), a
// grid that stops inside the stack and short of the light's radial extent (both overflows).
SimulationConfig ThinLayers(Estimator estimator, BoundaryMode boundary) {
    SimulationConfig c;
    c.stack.n_above = 1.0;
    c.stack.n_below = 1.0;
    c.stack.layers = {Layer{0.02, 100.0, 0.9, 1.53, 0.02}, Layer{0.015, 40.0, 0.85, 1.34, 0.08},
                      Layer{0.07, 30.0, 0.8, 1.4, 0.1}, Layer{0.07, 20.0, 0.76, 1.4, 0.4}};
    c.tallies.radial = {0.6, 30};
    c.tallies.z_bins = 25;
    c.tallies.dz = 0.02;  // 0.5 mm of 0.6: the rest goes to the overflow bin
    c.tallies.alpha_bins = 5;
    c.estimator = estimator;
    c.boundary = boundary;
    c.seed = 28;
    return c;
}

template <bool kWeighted, bool kSplit>
std::map<int, ReferenceSums> DirectReference(const SimulationConfig& c, std::uint64_t photons) {
    const LayerGeometry geometry(c.stack);
    const PreparedSource source(c.source);
    const TallyLayout layout = LayoutFor(c.tallies, geometry.Regions());
    const TransportControls controls{c.roulette.threshold, c.roulette.survival, c.max_steps};
    DirectAbsorptionRecord record(layout, c.tallies);
    std::map<int, ReferenceSums> sums;
    for (std::uint64_t photon = 0; photon < photons; ++photon) {
        PhotonRng source_rng(c.seed, photon, kSourceStreamBlock);
        const Entry entry = SampleSourceEntry(source, source_rng);
        EventRng rng(c.seed, photon);
        TracePhoton<kWeighted, kSplit, LayerGeometry, DirectAbsorptionRecord, true>(
            geometry, controls, entry, rng, record);
        record.Finish(sums);
    }
    return sums;
}

void CheckAgainstReference(const SimulationConfig& c, const std::map<int, ReferenceSums>& sums,
                           std::uint64_t photons) {
    const TallyLayout layout = LayoutFor(c.tallies, static_cast<int>(c.stack.layers.size()));
    for (int threads : {1, 3}) {
        const Tally tally = Simulate(c, 0, photons, threads);
        REQUIRE(tally.photons() == photons);
        int checked = 0, nonzero = 0, mismatches = 0;
        auto check = [&](int cell) {
            const auto found = sums.find(cell);
            const ReferenceSums reference = found == sums.end() ? ReferenceSums{} : found->second;
            if (!reference.Matches(tally.Cell(cell))) ++mismatches;
            if (reference.s1 != 0) ++nonzero;
            ++checked;
        };
        for (int iz = 0; iz <= layout.z_bins; ++iz) {
            check(layout.DepthIndex(iz));
            for (int ir = 0; ir <= layout.radial_bins; ++ir) check(layout.RadialDepthIndex(ir, iz));
        }
        INFO(threads << " threads: " << checked << " cells, " << nonzero << " with absorption");
        CHECK(mismatches == 0);
        // The run fills the grid (the analog walk absorbs once per photon, so fewer cells) and
        // reaches both overflows: the comparison is not vacuous.
        CHECK(nonzero > (c.estimator == Estimator::kWeighted ? checked / 2 : 100));
        CHECK(tally.Cell(layout.DepthIndex(layout.z_bins)).Sum() > 0);
        double beyond_r_max = 0.0;
        for (int iz = 0; iz <= layout.z_bins; ++iz)
            beyond_r_max += tally.Cell(layout.RadialDepthIndex(layout.radial_bins, iz)).Sum();
        CHECK(beyond_r_max > 0);
    }
}

}  // namespace

TEST_CASE("A(z), A(r, z): the tally's exact moments equal a direct per-deposit reference",
          "[mc][tallies][mcml]") {
    constexpr std::uint64_t kPhotons = 1500;
    SECTION("weighted, Fresnel splitting (the defaults)") {
        const SimulationConfig c = ThinLayers(Estimator::kWeighted, BoundaryMode::kSplit);
        CheckAgainstReference(c, DirectReference<true, true>(c, kPhotons), kPhotons);
    }
    SECTION("analog, random boundary") {
        const SimulationConfig c = ThinLayers(Estimator::kAnalog, BoundaryMode::kRandom);
        CheckAgainstReference(c, DirectReference<false, false>(c, kPhotons), kPhotons);
    }
}

TEST_CASE("CellSums: the fast path for [0, 8) gives the integers of the general path",
          "[mc][tally]") {
    // Values on both sides of 8 (the fast path's bound), signed ones, -0.0, halves of the 2^-60
    // unit (rounded away from zero), and repeated large ones whose k and k^2 carry across limbs.
    std::vector<double> values = {
        0.0, -0.0, 0x1p-61, 0x1.8p-60, 0x1p-60, 1.0 / 3.0, 0.7,     1.0,    7.999999999999999,
        8.0, 8.5,  1e3,     -1e-9,     -0.5,    -8.0,      -123.25, 0x1p39, 2.0 / 3.0};
    for (int i = 0; i < 40; ++i) values.push_back(7.75 + 0.00625 * i);
    // The reference: sum k and sum k^2 as signed and unsigned integers of 256 bits built from
    // __int128 halves (k < 2^100 here: k^2 < 2^200).
    struct Wide {
        U128 low = 0, high = 0;
        void Add(U128 lo, U128 hi) {
            low += lo;
            high += hi + (low < lo ? 1 : 0);
        }
    } s1, s2;
    CellSums cell;
    for (double x : values) {
        cell.Add(x);
        const double magnitude = std::abs(x) * 0x1p60;  // exact
        // Round half away from zero: a double >= 2^53 is an integer already; below, m + 0.5 is
        // exact in long double (64-bit mantissa) and its floor is the rounded value.
        const long double rounded = magnitude >= 0x1p53
                                        ? static_cast<long double>(magnitude)
                                        : std::floor(static_cast<long double>(magnitude) + 0.5L);
        const U128 k = static_cast<U128>(rounded);
        if (x < 0) {
            const U128 neg = ~k + 1;
            s1.Add(neg, ~static_cast<U128>(0) + (k == 0 ? 1 : 0));
        } else {
            s1.Add(k, 0);
        }
        // k^2 in 256 bits from 64-bit halves of k.
        const U128 k0 = static_cast<std::uint64_t>(k), k1 = k >> 64;
        const U128 p00 = k0 * k0, p01 = k0 * k1, p11 = k1 * k1;
        const U128 mid = p01 << 1;  // k1 < 2^36 here: no overflow
        U128 lo = p00 + (mid << 64);
        U128 hi = p11 + (mid >> 64) + (lo < p00 ? 1 : 0);
        s2.Add(lo, hi);
    }
    CHECK(cell.s1[0] == static_cast<std::uint64_t>(s1.low));
    CHECK(cell.s1[1] == static_cast<std::uint64_t>(s1.low >> 64));
    CHECK(cell.s1[2] == static_cast<std::uint64_t>(s1.high));
    CHECK(cell.s2[0] == static_cast<std::uint64_t>(s2.low));
    CHECK(cell.s2[1] == static_cast<std::uint64_t>(s2.low >> 64));
    CHECK(cell.s2[2] == static_cast<std::uint64_t>(s2.high));
    CHECK(cell.s2[3] == static_cast<std::uint64_t>(s2.high >> 64));
    CHECK(cell.s2[4] == 0);
    // Through Tally::AddPhoton (its own fast path), one photon per value: the same integers.
    TallyLayout layout;
    Tally tally(layout);
    const int target = layout.ScalarIndex(kRdTotal);
    std::vector<double> x(static_cast<std::size_t>(layout.Cells()), 0.0);
    for (double v : values) {
        x[static_cast<std::size_t>(target)] = v;
        tally.AddPhoton(x.data(), &target, 1, 0);
    }
    CHECK(tally.Cell(target) == cell);
}
