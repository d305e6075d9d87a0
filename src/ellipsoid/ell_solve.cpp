// alhazen ellipsoid — the solve flow (docs/ellipsoid.md §3-§6).
//
//   1. make_setup (exact reduction) and classify_setup (exact status/flags);
//      not reflecting: the classification is the answer.
//   2. Closed forms, exact and rational (§3): grazing -> N = L + t (S - L),
//      t = (c - b)/(a - 2b + c) (the tangency point, Corollary E2);
//      receiver on the surface (reflecting) -> N = S.
//   3. Otherwise the certified KKT point (ell_certify.hpp) through the one
//      rounding stage of the library (core::round_coordinate): an oracle per
//      coordinate whose enclosures come from Krawczyk's test at the requested
//      precision.  A coordinate is known exactly when a symmetry fixes it
//      (§3, Lemma E4: s_i = l_i = 0, or s_i = -l_i with s_j = l_j for j != i,
//      give N_i = C_i).  The exact sign of N_i - t (asked by the rounder only
//      when t, a rounding boundary or 0, lies in the enclosure) is decided by
//      enclosures of increasing precision; past the precision cap
//      (max(2 bits, 2048) + 64) the result gets the flag `undecided` with the
//      exact status and flags, N = NaN and no enclosure (§6): the one
//      documented outcome where no N is returned — never a guess.
//   That is Path::exact.  Path::certified first runs the floating-point filter
//   (ell_filter.hpp, docs/ellipsoid.md §9): interval classification, double /
//   double-double approximation, Krawczyk's test in double-double intervals,
//   the rounding test and enclosures on a dyadic grid; when the certificate,
//   the rounding test or the enclosure width declines, the MPFR certificate
//   seeded with the filter's point and the rounding stage above (§9 step 6,
//   counted in CertifiedStats::continued); any other decline, or a decline of
//   that step, runs the steps above (counted per reason in CertifiedStats).
//   Path::fast (§7): the filter's classification and double-double
//   approximation, rounded once; otherwise exact classification, closed forms
//   rounded exactly, the damped double iteration, and the certified N when
//   that declines (never NaN for a reflecting query).
#include <gmpxx.h>
#include <mpfr.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/exact_number.hpp"
#include "core/interval.hpp"
#include "core/resources.hpp"
#include "core/rounding.hpp"
#include "paths/endpoints.hpp"
#include "ellipsoid/ell_approx.hpp"
#include "ellipsoid/ell_certify.hpp"
#include "ellipsoid/ell_filter.hpp"
#include "ellipsoid/ell_internal.hpp"

namespace alhazen::ellipsoid {

namespace {

// The rational N of the closed forms, or false.
bool closed_form(const ExactSetup& st, const Classification& cls, std::array<mpq_class, 3>& n) {
    if (cls.flags.has(Flag::grazing) && st.at_infinity) {  // §8: t* = -<s, d>/q(d)
        const mpq_class t = -st.b / st.cc;
        for (int i = 0; i < 3; ++i) n[i] = st.c[i] + st.s[i] + t * st.l[i];
        return true;
    }
    if (cls.flags.has(Flag::grazing)) {
        const mpq_class t = (st.cc - st.b) / (st.a - 2 * st.b + st.cc);
        for (int i = 0; i < 3; ++i) n[i] = st.c[i] + st.l[i] + t * (st.s[i] - st.l[i]);
        return true;
    }
    if (cls.flags.has(Flag::receiver_on_sphere)) {
        for (int i = 0; i < 3; ++i) n[i] = st.c[i] + st.s[i];
        return true;
    }
    return false;
}

mpq_class scale_pow2(long e) {
    mpq_class p(1);
    if (e >= 0)
        mpq_mul_2exp(p.get_mpq_t(), p.get_mpq_t(), static_cast<mp_bitcnt_t>(e));
    else
        mpq_div_2exp(p.get_mpq_t(), p.get_mpq_t(), static_cast<mp_bitcnt_t>(-e));
    return p;
}

// Lemma E4: sigma flips the axes in `mask` (X_k - C_k -> -(X_k - C_k)); it maps E onto
// itself, and when it fixes S and L or swaps them it fixes the unique N.
bool symmetric_zero(const ExactSetup& st, int i) {
    for (int mask = 1; mask < 8; ++mask) {
        if (!(mask & (1 << i))) continue;
        bool fixes = true, swaps = true;
        for (int k = 0; k < 3; ++k) {
            const bool flip = (mask & (1 << k)) != 0;
            const mpq_class ss = flip ? mpq_class(-st.s[k]) : st.s[k], sl = flip ? mpq_class(-st.l[k]) : st.l[k];
            fixes = fixes && ss == st.s[k] && sl == st.l[k];
            swaps = swaps && !st.at_infinity && ss == st.l[k] && sl == st.s[k];
        }
        if (fixes || swaps) return true;
    }
    return false;
}

// The simplest rational (smallest denominator) in [lo, hi], lo <= hi (continued fractions).
mpq_class simplest_between(const mpq_class& lo, const mpq_class& hi, int depth = 0) {
    if (sgn(lo) <= 0 && sgn(hi) >= 0) return mpq_class(0);
    if (sgn(hi) < 0) return -simplest_between(-hi, -lo, depth);
    mpz_class a;
    mpz_fdiv_q(a.get_mpz_t(), lo.get_num_mpz_t(), lo.get_den_mpz_t());
    if (mpq_class(a) == lo) return mpq_class(a);
    if (mpq_class(a + 1) <= hi || depth > 4000) return mpq_class(a + 1);
    return mpq_class(a) + 1 / simplest_between(1 / (hi - a), 1 / (lo - a), depth + 1);
}

// Lemma E5 (docs/ellipsoid.md §6): a rational point N of the surface is the reflection point
// when n = D(N - C), wl = L - N (or d), ws = S - N satisfy: wl.n > 0, ws.n > 0, det[n, wl, ws] = 0,
// (wl.n)^2 |ws|^2 = (ws.n)^2 |wl|^2, and wl x n = 0 whenever wl x ws = 0.  All exact.
bool exact_reflection_point(const ExactSetup& st, const std::array<mpq_class, 3>& N) {
    std::array<mpq_class, 3> x, n, wl, ws;
    mpq_class qx(0);
    for (int i = 0; i < 3; ++i) {
        x[i] = N[i] - st.c[i];
        n[i] = x[i] / st.axis2[i];
        qx += x[i] * n[i];
        wl[i] = st.at_infinity ? st.l[i] : mpq_class(st.l[i] - x[i]);
        ws[i] = st.s[i] - x[i];
    }
    if (qx != 1) return false;
    auto dot = [](const std::array<mpq_class, 3>& a, const std::array<mpq_class, 3>& b) {
        return mpq_class(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
    };
    auto cross = [](const std::array<mpq_class, 3>& a, const std::array<mpq_class, 3>& b) {
        return std::array<mpq_class, 3>{mpq_class(a[1] * b[2] - a[2] * b[1]), mpq_class(a[2] * b[0] - a[0] * b[2]),
                                        mpq_class(a[0] * b[1] - a[1] * b[0])};
    };
    const mpq_class A = dot(wl, n), B = dot(ws, n);
    if (sgn(A) <= 0 || sgn(B) <= 0) return false;
    const std::array<mpq_class, 3> c = cross(wl, ws);
    if (sgn(dot(n, c)) != 0) return false;
    if (A * A * dot(ws, ws) != B * B * dot(wl, wl)) return false;
    if (sgn(c[0]) == 0 && sgn(c[1]) == 0 && sgn(c[2]) == 0) {
        const std::array<mpq_class, 3> cn = cross(wl, n);
        if (sgn(cn[0]) != 0 || sgn(cn[1]) != 0 || sgn(cn[2]) != 0) return false;
    }
    return true;
}

// A rational candidate for N, tried once per query: the simplest rational in each coordinate's
// certified enclosure, accepted only by exact_reflection_point.
struct Candidate {
    bool tried = false, ok = false;
    std::array<mpq_class, 3> n;
    void attempt(const ExactSetup& st, Certifier& c) {
        if (tried) return;
        tried = true;
        core::MpfrVar lo(64), hi(64);
        const long p = std::max(64L, c.certified_prec()) + 64;
        mpfr_set_prec(lo, static_cast<mpfr_prec_t>(p));
        mpfr_set_prec(hi, static_cast<mpfr_prec_t>(p));
        for (int i = 0; i < 3; ++i) {
            c.get(i, lo, hi);
            mpq_class ql, qh;
            mpfr_get_q(ql.get_mpq_t(), lo);
            mpfr_get_q(qh.get_mpq_t(), hi);
            n[i] = simplest_between(ql, qh);
        }
        ok = exact_reflection_point(st, n);
    }
};

// Thrown by the oracle past the precision cap; solve_mpfr turns it into the flag `undecided`.
struct Undecided : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class Oracle final : public core::CoordinateOracle {
public:
    Oracle(const ExactSetup& st, Certifier& c, int i, long cap, Candidate& cand)
        : st_(st), c_(c), i_(i), cap_(cap), cand_(cand) {}

    bool exact_value(mpq_class& v) override {
        if (!symmetric_zero(st_, i_)) return false;
        v = st_.c[i_];
        return true;
    }

    void enclose(long prec, mpfr_t lo, mpfr_t hi) override {
        long p = prec;
        while (!c_.certify(p)) {
            if (p > cap_) throw Undecided(undecided("the certificate failed"));
            p *= 2;
        }
        c_.get(i_, lo, hi);
    }

    int sign_minus(const mpq_class& t) override {
        mpq_class v;
        if (exact_value(v)) return cmp(v, t) < 0 ? -1 : cmp(v, t) > 0 ? 1 : 0;
        if (cand_.ok) return cmp(cand_.n[i_], t) < 0 ? -1 : cmp(cand_.n[i_], t) > 0 ? 1 : 0;
        long p = std::max(128L, c_.certified_prec());
        const long start = p;
        core::MpfrVar lo(64), hi(64);
        for (;;) {
            mpfr_set_prec(lo, static_cast<mpfr_prec_t>(p + 64));
            mpfr_set_prec(hi, static_cast<mpfr_prec_t>(p + 64));
            enclose(p, lo, hi);
            if (mpfr_cmp_q(lo, t.get_mpq_t()) > 0) return 1;
            if (mpfr_cmp_q(hi, t.get_mpq_t()) < 0) return -1;
            if (p >= 4 * start && !cand_.tried) {  // N_i may equal t: try the rational candidate
                cand_.attempt(st_, c_);
                if (cand_.ok) return cmp(cand_.n[i_], t) < 0 ? -1 : cmp(cand_.n[i_], t) > 0 ? 1 : 0;
            }
            if (p > cap_) throw Undecided(undecided("N_" + std::string(1, "xyz"[i_]) + " - " +
                                                             core::rational_text(t) + " has no certified sign"));
            p *= 2;
        }
    }

private:
    std::string undecided(const std::string& why) const {
        return "undecided: " + why + " up to " + std::to_string(cap_) +
               " bits (docs/ellipsoid.md, \"Undecided\"); no N is reported";
    }
    const ExactSetup& st_;
    Certifier& c_;
    int i_;
    long cap_;
    Candidate& cand_;
};

}  // namespace

}  // namespace alhazen::ellipsoid

namespace alhazen {

using namespace ellipsoid;

namespace {

// Step 3 of the file comment: N rounded (and enclosed) through the rounding stage from the
// certifier's enclosures.
void round_certified(const ExactSetup& st, Certifier& cert, const SolveOptions& opt, Result& r) {
    const long cap = std::max(2L * opt.bits, 2048L) + 64;
    bool all_exact = true;
    Candidate cand;
    try {
        for (int i = 0; i < 3; ++i) {
            Oracle o(st, cert, i, cap, cand);
            const core::RoundedCoordinate rc = core::round_coordinate(o, opt.bits, opt.want_enclosure);
            r.n[i] = rc.n;
            if (opt.want_enclosure) r.enclosure[i] = rc.enclosure;
            all_exact = all_exact && rc.exact;
        }
    } catch (const Undecided&) {  // §6: the exact status and flags, no N, never a guess
        r.classification.flags.set(Flag::undecided);
        const double nan = std::numeric_limits<double>::quiet_NaN();
        r.n = {nan, nan, nan};
        r.enclosure = {};
        r.n_exact = false;
        return;
    }
    r.n_exact = all_exact;
    if (cand.ok) {  // N is the rational point cand.n exactly (Lemma E5): report it as such
        for (int i = 0; i < 3; ++i) {
            r.n[i] = core::round_rational(cand.n[i]);
            if (opt.want_enclosure) r.enclosure[i].lo = r.enclosure[i].hi = core::rational_text(cand.n[i]);
        }
        r.n_exact = true;
    }
}

// The MPFR path (Path::exact, and the certified path's fallback): steps 1-3 of the file comment.
Result solve_mpfr(const EllipsoidQuery& q, const SolveOptions& opt) {
    core::RecordBudget budget;
    const ExactSetup st = make_setup(q);
    Result r;
    r.classification = classify_setup(st, q);
    if (r.classification.status != Status::reflects) return r;
    std::array<mpq_class, 3> exact;
    if (closed_form(st, r.classification, exact)) {
        for (int i = 0; i < 3; ++i) {
            r.n[i] = core::round_rational(exact[i]);
            if (opt.want_enclosure) r.enclosure[i].lo = r.enclosure[i].hi = core::rational_text(exact[i]);
        }
        r.n_exact = true;
        return r;
    }
    Certifier cert(st);
    round_certified(st, cert, opt, r);
    return r;
}

// §9 step 6: the filter's double-double point m, certified in MPFR (Certifier::certify_from:
// one Newton step at the working precision, Krawczyk's test there), then the MPFR path's
// rounding stage; the classification is the filter's.  False, r unchanged, when that first
// certificate fails or the rounding stage finds the query undecided (§6): the whole MPFR
// path then answers.
bool solve_continued(const EllipsoidQuery& q, const DoubleSetup& ds, const KktPoint& m, const SolveOptions& opt,
                     Result& r) {
    core::RecordBudget budget;
    const ExactSetup st = make_setup(q, false);
    Certifier cert(st);
    const double hi[3] = {m.x[0].h, m.x[1].h, m.x[2].h}, lo[3] = {m.x[0].l, m.x[1].l, m.x[2].l};
    if (!cert.certify_from(hi, lo, m.mu, std::ilogb(ds.up) - st.e, opt.bits)) return false;
    Result out;
    out.classification = r.classification;
    round_certified(st, cert, opt, out);
    if (out.classification.flags.has(Flag::undecided)) return false;
    r = out;
    return true;
}

Result mpfr_fallback(const EllipsoidQuery& q, const SolveOptions& opt, CertifiedStats* stats, FallbackReason why) {
    if (stats) {
        ++stats->solve_fallbacks;
        ++stats->fallback_by_reason[static_cast<int>(why)];
    }
    return solve_mpfr(q, opt);
}

// The largest bits the filter serves (its enclosures are ~2^-70 wide on the Earth).
constexpr int filter_max_bits = 100;

// §9 steps 4-5: Krawczyk's test in double-double intervals at m, the rounding test and the
// enclosures; true when all passed (r.n and r.enclosure set), else false and the step that
// declined in why.
bool filter_certify_round(const DoubleSetup& ds, const KktPoint& m, const SolveOptions& opt, Result& r,
                          FallbackReason& why) {
    std::array<paths::DI, 3> n;
    why = FallbackReason::certificate;
    if (!certify_dd(ds, m, n)) return false;
    for (int i = 0; i < 3; ++i) {
        why = FallbackReason::rounding;
        if (!paths::di_round_nearest(n[i], r.n[i])) return false;
        why = FallbackReason::enclosure;
        if (opt.want_enclosure &&
            (!(2.0 * n[i].r <= std::ldexp(1.0, -(opt.bits + 1))) ||
             !paths::endpoints(n[i], -(opt.bits + 3), r.enclosure[i].lo, r.enclosure[i].hi)))
            return false;
    }
    return true;
}

// The certified path (docs/ellipsoid.md §9): the floating-point filter, else the MPFR path.
Result solve_filtered(const EllipsoidQuery& q, const SolveOptions& opt, CertifiedStats* stats) {
    require_finite_fields(q);
    DoubleSetup ds;
    if (!make_double_setup(q, ds)) {
        if (stats && !is_double_ellipsoid_query(q)) ++stats->non_double_inputs;
        return mpfr_fallback(q, opt, stats, FallbackReason::scaling);
    }
    Result r;
    if (!classify_double(ds, r.classification)) {
        if (stats) ++stats->classify_fallbacks;
        return mpfr_fallback(q, opt, stats, FallbackReason::other_flag);
    }
    if (r.classification.status != Status::reflects) return r;
    if (opt.want_enclosure && opt.bits > filter_max_bits) return mpfr_fallback(q, opt, stats, FallbackReason::options);
    if (has_symmetric_coordinate(ds)) return mpfr_fallback(q, opt, stats, FallbackReason::other_flag);
    KktPoint m;
    if (!approximate_dd(ds, m)) return mpfr_fallback(q, opt, stats, FallbackReason::convergence);
    FallbackReason why{};
    if (filter_certify_round(ds, m, opt, r, why)) {
        r.n_exact = false;  // as the MPFR path: no coordinate fixed by symmetry, no rational candidate asked for
        return r;
    }
    // Step 6: continue from m in MPFR (the whole MPFR path when that declines).
    if (solve_continued(q, ds, m, opt, r)) {
        if (stats) ++stats->continued;
        return r;
    }
    return mpfr_fallback(q, opt, stats, why);
}

// The fast path of before the filter (exact classification in GMP); NaN when unconverged.
FastResult solve_fast_exact(const EllipsoidQuery& q) {
    core::RecordBudget budget;
    const ExactSetup st = make_setup(q);
    FastResult r;
    r.classification = classify_setup(st, q);
    if (r.classification.status != Status::reflects) return r;
    std::array<mpq_class, 3> exact;
    if (closed_form(st, r.classification, exact)) {
        for (int i = 0; i < 3; ++i) r.n[i] = core::round_rational(exact[i]);
        return r;
    }
    const LocalFrame f = make_frame(st);
    V3d dl, X;
    double mu = 0;
    bool quadratic = false;
    if (!approximate_kkt(f, dl, mu, &quadratic) || !quadratic) {
        r.n = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(),
               std::numeric_limits<double>::quiet_NaN()};
        return r;
    }
    for (int i = 0; i < 3; ++i) X[i] = f.P[i] + dl[i];
    for (int i = 0; i < 3; ++i)
        // C_i + 2^e X_i formed exactly, rounded once (mpq's get_d truncates).
        r.n[i] = core::round_rational(symmetric_zero(st, i) ? st.c[i]
                                                            : mpq_class(st.c[i] + mpq_class(X[i]) * scale_pow2(st.e)));
    return r;
}

}  // namespace

Result solve_ellipsoid(const EllipsoidQuery& q, Path path, const SolveOptions& opt, CertifiedStats* stats) {
    if (opt.bits < 1 || opt.bits > max_bits)
        throw std::invalid_argument("bits must be from 1 to " + std::to_string(max_bits) + ", got " +
                                    std::to_string(opt.bits));
    if (path == Path::fast) {
        const FastResult f = solve_ellipsoid_fast(q);
        Result r;
        r.classification = f.classification;
        r.n = f.n;
        return r;
    }
    if (path == Path::exact) return solve_mpfr(q, opt);
    if (stats) ++stats->queries;
    return solve_filtered(q, opt, stats);
}

Result solve_ellipsoid(const EllipsoidQuery& q, Path path, const SolveOptions& opt) {
    return solve_ellipsoid(q, path, opt, nullptr);
}

FastResult solve_ellipsoid_fast(const EllipsoidQuery& q) {
    require_finite_fields(q);
    DoubleSetup ds;
    FastResult r;
    if (make_double_setup(q, ds) && classify_double(ds, r.classification)) {
        if (r.classification.status != Status::reflects) return r;
        KktPoint m;
        if (!has_symmetric_coordinate(ds) && approximate_dd(ds, m)) {
            for (int i = 0; i < 3; ++i) r.n[i] = rounded_coordinate(ds, m, i);
            return r;
        }
    }
    r = solve_fast_exact(q);
    if (r.classification.status == Status::reflects && !(std::isfinite(r.n[0]) && std::isfinite(r.n[1]) && std::isfinite(r.n[2]))) {
        // Never NaN for a reflecting query: the double iteration did not converge, so the
        // certified N (correctly rounded) is the answer -- NaN only with the flag undecided (§6).
        SolveOptions o;
        o.want_enclosure = false;
        const Result c = solve_mpfr(q, o);
        r.n = c.n;
        if (c.classification.flags.has(Flag::undecided)) r.classification.flags.set(Flag::undecided);
    }
    return r;
}

bool ellipsoid_datum(const std::string& name, Point& axes) {
    const char* rf = name == "wgs84" ? "298257223563" : name == "grs80" ? "298257222101" : nullptr;
    if (!rf) return false;
    // f = 10^9 / rf_int; b = a (1 - f) = a (rf_int - 10^9) / rf_int, exactly.
    const mpz_class a = 6378137, k(rf), g = 1000000000;
    const mpq_class b(a * (k - g), k);  // canonicalised below
    mpq_class bc = b;
    bc.canonicalize();
    const NumberParse pa = parse_number("6378137"), pb = parse_number(core::rational_text(bc));
    if (!pa.ok || !pb.ok) throw std::logic_error("datum constants do not parse");
    axes = {pa.value, pa.value, pb.value};
    return true;
}

}  // namespace alhazen
