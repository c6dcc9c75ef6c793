#include "scene/procedural.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/errors.h"
#include "core/format.h"
#include "scene/hole_filling.h"
#include "scene/mesh_file.h"

namespace sssval::scene {

namespace {

using Index = std::uint32_t;

void RequirePositive(const char* field, double v) {
    if (!std::isfinite(v) || !(v > 0.0)) RejectValue(field, v, "must be finite and > 0");
}

int Resolution(const Shape& shape, const ResolutionLimits& limits) {
    const int n = shape.resolution == 0 ? limits.fallback : shape.resolution;
    if (n < limits.lowest || n > limits.highest)
        throw BadInput("shape.resolution = " + std::to_string(shape.resolution) +
                       ": must be 0 (default) or in [" + std::to_string(limits.lowest) + ", " +
                       std::to_string(limits.highest) + "]");
    return n;
}

// Makes every triangle counter-clockwise seen from outside, `outward(centroid)` being a
// direction pointing out of the shape near that triangle (the shapes below know it exactly).
void OrientOutward(TriangleMesh& mesh, const std::function<Vec3(const Vec3&)>& outward) {
    for (auto& t : mesh.triangles) {
        const Vec3& a = mesh.vertices[t[0]];
        const Vec3& b = mesh.vertices[t[1]];
        const Vec3& c = mesh.vertices[t[2]];
        const Vec3 centroid = (1.0 / 3.0) * (a + b + c);
        if (Dot(Cross(b - a, c - a), outward(centroid)) < 0.0) std::swap(t[1], t[2]);
    }
}

// Convex shapes centred on the origin: the centroid of a face points outward.
Vec3 FromOrigin(const Vec3& p) {
    return p;
}

// Icosahedron [Kahler, "Creating an icosphere mesh in code", 2009]: 12 vertices
// (0, +-1, +-phi) and cyclic permutations, 20 faces.
TriangleMesh Sphere(double radius, int n) {
    const double t = std::numbers::phi;
    const std::array<Vec3, 12> corner{{{-1, t, 0},
                                       {1, t, 0},
                                       {-1, -t, 0},
                                       {1, -t, 0},
                                       {0, -1, t},
                                       {0, 1, t},
                                       {0, -1, -t},
                                       {0, 1, -t},
                                       {t, 0, -1},
                                       {t, 0, 1},
                                       {-t, 0, -1},
                                       {-t, 0, 1}}};
    const std::array<std::array<int, 3>, 20> faces{
        {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
         {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
         {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}}};
    TriangleMesh mesh;
    // A grid point of a face is a weighted sum of corners (weights summing to n); keyed by its
    // (corner, weight) pairs in corner order, the point on an edge or a corner shared by two
    // faces is one vertex, computed once from the same canonical sum.
    std::map<std::array<int, 3>, Index> vertex_of;
    auto vertex = [&](const std::array<int, 3>& face, const std::array<int, 3>& weight) {
        std::array<std::pair<int, int>, 3> terms{
            {{face[0], weight[0]}, {face[1], weight[1]}, {face[2], weight[2]}}};
        std::sort(terms.begin(), terms.end());
        std::array<int, 3> key{-1, -1, -1};
        Vec3 sum;
        int k = 0;
        for (const auto& [c, w] : terms) {
            if (w == 0) continue;
            key[static_cast<std::size_t>(k++)] = c * (n + 1) + w;
            sum = sum + static_cast<double>(w) * corner[static_cast<std::size_t>(c)];
        }
        const auto [it, inserted] = vertex_of.try_emplace(key, Index{0});
        if (inserted) {
            it->second = static_cast<Index>(mesh.vertices.size());
            mesh.vertices.push_back(radius * Normalized(sum));
        }
        return it->second;
    };
    for (const auto& f : faces) {
        // Point (i, j) = ((n - i - j) A + i B + j C) / n.
        auto at = [&](int i, int j) { return vertex(f, {n - i - j, i, j}); };
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i + j < n; ++i) {
                mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
                if (i + j + 1 < n)
                    mesh.triangles.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
            }
        }
    }
    OrientOutward(mesh, FromOrigin);
    return mesh;
}

TriangleMesh Box(const Vec3& size) {
    TriangleMesh mesh;
    const Vec3 h = 0.5 * size;
    for (int k = 0; k < 8; ++k)  // bit 0: x, bit 1: y, bit 2: z
        mesh.vertices.push_back({k & 1 ? h.x : -h.x, k & 2 ? h.y : -h.y, k & 4 ? h.z : -h.z});
    // Two triangles per face, the face given by its four corners in cyclic order.
    const std::array<std::array<Index, 4>, 6> quads{{{0, 2, 6, 4},    // -x
                                                     {1, 5, 7, 3},    // +x
                                                     {0, 4, 5, 1},    // -y
                                                     {2, 3, 7, 6},    // +y
                                                     {0, 1, 3, 2},    // -z
                                                     {4, 6, 7, 5}}};  // +z
    for (const auto& q : quads) {
        mesh.triangles.push_back({q[0], q[1], q[2]});
        mesh.triangles.push_back({q[0], q[2], q[3]});
    }
    OrientOutward(mesh, FromOrigin);
    return mesh;
}

TriangleMesh Cylinder(double radius, double height, int n) {
    TriangleMesh mesh;
    const double half = 0.5 * height;
    for (int side = 0; side < 2; ++side) {  // ring k of the bottom (side 0) is vertex k
        const double y = side ? half : -half;
        for (int k = 0; k < n; ++k) {
            const double phi = 2.0 * std::numbers::pi * k / n;
            mesh.vertices.push_back({radius * std::cos(phi), y, radius * std::sin(phi)});
        }
    }
    const Index bottom = static_cast<Index>(mesh.vertices.size());
    mesh.vertices.push_back({0.0, -half, 0.0});
    const Index top = bottom + 1;
    mesh.vertices.push_back({0.0, half, 0.0});
    const Index m = static_cast<Index>(n);
    for (Index k = 0; k < m; ++k) {
        const Index next = (k + 1) % m;
        mesh.triangles.push_back({k, next, m + next});
        mesh.triangles.push_back({k, m + next, m + k});
        mesh.triangles.push_back({bottom, next, k});
        mesh.triangles.push_back({top, m + k, m + next});
    }
    OrientOutward(mesh, FromOrigin);
    return mesh;
}

TriangleMesh Torus(double major, double minor, int n) {
    TriangleMesh mesh;
    const int m = n / 2;  // segments around the tube
    // Vertex (i, j): angle u_i around y, angle v_j around the tube.
    for (int i = 0; i < n; ++i) {
        const double u = 2.0 * std::numbers::pi * i / n;
        for (int j = 0; j < m; ++j) {
            const double v = 2.0 * std::numbers::pi * j / m;
            const double ring = major + minor * std::cos(v);
            mesh.vertices.push_back({ring * std::cos(u), minor * std::sin(v), ring * std::sin(u)});
        }
    }
    auto at = [&](int i, int j) { return static_cast<Index>((i % n) * m + (j % m)); };
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < m; ++j) {
            mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    }
    // Outward from the tube's centre circle: p minus its nearest point on the circle.
    OrientOutward(mesh, [major](const Vec3& p) {
        const double rho = std::hypot(p.x, p.z);
        return Vec3{p.x - major * p.x / rho, p.y, p.z - major * p.z / rho};
    });
    return mesh;
}

void ValidateTransform(const Transform& t) {
    const std::array<std::pair<const char*, double>, 9> fields{
        {{"transform.scale.x", t.scale.x},
         {"transform.scale.y", t.scale.y},
         {"transform.scale.z", t.scale.z},
         {"transform.rotate.x", t.rotate_deg.x},
         {"transform.rotate.y", t.rotate_deg.y},
         {"transform.rotate.z", t.rotate_deg.z},
         {"transform.translate.x", t.translate.x},
         {"transform.translate.y", t.translate.y},
         {"transform.translate.z", t.translate.z}}};
    for (std::size_t k = 0; k < fields.size(); ++k) {
        const auto& [name, v] = fields[k];
        if (!std::isfinite(v)) RejectValue(name, v, "must be finite");
        if (k < 3 && v == 0.0) RejectValue(name, v, "must be nonzero");
    }
}

}  // namespace

Vec3 ApplyTransform(const Transform& t, const Vec3& p) {
    Vec3 q{t.scale.x * p.x, t.scale.y * p.y, t.scale.z * p.z};
    const double to_rad = std::numbers::pi / 180.0;
    {  // about x
        const double c = std::cos(t.rotate_deg.x * to_rad), s = std::sin(t.rotate_deg.x * to_rad);
        q = {q.x, c * q.y - s * q.z, s * q.y + c * q.z};
    }
    {  // about y
        const double c = std::cos(t.rotate_deg.y * to_rad), s = std::sin(t.rotate_deg.y * to_rad);
        q = {c * q.x + s * q.z, q.y, -s * q.x + c * q.z};
    }
    {  // about z
        const double c = std::cos(t.rotate_deg.z * to_rad), s = std::sin(t.rotate_deg.z * to_rad);
        q = {c * q.x - s * q.y, s * q.x + c * q.y, q.z};
    }
    return q + t.translate;
}

namespace {

/// A mesh file's mesh in its own coordinates, its holes closed when the shape asks.
TriangleMesh ReadMeshShape(const Shape& shape) {
    TriangleMesh mesh = LoadMeshFile(shape.path);
    if (shape.close_holes) {
        const HoleFilling filled = CloseHoles(mesh);
        if (filled.holes > 0)
            mesh.repair = "closed " + std::to_string(filled.holes) + " hole" +
                          (filled.holes == 1 ? "" : "s") + ": " +
                          std::to_string(filled.triangles_added) + " triangles, " +
                          FormatSignificant(filled.area_added, 4) + " mm^2 added to " +
                          FormatSignificant(filled.area_before, 6) + " mm^2";
    }
    return mesh;
}

}  // namespace

const ResolutionLimits* ResolutionLimitsOf(Shape::Kind kind) {
    switch (kind) {
        case Shape::Kind::kSphere:
            return &kSphereResolution;
        case Shape::Kind::kCylinder:
        case Shape::Kind::kDisc:
            return &kCylinderResolution;
        case Shape::Kind::kTorus:
            return &kTorusResolution;
        case Shape::Kind::kBox:
        case Shape::Kind::kMeshFile:
            return nullptr;
    }
    return nullptr;
}

std::vector<std::string> LoadMeshFiles(Scene& scene) {
    std::vector<std::string> repairs;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        Shape& shape = scene.objects[i].shape;
        if (shape.kind != Shape::Kind::kMeshFile || shape.mesh) continue;
        const std::string label =
            "objects[" + std::to_string(i) + "] '" + scene.objects[i].name + "': ";
        try {
            shape.mesh = std::make_shared<const TriangleMesh>(ReadMeshShape(shape));
        } catch (const BadInput& e) {
            throw BadInput(label + e.what());
        }
        if (shape.close_holes)
            repairs.push_back(label + (shape.mesh->repair.empty()
                                           ? "close_holes: the mesh has no hole"
                                           : shape.mesh->repair));
    }
    return repairs;
}

TriangleMesh BuildShape(const Shape& shape, const Transform& transform) {
    ValidateTransform(transform);
    TriangleMesh mesh;
    switch (shape.kind) {
        case Shape::Kind::kMeshFile:
            mesh = shape.mesh ? *shape.mesh : ReadMeshShape(shape);
            break;
        case Shape::Kind::kSphere:
            RequirePositive("shape.radius", shape.radius);
            mesh = Sphere(shape.radius, Resolution(shape, kSphereResolution));
            mesh.name = "sphere";
            break;
        case Shape::Kind::kBox:
            RequirePositive("shape.size.x", shape.size.x);
            RequirePositive("shape.size.y", shape.size.y);
            RequirePositive("shape.size.z", shape.size.z);
            mesh = Box(shape.size);
            mesh.name = "box";
            break;
        case Shape::Kind::kCylinder:
        case Shape::Kind::kDisc:
            RequirePositive("shape.radius", shape.radius);
            RequirePositive("shape.height", shape.height);
            mesh = Cylinder(shape.radius, shape.height, Resolution(shape, kCylinderResolution));
            mesh.name = shape.kind == Shape::Kind::kDisc ? "disc" : "cylinder";
            break;
        case Shape::Kind::kTorus:
            RequirePositive("shape.radius", shape.radius);
            RequirePositive("shape.minor_radius", shape.minor_radius);
            if (!(shape.minor_radius < shape.radius))
                RejectValue("shape.minor_radius", shape.minor_radius,
                            "must be < shape.radius (" + FormatSignificant(shape.radius, 17) + ")");
            mesh = Torus(shape.radius, shape.minor_radius, Resolution(shape, kTorusResolution));
            mesh.name = "torus";
            break;
    }
    for (Vec3& v : mesh.vertices) v = ApplyTransform(transform, v);
    // A mirror turns counter-clockwise into clockwise: restore the outward winding.
    if (transform.scale.x * transform.scale.y * transform.scale.z < 0.0)
        for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
    return mesh;
}

}  // namespace sssval::scene
