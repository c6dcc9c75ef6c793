#pragma once
// Camera rays and the front/back rule of docs/rendering.md#1-scene-conventions, for a
// scene::Camera.
//
// Frame: forward f = normalize(look_at - position), right r = normalize(f x up), and the true
// up u = r x f. Pixel (px, py) counts from the top-left; a sample at (px + a, py + b), a, b in
// [0, 1), maps to screen coordinates
//   sx = 2 (px + a) / width - 1,   sy = 1 - 2 (py + b) / height     (both in [-1, 1]).
// Pinhole: direction normalize(f + sx tan(fov/2) aspect r + sy tan(fov/2) u) from the
// position (fov vertical, aspect = width / height). Orthographic: direction f from
// position + sx (view_width / 2) r + sy (view_width / 2 / aspect) u.
//
// Front/back: a surface point x with outward normal n is front when dot(n, c - x) > 0 for a
// pinhole camera at c, dot(n, -f) > 0 for an orthographic one (the thesis's §5.2 index).

#include "core/errors.h"
#include "core/vec3.h"
#include "scene/scene.h"

namespace sssval::render {

struct Ray {
    Vec3 origin;
    Vec3 direction;  ///< unit
};

class CameraModel {
  public:
    /// \throw BadInput for a degenerate frame (look_at = position, up parallel to
    ///        the view) or a bad field of view, naming the field
    explicit CameraModel(const scene::Camera& camera);

    /// \brief The ray through (px + a, py + b); a, b in [0, 1).
    Ray Generate(int px, int py, double a, double b) const;

    /// \brief docs/rendering.md#1-scene-conventions: whether x (outward normal n) faces the camera.
    bool IsFront(const Vec3& x, const Vec3& n) const;

    int Width() const { return camera_.width; }
    int Height() const { return camera_.height; }
    const Vec3& Forward() const { return forward_; }

  private:
    scene::Camera camera_;
    Vec3 forward_, right_, up_;
    double half_width_ = 0.0, half_height_ = 0.0;  ///< pinhole: tangents; orthographic: mm
};

}  // namespace sssval::render
