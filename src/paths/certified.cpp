// alhazen paths — the certified path (docs/paths.md, "Certified path").
//
// Returns exactly what solve_exact returns.  Flow:
//   - a NaN or infinite input: std::invalid_argument naming the field
//     (require_finite), the same as the fast and exact paths;
//   - bits outside [1, max_bits], or want_algebraic: the exact path (the
//     former throws there; the latter needs the exact description);
//   - a non-binary64 input: the exact path (counted in non_double_inputs);
//   - classification: the filter (filters.hpp), else exact classify
//     (classify_fallbacks); not reflecting: the classification is the answer
//     (solve_exact returns nothing else then);
//   - reflecting with a flag: receiver_on_sphere gives N = S exactly (the
//     exact path's answer: rational, lo == hi); parallel, grazing and pole
//     their closed forms (degenerate.hpp: correctly rounded when decided,
//     rational coordinates as points, the others proved irrational); any
//     step declining sends the query to the exact path (solve_fallbacks);
//   - otherwise the kernel's approximation, the certificate (krawczyk.hpp),
//     the irrationality proof (irrationality.hpp: y* irrational, so N is not
//     reported exactly by the exact path), a rounding test per coordinate,
//     and enclosures of width <= 2^-bits; a coordinate whose rounding test or
//     enclosure width declines is continued in MPFR from the certified box
//     (continuation.hpp; counted in CertifiedStats::continued); any other
//     failure, or a decline of the continuation: the exact path.
// Rounding test: with the enclosure v in [c - r, c + r] and n = RN(c), the
// exact path's RN(v) equals n when |v - n| < half the smaller gap from n to
// its neighbours (ties impossible: strict).  A coordinate with S_i = L_i = C_i
// is C_i exactly; the exact path then reports it as an exact point, and so
// does this path (its text is the canonical rational of C_i).
// Enclosure text: endpoints rounded outward to the grid 2^-(bits+3) and
// kept binary (core::dyadic_endpoint; written by the writers in MPFR's "%Ra" form, core::hex_dyadic); 2r <= 2^-(bits+1) guarantees width <= 2^-bits.
// <cmath> before <gmpxx.h>: else gmpxx's ::sqrt templates make every std::sqrt(double)
// of this file a libm call despite -fno-math-errno (docs/numeric.md).
#include <cmath>

#include <gmpxx.h>

#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <utility>

#include "alhazen/alhazen.hpp"
#include "core/exact_number.hpp"
#include "core/number_text.hpp"
#include "paths/continuation.hpp"
#include "paths/degenerate.hpp"
#include "paths/endpoints.hpp"
#include "paths/filters.hpp"
#include "paths/fma_dispatch.hpp"
#include "paths/kernel.hpp"
#include "paths/krawczyk.hpp"
#include "paths/paths_internal.hpp"
#include "paths/irrationality.hpp"

namespace alhazen {
namespace paths {

namespace {

/// The largest bits the certified path serves: the double-double enclosures up to ~100, the
/// continuation in MPFR (continuation.hpp) beyond.
constexpr int certified_max_bits = 1000;

// The rounding test: sets n = RN(v) when certain (interval.hpp).
bool rounded(const DI& v, double& n) { return di_round_nearest(v, n); }

// Sets res to the exact path's answer; returns true (the kernel's "answered
// by the exact path").
bool exact_fallback(const Query& q, const SolveOptions& opt, CertifiedStats* st, FallbackReason why, Result& res) {
    if (st) {
        ++st->solve_fallbacks;
        ++st->fallback_by_reason[static_cast<int>(why)];
    }
    res = solve_exact(q, opt);
    return true;
}

// An Endpoint that is not the default one (text form, no text, zero bits).
inline bool is_set(const Endpoint& e) noexcept {
    return e.form() != Endpoint::Form::text || !e.stored_text().empty() || e.negative() || e.mantissa_hi() != 0 ||
           e.mantissa_lo() != 0 || e.exponent() != 0;
}

// A closed-form answer (degenerate.hpp): N correctly rounded, rational
// coordinates as exact points (the exact path's text), irrational ones (proved
// by closed_facts) as enclosures; false when a step declines.
template <bool F>
ALHAZEN_INLINE bool closed_answer(const DoubleQuery& q, const FilterValues& fv, ClosedKind ck, const SolveOptions& opt,
                                  Result& res, bool& continued) {
    ClosedN cn;
    ClosedFacts facts;
    const ExactDiffs e = exact_diffs(q, 1.0 / fv.up);
    if (!closed_form_n<F>(q, e, fv.up, ck, cn) || !round_closed(q, ck, cn, res.n) ||
        !closed_facts(q, ck, cn, opt.want_enclosure, facts))
        return false;
    res.n_exact = facts.rational[0] && facts.rational[1] && facts.rational[2];
    if (!opt.want_enclosure) return true;
    for (int i = 0; i < 3; ++i) {
        if (facts.rational[i]) {
            res.enclosure[i].lo = facts.text[i];
            res.enclosure[i].hi = std::move(facts.text[i]);
        } else if (!(2.0 * cn.n[i].r <= exact_pow2(-(opt.bits + 1))) ||
                   !endpoints(cn.n[i], -(opt.bits + 3), res.enclosure[i].lo, res.enclosure[i].hi)) {
            // Too wide for 2^-bits (large |N|, or bits > 100): the same formula in MPFR.
            if (!closed_form_enclosure(q, e, fv.up, ck, i, opt.bits, res.enclosure[i].lo, res.enclosure[i].hi))
                return false;
            continued = true;
        }
    }
    return true;
}

template <bool F>
ALHAZEN_INLINE bool certified_kernel(const Query& query, const DoubleQuery& q, const SolveOptions& opt,
                                     CertifiedStats* st, Result& res) {
    FilterValues fv;
    FilterReason why = FilterReason::static_bound;
    res.classification = classify_filtered(q, fv, [&query] { return classify(query); }, &why);
    if (st && is_fallback(why)) ++st->classify_fallbacks;
    if (st && why == FilterReason::expansion) ++st->expansion_classified;
    if (res.classification.status != Status::reflects) return false;
    const Flags fl = res.classification.flags;
    if (!fl.empty()) {
        if (fl.has(Flag::receiver_on_sphere)) {
            // N = S exactly (x = 1, y = 0): the exact path's rational answer.
            for (int i = 0; i < 3; ++i) res.n[i] = q.s[i] + 0.0;  // an exact 0 is +0
            res.n_exact = true;
            if (opt.want_enclosure)
                for (int i = 0; i < 3; ++i)
                    res.enclosure[i].lo = res.enclosure[i].hi = core::double_endpoint(q.s[i]);
            return false;
        }
        ClosedKind ck;  // parallel, grazing, pole: closed forms (degenerate.hpp)
        if (!fv.ok) return exact_fallback(query, opt, st, FallbackReason::scaling, res);
        if (!closed_kind_of(fl, ck)) return exact_fallback(query, opt, st, FallbackReason::other_flag, res);
        bool continued = false;
        if (closed_answer<F>(q, fv, ck, opt, res, continued)) {
            if (st && continued) ++st->continued;
            return false;
        }
        return exact_fallback(query, opt, st, FallbackReason::closed_form, res);
    }
    if (!fv.ok) return exact_fallback(query, opt, st, FallbackReason::scaling, res);
    const ExactDiffs e = exact_diffs(q, 1.0 / fv.up);
    if (!e.exact) return exact_fallback(query, opt, st, FallbackReason::scaling, res);
    PlaneApprox pa = plane_solve<F>(fv);
    if (!pa.ok) parallel_start(fv, pa.x, pa.y);
    const Refined rf = refine_xy<F>(e, fv, pa.x, pa.y, pa.ok ? 6 : 10, 0x1p-20);
    if (!rf.converged) return exact_fallback(query, opt, st, FallbackReason::convergence, res);
    CertifiedN cn;
    const double wmax = exact_pow2(-(opt.bits + 1));  // 2r <= 2^-(bits+1): width <= 2^-bits
    if (!certify_root<F>(q, e, fv.up, rf.x, rf.y, cn)) return exact_fallback(query, opt, st, FallbackReason::certificate,
                                                                             res);
    // Rounding and enclosures per coordinate; a coordinate the double-double enclosure does not
    // decide (rounding) or serve (width, range) is continued in MPFR from the certified box
    // (continuation.hpp) once y* is proved irrational.
    std::array<bool, 3> redo_round{}, redo_enclosure{};
    bool redo = false;
    FallbackReason redo_why = FallbackReason::enclosure;
    for (int i = 0; i < 3; ++i) {
        if (e.s[i].h == 0.0 && e.s[i].l == 0.0 && e.l[i].h == 0.0 && e.l[i].l == 0.0) {
            res.n[i] = q.center[i] + 0.0;  // N_i = C_i exactly (an exact 0 is +0)
            if (opt.want_enclosure) res.enclosure[i].lo = res.enclosure[i].hi = core::double_endpoint(q.center[i]);
            continue;
        }
        if (!rounded(cn.n[i], res.n[i])) {
            redo = redo_round[i] = redo_enclosure[i] = true;
            if (redo_why == FallbackReason::enclosure) redo_why = FallbackReason::rounding;
            continue;
        }
        if (opt.want_enclosure) {
            if (!(2.0 * cn.n[i].r <= wmax) ||
                !endpoints(cn.n[i], -(opt.bits + 3), res.enclosure[i].lo, res.enclosure[i].hi))
                redo = redo_enclosure[i] = true;
        }
    }
    // y* irrational: the exact path reports an interval answer (n_exact false).  A tangent line
    // LS (G = 0, decided exactly by the expansions) makes y_T a rational root of r: then the
    // cofactor r / (y - y_T) is tested instead (irrationality.hpp).
    // Classified by the expansions (the bounds left a sign undecided, as at G = 0): the tangent
    // test first (the modular test of r fails on all 30 primes there, the costly way).
    const bool irrational = why == FilterReason::expansion
                                ? tangent_line_root_irrational(q) || quartic_has_no_rational_root(q)
                                : quartic_has_no_rational_root(q) || tangent_line_root_irrational(q);
    if (!irrational) return exact_fallback(query, opt, st, FallbackReason::irrationality, res);
    if (redo) {
        const CertifiedBox box{rf.x, rf.y, cn.xs, cn.ys};
        if (!continue_in_mpfr(q, e, fv.up, box, opt.bits, opt.want_enclosure, redo_round, redo_enclosure, res))
            return exact_fallback(query, opt, st, redo_why, res);
        if (st) ++st->continued;
    }
    res.n_exact = false;
    return false;
}

using CertFn = bool (*)(const Query&, const DoubleQuery&, const SolveOptions&, CertifiedStats*, Result&);

bool cert_generic(const Query& qq, const DoubleQuery& q, const SolveOptions& o, CertifiedStats* s, Result& r) {
    return certified_kernel<false>(qq, q, o, s, r);
}

ALHAZEN_TARGET_FMA bool cert_fma(const Query& qq, const DoubleQuery& q, const SolveOptions& o, CertifiedStats* s,
                                 Result& r) {
    return certified_kernel<true>(qq, q, o, s, r);
}

// Sets every member of `r` but the enclosures to its default, keeping the
// storage (no allocation; members already at their defaults untouched).
void reset_but_enclosures(Result& r) noexcept {
    r.classification = Classification{};
    r.n = {};
    r.n_exact = false;
    r.has_algebraic = false;
    AlgebraicDescription& a = r.algebraic;
    if (!a.kind.empty() || !a.factor.empty() || !a.lo.empty() || !a.hi.empty() || !a.x_expression.empty())
        a = AlgebraicDescription{};
    r.error.clear();
}

void clear_enclosures(Result& r) noexcept {
    for (Enclosure& e : r.enclosure) {
        if (is_set(e.lo)) e.lo = Endpoint();
        if (is_set(e.hi)) e.hi = Endpoint();
    }
}

}  // namespace

Result solve_certified_generic(const Query& query, const SolveOptions& opt, CertifiedStats* stats) {
    Result r;
    solve_certified_into(query, opt, stats, false, r);
    return r;
}

Result solve_certified_with(const Query& query, const SolveOptions& opt, CertifiedStats* stats, bool allow_fma) {
    Result r;
    solve_certified_into(query, opt, stats, allow_fma, r);
    return r;
}

void solve_certified_into(const Query& query, const SolveOptions& opt, CertifiedStats* stats, bool allow_fma,
                          Result& out) {
    require_finite(query);  // NaN / infinity: std::invalid_argument naming the field, as on every path
    if (stats) ++stats->queries;
    if (opt.bits < 1 || opt.bits > max_bits) {
        out = solve_exact(query, opt);  // throws the exact path's error
        return;
    }
    const std::optional<DoubleQuery> q = to_double_query(query);
    if (!q) {
        if (stats) ++stats->non_double_inputs;
        out = solve_exact(query, opt);
        return;
    }
    if (opt.want_algebraic || opt.bits > certified_max_bits) {
        exact_fallback(query, opt, stats, FallbackReason::options, out);
        return;
    }
    static const CertFn impl = pick_instantiation(&cert_generic, &cert_fma);  // thread-safe one-time choice
    // The kernel's own answer (not the exact path's) writes all three
    // enclosures exactly when it reflects and opt.want_enclosure (the
    // continuation in MPFR writes those it redoes), and none otherwise: so
    // the enclosures are reset only when they are not written (no endpoint
    // reset and then assigned again on the common answer).
    reset_but_enclosures(out);
    if (!(allow_fma ? impl : &cert_generic)(query, *q, opt, stats, out) &&
        !(out.classification.status == Status::reflects && opt.want_enclosure))
        clear_enclosures(out);
}

}  // namespace paths

Result solve_certified(const Query& q, const SolveOptions& opt, CertifiedStats* stats) {
    return paths::solve_certified_with(q, opt, stats, true);
}

}  // namespace alhazen
