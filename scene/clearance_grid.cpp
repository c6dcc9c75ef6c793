#include "scene/clearance_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "scene/triangle_box_overlap.h"

namespace sssval::scene {

namespace {

// "Infinitely far" for the transform: finite, so that differences stay numbers.
constexpr double kFar = 1e30;

// One 1-D pass of the squared distance transform [FH2012, algorithm DT(f)] over n samples at
// spacing h, in place on f[0], f[stride], ...: f(q) <- min_p ((q - p) h)^2 + f(p).
void TransformLine(float* f, std::size_t n, std::size_t stride, double h, std::vector<double>& in,
                   std::vector<std::size_t>& v, std::vector<double>& z) {
    for (std::size_t q = 0; q < n; ++q) in[q] = f[q * stride];
    auto parabola_meet = [&](std::size_t q, std::size_t p) {  // where q's parabola passes p's
        const double xq = static_cast<double>(q) * h, xp = static_cast<double>(p) * h;
        return ((in[q] + xq * xq) - (in[p] + xp * xp)) / (2.0 * (xq - xp));
    };
    std::size_t k = 0;
    v[0] = 0;
    z[0] = -kFar;
    z[1] = kFar;
    for (std::size_t q = 1; q < n; ++q) {
        double s = parabola_meet(q, v[k]);
        while (s <= z[k] && k > 0) {
            --k;
            s = parabola_meet(q, v[k]);
        }
        if (s <= z[k]) {  // k == 0: q's parabola is below everywhere so far
            v[0] = q;
            z[1] = kFar;
            continue;
        }
        ++k;
        v[k] = q;
        z[k] = s;
        z[k + 1] = kFar;
    }
    k = 0;
    for (std::size_t q = 0; q < n; ++q) {
        const double x = static_cast<double>(q) * h;
        while (z[k + 1] < x) ++k;
        const double dx = x - static_cast<double>(v[k]) * h;
        f[q * stride] = static_cast<float>(std::min(dx * dx + in[v[k]], kFar));
    }
}

}  // namespace

ClearanceGrid::ClearanceGrid(const TriangleMesh& mesh) {
    const double inf = std::numeric_limits<double>::infinity();
    Vec3 lo{inf, inf, inf}, hi{-inf, -inf, -inf};
    for (const auto& t : mesh.triangles)
        for (const std::uint32_t v : t) {
            const Vec3& p = mesh.vertices[v];
            lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
            hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
        }
    const Vec3 extent = hi - lo;
    const double scale =
        std::max({extent.x, extent.y, extent.z, std::fabs(lo.x), std::fabs(lo.y), std::fabs(lo.z),
                  std::fabs(hi.x), std::fabs(hi.y), std::fabs(hi.z)});
    // Widen the box a little so that no vertex sits on its far faces.
    const double pad = 1e-9 * scale + std::numeric_limits<double>::min();
    lo = lo - Vec3{pad, pad, pad};
    const Vec3 size = extent + Vec3{2 * pad, 2 * pad, 2 * pad};
    // Cells as cubic as the box allows: side h from the volume, at least one cell per axis.
    const double volume =
        std::max(size.x, 1e-300) * std::max(size.y, 1e-300) * std::max(size.z, 1e-300);
    const double h = std::cbrt(volume / kTargetCells);
    auto cells = [&](double length) {
        return static_cast<std::size_t>(
            std::clamp(std::ceil(length / h), 1.0, double{kMaxCellsPerAxis}));
    };
    nx_ = cells(size.x);
    ny_ = cells(size.y);
    nz_ = cells(size.z);
    nx_f_ = static_cast<double>(nx_);
    ny_f_ = static_cast<double>(ny_);
    nz_f_ = static_cast<double>(nz_);
    const Vec3 cell{size.x / nx_f_, size.y / ny_f_, size.z / nz_f_};
    lo_ = lo;
    inv_h_ = {1.0 / cell.x, 1.0 / cell.y, 1.0 / cell.z};
    unit_ = 0.5 * std::min({cell.x, cell.y, cell.z});

    const std::size_t nx = nx_, ny = ny_, nz = nz_;
    auto index = [&](std::size_t x, std::size_t y, std::size_t z) { return (z * ny + y) * nx + x; };
    std::vector<float> f(nx * ny * nz, static_cast<float>(kFar));  // squared distance (mm^2)

    // Surface cells: the cells of each triangle's bounding box that the triangle passes through
    // (separating axes), each cell widened by a hair so that rounding can only add cells.
    auto clamp_cell = [](double c, std::size_t n) {
        return static_cast<std::size_t>(std::clamp(std::floor(c), 0.0, static_cast<double>(n - 1)));
    };
    const Vec3 widened_half = (0.5 + 1e-6) * cell;
    for (const auto& t : mesh.triangles) {
        const Vec3& a = mesh.vertices[t[0]];
        const Vec3& b = mesh.vertices[t[1]];
        const Vec3& c = mesh.vertices[t[2]];
        const Vec3 tlo{std::min({a.x, b.x, c.x}), std::min({a.y, b.y, c.y}),
                       std::min({a.z, b.z, c.z})};
        const Vec3 thi{std::max({a.x, b.x, c.x}), std::max({a.y, b.y, c.y}),
                       std::max({a.z, b.z, c.z})};
        const double eps = 1e-6;  // of a cell
        const std::size_t x0 = clamp_cell((tlo.x - lo_.x) * inv_h_.x - eps, nx),
                          x1 = clamp_cell((thi.x - lo_.x) * inv_h_.x + eps, nx);
        const std::size_t y0 = clamp_cell((tlo.y - lo_.y) * inv_h_.y - eps, ny),
                          y1 = clamp_cell((thi.y - lo_.y) * inv_h_.y + eps, ny);
        const std::size_t z0 = clamp_cell((tlo.z - lo_.z) * inv_h_.z - eps, nz),
                          z1 = clamp_cell((thi.z - lo_.z) * inv_h_.z + eps, nz);
        for (std::size_t z = z0; z <= z1; ++z)
            for (std::size_t y = y0; y <= y1; ++y)
                for (std::size_t x = x0; x <= x1; ++x) {
                    const Vec3 centre{lo_.x + (static_cast<double>(x) + 0.5) * cell.x,
                                      lo_.y + (static_cast<double>(y) + 0.5) * cell.y,
                                      lo_.z + (static_cast<double>(z) + 0.5) * cell.z};
                    if (TriangleOverlapsBox(a, b, c, centre, widened_half))
                        f[index(x, y, z)] = 0.0f;
                }
    }

    // The separable transform: along x, then y, then z [FH2012 sec. 2.3].
    const std::size_t longest = std::max({nx, ny, nz});
    std::vector<double> in(longest), z(longest + 1);
    std::vector<std::size_t> v(longest);
    for (std::size_t k = 0; k < nz; ++k)
        for (std::size_t j = 0; j < ny; ++j)
            TransformLine(&f[index(0, j, k)], nx, 1, cell.x, in, v, z);
    for (std::size_t k = 0; k < nz; ++k)
        for (std::size_t i = 0; i < nx; ++i)
            TransformLine(&f[index(i, 0, k)], ny, nx, cell.y, in, v, z);
    for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i)
            TransformLine(&f[index(i, j, 0)], nz, nx * ny, cell.z, in, v, z);

    // Bound = D - one cell diagonal - margin; the margin covers the float rounding of D^2
    // (relative 1e-6 is generous for a few float operations) and a position rounded into the
    // neighbouring cell (1e-9 of the scene).
    const double diagonal = Length(cell);
    q_.resize(f.size());
    for (std::size_t c = 0; c < f.size(); ++c) {
        const double d = std::sqrt(static_cast<double>(f[c]));
        const double bound = d * (1.0 - 1e-6) - diagonal - 1e-9 * scale;
        const double units = bound > 0.0 ? std::floor(bound / unit_) : 0.0;
        q_[c] = static_cast<std::uint8_t>(std::min(units, 255.0));
    }
}

}  // namespace sssval::scene
