// alhazen paths — internal entry points shared by the paths' sources, the
// bench command and the tests (not part of the public API).
#pragma once

#include <array>
#include <cstddef>

#include "alhazen/paths.hpp"
#include "alhazen/types.hpp"

namespace alhazen::paths {

/// Returns the fast path's answer computed by the instantiation without FMA
/// (solve_fast picks the FMA one when the CPU has it); same contract.
FastResult solve_fast_generic(const DoubleQuery& q) noexcept;

/// Returns the answer of the instantiation with FMA when `fma` and the CPU
/// has it (cpu_has_fma()), else of the one without; same contract as
/// solve_fast (solve_fast is solve_fast_instantiation(q, cpu_has_fma())).
FastResult solve_fast_instantiation(const DoubleQuery& q, bool fma);

/// solve_fast_soa computed by the chosen SIMD target's kernel, the queries it
/// does not decide by the scalar instantiation with the same arithmetic
/// (FMA iff simd_kernel_fma()), whatever the CPU's scalar choice; returns
/// how many queries the kernel decided.  Same contract as solve_fast_soa
/// otherwise (tests call it for every target, simd_fast.hpp).
std::size_t solve_fast_soa_kernel(const FastSoaInput& in, const FastSoaOutput& out);

/// Sets out[k] = solve_fast(q[k]) for k < m, through solve_fast_soa (the
/// batch's block, m <= fast_block_size); throws what solve_fast_soa throws.
void solve_fast_block(const DoubleQuery* q, std::size_t m, FastResult* out);
inline constexpr std::size_t fast_block_size = 256;

/// solve_certified with the FMA instantiation allowed (when the CPU has it)
/// or not; same contract as solve_certified.
Result solve_certified_with(const Query& q, const SolveOptions& opt, CertifiedStats* stats, bool allow_fma);

/// Sets `out` to what solve_certified_with(q, opt, stats, allow_fma) returns,
/// member for member, reusing out's storage: the record pipeline's and
/// solve_batch's call, without a Result built, moved and destroyed per
/// query (the binary endpoints of the common answer allocate nothing).
/// Throws what solve_certified throws; `out` is then valid but unspecified.
void solve_certified_into(const Query& q, const SolveOptions& opt, CertifiedStats* stats, bool allow_fma,
                          Result& out);

/// solve_certified computed by the instantiation without FMA.
Result solve_certified_generic(const Query& q, const SolveOptions& opt, CertifiedStats* stats);

/// The seed's method in double (seed_method.cpp): found == false when no
/// root pair passes the seed's rule x > 0, y > 0.
struct SeedResult {
    bool found = false;
    std::array<double, 3> n{};
};

/// Returns the seed's answer for q: Ferrari's quartic solver in double and
/// the selection x > 0, y > 0, with no polishing.
SeedResult solve_seed(const DoubleQuery& q) noexcept;

/// Ferrari's method: stores the real roots of sum coef[k] y^k (coef[4] != 0)
/// in roots and returns their number (with multiplicity as computed).
int seed_quartic_roots(const double coef[5], double roots[4]) noexcept;

}  // namespace alhazen::paths
