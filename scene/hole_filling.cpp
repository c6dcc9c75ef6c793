#include "scene/hole_filling.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

#include <iterator>
#include <string>
#include <tuple>
#include <vector>

#include "core/errors.h"

namespace sssval::scene {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Surface = CGAL::Surface_mesh<Kernel::Point_3>;
namespace pmp = CGAL::Polygon_mesh_processing;

[[noreturn]] void Fail(const TriangleMesh& mesh, const std::string& reason) {
    throw BadInput(mesh.name + ": cannot close its holes: " + reason);
}

}  // namespace

HoleFilling CloseHoles(TriangleMesh& mesh) {
    std::vector<Kernel::Point_3> points;
    points.reserve(mesh.vertices.size());
    for (const Vec3& v : mesh.vertices) points.emplace_back(v.x, v.y, v.z);
    std::vector<std::vector<std::size_t>> polygons;
    polygons.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) polygons.push_back({t[0], t[1], t[2]});
    if (!pmp::is_polygon_soup_a_polygon_mesh(polygons))
        Fail(mesh,
             "its triangles are not an oriented 2-manifold surface (an edge shared by more "
             "than two triangles, or neighbours of opposite orientation)");
    Surface surface;
    pmp::polygon_soup_to_polygon_mesh(points, polygons, surface);

    HoleFilling report;
    report.area_before = pmp::area(surface);
    std::vector<Surface::Halfedge_index> borders;
    pmp::extract_boundary_cycles(surface, std::back_inserter(borders));
    for (const Surface::Halfedge_index border : borders) {
        std::vector<Surface::Face_index> patch;
        std::vector<Surface::Vertex_index> added;
        const bool faired = std::get<0>(pmp::triangulate_refine_and_fair_hole(
            surface, border, std::back_inserter(patch), std::back_inserter(added)));
        if (!faired)
            Fail(mesh, "the fairing of hole " + std::to_string(report.holes + 1) + " of " +
                           std::to_string(borders.size()) + " failed");
        ++report.holes;
        report.triangles_added += patch.size();
        for (const Surface::Face_index f : patch) report.area_added += pmp::face_area(f, surface);
    }
    if (report.holes == 0) return report;

    // Back to the project's mesh: Surface_mesh indices are dense (nothing was removed).
    mesh.vertices.clear();
    for (const Surface::Vertex_index v : surface.vertices()) {
        const Kernel::Point_3& p = surface.point(v);
        mesh.vertices.push_back({p.x(), p.y(), p.z()});
    }
    mesh.triangles.clear();
    for (const Surface::Face_index f : surface.faces()) {
        std::array<std::uint32_t, 3> t{};
        int k = 0;
        for (const Surface::Vertex_index v :
             CGAL::vertices_around_face(surface.halfedge(f), surface)) {
            if (k == 3) Fail(mesh, "a patch face is not a triangle");
            t[k++] = static_cast<std::uint32_t>(v.idx());
        }
        mesh.triangles.push_back(t);
    }
    return report;
}

}  // namespace sssval::scene
