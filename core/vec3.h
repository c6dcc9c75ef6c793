#pragma once
// The project's one 3-vector of doubles (positions in mm, directions, normals) and its small
// helpers: the MC kernel, the scenes, meshes and both renderers share it. A plain value type the
// hot loop keeps in registers.

#include <cmath>

namespace sssval {

struct Vec3 {
    double x = 0.0, y = 0.0, z = 0.0;
};

inline Vec3 operator+(const Vec3& a, const Vec3& b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Vec3 operator-(const Vec3& a, const Vec3& b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline Vec3 operator*(double s, const Vec3& a) {
    return {s * a.x, s * a.y, s * a.z};
}
inline Vec3 operator-(const Vec3& a) {
    return {-a.x, -a.y, -a.z};
}
inline double Dot(const Vec3& a, const Vec3& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline double Length(const Vec3& a) {
    return std::sqrt(Dot(a, a));
}
inline Vec3 Cross(const Vec3& a, const Vec3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// a / |a|; the caller guarantees a != 0.
inline Vec3 Normalized(const Vec3& a) {
    return (1.0 / Length(a)) * a;
}

/// \brief s, t such that (s, t, n) is a right-handed orthonormal basis, for unit n, without a
/// branch on a threshold [Duff et al. 2017, "Building an orthonormal basis, revisited", JCGT
/// 6(1), listing 3].
inline void OrthonormalBasis(const Vec3& n, Vec3& s, Vec3& t) {
    const double sign = std::copysign(1.0, n.z);
    const double a = -1.0 / (sign + n.z);
    const double b = n.x * n.y * a;
    s = {1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x};
    t = {b, sign + n.y * n.y * a, -n.y};
}

}  // namespace sssval
