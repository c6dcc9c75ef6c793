#include "mc/source.h"

#include <cmath>
#include <numbers>

#include "core/format.h"

namespace sssval::mc {

const char* ToString(SourceKind kind) {
    switch (kind) {
        case SourceKind::kPencil:
            return "pencil";
        case SourceKind::kGaussianBeam:
            return "gaussian";
        case SourceKind::kFlatBeam:
            return "flat";
    }
    return "pencil";
}

std::optional<SourceKind> ParseSourceKind(std::string_view name) {
    if (name == "pencil") return SourceKind::kPencil;
    if (name == "gaussian") return SourceKind::kGaussianBeam;
    if (name == "flat") return SourceKind::kFlatBeam;
    return std::nullopt;
}

void Source::Validate() const {
    if (!std::isfinite(polar_angle) || polar_angle < 0 || polar_angle >= 0.5 * std::numbers::pi)
        RejectValue("source.polar_angle", polar_angle, "must be in [0, pi/2) radians");
    if (!std::isfinite(radius) || radius < 0)
        RejectValue("source.radius", radius, "must be finite and >= 0 (mm)");
    if (kind != SourceKind::kPencil && radius <= 0)
        RejectValue("source.radius", radius, "must be > 0 for a Gaussian or flat beam");
}

PreparedSource::PreparedSource(const Source& s)
    : source(s), direction{std::sin(s.polar_angle), 0.0, std::cos(s.polar_angle)} {
    source.Validate();
}

Entry SampleSourceEntry(const PreparedSource& prepared, PhotonRng& rng) {
    const Source& source = prepared.source;
    Entry entry;
    entry.direction = prepared.direction;
    if (source.kind == SourceKind::kPencil) return entry;
    // Radius of the footprint point: inverse CDFs of the radial densities on the disk.
    double r;
    if (source.kind == SourceKind::kGaussianBeam) {
        // Intensity exp(-2 r^2 / w^2): r^2 is exponential with mean w^2 / 2.
        r = source.radius * std::sqrt(-0.5 * std::log(rng.Uniform()));
    } else {
        r = source.radius * std::sqrt(rng.Uniform());  // uniform over the disk
    }
    const double phi = 2.0 * std::numbers::pi * rng.Uniform();
    entry.position = {r * std::cos(phi), r * std::sin(phi), 0.0};
    return entry;
}

}  // namespace sssval::mc
