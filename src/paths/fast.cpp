// alhazen paths — the fast path: exact classification (filtered, with exact
// fallback) and N in double / double-double arithmetic (docs/paths.md,
// "Fast path").
//
// Cases:
//   - status not reflects: no N;
//   - on the sphere: N = S                    (exact)
//   - parallel:      N = C + R l/|l|
//   - grazing:       N = L + t (S-L), t = (K-B)/(A-2B+K), the tangency point
//   - pole:          N = C + x s + y0 l, y0 = -1/(2b), x = (1 + sqrt D)/(2a)
//     (these three: closed forms in double-double intervals, correctly
//     rounded when the enclosure decides, degenerate.hpp; else exactly: GMP)
//   - otherwise (multiple_root without pole cannot happen off the sphere):
//     kernel.hpp, stage 1 in double on the circle, stage 2 Newton in
//     double-double on (p, q).
// The kernel is compiled twice, with and without FMA (run-time dispatch,
// fma_dispatch.hpp); both give the stated error bound.  A valid input never yields NaN or inf:
// inputs whose differences cannot be scaled into range, and inputs where the
// double-double Newton iteration does not converge (quadratic error model and
// the a-posteriori bound step_error_bounded, kernel.hpp: it covers the
// Jacobian's rounding and its change over the step, e.g. a tiny sphere with
// C nearly on the segment SL, docs/paths.md) within 6 steps or lands on a root that fails the selection conditions (ill-conditioned
// near-double roots, e.g. S within a few ulps of the sphere with L near its
// tangent plane), are answered by the exact path, rounded.
// Failures are exceptions, never answers: a NaN or infinite input throws
// std::invalid_argument naming the field (require_finite, as on the other
// paths), and an exception of the exact fallback (std::bad_alloc, a resource
// limit) propagates to the caller; no N is ever made up.
// <cmath> before <gmpxx.h>: gmpxx.h declares its own ::sqrt templates (mpz, mpf)
// first otherwise, and GCC then compiles every std::sqrt(double) of the kernels
// to a call of libm's sqrt (with its errno wrapper) instead of the one
// instruction -fno-math-errno allows (sqrtsd); same value, correctly rounded.
#include <cmath>

#include <gmpxx.h>

#include "alhazen/alhazen.hpp"
#include "core/rounding.hpp"
#include "paths/dd.hpp"
#include "paths/degenerate.hpp"
#include "paths/filters.hpp"
#include "paths/fma_dispatch.hpp"
#include "paths/kernel.hpp"
#include "paths/paths_internal.hpp"

namespace alhazen {
namespace paths {

namespace {

bool finite3(const std::array<double, 3>& n) {
    return std::isfinite(n[0]) && std::isfinite(n[1]) && std::isfinite(n[2]);
}

// The selection conditions of docs/derivation.md §3.2, Theorem 2 (x > 0, y >= 0, N.S >= 1, N.L >= 1),
// checked in double with a relative slack: a Newton iteration that converged
// to another root of {p, q} fails them.
bool selection_holds(const FilterValues& fv, double r, double x, double y) noexcept {
    const double r2 = r * r, A = fv.a_r2 + r2, B = fv.b, K = fv.k_r2 + r2;
    const double ns = (x * A + y * B) - r2, nl = (x * B + y * K) - r2;
    const double scale = (std::fabs(x) * A + std::fabs(y) * (std::fabs(B) + K)) + r2;
    return x > 0.0 && y >= 0.0 && ns >= -0x1p-30 * scale && nl >= -0x1p-30 * scale;
}

// Sets n to the exact path's N, rounded (fallback for unscalable inputs and
// for inputs where the double method cannot confirm convergence:
// near-double roots).  Throws what solve_exact throws.
void exact_fallback(const DoubleQuery& q, std::array<double, 3>& n) {
    SolveOptions opt;
    opt.want_enclosure = false;
    n = solve_exact(to_query(q), opt).n;
}

// Sets n to the tangency point T = L + t (S - L), t = (K - B)/(A - 2B + K),
// rounded exactly (it is rational).  Throws only std::bad_alloc.
void grazing_point(const DoubleQuery& q, std::array<double, 3>& n) {
    mpq_class s[3], l[3], A = 0, B = 0, K = 0;
    for (int i = 0; i < 3; ++i) {
        s[i] = mpq_class(q.s[i]) - mpq_class(q.center[i]);
        l[i] = mpq_class(q.l[i]) - mpq_class(q.center[i]);
        A += s[i] * s[i];
        B += s[i] * l[i];
        K += l[i] * l[i];
    }
    const mpq_class t = (K - B) / (A - 2 * B + K);
    for (int i = 0; i < 3; ++i)
        n[i] = core::round_rational(mpq_class(q.l[i]) + t * (mpq_class(q.s[i]) - mpq_class(q.l[i])));
}

template <bool F>
ALHAZEN_INLINE FastResult fast_kernel(const DoubleQuery& q) {
    FastResult out;
    FilterValues fv;
    out.classification = classify_filtered(q, fv, [&q] { return classify(to_query(q)); });
    if (out.classification.status != Status::reflects) return out;
    const Flags fl = out.classification.flags;
    if (fl.has(Flag::receiver_on_sphere)) {
        for (int i = 0; i < 3; ++i) out.n[i] = q.s[i] + 0.0;  // N = S exactly (an exact 0 is +0)
        return out;
    }
    if (!fv.ok) {
        exact_fallback(q, out.n);
        return out;
    }
    ClosedKind ck;
    if (closed_kind_of(fl, ck)) {
        const ExactDiffs e = exact_diffs(q, 1.0 / fv.up);
        // Parallel, grazing, pole: the closed form, correctly rounded when its
        // enclosure decides (degenerate.hpp), else exactly (GMP).
        ClosedN cn;
        if (closed_form_n<F>(q, e, fv.up, ck, cn) && round_closed(q, ck, cn, out.n)) return out;
        if (ck == ClosedKind::grazing)
            grazing_point(q, out.n);
        else
            exact_fallback(q, out.n);
    } else {
        // The generic case never reads e.exact (the filter's scaling is exact for the
        // rounded differences; a low part lost to underflow is below the contract's
        // absolute term): its 13 checks are skipped, as in the SIMD kernel.
        const ExactDiffs e = exact_diffs<false>(q, 1.0 / fv.up);
        PlaneApprox pa = plane_solve<F>(fv);
        if (!pa.ok) parallel_start(fv, pa.x, pa.y);
        const Refined rf = refine_xy<F, true>(e, fv, pa.x, pa.y, pa.ok ? 6 : 10, 0x1p-20);
        for (int i = 0; i < 3; ++i) out.n[i] = dd_round(dd_add_d<F>(dd_scale(rf.n[i], fv.up), q.center[i]));
        const bool good = finite3(out.n) && rf.converged && selection_holds(fv, e.r, rf.x.h, rf.y.h);
        if (!good) exact_fallback(q, out.n);
    }
    // A non-finite approximation (overflow inside the double method): the
    // exact path's N, finite for binary64 inputs (paths.hpp, FastResult).
    if (!finite3(out.n)) exact_fallback(q, out.n);
    return out;
}

using FastFn = FastResult (*)(const DoubleQuery&);

FastResult fast_generic(const DoubleQuery& q) { return fast_kernel<false>(q); }

ALHAZEN_TARGET_FMA FastResult fast_fma(const DoubleQuery& q) { return fast_kernel<true>(q); }

FastResult fast_dispatch(const DoubleQuery& q) {
    static const FastFn impl = pick_instantiation(&fast_generic, &fast_fma);  // thread-safe one-time choice
    return impl(q);
}

}  // namespace

/// Returns the generic (no-FMA) instantiation's answer; used by tests to
/// check that both instantiations meet the error bound.  It is noexcept
/// (paths_internal.hpp): an exception (non-finite input, exhausted memory)
/// terminates the test instead of yielding a made-up answer.
FastResult solve_fast_generic(const DoubleQuery& q) noexcept {
    require_finite(q);
    return fast_generic(q);
}

FastResult solve_fast_instantiation(const DoubleQuery& q, bool fma) {
    require_finite(q);
    return fma && cpu_has_fma() ? fast_fma(q) : fast_generic(q);
}

}  // namespace paths

FastResult solve_fast(const DoubleQuery& q) {
    require_finite(q);
    return paths::fast_dispatch(q);
}

}  // namespace alhazen
