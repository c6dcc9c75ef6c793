#pragma once
// One closed triangle mesh holding a homogeneous medium, as a geometry of the MC transport
// kernel (mc/geometry.h, mc/transport.h): the kernel's photons then run inside any validated
// mesh with exactly the physics of the plane-parallel code.
//
// Regions: 0 is the inside of the mesh; outside, a photon has left for good. Which outside
// port it is tallied in is chosen by the exit face's outward normal n against the given "up"
// vector (pointing to where the light comes from): dot(n, up) >= 0 -> mc::kOutsideTop (the
// reflectance, Rd), else mc::kOutsideBottom (the transmittance, Tt). For a box lit from above
// this is exactly the slab's split; its side faces (dot = 0) count as the top.
// Interface normals point into the region beyond, as mc/geometry.h says: the outward normal
// when leaving, the inward one when entering. The exit point's x and y are what the kernel
// tallies as the radial position (mc::PhotonRecord::Exit): put the entry point on the z axis
// and up along -z to compare with the layer geometry.
//
// Queries go to EmbreeScene (embree_scene.h, its self-intersection rule): an inside photon asks
// for faces it leaves through (Facing::kLeaving), one outside for faces it enters
// (Facing::kEntering), so a photon reflected or refracted at a face never finds that face
// again. NextInterfaceWithin hands the free path to Embree as tfar (enlarged by the float
// slack; the double distance decides), so a collision step costs at most one short ray query;
// and none when the free path ends before the nearest face could be reached, by a conservative
// distance field (clearance_grid.h): the common step deep inside costs a table lookup; nor when
// the step near the surface stays inside its cell's safe ball, or leaves the surface facing
// away from every face near it (bounding_ball_grid.h); in the kernel, most steps first by a
// bound on the distance to the surface the photon carries from its last lookup (PhotonState,
// docs/rendering.md#the-carried-bound); and a photon's entry query is answered from
// the thread's memo of the last one when the ray is bit for bit the same (a pencil beam). The
// shortcuts are exact (they answer what the query would), so results do not depend on them
// (docs/rendering.md#mesh-query-shortcuts).
// Distances are double on the double mesh.
//
// Thread safety: every member is const after construction but for the safe balls, built once
// under a mutex on first use (or by PrepareBalls); any number of threads may trace photons through
// one MeshGeometry at once.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>

#include "core/errors.h"
#include "mc/geometry.h"
#include "scene/bounding_ball_grid.h"
#include "scene/clearance_grid.h"
#include "scene/embree_scene.h"
#include "scene/triangle_mesh.h"

namespace sssval::scene {

/// Which exact shortcuts may skip a collision step's ray query (all of them but for tests and
/// measurements: the answers are the same).
enum class QueryShortcuts {
    kNone,               ///< always ask Embree
    kClearance,          ///< the clearance grid only
    kClearanceAndBalls,  ///< the clearance grid, then the safe balls and facing cones
};
// Every value but kNone also answers a photon's entry query from the thread's memo of the
// last one (the same ray: the same answer).

class MeshGeometry {
  public:
    /// \brief The medium `medium` (core/medium.h: sigma_a, sigma_s, g and the absolute index n)
    /// inside `mesh`, surrounded by index n_outside.
    /// \param up unit-free direction towards the light's side (normalized here)
    /// \param shortcuts the query shortcuts used (for tests and measurements of them)
    /// \pre medium is valid (Medium::Validate: validated where it was read); std::logic_error
    ///      otherwise
    /// \throw BadInput for a mesh that is not closed and outward (the message of
    ///        ValidateClosedMesh, naming the mesh and the first bad edge or triangle), or a bad
    ///        value ("up = (0, 0, 0): must be a nonzero
    ///        finite vector", "n_outside = 0: must be finite and > 0")
    MeshGeometry(const TriangleMesh& mesh, const Medium& medium, const Vec3& up,
                 double n_outside = 1.0,
                 QueryShortcuts shortcuts = QueryShortcuts::kClearanceAndBalls);

    mc::Interface NextInterface(const Vec3& origin, const Vec3& direction, int region) const {
        return NextInterfaceWithin(origin, direction, region, kInfinity);
    }

    /// \brief As NextInterface, but {kInfinity, ...} when no face is reached within
    /// max_distance (the free path).
    mc::Interface NextInterfaceWithin(const Vec3& origin, const Vec3& direction, int region,
                                      double max_distance) const {
        // Inline up to the shortcuts, so that a skipped step (most of them) costs no call and
        // its "no face" stays in registers; the queries are out of line.
        if (region < 0) return Entering(origin, direction, region);
        if (SkipsQuery(origin, direction, max_distance))
            return {kInfinity, {0.0, 0.0, 1.0}, medium_.n, medium_.n, region};
        return Leaving(origin, direction, region, max_distance);
    }

    /// \brief What the geometry carries along a photon's path (mc/geometry.h): a lower bound
    /// on its distance to the surface, less the margin m (docs/rendering.md#the-carried-bound);
    /// 0, no bound, on entry and on a face.
    struct PhotonState {
        double clear = 0.0;
    };

    /// \brief As NextInterfaceWithin, and first by the photon's carried bound, which answers
    /// the step in registers when it ends well within it; every lookup the shortcuts make
    /// refreshes the bound. The same answers as the stateless member.
    mc::Interface NextInterfaceWithin(const Vec3& origin, const Vec3& direction, int region,
                                      double max_distance, PhotonState& state) const {
        if (region < 0 || shortcuts_ == QueryShortcuts::kNone) {
            state.clear = 0.0;
            return NextInterfaceWithin(origin, direction, region, max_distance);
        }
        if (StepIsClear(origin, direction, max_distance, state))
            return {kInfinity, {0.0, 0.0, 1.0}, medium_.n, medium_.n, region};
        const mc::Interface hit = Leaving(origin, direction, region, max_distance);
        if (hit.distance != kInfinity) state.clear = 0.0;  // the photon stops on a face
        return hit;
    }

    /// \brief The shortcuts of the stateful member, in its order, for a step from inside
    /// (region >= 0, shortcuts not kNone): whether they answer "no face" (the query would find
    /// none). Leaves in `state` the bound the photon carries if the step ends in a collision;
    /// whoever then finds a face sets it to 0. (bench_scene's exact-query measurement runs the
    /// same shortcuts through it.)
    bool StepIsClear(const Vec3& origin, const Vec3& direction, double max_distance,
                     PhotonState& state) const {
        // The end's clearance is looked up on every step, for the next one: this step decides
        // on the bound carried from the last, in a register, while the load completes.
        const double used = CarriedStep(max_distance);
        const double end = clearance_.Clearance(origin + max_distance * direction);
        const double carried = state.clear;
        state.clear = std::max(carried - used, end - carry_margin_);
        if (used < carried) return true;                        // inside the carried bound
        if (used + carry_margin_ < carried + end) return true;  // the two balls cover it
        return shortcuts_ == QueryShortcuts::kClearanceAndBalls &&
               Balls().LeavingQueryFindsNothing(origin, direction, max_distance);
    }

    /// \brief The length a step of `length` takes off the carried bound: its length with a
    /// relative and an absolute margin for the rounding of the position and direction
    /// (docs/rendering.md#the-carried-bound). Whether a step is answered by the carried bound
    /// alone: CarriedStep(length) < state.clear.
    double CarriedStep(double length) const { return length * kCarrySlope + carry_per_step_; }

    /// The factor of CarriedStep: 1 + 2^-20.
    static constexpr double kCarrySlope = 1.0 + 1.0 / 1048576.0;

    /// \brief Whether the shortcuts answer the step inside the mesh from origin along direction
    /// over max_distance without a ray query: then no face lies within it (the query would
    /// find none).
    bool SkipsQuery(const Vec3& origin, const Vec3& direction, double max_distance) const {
        // The clearance first (one byte; most steps deep inside), then the cell's plane (most
        // steps near a surface that do not reach it).
        if (shortcuts_ == QueryShortcuts::kNone) return false;
        if (clearance_.SegmentIsClear(origin, direction, max_distance)) return true;
        return shortcuts_ == QueryShortcuts::kClearanceAndBalls &&
               Balls().LeavingQueryFindsNothing(origin, direction, max_distance);
    }

    const mc::KernelMedium& MediumOf(int /*region*/) const { return medium_; }
    int Regions() const { return 1; }

    const EmbreeScene& Scene() const { return scene_; }
    const ClearanceGrid& Clearance() const { return clearance_; }
    /// The safe balls, built on the first call (by the first step that gets past the clearance
    /// grid) unless PrepareBalls built them: a renderer that never walks inside, the diffusion
    /// pipeline, does not pay for them.
    const BoundingBallGrid& Balls() const {
        const BoundingBallGrid* balls = balls_.load(std::memory_order_acquire);
        return balls ? *balls : BuildBalls();
    }
    /// \brief Builds the safe balls now, unless built, on `threads` threads (0 = all cores):
    /// what a run calls before its first photon, so that the build uses its threads rather than
    /// one, under the lock of the first use, while the others wait. The same balls either way.
    void PrepareBalls(int threads) const;
    const Vec3& Up() const { return up_; }

  private:
    EmbreeScene scene_;
    ClearanceGrid clearance_;
    const BoundingBallGrid& BuildBalls(unsigned workers = 1) const;
    /// The entering query from outside, through the thread's memo of the last one.
    SurfaceHit EnteringHit(const Vec3& origin, const Vec3& direction) const;
    /// NextInterfaceWithin from outside (region < 0), and from inside by the ray query.
    mc::Interface Entering(const Vec3& origin, const Vec3& direction, int region) const;
    mc::Interface Leaving(const Vec3& origin, const Vec3& direction, int region,
                          double max_distance) const;
    mutable std::mutex balls_mutex_;                         ///< guards the building
    mutable std::unique_ptr<const BoundingBallGrid> built_;  ///< owns what balls_ points to
    mutable std::atomic<const BoundingBallGrid*> balls_{nullptr};
    QueryShortcuts shortcuts_;
    mc::KernelMedium medium_;
    Vec3 up_;
    double n_outside_;
    double carry_margin_ = 0.0;    ///< m: 2^-14 of the scene scale
    double carry_per_step_ = 0.0;  ///< CarriedStep's absolute margin: 2^-40 of the scene scale
    std::uint64_t id_;             ///< this geometry's number (the entry memo's key)
};

static_assert(mc::Geometry<MeshGeometry>);

}  // namespace sssval::scene
