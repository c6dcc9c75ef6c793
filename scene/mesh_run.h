#pragma once
// `sssval mc` on a triangle mesh (issue 8, section 3): the "geometry" object of an MC
// configuration (mc/run/config.h, McConfig::geometry) turned into the kernel's geometry.
//
//   "geometry": {"shape": {...}, "transform": {...},     the scene-file schema (scene_file.h):
//                                                        a procedural shape or {"type": "mesh",
//                                                        "path": "file.obj"}
//                "entry": [x, y, z],                      a point on the surface (mm)
//                "direction": [dx, dy, dz]}               the beam's direction, into the mesh
// The configuration's one layer is the medium (mua, mus, g, n) and n_above the index outside.
//
// Frame: the mesh is moved so that the entry point is the origin and the direction is +z
// (a rotation by the orthonormal basis of the direction, so the winding stays outward); the
// configuration's source then enters exactly there, as it enters the layers' top plane at the
// origin (beams keep their footprint on the plane z = 0 and travel along +z, so they meet a
// curved surface where their parallel rays do). Radial tallies bin the Euclidean distance of
// the exit point from the entry point; x and y of the xy tally are the frame's lateral
// coordinates; an exit whose outward normal points towards the light (dot(n, -z) >= 0) counts
// as reflectance, any other as transmittance (scene/mesh_geometry.h). Areas are those of the
// flat annuli, as for layers, so a curved surface's Rd(r) compares with the flat one directly.

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "mc/simulation.h"
#include "mc/tally.h"
#include "scene/mesh_geometry.h"

namespace sssval::scene {

class EntryFrameGeometry;  // mesh_run.cpp

class MeshRun {
  public:
    /// \brief Builds and validates the mesh geometry of `geometry` for `simulation`'s medium.
    /// \throw BadInput naming the key ("geometry:1: key 'entry': ..."), an open
    ///        mesh (its file and first bad edge), or an entry point that is not on the surface
    MeshRun(const nlohmann::ordered_json& geometry, const mc::SimulationConfig& simulation);

    /// \brief mc::Simulate on the mesh (same arguments and determinism).
    mc::Tally Simulate(const mc::SimulationConfig& config, std::uint64_t first, std::uint64_t count,
                       int threads, const std::function<bool(std::uint64_t)>& keep_going) const;

    /// \brief What was changed to make the file's mesh closed ("closed 2 holes: ..."), or empty.
    const std::string& Repair() const { return repair_; }

  private:
    std::shared_ptr<const EntryFrameGeometry> frame_;
    std::string repair_;
};

}  // namespace sssval::scene
