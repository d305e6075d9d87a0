// alhazen core — approximate real roots of an integer polynomial in double
// (never a decision: every approximation is certified by exact signs
// elsewhere, isolation_fast.hpp).
//
// Method: a single double-precision copy of f cannot hold roots of widely
// different magnitudes, so f's roots are approximated one scale at a time:
// the scales sigma (|y| ~ 2^sigma) come from the edges of f's Newton
// polygon, and at each scale f(2^sigma z) is rounded to doubles with a
// common power-of-two factor (no overflow for any input size), Aberth's
// simultaneous iteration runs on it, and the near-real approximations are
// polished by Newton's iteration on the real axis.
// Degenerate cases: degree < 1 gives no approximation; coefficients that
// underflow at a scale belong to roots at other scales and are dropped
// there; a non-finite step leaves that approximation where it is.
// Internal header: GMP types allowed.
#pragma once

#include <vector>

#include "core/quartic.hpp"

namespace alhazen::core {

/// A polynomial h(2^sigma z) with coefficients rounded to doubles and scaled
/// by a common power of two (no overflow for any input size): for fast
/// approximate evaluation only (never for a decision).
struct ScaledPoly {
    std::vector<double> g;
    ScaledPoly(const ZPoly& h, long sigma);
    double operator()(double z) const;
    double derivative(double z) const;
};

/// Returns the exponent sigma that balances f's roots around magnitude 1
/// (y = 2^sigma z): sigma ~ log2 |f_0 / f_n|^(1/n).
long balancing_exponent(const ZPoly& f);

/// Returns the scales sigma at which f's roots lie (|y| ~ 2^sigma), one per
/// edge of f's Newton polygon (upper hull of (i, log2 |f_i|)), merged when
/// close: a single double-precision copy of f cannot hold roots of widely
/// different magnitudes, so each scale gets its own.
std::vector<long> root_scales(const ZPoly& f);

/// Approximates the real roots z of f(2^sigma z) in double (Aberth's
/// simultaneous iteration on the scaled polynomial, then Newton polishing);
/// returns approximations of the roots that look real, most real first.
/// An approximation only: callers certify it (certify_bracket).
std::vector<double> approximate_real_roots(const ZPoly& f, long sigma);

}  // namespace alhazen::core
