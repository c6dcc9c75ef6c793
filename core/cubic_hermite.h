#pragma once
// The cubic Hermite interpolant on one interval (docs/formulas.md#cubic-hermite-interpolation):
// the cubic that takes the values y0, y1 and the slopes m0, m1 at the ends of an interval of
// width h, at the fraction s in [0, 1] of the way along it. Profile tables
// (render/profile_table.h) and the monotone interpolant (core/monotone_cubic.h) evaluate their
// pieces with it; they differ only in how they choose the node slopes.
//
// The basis is kept in its expanded form and the sum in one fixed order (with
// -ffp-contract=off), so every caller gets bitwise the same number for the same inputs.

namespace sssval {

/// The four Hermite basis functions at one s, computed once and applied to any number of
/// pieces that share the interval (a table of several profiles on one grid).
struct CubicHermite {
    /// \param s the fraction of the interval, in [0, 1]
    explicit CubicHermite(double s) {
        const double s2 = s * s, s3 = s2 * s;
        h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        h10 = s3 - 2.0 * s2 + s;
        h01 = -2.0 * s3 + 3.0 * s2;
        h11 = s3 - s2;
    }

    /// \brief The cubic with values y0, y1 and slopes m0, m1 (per unit of the abscissa) at the
    ///        ends of an interval of width h.
    double operator()(double y0, double m0, double y1, double m1, double h) const {
        return h00 * y0 + h10 * h * m0 + h01 * y1 + h11 * h * m1;
    }

    double h00, h10, h01, h11;
};

}  // namespace sssval
