#include "render/delta_lights.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>

#include "core/fresnel.h"
#include "mc/fresnel_boundary.h"
#include "mc/henyey_greenstein.h"

namespace sssval::render {
namespace {

using scene::Facing;
using Kind = scene::Light::Kind;

// Reflection chains (InScattered): continued with this probability per reflection, at most
// this long (a chain of 64 reflections is drawn with probability 2^-64: never).
constexpr double kContinue = 0.5;
constexpr int kMaxReflections = 64;

// Snell's law in the plane of incidence of a point light (docs/rendering.md#25-delta-lights):
// the light at height h_l above the plane, v at depth h_v below it, their feet D apart; the
// refraction point at r from the light's foot towards v's solves
//   f(r) = r / sqrt(r^2 + h_l^2) - eta (D - r) / sqrt((D - r)^2 + h_v^2) = 0,
// f increasing on [0, D] with f(0) <= 0 <= f(D): one root, found by Newton's method kept inside
// the bracket (bisection when a step would leave it). It stops when a step is below 1e-15 of
// D + h_l + h_v or f is within its own rounding (a few epsilon of its two terms, at most 1 and
// eta): below that the steps only follow rounding noise (v near the face, the root near D, took
// ~50 steps of bisection), and the root is then known to its conditioning, |f| / f'.
constexpr double kEpsilon = 2.220446049250313e-16;
double RefractionRadius(double h_l, double h_v, double d, double eta) {
    if (!(d > 0.0)) return 0.0;
    double lo = 0.0, hi = d;
    // Start where the straight line from the light to v meets the plane (exact at eta = 1).
    double r = d * h_l / (h_l + h_v);
    for (int iteration = 0; iteration < 200; ++iteration) {
        const double a = std::sqrt(r * r + h_l * h_l), b = std::sqrt((d - r) * (d - r) + h_v * h_v);
        const double f = r / a - eta * (d - r) / b;
        if (std::abs(f) <= 4.0 * kEpsilon * (1.0 + eta)) return r;
        if (f < 0.0)
            lo = r;
        else
            hi = r;
        const double slope = h_l * h_l / (a * a * a) + eta * h_v * h_v / (b * b * b);
        double next = r - f / slope;
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (std::abs(next - r) <= 1e-15 * (d + h_l + h_v) || hi - lo <= 1e-15 * d) return next;
        r = next;
    }
    return r;
}

// Whether the line through v along d (unit) passes within the plane's bounding sphere: the
// refraction point of a directional light lies on it.
template <class Plane>
bool LineNearSphere(const Vec3& v, const Vec3& d, const Plane& plane) {
    const Vec3 q = plane.centre - v;
    const double along = Dot(q, d);
    return Dot(q, q) - along * along <= plane.radius * plane.radius;
}

// Whether the segment between the feet of a point light and of v on the plane passes within
// the bounding sphere: the refraction point lies on it (docs/rendering.md#25-delta-lights).
template <class Plane>
bool SegmentNearSphere(const Vec3& light, const Vec3& v, const Plane& plane) {
    const Vec3 a = light - (Dot(plane.normal, light) - plane.offset) * plane.normal;
    const Vec3 b = v - (Dot(plane.normal, v) - plane.offset) * plane.normal;
    const Vec3 ab = b - a, q = plane.centre - a;
    const double length2 = Dot(ab, ab);
    const double s = length2 > 0.0 ? std::clamp(Dot(q, ab) / length2, 0.0, 1.0) : 0.0;
    const Vec3 nearest = q - s * ab;
    return Dot(nearest, nearest) <= plane.radius * plane.radius;
}

// Whether p lies in triangle t (barycentric coordinates of its projection, each >= -slack).
bool InTriangle(const scene::TriangleMesh& mesh, std::uint32_t t, const Vec3& p, double slack) {
    const auto& tri = mesh.triangles[t];
    const Vec3 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
    const Vec3 e1 = b - a, e2 = c - a, q = p - a;
    const double d11 = Dot(e1, e1), d12 = Dot(e1, e2), d22 = Dot(e2, e2);
    const double q1 = Dot(q, e1), q2 = Dot(q, e2);
    const double det = d11 * d22 - d12 * d12;
    const double s = (d22 * q1 - d12 * q2) / det, u = (d11 * q2 - d12 * q1) / det;
    return s >= -slack && u >= -slack && s + u <= 1.0 + slack;
}

// A plane's triangles with more than this many get a grid (InGroupTriangle).
constexpr std::size_t kGridTriangles = 8;

// Whether the 2-D triangle (a, b, c) comes within `margin` of the box [lo, hi] (per axis):
// separating axes of the box (its bounding box against the box grown by margin) and of the
// triangle's three edges (the grown box's nearest corner beyond an edge's outward side). The
// margin is far above the rounding of these few operations, so no cell the triangle reaches
// is missed.
bool TriangleNearBox(const std::array<double, 2> p[3], const std::array<double, 2>& lo,
                     const std::array<double, 2>& hi, double margin) {
    for (int k = 0; k < 2; ++k) {
        const double tmin = std::min({p[0][k], p[1][k], p[2][k]});
        const double tmax = std::max({p[0][k], p[1][k], p[2][k]});
        if (tmin > hi[k] + margin || tmax < lo[k] - margin) return false;
    }
    const double area =
        (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
    if (area == 0.0) return true;  // degenerate: keep it (the exact test decides)
    for (int e = 0; e < 3; ++e) {
        const auto& a = p[e];
        const auto& b = p[(e + 1) % 3];
        // Outward normal of edge a -> b for a triangle of this orientation.
        double nx = b[1] - a[1], ny = -(b[0] - a[0]);
        if (area < 0.0) nx = -nx, ny = -ny;
        const double length = std::hypot(nx, ny);
        if (!(length > 0.0)) continue;
        nx /= length;
        ny /= length;
        // The box corner least far along the normal.
        const double x = nx > 0.0 ? lo[0] : hi[0], y = ny > 0.0 ? lo[1] : hi[1];
        if (nx * (x - a[0]) + ny * (y - a[1]) > margin) return false;
    }
    return true;
}

}  // namespace

std::optional<RefractedBeam> RefractDirectional(const Vec3& w, const Vec3& n, double eta) {
    if (!(Dot(w, n) < 0.0)) return std::nullopt;
    // Entering: the interface normal points into the medium (mc/fresnel_boundary.h).
    const mc::FresnelEvent f = mc::EvaluateFresnel(w, -1.0 * n, 1.0, eta);
    if (!(f.reflectance < 1.0) || !(f.cos_t > 0.0)) return std::nullopt;
    RefractedBeam beam;
    beam.direction = Normalized(mc::RefractDirection(w, -1.0 * n, f));
    beam.cos_i = f.cos_i;
    beam.cos_t = f.cos_t;
    // The beam's cross-section grows by cos_t / cos_i on refraction: the power T_F E cos_i per
    // unit area of the face crosses cos_t of it perpendicularly.
    beam.spread = (1.0 - f.reflectance) * f.cos_i / f.cos_t;
    return beam;
}

std::optional<RefractedBeam> RefractPoint(const Vec3& light, const Vec3& v, const Vec3& n,
                                          double offset, double eta) {
    const double h_l = Dot(n, light) - offset, h_v = offset - Dot(n, v);
    if (!(h_l > 0.0) || !(h_v > 0.0)) return std::nullopt;
    const Vec3 light_foot = light - h_l * n;
    const Vec3 across = (v + h_v * n) - light_foot;
    const double d = Length(across);
    const double r = RefractionRadius(h_l, h_v, d, eta);
    RefractedBeam beam;
    beam.entry = d > 0.0 ? light_foot + (r / d) * across : light_foot;
    beam.outside = std::sqrt(r * r + h_l * h_l);
    beam.inside = std::sqrt((d - r) * (d - r) + h_v * h_v);
    beam.direction = (1.0 / beam.inside) * (v - beam.entry);
    beam.cos_i = h_l / beam.outside;
    beam.cos_t = h_v / beam.inside;
    const double reflectance = FresnelReflectance(beam.cos_i, 1.0 / eta);
    // The ray bundle about the normal through the light: radius r on the plane maps to radius
    // rho(r) = r + h_v tan theta_t(r) at v's depth, so a solid angle cos_i r dr dphi / l_o^2
    // leaves the light and crosses cos_t rho drho dphi at v. r / rho at rho = 0 is the paraxial
    // limit 1 / (1 + h_v / (eta h_l)).
    const double r_over_rho = d > 0.0 ? r / d : 1.0 / (1.0 + h_v / (eta * h_l));
    const double drho_dr = 1.0 + beam.inside * beam.cos_i * beam.cos_i /
                                     (eta * beam.outside * beam.cos_t * beam.cos_t);
    beam.spread = (1.0 - reflectance) * beam.cos_i * r_over_rho /
                  (beam.outside * beam.outside * beam.cos_t * drho_dr);
    return beam;
}

// A grid over a plane of many triangles, so that InGroupTriangle tests the few triangles near
// the point instead of all (a disc's cap has 128). scale: the scene's (EmbreeScene::SceneScale).
void DeltaLights::BuildGrid(Plane& p, const scene::TriangleMesh& mesh, double scale) {
    OrthonormalBasis(p.normal, p.axis_u, p.axis_w);
    std::vector<std::array<std::array<double, 2>, 3>> flat;
    double lo[2] = {kInfinity, kInfinity}, hi[2] = {-kInfinity, -kInfinity};
    for (std::uint32_t t : p.triangles) {
        std::array<std::array<double, 2>, 3> q;
        for (int k = 0; k < 3; ++k) {
            const Vec3& x = mesh.vertices[mesh.triangles[t][static_cast<std::size_t>(k)]];
            q[static_cast<std::size_t>(k)] = {Dot(x, p.axis_u), Dot(x, p.axis_w)};
            for (int a = 0; a < 2; ++a) {
                lo[a] = std::min(lo[a], q[static_cast<std::size_t>(k)][a]);
                hi[a] = std::max(hi[a], q[static_cast<std::size_t>(k)][a]);
            }
        }
        flat.push_back(q);
    }
    const double extent = std::max(hi[0] - lo[0], hi[1] - lo[1]);
    // A point the exact test accepts lies within its slack (1e-9 of a triangle's
    // size) of the triangle, and its projection within rounding of that: a margin
    // of 1e-7 of the plane's extent covers both (and 1e-12 of the scene for a tiny
    // plane).
    p.margin = 1e-7 * extent + 1e-12 * scale;
    p.cells = std::clamp(
        static_cast<int>(std::ceil(2.0 * std::sqrt(static_cast<double>(p.triangles.size())))), 1,
        64);
    p.min_u = lo[0];
    p.min_w = lo[1];
    p.cell = std::max(extent, 1e-300) / p.cells;
    std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(p.cells) *
                                                  static_cast<std::size_t>(p.cells));
    for (int cu = 0; cu < p.cells; ++cu)
        for (int cw = 0; cw < p.cells; ++cw) {
            const std::array<double, 2> box_lo = {p.min_u + cu * p.cell, p.min_w + cw * p.cell};
            const std::array<double, 2> box_hi = {box_lo[0] + p.cell, box_lo[1] + p.cell};
            for (std::size_t t = 0; t < flat.size(); ++t)
                if (TriangleNearBox(flat[t].data(), box_lo, box_hi, p.margin))
                    cells[static_cast<std::size_t>(cu * p.cells + cw)].push_back(p.triangles[t]);
        }
    p.cell_start.push_back(0);
    for (const auto& c : cells) {
        p.cell_triangles.insert(p.cell_triangles.end(), c.begin(), c.end());
        p.cell_start.push_back(static_cast<std::uint32_t>(p.cell_triangles.size()));
    }
}

DeltaLights::DeltaLights(const RenderScene& scene, std::optional<bool> planar_lights,
                         bool shortcuts)
    : scene_(scene) {
    for (const scene::Light& l : scene.Scene().lights)
        if (l.IsDelta()) {
            lights_.push_back(l);
            cones_.push_back(scene::SpotCone::Of(l));
        }
    for (int i = 0; planar_lights.value_or(true) && i < scene.Lights().Count(); ++i)
        if (scene.Lights().IsPlanar(i)) planar_.push_back(i);
    if (Empty()) return;
    const scene::EmbreeScene& surfaces = scene.Surfaces();
    objects_.resize(static_cast<std::size_t>(surfaces.Objects()));
    const double scale = surfaces.SceneScale();
    for (int i = 0; i < surfaces.Objects(); ++i) {
        if (!scene.IsTranslucent(i)) continue;
        ObjectPlanes& planes = objects_[static_cast<std::size_t>(i)];
        const scene::TriangleMesh& mesh = surfaces.Mesh(i);
        // Coplanar faces share one plane (and so one refracted direction per directional
        // light). The key rounds the plane at 1e-9; a plane split in two by the rounding is
        // still counted once per face, since a contribution needs the exit face to be in the
        // plane (InScattered).
        std::map<std::array<long long, 4>, std::uint32_t> index;
        planes.plane_of.resize(mesh.triangles.size());
        for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
            const Vec3& n = surfaces.Normal(i, t);
            const double offset = Dot(n, mesh.vertices[mesh.triangles[t][0]]);
            const std::array<long long, 4> key = {std::llround(n.x * 1e9), std::llround(n.y * 1e9),
                                                  std::llround(n.z * 1e9),
                                                  std::llround(offset / scale * 1e9)};
            const auto [it, fresh] =
                index.emplace(key, static_cast<std::uint32_t>(planes.planes.size()));
            if (fresh) {
                Plane plane;
                plane.normal = n;
                plane.offset = offset;
                planes.planes.push_back(plane);
            }
            planes.planes[it->second].triangles.push_back(t);
            planes.plane_of[t] = it->second;
        }
        for (Plane& p : planes.planes) {
            Vec3 sum{0.0, 0.0, 0.0};
            for (std::uint32_t t : p.triangles)
                for (std::uint32_t k : mesh.triangles[t]) sum = sum + mesh.vertices[k];
            p.centre = (1.0 / (3.0 * static_cast<double>(p.triangles.size()))) * sum;
            for (std::uint32_t t : p.triangles)
                for (std::uint32_t k : mesh.triangles[t])
                    p.radius = std::max(p.radius, Length(mesh.vertices[k] - p.centre));
            p.radius = p.radius * (1.0 + 1e-9) + 1e-12 * scale;
        }
        // Convexity costs planes x vertices: tested up to 1e8 (a mesh beyond it is treated as
        // not convex, which is only slower).
        if (static_cast<double>(planes.planes.size()) * static_cast<double>(mesh.vertices.size()) <=
            1e8) {
            planes.convex = true;
            for (const Plane& p : planes.planes)
                for (const Vec3& x : mesh.vertices)
                    if (Dot(p.normal, x) - p.offset > 1e-9 * scale) planes.convex = false;
        }
        alone_ = surfaces.Objects() == 1 && planes.convex;
        const double eta = scene.Scene().objects[static_cast<std::size_t>(i)].translucent->Eta();
        planes.beams.resize(lights_.size());
        for (std::size_t l = 0; l < lights_.size(); ++l) {
            if (lights_[l].kind != Kind::kDirectional) continue;
            for (const Plane& p : planes.planes)
                planes.beams[l].push_back(RefractDirectional(lights_[l].direction, p.normal, eta));
        }
        // The planes each light can reach (docs/rendering.md#26-area-lights-from-inside): a
        // light whose every point lies on a plane's inner side gives no beam through it
        // (RefractPoint needs h_l > 0; a directional light a beam), so the construction skips
        // it without a change to any sum.
        const auto count = static_cast<std::uint32_t>(planes.planes.size());
        planes.lit.resize(lights_.size());
        for (std::size_t l = 0; l < lights_.size(); ++l)
            for (std::uint32_t k = 0; k < count; ++k) {
                const Plane& p = planes.planes[k];
                const bool reaches = lights_[l].kind == Kind::kDirectional
                                         ? planes.beams[l][k].has_value()
                                         // The same expression as RefractPoint's h_l.
                                         : Dot(p.normal, lights_[l].position) - p.offset > 0.0;
                if (reaches || !shortcuts) planes.lit[l].push_back(k);
            }
        planes.planar_lit.resize(planar_.size());
        for (std::size_t j = 0; j < planar_.size(); ++j)
            for (std::uint32_t k = 0; k < count; ++k) {
                const Plane& p = planes.planes[k];
                // A sampled point y is the light's corner or centre plus at most its extent,
                // rounded within ~1e-15 of those magnitudes: n . y - offset stays below 0
                // when the support is below the offset by 1e-9 of them.
                const double high = scene.Lights().Support(planar_[j], p.normal);
                const double low = -scene.Lights().Support(planar_[j], -1.0 * p.normal);
                const double margin =
                    1e-9 * (std::abs(high) + std::abs(low) + std::abs(p.offset)) + 1e-300;
                if (high - p.offset > -margin || !shortcuts) planes.planar_lit[j].push_back(k);
            }
        if (!shortcuts) continue;
        for (Plane& p : planes.planes)
            if (p.triangles.size() > kGridTriangles) BuildGrid(p, mesh, scale);
    }
    // By default the quad and disc lights are reached from inside only where the planes they
    // can lie above are few (kAutoInsidePlanes): each costs a construction per event.
    if (!planar_lights.has_value()) {
        bool few = true;
        for (const ObjectPlanes& o : objects_)
            for (const auto& lit : o.planar_lit) few = few && lit.size() <= kAutoInsidePlanes;
        if (!few) {
            planar_.clear();
            for (ObjectPlanes& o : objects_) o.planar_lit.clear();
        }
    }
}

// Whether p (on the plane) lies in one of the plane's triangles. With the exit query to follow
// (an object that is not convex), a relative slack of 1e-9 so that an edge is never missed: the
// query decides. Without it (convex), none, so that no point counts in two planes.
bool DeltaLights::InGroupTriangle(int object, const Plane& plane, const Vec3& p) const {
    const scene::TriangleMesh& mesh = scene_.Surfaces().Mesh(object);
    const double slack = objects_[static_cast<std::size_t>(object)].convex ? 0.0 : 1e-9;
    if (plane.cells == 0) {
        for (std::uint32_t t : plane.triangles)
            if (InTriangle(mesh, t, p, slack)) return true;
        return false;
    }
    // The grid's cell of p (clamped: a point the exact test accepts lies within the margin of
    // its triangle, which reaches within the margin of the clamped cell). The answer is the
    // same as over every triangle: it does not depend on the order, and the cell lists every
    // triangle that can accept p.
    auto cell_of = [&](double x, double min) {
        const double f = std::floor((x - min) / plane.cell);
        if (!(f > 0.0)) return 0;  // (and NaN)
        return f < plane.cells - 1 ? static_cast<int>(f) : plane.cells - 1;
    };
    const int cu = cell_of(Dot(p, plane.axis_u), plane.min_u);
    const int cw = cell_of(Dot(p, plane.axis_w), plane.min_w);
    const auto c = static_cast<std::size_t>(cu * plane.cells + cw);
    for (std::uint32_t i = plane.cell_start[c]; i < plane.cell_start[c + 1]; ++i)
        if (InTriangle(mesh, plane.cell_triangles[i], p, slack)) return true;
    return false;
}

void DeltaLights::Add(int object, const Plane& plane, std::uint32_t plane_index,
                      const RefractedBeam& beam, const Vec3& v, const Vec3& incident,
                      const scene::Light& light, const scene::SpotCone& cone, bool area,
                      const Vec3& to_light, double light_distance, scene::Rgb out[2],
                      std::uint64_t& rays) const {
    // A point of an area light emits I = L A cos theta_y from its side only (section 2.6); a
    // spot I c(w) in the direction w from the light to the entry point (exactly I for a point
    // light, c = 1: docs/rendering.md#spot-lights).
    const double cos_y = (area ? -Dot(light.normal, to_light) : 1.0) * cone.Factor(-1.0 * to_light);
    if (!(cos_y > 0.0)) return;
    const scene::Rgb& power = light.kind == Kind::kDirectional ? light.irradiance : light.intensity;
    const TranslucentObject& translucent = *scene_.Translucent(object);
    // The segment from v back along the beam must leave the object first through this plane
    // (InGroupTriangle has found x in one of its triangles: for a convex object that suffices).
    double inside = beam.inside;
    if (!objects_[static_cast<std::size_t>(object)].convex) {
        ++rays;
        const scene::SurfaceHit exit = translucent.mesh->Scene().Intersect(
            v, -1.0 * beam.direction, kInfinity, Facing::kLeaving);
        if (!exit.Found() ||
            objects_[static_cast<std::size_t>(object)].plane_of[exit.triangle] != plane_index)
            return;
        inside = exit.distance;
    }
    const Vec3 x = v - inside * beam.direction;
    if (!alone_) {
        ++rays;
        if (scene_.Surfaces().Occluded(x, to_light, light_distance, Facing::kAny, plane.normal))
            return;
    }
    // An area light between shadows it (emitters are opaque: RenderScene::Occluded).
    if (scene_.Lights().Intersect(x, to_light, light_distance)) return;
    const double eta = scene_.Scene().objects[static_cast<std::size_t>(object)].translucent->Eta();
    scene::Rgb& sum = out[scene_.Camera().IsFront(x, plane.normal) ? 0 : 1];
    for (std::size_t c = 0; c < 3; ++c) {
        if (!(power[c] > 0.0)) continue;
        const mc::KernelMedium& medium = translucent.channels[c].MediumOf(0);
        const double phase =
            mc::HenyeyGreensteinPdf(medium.g, Dot(beam.direction, -1.0 * incident)) /
            (2.0 * std::numbers::pi);
        sum[c] += power[c] * cos_y * beam.spread * std::exp(-medium.sigma_t * inside) * phase /
                  (eta * eta);
    }
}

namespace {

bool AnyPositive(const scene::Rgb& x) {
    return x[0] > 0.0 || x[1] > 0.0 || x[2] > 0.0;
}

}  // namespace

void DeltaLights::AddDirect(int object, const std::vector<scene::Light>& lights,
                            const std::vector<scene::SpotCone>* cones, bool area,
                            const std::vector<std::vector<std::uint32_t>>& lit, const Vec3& v,
                            const Vec3& incident, scene::Rgb out[2], std::uint64_t& rays) const {
    const ObjectPlanes& planes = objects_[static_cast<std::size_t>(object)];
    const double eta = scene_.Scene().objects[static_cast<std::size_t>(object)].translucent->Eta();
    const scene::SpotCone point = scene::SpotCone::Point();
    for (std::size_t l = 0; l < lights.size(); ++l) {
        const scene::Light& light = lights[l];
        const scene::SpotCone& cone = cones ? (*cones)[l] : point;
        for (const std::uint32_t k : lit[l]) {
            const Plane& plane = planes.planes[k];
            if (light.kind == Kind::kDirectional) {
                if (!AnyPositive(light.irradiance) || !planes.beams[l][k]) continue;
                RefractedBeam beam = *planes.beams[l][k];
                const double h_v = plane.offset - Dot(plane.normal, v);
                if (!(h_v > 0.0) || !LineNearSphere(v, beam.direction, plane)) continue;
                beam.inside = h_v / -Dot(plane.normal, beam.direction);
                beam.entry = v - beam.inside * beam.direction;
                if (!InGroupTriangle(object, plane, beam.entry)) continue;
                Add(object, plane, k, beam, v, incident, light, cone, false, -1.0 * light.direction,
                    kInfinity, out, rays);
            } else {
                if (!AnyPositive(light.intensity) || !SegmentNearSphere(light.position, v, plane))
                    continue;
                const auto beam = RefractPoint(light.position, v, plane.normal, plane.offset, eta);
                if (!beam || !InGroupTriangle(object, plane, beam->entry)) continue;
                Add(object, plane, k, *beam, v, incident, light, cone, area,
                    (1.0 / beam->outside) * (light.position - beam->entry),
                    beam->outside * (1.0 - 1e-9), out, rays);
            }
        }
    }
}

void DeltaLights::InScattered(int object, const Vec3& v, const Vec3& incident, scene::Rgb out[2],
                              mc::PhotonRng& rng, std::uint64_t& rays) const {
    out[0] = out[1] = scene::Rgb{0.0, 0.0, 0.0};
    if (Empty()) return;
    // One point on every quad and disc light, uniform in its area, as a point light of
    // intensity L A (times cos theta_y, applied in Add)
    // (docs/rendering.md#26-area-lights-from-inside).
    std::vector<scene::Light> points;
    points.reserve(planar_.size());
    for (const int i : planar_) {
        const double u1 = rng.Uniform(), u2 = rng.Uniform();
        const EmitterPoint e = scene_.Lights().SamplePoint(i, u1, u2);
        scene::Light point;
        point.kind = Kind::kPoint;
        point.position = e.position;
        point.normal = e.normal;
        for (std::size_t c = 0; c < 3; ++c) point.intensity[c] = e.radiance[c] * e.area;
        points.push_back(point);
    }
    const ObjectPlanes& planes = objects_[static_cast<std::size_t>(object)];
    AddDirect(object, lights_, &cones_, false, planes.lit, v, incident, out, rays);
    AddDirect(object, points, nullptr, true, planes.planar_lit, v, incident, out, rays);
    // Light reflected inside before it reaches v: chains of k >= 1 specular reflections, the
    // planes B_k (nearest v), ..., B_1 drawn backwards from v, each uniformly among the P planes,
    // and the chain continued with probability kContinue: a chain has probability
    // (kContinue / P)^k and weight its inverse, so that the sum over all chains is estimated
    // without bias (docs/rendering.md#25-delta-lights). Unfolded, the light path to v is the
    // straight refraction to v's mirror image in B_k, ..., B_1: the direct construction applies.
    const double count = static_cast<double>(planes.planes.size());
    std::vector<std::uint32_t> chain;
    Vec3 image = v;
    double weight = 1.0;
    for (int depth = 1; depth <= kMaxReflections; ++depth) {
        if (!(rng.Uniform() < kContinue)) break;
        const auto b = std::min(static_cast<std::uint32_t>(rng.Uniform() * count),
                                static_cast<std::uint32_t>(planes.planes.size() - 1));
        const Plane& plane = planes.planes[b];
        weight *= count / kContinue;
        image = image - (2.0 * (Dot(plane.normal, image) - plane.offset)) * plane.normal;
        chain.push_back(b);
        AddChain(object, lights_, &cones_, false, planes.lit, image, chain, weight, incident, out,
                 rays);
        AddChain(object, points, nullptr, true, planes.planar_lit, image, chain, weight, incident,
                 out, rays);
    }
}

void DeltaLights::AddChain(int object, const std::vector<scene::Light>& lights,
                           const std::vector<scene::SpotCone>* cones, bool area,
                           const std::vector<std::vector<std::uint32_t>>& lit, const Vec3& image,
                           const std::vector<std::uint32_t>& chain, double weight,
                           const Vec3& incident, scene::Rgb out[2], std::uint64_t& rays) const {
    const ObjectPlanes& planes = objects_[static_cast<std::size_t>(object)];
    const TranslucentObject& translucent = *scene_.Translucent(object);
    const double eta = scene_.Scene().objects[static_cast<std::size_t>(object)].translucent->Eta();
    const scene::SpotCone point = scene::SpotCone::Point();
    for (std::size_t l = 0; l < lights.size(); ++l) {
        const scene::Light& light = lights[l];
        const scene::SpotCone& cone = cones ? (*cones)[l] : point;
        const bool directional = light.kind == Kind::kDirectional;
        const scene::Rgb& power = directional ? light.irradiance : light.intensity;
        if (!AnyPositive(power)) continue;
        for (const std::uint32_t k : lit[l]) {
            const Plane& entry = planes.planes[k];
            // The straight refraction through the entry plane to the image.
            std::optional<RefractedBeam> beam;
            if (directional) {
                if (!planes.beams[l][k]) continue;
                const double h = entry.offset - Dot(entry.normal, image);
                if (!(h > 0.0) || !LineNearSphere(image, planes.beams[l][k]->direction, entry))
                    continue;
                beam = planes.beams[l][k];
                beam->inside = h / -Dot(entry.normal, beam->direction);
                beam->entry = image - beam->inside * beam->direction;
            } else {
                if (!SegmentNearSphere(light.position, image, entry)) continue;
                beam = RefractPoint(light.position, image, entry.normal, entry.offset, eta);
                if (!beam) continue;
            }
            if (!InGroupTriangle(object, entry, beam->entry)) continue;
            // Folded back: from the entry point, reflect at B_1, ..., B_k, each point on a face
            // of its plane and reached inside the object, then straight on to v.
            Vec3 p = beam->entry, d = beam->direction;
            double remaining = beam->inside, reflectance = 1.0;
            bool valid = true;
            for (std::size_t j = chain.size(); j-- > 0 && valid;) {
                const Plane& mirror = planes.planes[chain[j]];
                const double toward = Dot(mirror.normal, d);
                const double s =
                    toward > 0.0 ? (mirror.offset - Dot(mirror.normal, p)) / toward : -1.0;
                if (!(s > 0.0 && s < remaining)) {
                    valid = false;
                    break;
                }
                const Vec3 q = p + s * d;
                if (!InGroupTriangle(object, mirror, q)) {
                    valid = false;
                    break;
                }
                if (!planes.convex) {
                    ++rays;
                    const scene::SurfaceHit hit =
                        translucent.mesh->Scene().Intersect(p, d, kInfinity, Facing::kLeaving);
                    if (!hit.Found() || planes.plane_of[hit.triangle] != chain[j]) {
                        valid = false;
                        break;
                    }
                }
                const mc::FresnelEvent f = mc::EvaluateFresnel(d, mirror.normal, eta, 1.0);
                reflectance *= f.reflectance;
                d = mc::ReflectDirection(d, mirror.normal, f.cos_i);
                remaining -= s;
                p = q;
            }
            if (!valid || !(reflectance > 0.0)) continue;
            if (!planes.convex) {
                ++rays;
                const scene::SurfaceHit hit =
                    translucent.mesh->Scene().Intersect(p, d, remaining, Facing::kLeaving);
                if (hit.Found()) continue;  // the last leg leaves the object before v
            }
            const Vec3 to_light = directional
                                      ? -1.0 * light.direction
                                      : (1.0 / beam->outside) * (light.position - beam->entry);
            const double distance = directional ? kInfinity : beam->outside * (1.0 - 1e-9);
            // As in Add: an area light's cos theta_y, a spot's cone factor, area lights shadow.
            const double cos_y =
                (area ? -Dot(light.normal, to_light) : 1.0) * cone.Factor(-1.0 * to_light);
            if (!(cos_y > 0.0)) continue;
            if (!alone_) {
                ++rays;
                if (scene_.Surfaces().Occluded(beam->entry, to_light, distance, Facing::kAny,
                                               entry.normal))
                    continue;
            }
            if (scene_.Lights().Intersect(beam->entry, to_light, distance)) continue;
            scene::Rgb& sum = out[scene_.Camera().IsFront(beam->entry, entry.normal) ? 0 : 1];
            for (std::size_t c = 0; c < 3; ++c) {
                if (!(power[c] > 0.0)) continue;
                const mc::KernelMedium& medium = translucent.channels[c].MediumOf(0);
                const double phase = mc::HenyeyGreensteinPdf(medium.g, Dot(d, -1.0 * incident)) /
                                     (2.0 * std::numbers::pi);
                sum[c] += weight * power[c] * cos_y * beam->spread * reflectance *
                          std::exp(-medium.sigma_t * beam->inside) * phase / (eta * eta);
            }
        }
    }
}

scene::Rgb DeltaLights::LambertIrradiance(const Vec3& x, const Vec3& n, std::uint64_t& rays) const {
    scene::Rgb sum{0.0, 0.0, 0.0};
    for (std::size_t l = 0; l < lights_.size(); ++l) {
        const scene::Light& light = lights_[l];
        if (light.kind == Kind::kDirectional) {
            const double cos_x = -Dot(light.direction, n);
            if (!(cos_x > 0.0) || !AnyPositive(light.irradiance)) continue;
            if (!scene_.Occluded(x, -1.0 * light.direction, kInfinity, n, rays))
                for (std::size_t c = 0; c < 3; ++c)
                    if (light.irradiance[c] > 0.0) sum[c] += light.irradiance[c] * cos_x;
        } else {
            const Vec3 to = light.position - x;
            const double distance = Length(to);
            const Vec3 w = (1.0 / distance) * to;
            // A spot's cone factor of the direction from the light to x (1 for a point light).
            const double cos_x = Dot(w, n) * cones_[l].Factor(-1.0 * w);
            if (!(cos_x > 0.0) || !AnyPositive(light.intensity)) continue;
            if (!scene_.Occluded(x, w, distance * (1.0 - 1e-9), n, rays))
                for (std::size_t c = 0; c < 3; ++c)
                    if (light.intensity[c] > 0.0)
                        sum[c] += light.intensity[c] * cos_x / (distance * distance);
        }
    }
    return sum;
}

}  // namespace sssval::render
