#pragma once
// Light sources: where and in which direction a photon enters the top surface z = 0.
//
// All beams travel downward (+z) in the ambient medium above, tilted by polar_angle towards
// +x; the footprint is centred on the origin. The photon is refracted into layer 0 by Snell's
// law; the first-surface Fresnel reflection is the specular reflectance R_specular.
//
// References: [Wang1995] (pencil beam, specular reflection); Gaussian beam profile with the
// 1/e^2 intensity radius as in laser optics.

#include <optional>
#include <string_view>

#include "core/errors.h"
#include "core/vec3.h"
#include "mc/rng.h"

namespace sssval::mc {

enum class SourceKind {
    kPencil,        ///< infinitely narrow beam hitting the origin (default)
    kGaussianBeam,  ///< footprint intensity exp(-2 r^2 / radius^2) (radius = 1/e^2 radius)
    kFlatBeam,      ///< uniform footprint over the disk r <= radius
};

const char* ToString(SourceKind kind);  ///< "pencil" | "gaussian" | "flat"
std::optional<SourceKind> ParseSourceKind(std::string_view name);

struct Source {
    SourceKind kind = SourceKind::kPencil;
    double polar_angle = 0.0;  ///< incidence angle in the medium above (radians), [0, pi/2)
    double radius = 0.0;       ///< footprint radius on z = 0 (mm); > 0 for the beams, 0 pencil

    /// \brief Throws BadInput naming "source.polar_angle" or "source.radius".
    void Validate() const;
};

/// Where a photon enters: the point on z = 0 and the incident (not yet refracted) direction.
struct Entry {
    Vec3 position;   ///< on z = 0 (mm)
    Vec3 direction;  ///< unit, z > 0, in the medium above
};

/// A validated Source with its incident direction computed once.
struct PreparedSource {
    explicit PreparedSource(const Source& source);
    Source source;
    Vec3 direction;  ///< (sin polar_angle, 0, cos polar_angle)
};

/// \brief Samples the entry point of one photon (pencil: deterministic, draws nothing).
Entry SampleSourceEntry(const PreparedSource& source, PhotonRng& rng);

}  // namespace sssval::mc
