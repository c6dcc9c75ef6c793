#pragma once
// The environment: radiance arriving from infinitely far, looked up by direction when a path
// escapes the scene (docs/rendering.md#2-mc-ground-truth). One interface for the three kinds of
// scene::Environment: none (black), constant, and a lat-long (equirectangular) EXR image.
//
// Lat-long mapping (Mitsuba 3's envmap emitter, src/emitters/envmap.cpp), +y up: a unit
// direction d, in the map's own frame, has
//   u = atan2(d.x, -d.z) / (2 pi)   wrapped into [0, 1)    (column: u * width)
//   v = acos(d.y) / pi              in [0, 1], 0 = +y      (row from the top: v * height)
// so the centre of the image looks along +z, its left and right edges along -z, the top row
// is the zenith. Texel (i, j) covers [i, i+1) x [j, j+1) in (u * width, v * height); lookups
// interpolate **bilinearly** between texel centres, wrapping in u and clamping in v.
// rotation_deg turns the map about +y (right-handed: +x towards -z for 90 degrees): the
// radiance seen along world direction d is the map's at R_y(-rotation) d. scale multiplies it.
// upper_hemisphere_only: zero for every d with dot(d, up) <= 0 (a sky over a black ground).

#include <string>
#include <vector>

#include "core/errors.h"
#include "core/vec3.h"
#include "scene/scene.h"

namespace sssval::render {

class EnvironmentMap {
  public:
    /// \brief The environment of a scene; a lat-long map is read from its EXR file
    ///        (render/exr_io.h: the layer "rgb" (plain R, G, B channels), else "beauty",
    ///        else the file's only layer).
    /// \throw BadInput "PATH: ..." for an unreadable map, a map with several
    ///        layers and none of those names, or a texel that is negative or not finite
    static EnvironmentMap FromScene(const scene::Environment& environment);

    /// \brief Radiance (W sr^-1 mm^-2) arriving along -direction, i.e. seen by a ray
    ///        travelling in `direction` (a unit vector) that leaves the scene.
    scene::Rgb Radiance(const Vec3& direction) const;

    /// \brief True when the environment is black in every direction (kind none, or all zero).
    bool IsBlack() const;

    int Width() const { return width_; }    ///< lat-long texels; 0 otherwise
    int Height() const { return height_; }  ///< lat-long texels; 0 otherwise

  private:
    scene::Environment::Kind kind_ = scene::Environment::Kind::kNone;
    scene::Rgb radiance_{0.0, 0.0, 0.0};  // constant
    int width_ = 0, height_ = 0;          // lat-long
    std::vector<float> texels_;           // lat-long: 3 * width * height, row 0 = +y
    double scale_ = 1.0;
    double cos_rotation_ = 1.0, sin_rotation_ = 0.0;
    bool upper_hemisphere_only_ = false;
    Vec3 up_{0.0, 1.0, 0.0};

    scene::Rgb Texel(int i, int j) const;
    scene::Rgb LatLong(const Vec3& d) const;
};

}  // namespace sssval::render
