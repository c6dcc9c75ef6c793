#include "core/materials.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "core/errors.h"

namespace sssval {
namespace {

// docs/formulas.md#103-jensen-2001-media [Jensen2001], as pbrt-v3 and Mitsuba 0.6 tabulate it:
// sigma_s' and sigma_a in mm^-1 (R, G, B), eta per Mitsuba.
//
// Chicken1 and Chicken2, red sigma_a: pbrt-v3 has 0.015 and 0.018, Mitsuba 0.0015 and 0.0018;
// the two tables agree everywhere else. We use pbrt's values because they are the consistent
// ones: with them the red channel's albedo alpha' = 0.909 (Chicken1) sits in the same range
// as the other channels and the other soft tissues, and the classical closed-form total
// (docs/formulas.md#2-classical-dipole, eta = 1.3) is Rd_tot = 0.314 / 0.321 for the red channels,
// next to 0.156 and 0.126 for Chicken1 green and blue; Mitsuba's values would make the red channel
// of raw chicken nearly non-absorbing (alpha' = 0.990, Rd_tot = 0.646 / 0.653), a tenfold step that
// looks like a dropped digit. Neither value was checked against the paper's printed table, so a
// validation of these two rows should say so.
constexpr MeasuredMaterial kTable[] = {
    {"Apple", {2.29, 2.39, 1.97}, {0.0030, 0.0034, 0.046}, 1.3},
    {"Chicken1", {0.15, 0.21, 0.38}, {0.015, 0.077, 0.19}, 1.3},
    {"Chicken2", {0.19, 0.25, 0.32}, {0.018, 0.088, 0.20}, 1.3},
    {"Cream", {7.38, 5.47, 3.15}, {0.0002, 0.0028, 0.0163}, 1.3},
    {"Ketchup", {0.18, 0.07, 0.03}, {0.061, 0.97, 1.45}, 1.3},
    {"Marble", {2.19, 2.62, 3.00}, {0.0021, 0.0041, 0.0071}, 1.5},
    {"Potato", {0.68, 0.70, 0.55}, {0.0024, 0.0090, 0.12}, 1.3},
    {"Skimmilk", {0.70, 1.22, 1.90}, {0.0014, 0.0025, 0.0142}, 1.3},
    {"Skin1", {0.74, 0.88, 1.01}, {0.032, 0.17, 0.48}, 1.3},
    {"Skin2", {1.09, 1.59, 1.79}, {0.013, 0.070, 0.145}, 1.3},
    {"Spectralon", {11.6, 20.4, 14.9}, {0.0, 0.0, 0.0}, 1.3},
    {"Wholemilk", {2.55, 3.21, 3.77}, {0.0011, 0.0024, 0.014}, 1.3},
};

bool EqualsIgnoringCase(std::string_view a, std::string_view b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
               return std::tolower(static_cast<unsigned char>(x)) ==
                      std::tolower(static_cast<unsigned char>(y));
           });
}

}  // namespace

const char* ToString(Channel channel) {
    switch (channel) {
        case Channel::kRed:
            return "R";
        case Channel::kGreen:
            return "G";
        case Channel::kBlue:
            return "B";
    }
    return "?";
}

OpticalParams MeasuredMaterial::Params(Channel channel) const {
    const auto i = static_cast<size_t>(channel);
    return FromReduced(sigma_a[i], sigma_s_prime[i], eta);
}

std::span<const MeasuredMaterial> MeasuredMaterials() {
    return kTable;
}

const MeasuredMaterial& FindMaterial(std::string_view name) {
    for (const MeasuredMaterial& material : kTable)
        if (EqualsIgnoringCase(material.name, name)) return material;
    throw BadInput("unknown material '" + std::string(name) + "' (known: " + MaterialNames() + ")");
}

std::string MaterialNames() {
    std::string names;
    for (const MeasuredMaterial& material : kTable) {
        if (!names.empty()) names += ", ";
        names += material.name;
    }
    return names;
}

}  // namespace sssval
