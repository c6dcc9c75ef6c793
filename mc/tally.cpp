#include "mc/tally.h"

#include <cmath>
#include <cstdio>
#if defined(__x86_64__)
#include <immintrin.h>
#endif
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "core/errors.h"
#include "core/format.h"

namespace sssval::mc {

// ---- CellSums ------------------------------------------------------------------------------

namespace {

__extension__ typedef unsigned __int128 Uint128;

// Adds a (N limbs, little-endian) to b in place, propagating the carry.
template <int N>
void AddLimbs(std::uint64_t (&b)[N], const std::uint64_t (&a)[N]) {
    std::uint64_t carry = 0;
    for (int i = 0; i < N; ++i) {
        const Uint128 t = static_cast<Uint128>(b[i]) + a[i] + carry;
        b[i] = static_cast<std::uint64_t>(t);
        carry = static_cast<std::uint64_t>(t >> 64);
    }
}

// Product of two unsigned numbers of A and B limbs into A + B limbs (schoolbook).
template <int A, int B>
void MultiplyLimbs(const std::uint64_t (&a)[A], const std::uint64_t (&b)[B],
                   std::uint64_t (&out)[A + B]) {
    for (int i = 0; i < A + B; ++i) out[i] = 0;
    for (int i = 0; i < A; ++i) {
        std::uint64_t carry = 0;
        for (int j = 0; j < B; ++j) {
            const Uint128 t = static_cast<Uint128>(a[i]) * b[j] + out[i + j] + carry;
            out[i + j] = static_cast<std::uint64_t>(t);
            carry = static_cast<std::uint64_t>(t >> 64);
        }
        out[i + B] = carry;
    }
}

// Two's complement negation in place.
template <int N>
void NegateLimbs(std::uint64_t (&a)[N]) {
    std::uint64_t carry = 1;
    for (int i = 0; i < N; ++i) {
        const Uint128 t = static_cast<Uint128>(~a[i]) + carry;
        a[i] = static_cast<std::uint64_t>(t);
        carry = static_cast<std::uint64_t>(t >> 64);
    }
}

// The unsigned value of `limbs` as a double (rounded at each of N steps: relative error
// about N ulp).
template <int N>
double LimbsToDouble(const std::uint64_t (&limbs)[N]) {
    double v = 0.0;
    for (int i = N - 1; i >= 0; --i) v = v * 0x1p64 + static_cast<double>(limbs[i]);
    return v;
}

// |x| * 2^60 rounded half away from zero, as a 128-bit magnitude (|x| < 2^40: < 2^100).
Uint128 FixedMagnitude(double magnitude) {
    const double y = magnitude * CellSums::kScale;  // exact: a power-of-two scale
    if (y < 0x1p63) {
        auto t = static_cast<std::uint64_t>(y);  // truncation
        if (y - static_cast<double>(t) >= 0.5) ++t;
        return t;
    }
    // y >= 2^63 is an integer already (53-bit mantissa); split it exactly into two parts.
    const double high = std::floor(y * 0x1p-64);
    const double low = y - high * 0x1p64;  // exact, in [0, 2^64)
    return (static_cast<Uint128>(static_cast<std::uint64_t>(high)) << 64) |
           static_cast<std::uint64_t>(low);
}

// a + b + carry_in into *out, returning the carry out (the adc instruction on x86-64; GCC
// spills unsigned __int128 chains through the stack, which cost twice as many instructions
// here; so do local copies of the limbs, measured).
inline unsigned char AddCarry(unsigned char carry_in, std::uint64_t a, std::uint64_t b,
                              std::uint64_t* out) {
#if defined(__x86_64__)
    unsigned long long sum;
    const unsigned char carry = _addcarry_u64(carry_in, a, b, &sum);
    *out = sum;
    return carry;
#else
    const Uint128 t = static_cast<Uint128>(a) + b + carry_in;
    *out = static_cast<std::uint64_t>(t);
    return static_cast<unsigned char>(t >> 64);
#endif
}

// Adds k and k^2 to the accumulators of a non-negative k < 2^63, the case of every
// contribution in [0, 8): s1 gets k through one carry chain and s2 the 126-bit square through
// another, with no branch and no loop. The same integers as the general path (CellSums::Add
// below), so the sums are bitwise those of it.
inline void AddSmallMagnitude(CellSums& cell, std::uint64_t k) {
    unsigned char c = AddCarry(0, cell.s1[0], k, &cell.s1[0]);
    c = AddCarry(c, cell.s1[1], 0, &cell.s1[1]);
    AddCarry(c, cell.s1[2], 0, &cell.s1[2]);
    const Uint128 square = static_cast<Uint128>(k) * k;
    c = AddCarry(0, cell.s2[0], static_cast<std::uint64_t>(square), &cell.s2[0]);
    c = AddCarry(c, cell.s2[1], static_cast<std::uint64_t>(square >> 64), &cell.s2[1]);
    c = AddCarry(c, cell.s2[2], 0, &cell.s2[2]);
    c = AddCarry(c, cell.s2[3], 0, &cell.s2[3]);
    AddCarry(c, cell.s2[4], 0, &cell.s2[4]);
}

// x * 2^60 rounded half away from zero for x in [0, 8): FixedMagnitude's first branch.
inline std::uint64_t SmallFixed(double x) {
    const double y = x * CellSums::kScale;   // exact; < 2^63
    auto k = static_cast<std::uint64_t>(y);  // truncation
    if (y - static_cast<double>(k) >= 0.5) ++k;
    return k;
}

// The contributions x in [0, 8) that the fast path takes (every absorption and exit weight of
// a photon that roulette has not boosted past 8; -0.0 included, whose k is 0).
constexpr double kSmallContribution = 0x1p3;

}  // namespace

void CellSums::Add(double x) {
    if (x >= 0.0 && x < kSmallContribution) {
        AddSmallMagnitude(*this, SmallFixed(x));
        return;
    }
    const bool negative = x < 0;
    const Uint128 k = FixedMagnitude(negative ? -x : x);
    // sum k: sign-extend the 128-bit magnitude to 192 bits, negated when x < 0.
    std::uint64_t k1[3] = {static_cast<std::uint64_t>(k), static_cast<std::uint64_t>(k >> 64), 0};
    if (negative) NegateLimbs(k1);
    AddLimbs(s1, k1);
    // sum k^2: the square (128 bits when k < 2^64, the usual case; else 256), widened to 320.
    std::uint64_t k2[5] = {0, 0, 0, 0, 0};
    if ((k >> 64) == 0) {
        const Uint128 square = k * k;
        k2[0] = static_cast<std::uint64_t>(square);
        k2[1] = static_cast<std::uint64_t>(square >> 64);
    } else {
        const std::uint64_t m[2] = {static_cast<std::uint64_t>(k),
                                    static_cast<std::uint64_t>(k >> 64)};
        std::uint64_t square[4];
        MultiplyLimbs(m, m, square);
        for (int i = 0; i < 4; ++i) k2[i] = square[i];
    }
    AddLimbs(s2, k2);
}

void CellSums::Add(const CellSums& other) {
    AddLimbs(s1, other.s1);
    AddLimbs(s2, other.s2);
}

double CellSums::Sum() const {
    std::uint64_t magnitude[3] = {s1[0], s1[1], s1[2]};
    const bool negative = static_cast<std::int64_t>(s1[2]) < 0;
    if (negative) NegateLimbs(magnitude);
    const double v = LimbsToDouble(magnitude) / kScale;
    return negative ? -v : v;
}

double CellSums::ScaledVarianceNumerator(std::uint64_t n) const {
    // N * sum k^2 minus (sum k)^2, both exact in 384 bits; the difference is >= 0 by the
    // Cauchy-Schwarz inequality on the integers k.
    const std::uint64_t count[1] = {n};
    std::uint64_t a[6];
    MultiplyLimbs(s2, count, a);
    std::uint64_t m[3] = {s1[0], s1[1], s1[2]};
    if (static_cast<std::int64_t>(s1[2]) < 0) NegateLimbs(m);
    std::uint64_t b[6];
    MultiplyLimbs(m, m, b);
    NegateLimbs(b);
    AddLimbs(a, b);
    if (static_cast<std::int64_t>(a[5]) < 0) return 0.0;  // unreachable (Cauchy-Schwarz)
    return LimbsToDouble(a);
}

// ---- bins and options ----------------------------------------------------------------------

std::vector<double> RadialBins::Edges() const {
    std::vector<double> edges(static_cast<std::size_t>(bins) + 1);
    if (!log_spacing) {
        for (int i = 0; i <= bins; ++i) edges[i] = r_max * i / bins;
    } else {
        const double first = r_min > 0 ? r_min : r_max * 1e-3;
        edges[0] = 0.0;
        for (int i = 1; i <= bins; ++i)
            edges[i] = first * std::pow(r_max / first, static_cast<double>(i - 1) / (bins - 1));
    }
    edges[bins] = r_max;  // exactly, whatever the rounding of the formulas
    return edges;
}

namespace {

constexpr int kMaxBins = 10'000'000;

void CheckCount(const char* field, int value, int min, int max) {
    if (value < min || value > max) {
        throw BadInput(std::string(field) + " = " + std::to_string(value) + ": must be in [" +
                       std::to_string(min) + ", " + std::to_string(max) + "]");
    }
}

void CheckExtent(const char* field, double value) {
    if (!std::isfinite(value) || value <= 0)
        RejectValue(field, value, "must be finite and > 0 (mm)");
}

}  // namespace

void TallyOptions::Validate() const {
    CheckExtent("tallies.radial.r_max", radial.r_max);
    CheckCount("tallies.radial.bins", radial.bins, radial.log_spacing ? 2 : 1, kMaxBins);
    if (!std::isfinite(radial.r_min) || radial.r_min < 0 || radial.r_min >= radial.r_max)
        RejectValue("tallies.radial.r_min", radial.r_min,
                    "must be in [0, r_max) (0 = r_max / 1000)");
    CheckCount("tallies.angle_bins", angle_bins, 0, 100'000);
    if (static_cast<double>(angle_bins) * radial.bins > kMaxBins)
        throw BadInput("tallies.angle_bins = " + std::to_string(angle_bins) +
                       ": angle_bins * radial bins must be <= 10000000");
    CheckCount("tallies.xy_bins", xy_bins, 0, 3000);
    if (xy_bins > 0) CheckExtent("tallies.xy_half_width", xy_half_width);
    if (xy_multiple && xy_bins == 0)
        throw BadInput("tallies.xy_multiple: needs xy_bins > 0 (a map to split)");
    CheckCount("tallies.path_bins", path_bins, 0, kMaxBins);
    if (path_bins > 0) CheckExtent("tallies.path_max", path_max);
    CheckCount("tallies.z_bins", z_bins, 0, kMaxBins);
    if (z_bins > 0) {
        CheckExtent("tallies.dz", dz);
        if ((radial.bins + 1.0) * (z_bins + 1.0) > kMaxBins)
            throw BadInput("tallies.z_bins = " + std::to_string(z_bins) +
                           ": (z_bins + 1) * (radial bins + 1) must be <= 10000000");
    }
    CheckCount("tallies.alpha_bins", alpha_bins, 0, 100'000);
    if ((radial.bins + 1.0) * alpha_bins > kMaxBins)
        throw BadInput("tallies.alpha_bins = " + std::to_string(alpha_bins) +
                       ": alpha_bins * (radial bins + 1) must be <= 10000000");
}

TallyLayout LayoutFor(const TallyOptions& options, int layers) {
    TallyLayout layout;
    layout.layers = layers;
    layout.radial_bins = options.radial.bins;
    layout.angle_bins = options.angle_bins;
    layout.xy_bins = options.xy_bins;
    layout.xy_multiple = options.xy_multiple && options.xy_bins > 0;
    layout.path_bins = options.path_bins;
    layout.z_bins = options.z_bins;
    layout.alpha_bins = options.alpha_bins;
    return layout;
}

// ---- Tally ---------------------------------------------------------------------------------

Tally::Tally(const TallyLayout& layout)
    : layout_(layout), cells_(static_cast<std::size_t>(layout.Cells())) {}

void Tally::Merge(const Tally& other) {
    if (!(layout_ == other.layout_))
        throw BadInput("Tally::Merge: the two tallies have different layouts");
    photons_ += other.photons_;
    events_ += other.events_;
    for (std::size_t i = 0; i < cells_.size(); ++i) cells_[i].Add(other.cells_[i]);
}

void Tally::AddPhoton(const double* x, const int* touched, int touched_count,
                      std::uint64_t collisions) {
    ++photons_;
    events_ += collisions;
    // A photon of the MCML tallies touches ~200 cells spread over 1.1 * 10^5 (7.3 MB of
    // accumulators): fetching the lines a few cells ahead overlaps their cache misses instead of
    // taking them one at a time (not measured on its own: the shared machine's CPU times are
    // too noisy for a few per cent).
    constexpr int kPrefetchAhead = 8;
    for (int k = 0; k < touched_count; ++k) {
        if (k + kPrefetchAhead < touched_count)
            __builtin_prefetch(&cells_[static_cast<std::size_t>(touched[k + kPrefetchAhead])], 1);
        const int cell = touched[k];
        const double v = x[cell];
        if (v >= 0.0 && v < kSmallContribution) {  // the usual case: CellSums::Add's fast path
            AddSmallMagnitude(cells_[static_cast<std::size_t>(cell)], SmallFixed(v));
            continue;
        }
        // Far beyond anything roulette can produce (tally.h); also stops a NaN from reaching
        // the integer conversion.
        if (!(std::abs(v) < CellSums::kMaxContribution))
            throw std::logic_error("Tally: per-photon contribution " + FormatSignificant(v, 17) +
                                   " outside (-2^40, 2^40) in cell " + std::to_string(cell));
        cells_[static_cast<std::size_t>(cell)].Add(v);
    }
}

namespace {

constexpr const char* kFormat = "sssval-mc-tally-1";

// Limbs as big-endian hex without leading zeros ("0" for zero).
template <int N>
std::string ToHex(const std::uint64_t (&limbs)[N]) {
    std::string text;
    char buffer[20];
    for (int i = N - 1; i >= 0; --i) {
        if (text.empty()) {
            if (limbs[i] == 0 && i > 0) continue;
            std::snprintf(buffer, sizeof buffer, "%llx", static_cast<unsigned long long>(limbs[i]));
        } else {
            std::snprintf(buffer, sizeof buffer, "%016llx",
                          static_cast<unsigned long long>(limbs[i]));
        }
        text += buffer;
    }
    return text;
}

template <int N>
void FromHex(const nlohmann::json& value, const std::string& key, std::uint64_t (&limbs)[N]) {
    if (!value.is_string()) throw BadInput(key + ": must be a hex string");
    const std::string& text = value.get_ref<const std::string&>();
    if (text.empty() || text.size() > 16 * N)
        throw BadInput(key + ": must hold 1 to " + std::to_string(16 * N) + " hex digits");
    for (int i = 0; i < N; ++i) limbs[i] = 0;
    for (char c : text) {
        std::uint64_t digit;
        if (c >= '0' && c <= '9') {
            digit = static_cast<std::uint64_t>(c - '0');
        } else if (c >= 'a' && c <= 'f') {
            digit = static_cast<std::uint64_t>(c - 'a' + 10);
        } else {
            throw BadInput(key + ": '" + text + "' is not lower-case hex");
        }
        for (int i = N - 1; i > 0; --i) limbs[i] = (limbs[i] << 4) | (limbs[i - 1] >> 60);
        limbs[0] = (limbs[0] << 4) | digit;
    }
}

const nlohmann::json& Field(const nlohmann::json& json, const char* key) {
    if (!json.is_object() || !json.contains(key))
        throw BadInput(std::string("tally: missing key \"") + key + "\"");
    return json.at(key);
}

std::uint64_t Unsigned(const nlohmann::json& json, const char* key) {
    const nlohmann::json& v = Field(json, key);
    if (!v.is_number_unsigned())
        throw BadInput(std::string("tally.") + key + ": must be an unsigned integer");
    return v.get<std::uint64_t>();
}

int Count(const nlohmann::json& json, const char* key, int min) {
    const nlohmann::json& v = Field(json, key);
    if (!v.is_number_integer() || v.get<long long>() < min || v.get<long long>() > kMaxBins)
        throw BadInput(std::string("tally.layout.") + key + ": must be an integer in [" +
                       std::to_string(min) + ", " + std::to_string(kMaxBins) + "]");
    return static_cast<int>(v.get<long long>());
}

}  // namespace

nlohmann::json Tally::ToJson() const {
    nlohmann::json json;
    json["format"] = kFormat;
    json["layout"] = {{"layers", layout_.layers},
                      {"radial_bins", layout_.radial_bins},
                      {"angle_bins", layout_.angle_bins},
                      {"xy_bins", layout_.xy_bins},
                      {"path_bins", layout_.path_bins}};
    // Written only when on, so the checkpoints of runs without them keep their text.
    if (layout_.z_bins > 0) json["layout"]["z_bins"] = layout_.z_bins;
    if (layout_.alpha_bins > 0) json["layout"]["alpha_bins"] = layout_.alpha_bins;
    if (layout_.xy_multiple) json["layout"]["xy_multiple"] = true;
    json["photons"] = photons_;
    json["events"] = events_;
    nlohmann::json sums = nlohmann::json::array();
    nlohmann::json squares = nlohmann::json::array();
    for (const CellSums& cell : cells_) {
        sums.push_back(ToHex(cell.s1));
        squares.push_back(ToHex(cell.s2));
    }
    json["sum"] = std::move(sums);
    json["sum_sq"] = std::move(squares);
    return json;
}

Tally Tally::FromJson(const nlohmann::json& json) {
    const nlohmann::json& format = Field(json, "format");
    if (!format.is_string() || format.get<std::string>() != kFormat)
        throw BadInput(std::string("tally.format: must be \"") + kFormat + "\"");
    const nlohmann::json& l = Field(json, "layout");
    TallyLayout layout;
    layout.layers = Count(l, "layers", 1);
    layout.radial_bins = Count(l, "radial_bins", 1);
    layout.angle_bins = Count(l, "angle_bins", 0);
    layout.xy_bins = Count(l, "xy_bins", 0);
    layout.path_bins = Count(l, "path_bins", 0);
    if (l.contains("z_bins")) layout.z_bins = Count(l, "z_bins", 1);
    if (l.contains("alpha_bins")) layout.alpha_bins = Count(l, "alpha_bins", 1);
    if (l.contains("xy_multiple")) {
        if (!l["xy_multiple"].is_boolean() || !l["xy_multiple"].get<bool>() || layout.xy_bins == 0)
            throw BadInput("tally.layout.xy_multiple: must be true, with xy_bins > 0");
        layout.xy_multiple = true;
    }
    if (static_cast<double>(layout.radial_bins) * (kArrayCells + layout.angle_bins) +
            (layout.xy_multiple ? 2.0 : 1.0) * layout.xy_bins * layout.xy_bins + layout.path_bins +
            layout.layers + (layout.radial_bins + 2.0) * (layout.z_bins + 1.0) +
            2.0 * (layout.radial_bins + 2.0) * layout.alpha_bins >
        1e8)
        throw BadInput("tally.layout: too many cells");
    Tally tally(layout);
    tally.photons_ = Unsigned(json, "photons");
    tally.events_ = Unsigned(json, "events");
    const nlohmann::json& sums = Field(json, "sum");
    const nlohmann::json& squares = Field(json, "sum_sq");
    for (const char* key : {"sum", "sum_sq"}) {
        const nlohmann::json& array = Field(json, key);
        if (!array.is_array() || array.size() != tally.cells_.size())
            throw BadInput(std::string("tally.") + key + ": must be an array of " +
                           std::to_string(tally.cells_.size()) + " hex strings");
    }
    for (std::size_t i = 0; i < tally.cells_.size(); ++i) {
        // Built with append: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
        std::string index = std::to_string(i);
        index.append("]");
        std::string sum_key = "tally.sum[";
        sum_key.append(index);
        std::string square_key = "tally.sum_sq[";
        square_key.append(index);
        FromHex(sums[i], sum_key, tally.cells_[i].s1);
        FromHex(squares[i], square_key, tally.cells_[i].s2);
    }
    return tally;
}

}  // namespace sssval::mc
