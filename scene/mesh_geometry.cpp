#include "scene/mesh_geometry.h"

#include <cmath>
#include <stdexcept>

#include "core/errors.h"
#include "core/format.h"
#include "scene/mesh_validation.h"

namespace sssval::scene {

namespace {

// A medium is validated once, where it is read (the scene reader, LayerStack::Validate for
// `sssval mc` on a mesh; docs/design.md#one-medium): here an invalid one is a caller's bug.
mc::KernelMedium CheckedKernelMedium(const Medium& m) {
    try {
        m.Validate();
    } catch (const BadInput& e) {
        throw std::logic_error(std::string("MeshGeometry: an unvalidated medium: ") + e.what());
    }
    return mc::KernelMedium(m);
}

Vec3 UnitUp(const Vec3& up) {
    const double length = Length(up);
    if (!std::isfinite(length) || !(length > 0.0))
        throw BadInput("up = (" + FormatSignificant(up.x, 17) + ", " + FormatSignificant(up.y, 17) +
                       ", " + FormatSignificant(up.z, 17) + "): must be a nonzero finite vector");
    return (1.0 / length) * up;
}

}  // namespace

namespace {

const TriangleMesh& Validated(const TriangleMesh& mesh) {
    ValidateClosedMesh(mesh);
    return mesh;
}

}  // namespace

MeshGeometry::MeshGeometry(const TriangleMesh& mesh, const Medium& medium, const Vec3& up,
                           double n_outside, QueryShortcuts shortcuts)
    : clearance_(Validated(mesh)),
      shortcuts_(shortcuts),
      medium_(CheckedKernelMedium(medium)),
      up_(UnitUp(up)),
      n_outside_(n_outside) {
    if (!std::isfinite(n_outside) || !(n_outside > 0.0))
        RejectValue("n_outside", n_outside, "must be finite and > 0");
    scene_.AddMesh(mesh);
    scene_.Commit();
}

const BoundingBallGrid& MeshGeometry::BuildBalls() const {
    const std::lock_guard<std::mutex> lock(balls_mutex_);
    if (!built_) {
        built_ = std::make_unique<const BoundingBallGrid>(scene_.Mesh(0));
        balls_.store(built_.get(), std::memory_order_release);
    }
    return *built_;
}

mc::Interface MeshGeometry::NextInterfaceWithin(const Vec3& origin, const Vec3& direction,
                                                int region, double max_distance) const {
    if (region < 0) {  // outside: the face where the ray enters
        const SurfaceHit hit = scene_.Intersect(origin, direction, kInfinity, Facing::kEntering);
        if (!hit.Found()) return {kInfinity, {0.0, 0.0, 1.0}, n_outside_, n_outside_, region};
        return {hit.distance, -hit.normal, n_outside_, medium_.n, 0};
    }
    // No face within the free path: the query's own answer, without the query.
    const mc::Interface none{kInfinity, {0.0, 0.0, 1.0}, medium_.n, medium_.n, region};
    if (SkipsQuery(origin, direction, max_distance)) return none;
    const SurfaceHit hit = scene_.Intersect(origin, direction, max_distance, Facing::kLeaving);
    if (!hit.Found()) return none;
    const int beyond = Dot(hit.normal, up_) >= 0.0 ? mc::kOutsideTop : mc::kOutsideBottom;
    return {hit.distance, hit.normal, medium_.n, n_outside_, beyond};
}

}  // namespace sssval::scene
