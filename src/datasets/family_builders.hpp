// Internal to the datasets component: the builders behind make_case
// (families.cpp: floating-point families; family_exact.cpp: the exactly
// degenerate families built from integer geometry).  docs/datasets.md,
// "Families", says how each is built and why it exists.
#pragma once

#include <initializer_list>

#include "datasets/families.hpp"
#include "datasets/family_rng.hpp"

namespace alhazen::datasets::detail {

inline constexpr std::uint16_t all_flag_bits = 0x3FF;
inline constexpr std::uint16_t root_flag_bits =
    static_cast<std::uint16_t>(Flag::pole) | static_cast<std::uint16_t>(Flag::multiple_root);

/// Returns the intent "status is `s`; of the flags in `mask`, exactly `present` hold".
inline Intent make_intent(Status s, std::uint16_t mask, std::initializer_list<Flag> present) {
    Intent in;
    in.known = true;
    in.status = s;
    in.flag_mask = mask;
    for (Flag f : present) in.flags.set(f);
    return in;
}

/// Moves one nonzero coordinate of S (or of L when `light`) by 1..8 ulps up
/// or down, and clears the intent: the case is then near, not on, the
/// degenerate set.
void nudge_case(Case& c, Rng& rng, bool light);

/// A tangent frame: T on the sphere of radius n, d orthogonal to T, d != 0
/// (integer geometry; `unit` when the rotation is a signed permutation, n = 1).
struct Frame {
    IVec t{}, d{};
    std::int64_t n = 1;
    bool unit = false;
};

/// A random tangent frame (family_exact.cpp).
Frame random_frame(Rng& rng);

Case build_shadow_boundary(Rng& rng);
Case build_parallel(Rng& rng, bool anti);
Case build_on_sphere(Rng& rng);
Case build_pole(Rng& rng);
Case build_repeated_root(Rng& rng);
Case build_invalid(Rng& rng);

/// The ellipsoid families (family_ellipsoid.cpp).
Case build_ellipsoid_case(Family f, Rng& rng);

}  // namespace alhazen::datasets::detail
