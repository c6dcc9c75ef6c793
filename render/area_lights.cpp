#include "render/area_lights.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/optical_params.h"
#include "render/sampling.h"

namespace sssval::render {
namespace {

constexpr double kPi = std::numbers::pi;

// The nearest root t in (0, max) of |o + t d - c| = r, robust form (Numerical Recipes 5.6).
std::optional<double> SphereDistance(const Vec3& o, const Vec3& d, const Vec3& c, double r,
                                     double max_distance) {
    const Vec3 oc = o - c;
    const double b = Dot(oc, d);
    const double cc = Dot(oc, oc) - r * r;
    const double disc = b * b - cc;
    if (disc < 0.0) return std::nullopt;
    const double q = -(b + std::copysign(std::sqrt(disc), b));
    double t0 = q, t1 = q != 0.0 ? cc / q : 0.0;
    if (t0 > t1) std::swap(t0, t1);
    const double t = t0 > 0.0 ? t0 : t1;
    if (!(t > 0.0) || !(t < max_distance)) return std::nullopt;
    return t;
}

}  // namespace

AreaLights::AreaLights(const std::vector<scene::Light>& lights) {
    for (const scene::Light& l : lights) {
        if (l.IsDelta()) continue;
        Emitter e{l, {}, 0.0};
        switch (l.kind) {
            case scene::Light::Kind::kSphere:
                e.area = 4.0 * kPi * l.radius * l.radius;
                break;
            case scene::Light::Kind::kQuad: {
                const Vec3 c = Cross(l.edge_u, l.edge_v);
                e.area = Length(c);
                e.normal = Normalized(c);
                break;
            }
            case scene::Light::Kind::kDisc:
                e.area = kPi * l.radius * l.radius;
                e.normal = Normalized(l.normal);
                break;
            default:
                break;
        }
        lights_.push_back(e);
    }
}

std::optional<LightHit> AreaLights::Intersect(const Vec3& o, const Vec3& d,
                                              double max_distance) const {
    std::optional<LightHit> best;
    double nearest = max_distance;
    for (int i = 0; i < Count(); ++i) {
        const Emitter& e = lights_[static_cast<std::size_t>(i)];
        const scene::Light& l = e.light;
        std::optional<double> t;
        bool front = true;
        if (l.kind == scene::Light::Kind::kSphere) {
            t = SphereDistance(o, d, l.position, l.radius, nearest);
        } else {
            const double denom = Dot(d, e.normal);
            if (denom == 0.0) continue;
            const double dist = Dot(l.position - o, e.normal) / denom;
            if (!(dist > 0.0 && dist < nearest)) continue;
            const Vec3 p = o + dist * d;
            if (l.kind == scene::Light::Kind::kQuad) {
                // p = corner + s u + t v: solve by projection on the (possibly skew) edges.
                const Vec3 q = p - l.position;
                const double uu = Dot(l.edge_u, l.edge_u), vv = Dot(l.edge_v, l.edge_v);
                const double uv = Dot(l.edge_u, l.edge_v);
                const double qu = Dot(q, l.edge_u), qv = Dot(q, l.edge_v);
                const double det = uu * vv - uv * uv;
                const double s = (qu * vv - qv * uv) / det, w = (qv * uu - qu * uv) / det;
                if (!(s >= 0.0 && s <= 1.0 && w >= 0.0 && w <= 1.0)) continue;
            } else {
                const Vec3 q = p - l.position;
                if (!(Dot(q, q) <= l.radius * l.radius)) continue;
            }
            t = dist;
            front = denom < 0.0;  // the ray arrives against the emitting normal
        }
        if (!t) continue;
        nearest = *t;
        best = LightHit{*t, i, front ? l.radiance : scene::Rgb{0.0, 0.0, 0.0}};
    }
    return best;
}

Vec3 AreaLights::PointOn(const Emitter& e, double u1, double u2) {
    const scene::Light& l = e.light;
    if (l.kind == scene::Light::Kind::kQuad) return l.position + u1 * l.edge_u + u2 * l.edge_v;
    // Concentric map of the unit square onto the disc [Shirley & Chiu 1997].
    const double a = 2.0 * u1 - 1.0, b = 2.0 * u2 - 1.0;
    double r = 0.0, phi = 0.0;
    if (a != 0.0 || b != 0.0) {
        if (std::abs(a) > std::abs(b)) {
            r = a;
            phi = 0.25 * kPi * (b / a);
        } else {
            r = b;
            phi = 0.5 * kPi - 0.25 * kPi * (a / b);
        }
    }
    Vec3 s, t;
    OrthonormalBasis(e.normal, s, t);
    return l.position + (l.radius * r * std::cos(phi)) * s + (l.radius * r * std::sin(phi)) * t;
}

bool AreaLights::IsPlanar(int i) const {
    const scene::Light::Kind kind = lights_[static_cast<std::size_t>(i)].light.kind;
    return kind == scene::Light::Kind::kQuad || kind == scene::Light::Kind::kDisc;
}

EmitterPoint AreaLights::SamplePoint(int i, double u1, double u2) const {
    const Emitter& e = lights_[static_cast<std::size_t>(i)];
    return EmitterPoint{PointOn(e, u1, u2), e.normal, e.area, e.light.radiance};
}

double AreaLights::Support(int i, const Vec3& n) const {
    const Emitter& e = lights_[static_cast<std::size_t>(i)];
    const scene::Light& l = e.light;
    if (l.kind == scene::Light::Kind::kQuad) {
        // A linear function is largest over a parallelogram at one of its corners.
        const double a = Dot(n, l.position), u = Dot(n, l.edge_u), v = Dot(n, l.edge_v);
        return a + std::max(u, 0.0) + std::max(v, 0.0);
    }
    // A disc of centre c, unit normal m and radius r: n . c + r |n - (n . m) m|.
    const double along = Dot(n, e.normal);
    return Dot(n, l.position) + l.radius * std::sqrt(std::max(0.0, Dot(n, n) - along * along));
}

std::optional<LightSample> AreaLights::Sample(const Vec3& x, double choice, double u1,
                                              double u2) const {
    if (lights_.empty()) return std::nullopt;
    const int n = Count();
    const int i = std::min(static_cast<int>(choice * n), n - 1);
    const Emitter& e = lights_[static_cast<std::size_t>(i)];
    const scene::Light& l = e.light;
    const double choose = 1.0 / n;
    if (l.kind == scene::Light::Kind::kSphere) {
        const Vec3 to_center = l.position - x;
        const double dc2 = Dot(to_center, to_center);
        const double r2 = l.radius * l.radius;
        if (!(dc2 > r2)) return std::nullopt;
        const double dc = std::sqrt(dc2);
        const Vec3 w = (1.0 / dc) * to_center;
        // cos theta_max = sqrt(1 - r^2 / dc^2); 1 - cos theta_max without cancellation.
        const double sin2_max = r2 / dc2;
        const double one_minus_cos_max = sin2_max / (1.0 + std::sqrt(1.0 - sin2_max));
        const double one_minus_cos = u1 * one_minus_cos_max;
        const double cos_t = 1.0 - one_minus_cos;
        const double sin_t = std::sqrt(std::max(0.0, one_minus_cos * (2.0 - one_minus_cos)));
        const double phi = 2.0 * kPi * u2;
        Vec3 s, t;
        OrthonormalBasis(w, s, t);
        const Vec3 dir = (sin_t * std::cos(phi)) * s + (sin_t * std::sin(phi)) * t + cos_t * w;
        const std::optional<double> dist = SphereDistance(x, dir, l.position, l.radius, kInfinity);
        if (!dist) return std::nullopt;  // grazing the rim: rounding
        return LightSample{dir, *dist, choose / (2.0 * kPi * one_minus_cos_max), l.radiance};
    }
    const Vec3 p = PointOn(e, u1, u2);
    const Vec3 to = p - x;
    const double d2 = Dot(to, to);
    if (!(d2 > 0.0)) return std::nullopt;
    const double dist = std::sqrt(d2);
    const Vec3 dir = (1.0 / dist) * to;
    const double cos_l = -Dot(dir, e.normal);
    if (!(cos_l > 0.0)) return std::nullopt;  // the back of a one-sided emitter
    return LightSample{dir, dist, choose * d2 / (e.area * cos_l), l.radiance};
}

}  // namespace sssval::render
