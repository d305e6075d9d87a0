// alhazen ellipsoid — internal declarations shared by the ellipsoid room
// (docs/ellipsoid.md gives every proof cited here by section).
//
// ExactSetup holds the query reduced exactly: s = S - C, l = L - C and the
// diagonal quadratic form d_i = 1/A_i^2 (semi-axes squared, so a negative
// semi-axis acts as its absolute value; bad_radius is flagged), and the same
// data scaled by a power of two 2^-e (e = the exponent of the largest
// semi-axis) for the numerical stages, so that the scaled ellipsoid has
// semi-axes in (1/2, 1] and every scaled quantity stays exact.
// Internal header: GMP/MPFR types allowed.
#pragma once

#include <gmpxx.h>

#include <array>

#include "alhazen/ellipsoid.hpp"
#include "ellipsoid/ell_approx.hpp"

namespace alhazen::ellipsoid {

struct ExactSetup {
    std::array<mpq_class, 3> s, l, c;   ///< S - C, L - C (original units), centre
    std::array<mpq_class, 3> axis2;     ///< A_i^2
    bool degenerate = false;            ///< some semi-axis is 0 (bad_radius)
    bool at_infinity = false;           ///< l is the direction d towards a light at infinity (§8)
    // Invariants in E's quadratic form (docs/ellipsoid.md §2): a = q(s),
    // b = s.D.l, c = q(l), G = (a-1)(c-1) - (b-1)^2.  Valid when !degenerate.
    // At infinity (§8): a = q(s), b = <s, d>, c = q(d), G = (a - 1) q(d) - b^2.
    mpq_class a, b, cc, G;
    // Scaled data: original = C + 2^e * scaled.
    long e = 0;
    std::array<mpq_class, 3> ss, sl, sd;  ///< s 2^-e, l 2^-e, d_i 2^(2e)
};

/// Throws std::invalid_argument naming the first NaN or infinite input field.
void require_finite_fields(const EllipsoidQuery& q);

/// Builds the setup (require_finite first: std::invalid_argument naming the field).
/// invariants = false leaves a, b, cc, G at 0 (only the scaled data, for a certifier
/// seeded with its approximation: docs/ellipsoid.md §9 step 6).
ExactSetup make_setup(const EllipsoidQuery& q, bool invariants = true);

/// The exact classification (docs/ellipsoid.md §2, §5) of the setup.
Classification classify_setup(const ExactSetup& st, const EllipsoidQuery& q);

/// The local frame of the double approximation (ell_approx.hpp): P the
/// radial foot (in E's unit-ball coordinates) of whichever of S and L has
/// the smaller q, rounded to doubles; s - P, l - P, q(P) - 1 computed exactly
/// and rounded.  Scaled coordinates.
LocalFrame make_frame(const ExactSetup& st);

/// True when every input is a binary64 value.
bool is_double_ellipsoid_query(const EllipsoidQuery& q) noexcept;

}  // namespace alhazen::ellipsoid
