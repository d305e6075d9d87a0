// alhazen ellipsoid — the floating-point first stage of the certified and fast
// paths (docs/ellipsoid.md §9, "The floating-point filter", proves every step).
//
//   1. make_double_setup: the query reduced in binary64 when S, L and C are
//      binary64 values and every semi-axis is a binary64 value or a rational
//      p/q with p, q <= 10 * 2^59 + 9 (~5.76e18; small_positive_rational):
//      s = (S - C) 2^-e and l = (L - C) 2^-e exactly as
//      double-double pairs (two_sum, exact power-of-two scaling, checked), and
//      d_i = 2^(2e) / A_i^2 enclosed in a double-double interval (interval.hpp).
//   2. classify_double: the predicates of §2 (validity, shadow, grazing,
//      collinearity) in double intervals; decided only when every sign is
//      certain and no flag can be set (otherwise the exact classifier).
//   3. approximate_dd: Newton's method in double (ell_approx.hpp), then one
//      Newton step whose residual F(m) is evaluated in double-double: an
//      approximation m of the KKT point to about 2^-100 relative.
//   4. certify_dd: Krawczyk's test on the KKT system of §4 at m, F(m) in
//      double-double intervals, J over the box in double-double intervals
//      reduced to double intervals, Y = J(m)^-1 in double; success proves the
//      unique zero in the box, with mu > 0: the reflection point (Lemma E2).
// Everything here is approximate except what the intervals prove.  A false
// return of certify_dd (or an undecided rounding or too wide an enclosure)
// continues from m in MPFR (docs/ellipsoid.md §9 step 6: Certifier::certify_from,
// ell_solve.cpp); any other false return sends the query to the MPFR path
// (ell_certify.hpp).
// Internal header.
#pragma once

#include <array>

#include "alhazen/ellipsoid.hpp"
#include "paths/interval.hpp"

namespace alhazen::ellipsoid {

using paths::DD;
using paths::DI;
using paths::Iv;

/// The query in binary64: original = C + 2^e * scaled.
struct DoubleSetup {
    std::array<DD, 3> s{}, l{};  ///< (S - C) 2^-e and (L - C) 2^-e, exactly
    std::array<DI, 3> d{};       ///< 2^(2e) / A_i^2, enclosed (radius 0 is not claimed)
    std::array<double, 3> c{};   ///< the centre (exact)
    double up = 1.0;             ///< 2^e
};

/// Returns true and ds when q is in the filter's domain (see the file comment;
/// also: not a light at infinity, not A = B = C as doubles — a sphere keeps the
/// sphere's quartic flags —, every semi-axis positive, magnitudes in range).
/// q's inputs must be finite (require_finite_fields first).
bool make_double_setup(const EllipsoidQuery& q, DoubleSetup& ds);

/// Returns true and the exact classification when the interval predicates
/// decide it: reflects or shadowed with no flag, or invalid with receiver_inside
/// alone (S in the interior, L outside, not collinear); false otherwise.
bool classify_double(const DoubleSetup& ds, Classification& out) noexcept;

/// True when an axis-flip symmetry fixes a coordinate of N (Lemma E4: the MPFR
/// path then reports that coordinate exactly; the filter leaves such queries to it).
bool has_symmetric_coordinate(const DoubleSetup& ds) noexcept;

/// An approximate KKT point (scaled): X as double-double, mu, and the double
/// Jacobian J of F near it (rows: F's components; columns: X, mu).
struct KktPoint {
    std::array<DD, 3> x{};
    double mu = 0.0;
    double J[4][4]{};
};

/// Returns true and m when Newton's method converged (step 3 above).  Its
/// double-double arithmetic uses FMA when the CPU has it and allow_fma (both
/// instantiations meet every bound; allow_fma = false is for the tests).
bool approximate_dd(const DoubleSetup& ds, KktPoint& m, bool allow_fma = true) noexcept;

/// Returns true and enclosures n[i] of N_i in original units when Krawczyk's
/// test succeeds at m with mu > 0 (step 4 above); allow_fma as above.
bool certify_dd(const DoubleSetup& ds, const KktPoint& m, std::array<DI, 3>& n, bool allow_fma = true) noexcept;

/// N_i rounded from the approximation: RN(C_i + 2^e x_i) (the fast path).
double rounded_coordinate(const DoubleSetup& ds, const KktPoint& m, int i) noexcept;

}  // namespace alhazen::ellipsoid
