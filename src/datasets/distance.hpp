// The Euclidean distance |a - n| between an answer's N and the dataset's N, bounded and
// compared rigorously (docs/datasets.md, "Metrics"): verify's `error` column and its
// --max-error / --max-error-m verdict.
//
// Upper bound: each |a_i - n_i| is computed in MPFR at 64 bits rounded away from zero (an upper
// bound of the exact difference of two doubles), squared and summed rounded up, the square root
// rounded up, and the result rounded up to binary64: every step can only increase the value, so
// distance_upper(a, n) >= |a - n| exactly, and it exceeds |a - n| by at most about 5 * 2^-53
// relative (four roundings at 64 bits and the last at 53).  Exact comparison: |a - n| > x iff
// sum_i (a_i - n_i)^2 > x^2, evaluated in GMP rationals (every double is a dyadic rational, so
// this is exact, with no rounding at all).
#pragma once

#include <array>

namespace alhazen::datasets {

/// Returns an upper bound of |a - n| (see above): 0 exactly when a == n; +inf when a coordinate
/// is not finite, or when the bound overflows binary64.
double distance_upper(const std::array<double, 3>& a, const std::array<double, 3>& n) noexcept;

/// Returns true when |a - n| > x exactly (x >= 0 finite; a non-finite coordinate is farther than
/// any x).
bool distance_exceeds(const std::array<double, 3>& a, const std::array<double, 3>& n, double x);

}  // namespace alhazen::datasets
