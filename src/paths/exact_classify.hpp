// alhazen paths — exact classification in floating point: every sign of
// docs/classification.md decided exactly by floating-point expansions
// (expansion.hpp), so that exactly degenerate inputs (on the sphere,
// parallel, grazing, the pole, a repeated root, R <= 0, S = L) are
// classified without GMP (docs/paths.md, "Exact signs in floating point").
//
// The predicates are those of core/predicates.hpp, on the exact differences
// s = S-C, l = L-C, d = S-L (each an exact pair from two_sum) and r = R:
//   A = s.s, B = s.l, K = l.l, R2 = r^2, s x l, |d|^2 = A - 2B + K,
//   G R^4 = |s x l|^2 - R^2 |d|^2, P = B (2B - R^2) - K R^2 (pole: c = 2b^2 - b).
// The flags pole and multiple_root, which the exact classifier finds from
// r's roots, follow here from signs (proofs in docs/paths.md):
//   - S on the sphere and reflecting: B >= R^2 > 0 (so no pole), the solution
//     is y = 0, r(0) = R^4 (A - R^2) = 0 and r'(0) = 2 R^4 (A - B): a
//     multiple root iff A = B (then also grazing);
//   - grazing, S outside: the solution is a simple root (the q-curve crosses
//     the tangent line LS transversally at T), unless it is the pole;
//   - otherwise, with B < 0 and P = 0: pole iff m = R^2 (A - 3B) + 2AB <= 0
//     (the candidate x = (1 + sqrt D)/(2a) passes the selection rule iff
//     D >= 4, D = 1 + 2a + a/b); pole implies multiple_root; without the pole
//     the solution is simple (docs/paths.md, "Why the generic solution is a
//     simple root").
// Undecided (the caller then asks GMP): a leaf outside the exact range (a
// nonzero scaled component below 2^-200, i.e. more than ~200 binades between
// the largest and smallest input difference), a non-finite difference, every
// input zero, an expansion beyond its capacity, or grazing at the pole.
#pragma once

#include <cstdint>

#include "alhazen/types.hpp"
#include "core/uncertain.hpp"

namespace alhazen::paths {

/// How the solution follows from the classification (as core::SolutionKind).
enum class FpKind : std::uint8_t {
    none,       ///< status is not reflects
    parallel,   ///< N = C + R l/|l|
    on_sphere,  ///< N = S
    grazing,    ///< N = T = L + t (S-L), t = (K-B)/(A-2B+K)
    pole,       ///< y = -1/(2b), x = (1 + sqrt D)/(2a)
    simple,     ///< a simple root of r: the kernel
};

/// An exact classification and the kind of its solution.
struct FpClassification {
    Classification cls;
    FpKind kind = FpKind::none;
    bool tangent_line = false;  ///< G = 0: the line LS is tangent to the sphere (set when G was decided)
};

/// Returns the exact classification of q (equal to classify(to_query(q)))
/// with the solution's kind, decided by floating-point expansions alone;
/// undecided in the cases named in the header.  Small dyadic inputs
/// (degenerate_int.hpp: the ten inputs V 2^e with |V| < 2^26) are decided by
/// the same rules in exact 128-bit integer arithmetic when use_integers (the
/// default; false: the expansions, for the tests).  Never allocates; needs
/// about 150 KB of stack (fixed-capacity expansions).
Uncertain<FpClassification> classify_expansions(const DoubleQuery& q, bool use_integers = true) noexcept;

}  // namespace alhazen::paths
