// alhazen — the fast and certified paths, and batches (docs/paths.md).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "alhazen/types.hpp"

namespace alhazen {

/// The answer of the fast path: the classification is exact (filtered
/// predicates with exact fallback); N is a double approximation whose error
/// bound is stated in docs/paths.md.  n is valid only when status == reflects
/// and is then always finite (a visible N has N_x - C_x <= max(S_x - C_x,
/// L_x - C_x), and likewise for y and z, so |N_i| <= DBL_MAX for binary64
/// inputs; docs/numeric.md, "Infinities").
struct FastResult {
    Classification classification;
    std::array<double, 3> n{};
};

/// Returns the exact classification of `q` and an approximation of N
/// computed in double arithmetic (docs/paths.md, "Fast path").  Failures are
/// exceptions, never answers: throws std::invalid_argument naming the field
/// when an input is NaN or infinite (require_finite; the same as
/// solve_certified, solve_exact and classify), and lets the exact fallback's
/// exceptions through (std::bad_alloc, a resource limit; docs/numeric.md).
FastResult solve_fast(const DoubleQuery& q);

/// The inputs of solve_fast_soa (structure of arrays): query i < n has
/// S = (sx[i], sy[i], sz[i]), L = (lx[i], ly[i], lz[i]), C = (cx[i], cy[i],
/// cz[i]) and R = r[i].
struct FastSoaInput {
    const double* sx = nullptr;
    const double* sy = nullptr;
    const double* sz = nullptr;
    const double* lx = nullptr;
    const double* ly = nullptr;
    const double* lz = nullptr;
    const double* cx = nullptr;
    const double* cy = nullptr;
    const double* cz = nullptr;
    const double* r = nullptr;
    std::size_t n = 0;
};

/// The outputs of solve_fast_soa: arrays of FastSoaInput::n entries.
struct FastSoaOutput {
    Status* status = nullptr;
    std::uint16_t* flags = nullptr;  ///< Flags::bits
    double* nx = nullptr;
    double* ny = nullptr;
    double* nz = nullptr;
};

/// Sets status[i], flags[i] and (nx[i], ny[i], nz[i]) to the classification
/// and n of solve_fast(query i), bit for bit, for every i < in.n, computing
/// the common case several queries at a time in SIMD lanes (docs/paths.md,
/// "SIMD batch path"); throws what solve_fast throws for the first query in
/// index order that makes it throw, after writing the outputs of the queries
/// before it.
void solve_fast_soa(const FastSoaInput& in, const FastSoaOutput& out);

/// Why a certified answer needed the exact path: the step that failed
/// (docs/paths.md, "Certified path"); CertifiedStats::fallback_by_reason.
enum class FallbackReason : std::uint8_t {
    options,         ///< want_algebraic or bits > 1000: exact by design
    scaling,         ///< the differences cannot be scaled exactly into range
    closed_form,     ///< parallel / grazing / pole: a magnitude guard, the rounding test, the
                     ///< irrationality proof or the enclosure width declined
    other_flag,      ///< a flag combination without a closed form here (not expected: the
                     ///< exact classifier's multiple_root without pole, off the sphere)
    convergence,     ///< the kernel's Newton iteration did not converge
    certificate,     ///< the Krawczyk certificate (or selection, den, det J) failed
    rounding,        ///< the rounding test could not decide a coordinate
    enclosure,       ///< an enclosure wider than 2^-bits or out of range
    irrationality,   ///< y* was not proved irrational
};
inline constexpr int fallback_reason_count = 9;

/// Returns the documented name of r ("options", "scaling", ...).
const char* to_string(FallbackReason r) noexcept;

/// Counters of the certified path; add()-able across threads and batches.
struct CertifiedStats {
    std::uint64_t queries = 0;             ///< queries answered
    std::uint64_t classify_fallbacks = 0;  ///< classifications neither the double filter nor the
                                           ///< floating-point expansions could decide (GMP)
    std::uint64_t solve_fallbacks = 0;     ///< answers that needed the exact path
    std::uint64_t non_double_inputs = 0;   ///< queries with a non-binary64 input (always exact)
    std::uint64_t expansion_classified = 0;  ///< classifications decided by the expansions
    /// answers finished in MPFR from the floating-point certificate when its rounding test or
    /// enclosure width declined (sphere: from the certified box, docs/paths.md "Certified path"
    /// step 8; ellipsoid: from the filter's double-double point, docs/ellipsoid.md §9 step 6, also
    /// when its certificate declined); not fallbacks: solve_fallbacks counts only the queries
    /// that ran the whole exact / MPFR path.
    std::uint64_t continued = 0;
    /// solve_fallbacks by the step that failed (index: FallbackReason); they sum to solve_fallbacks.
    std::array<std::uint64_t, fallback_reason_count> fallback_by_reason{};
    void add(const CertifiedStats& o) noexcept {
        queries += o.queries;
        classify_fallbacks += o.classify_fallbacks;
        solve_fallbacks += o.solve_fallbacks;
        non_double_inputs += o.non_double_inputs;
        expansion_classified += o.expansion_classified;
        continued += o.continued;
        for (int i = 0; i < fallback_reason_count; ++i) fallback_by_reason[i] += o.fallback_by_reason[i];
    }
    /// Returns the fallbacks of reason r.
    std::uint64_t fallbacks(FallbackReason r) const noexcept { return fallback_by_reason[static_cast<int>(r)]; }
};

/// Returns exactly what solve_exact(q, opt) returns (status, flags, rounded
/// N, and enclosures containing N of width <= 2^-opt.bits), proving a
/// floating-point result correct and using exact arithmetic only where that
/// proof fails; `stats`, when given, counts the fallbacks.  Throws what solve_exact
/// throws, and std::invalid_argument naming the field for a NaN or infinite
/// input (require_finite).
Result solve_certified(const Query& q, const SolveOptions& opt = {}, CertifiedStats* stats = nullptr);

/// Returns the answer of the chosen path; for Path::fast the enclosures are
/// absent (want_enclosure is ignored) and n is the fast approximation.
Result solve(const Query& q, Path path, const SolveOptions& opt = {}, CertifiedStats* stats = nullptr);

/// Returns, in input order, solve(queries[i], path, opt) for every i, using
/// min(threads, max 256, queries.size()) worker threads (0 = all cores; a
/// thread that cannot start means fewer workers, docs/threads.md).  The
/// output is identical for any thread count.  A record whose solve throws
/// (std::bad_alloc, a resource limit, the fast path given a non-binary64
/// input) does not stop the batch: its Result has a non-empty `error`
/// ("memory exhausted", the exception's what(), or "internal error") and
/// every other Result is its answer.  Throws std::invalid_argument, before
/// any work, only when opt.bits is outside [1, max_bits].  `stats`, when
/// given, receives the summed counters (a failed record counts what it did).
std::vector<Result> solve_batch(const std::vector<Query>& queries, Path path, const SolveOptions& opt = {},
                                unsigned threads = 0, CertifiedStats* stats = nullptr);

/// Writes solve_batch(queries, path, opt, threads, stats) into `out` (resized
/// to queries.size(); every slot overwritten, whatever an earlier call left
/// in it), reusing out's storage: once its capacity suffices no Result is
/// allocated, so a caller that solves batch after batch pays for fresh
/// memory (page faults, on some machines ~1 ns per byte) only once.  Same
/// values, errors and exceptions as solve_batch; on the exception `out` is
/// unchanged.
void solve_batch_into(const std::vector<Query>& queries, std::vector<Result>& out, Path path,
                      const SolveOptions& opt = {}, unsigned threads = 0, CertifiedStats* stats = nullptr);

/// Returns, in input order, solve_fast(queries[i]) for every i (bit for
/// bit), computed by solve_fast_soa in blocks of 256 queries on `threads`
/// worker threads (0 = all cores); rethrows the exception of the smallest
/// index whose solve_fast throws.
std::vector<FastResult> solve_fast_batch(const std::vector<DoubleQuery>& queries, unsigned threads = 0);

/// Writes solve_fast_batch(queries, threads) into `out` (resized to
/// queries.size(), every slot overwritten), reusing out's storage; the same
/// bits and the same exception as solve_fast_batch (then the slots before
/// the failing block's are written, the others unspecified).
void solve_fast_batch_into(const std::vector<DoubleQuery>& queries, std::vector<FastResult>& out,
                           unsigned threads = 0);

}  // namespace alhazen
