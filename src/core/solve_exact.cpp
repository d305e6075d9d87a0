// alhazen core — the exact path: solve_exact.
//
// Pipeline (docs/derivation.md §1-§4):
//  1. Exact classification (predicates.cpp).  Invalid and shadowed queries
//     stop here.  For parallel input, S on the sphere, grazing, the pole
//     and a repeated solution root, the classification already gives x, y
//     exactly in Q(sqrt d).
//  2. Otherwise y* is a simple root of r.  Fast certified isolation first
//     (fast_select, isolation_fast.cpp): r's roots are approximated in double (Aberth, one
//     scaled copy per Newton-polygon scale; clusters of close roots are
//     separated by exact integer Taylor shifts), a candidate's bracket is
//     certified by an exact sign change of r at dyadic endpoints, and the
//     selection rule is checked strictly on the whole bracket by interval
//     arithmetic; uniqueness of the reflection point then proves the bracket
//     isolates y* (proof at fast_select).  When that does not succeed (r not
//     square-free, or an undecided filter), r's square-free part f
//     (primitive integer) is isolated by CGAL (isolation.cpp), and the
//     selection rule of Theorem 2 (y >= 0, xnum den > 0, u den >= 0,
//     w den >= 0) is evaluated by exact signs at each real root (interval
//     filter first, gcd-based exact test when the filter cannot decide;
//     refinement.cpp).  The pole root y0 (den = 0) is skipped: it is the
//     solution only in the pole case, already handled.
//  3. A rational y* (detected exactly, refinement.cpp) makes N rational.
//  4. Each coordinate N_i = C_i + x s_i + y l_i is rounded and enclosed by
//     rounding.cpp, with exact sign tests for rounding boundaries.  x* is
//     enclosed both as xnum/den and by the quadratic formula from p = 0
//     (branch decided by an exact sign), intersected: the second stays
//     well-conditioned near the pole, where xnum and den both vanish.
//  5. On request, the algebraic description as text (algebraic_text.cpp).
// Degenerate cases handled here: parallel (Q(sqrt K)), S on the sphere,
// grazing (rational T), pole (Q(sqrt D)), repeated solution root (Q(sqrt
// Delta)), rational simple roots, coordinates that are exactly 0 or exactly
// a rounding boundary, overflow past DBL_MAX, subnormal coordinates.
#include <algorithm>
#include <stdexcept>
#include <string>

#include "alhazen/alhazen.hpp"
#include "core/exact_solver.hpp"
#include "core/interval.hpp"
#include "core/algebraic_text.hpp"
#include "core/isolation.hpp"
#include "core/isolation_fast.hpp"
#include "core/resources.hpp"
#include "core/rounding.hpp"

namespace alhazen::core {

namespace {

// N_i = alpha + beta sqrt(d).
class QuadCoordinate final : public CoordinateOracle {
public:
    QuadCoordinate(mpq_class alpha, mpq_class beta, const mpq_class& d)
        : alpha_(std::move(alpha)), beta_(std::move(beta)), d_(d) {}
    bool exact_value(mpq_class& v) override {
        if (sgn(d_) != 0 && sgn(beta_) != 0) return false;
        v = alpha_;
        return true;
    }
    void enclose(long prec, mpfr_t lo, mpfr_t hi) override {
        mpfr_prec_t p = static_cast<mpfr_prec_t>(prec + 32);
        Ival s(p), b(p), a(p), r(p);
        iv_set(s, d_);
        iv_sqrt(s, s);
        iv_set(b, beta_);
        iv_set(a, alpha_);
        iv_mul(r, b, s);
        iv_add(r, r, a);
        mpfr_set(lo, r.lo, MPFR_RNDD);
        mpfr_set(hi, r.hi, MPFR_RNDU);
    }
    int sign_minus(const mpq_class& t) override { return quad_sign(Quad(alpha_ - t, beta_), d_); }

private:
    mpq_class alpha_, beta_;
    const mpq_class& d_;
};

// N_i = C_i + s_i xnum(y*)/den(y*) + l_i y*.
class AlgebraicCoordinate final : public CoordinateOracle {
public:
    AlgebraicCoordinate(ExactSolution& sol, int i) : sol_(sol), i_(i) {}
    bool exact_value(mpq_class& v) override {
        const Invariants& inv = sol_.ec.inv;
        if (sgn(inv.s[i_]) != 0 || sgn(inv.l[i_]) != 0) return false;
        v = inv.ctr[i_];
        return true;
    }
    void enclose(long prec, mpfr_t lo, mpfr_t hi) override {
        const Invariants& inv = sol_.ec.inv;
        enclose_xy(sol_, prec);
        const Ival &x = *sol_.x_enc, &y = *sol_.y_enc;
        mpfr_prec_t p = x.prec();
        Ival t(p), r(p);
        iv_set(t, inv.s[i_]);
        iv_mul(r, t, x);
        iv_set(t, inv.l[i_]);
        iv_mul(t, t, y);
        iv_add(r, r, t);
        iv_set(t, inv.ctr[i_]);
        iv_add(r, r, t);
        mpfr_set(lo, r.lo, MPFR_RNDD);
        mpfr_set(hi, r.hi, MPFR_RNDU);
    }
    int sign_minus(const mpq_class& t) override { return coordinate_sign(sol_, i_, t); }

private:
    ExactSolution& sol_;
    int i_;
};

// Selects the solution among the real roots of f (simple-root case).
void select_simple_root(ExactSolution& sol, bool fast) {
    const Invariants& v = sol.ec.inv;
    ZPoly f = sol.ec.rz;
    if (!sol.ec.squarefree) f = primitive(divide(to_qpoly(f), sol.ec.g));
    const SelectionPolys sp(v);
    sol.xnum = to_qpoly(sp.xnum);
    sol.den = to_qpoly(sp.den);
    RootBracket chosen;
    if (fast && sol.ec.squarefree && fast_select(f, sp, chosen)) {
        sol.root = std::move(chosen);
        sol.den_sign = sign_at_root(sol.root, sol.den);
    } else {
        // Certified isolation of every real root (CGAL) and exact signs; the
        // pole root y0 (den = 0) fails the rule: not the solution here.
        int found = 0;
        for (const IsolatedRoot& ir : isolate_real_roots(f)) {
            RootBracket b = make_bracket(f, ir);
            int sd = 0;
            if (!selection_exact(b, sp, sd)) continue;
            if (found++) throw std::logic_error("two roots of r pass the selection rule");
            sol.root = std::move(b);
            sol.den_sign = sd;
        }
        if (found != 1) throw std::logic_error("no root of r passes the selection rule for a reflecting query");
    }
    sol.algebraic = true;
    mpq_class yq;
    if (rational_root(sol.root, yq)) {
        // Rational y*: N is rational (x = xnum/den).
        sol.algebraic = false;
        sol.ec.d = 0;
        sol.ec.y = Quad(yq);
        sol.ec.x = Quad(eval(sol.xnum, yq) / eval(sol.den, yq));
    }
}

}  // namespace

ExactSolution exact_solution(const Query& q, bool fast_isolation) {
    RecordBudget budget;  // resource limits of one record (resources.hpp)
    ExactSolution sol;
    sol.ec = classify_detail(q);
    if (sol.ec.cls.status == Status::reflects && sol.ec.kind == SolutionKind::simple) select_simple_root(sol, fast_isolation);
    return sol;
}

void enclose_xy(ExactSolution& sol, long prec) {
    if (sol.cache_prec >= prec && sol.x_enc) return;
    const Invariants& v = sol.ec.inv;
    if (sol.x_branch == 0) {
        // sign(x* + B y*/A) = sign(A xnum + B y den) sign(den) at y*.
        QPoly h = add(scale(sol.xnum, mpq_class(v.Az)), mul(QPoly{mpq_class(0), mpq_class(v.Bz)}, sol.den));
        sol.x_branch = sign_at_root(sol.root, h) * sol.den_sign;
        if (sol.x_branch == 0) sol.x_branch = 1;  // Delta(y*) = 0: both branches agree
    }
    const QPoly delta = {mpq_class(v.Az * v.R2z), mpq_class(0), mpq_class(-(v.Az * v.Kz - v.Bz * v.Bz))};
    for (long k = prec;; k += std::max(32L, k / 2)) {
        refine(sol.root, k);
        const mpfr_prec_t p = static_cast<mpfr_prec_t>(prec + 32);
        auto y = std::make_unique<Ival>(p);
        auto x = std::make_unique<Ival>(p);
        Ival xn(p), de(p), x1(p), t(p), b(p);
        enclose_root(*y, sol.root);
        // x from q (xnum/den) and from p (the quadratic formula); both contain x*.
        iv_eval(t, delta, *y);
        iv_sqrt(t, t);  // Delta(y*) >= 0 (x* is real); a negative lower end is clamped
        if (sol.x_branch < 0) {
            mpfr_neg(b.lo, t.hi, MPFR_RNDD);
            mpfr_neg(b.hi, t.lo, MPFR_RNDU);
            t = b;
        }
        iv_set(b, mpz_class(-v.Bz));
        iv_mul(b, b, *y);
        iv_add(t, t, b);
        iv_set(b, v.Az);
        iv_div(*x, t, b);  // A > 0
        iv_eval(xn, sol.xnum, *y);
        iv_eval(de, sol.den, *y);
        if (iv_div(x1, xn, de)) iv_intersect(*x, *x, x1);
        // Accept when x's enclosure is about as tight as y's.
        MpfrVar w(64);
        mpfr_sub(w, x->hi, x->lo, MPFR_RNDU);
        const bool tight = mpfr_zero_p(w) || mpfr_get_exp(w) <= -static_cast<long>(prec) + 8 ||
                           mpfr_get_exp(w) <= mpfr_get_exp(x->hi) - static_cast<long>(prec) + 8;
        if (!tight && k < 8 * prec + 256) continue;
        sol.x_enc = std::move(x);
        sol.y_enc = std::move(y);
        sol.cache_prec = prec;
        return;
    }
}

int coordinate_sign(ExactSolution& sol, int i, const mpq_class& t) {
    if (sol.ec.cls.status != Status::reflects) throw std::invalid_argument("the query does not reflect");
    if (i < 0 || i > 2) throw std::invalid_argument("coordinate index out of range");
    const Invariants& v = sol.ec.inv;
    if (!sol.algebraic) {
        const ExactClassification& ec = sol.ec;
        Quad n(v.ctr[i] + ec.x.p * v.s[i] + ec.y.p * v.l[i] - t, ec.x.q * v.s[i] + ec.y.q * v.l[i]);
        return quad_sign(n, ec.d);
    }
    // N_i - t = h(y*)/den(y*), h = s_i xnum + (l_i y + C_i - t) den.
    QPoly lin = {v.ctr[i] - t, v.l[i]};
    QPoly h = add(scale(sol.xnum, v.s[i]), mul(lin, sol.den));
    return sign_at_root(sol.root, h) * sol.den_sign;
}

int exact_coordinate_sign(const Query& q, int i, const mpq_class& t) {
    RecordBudget budget;
    ExactSolution sol = exact_solution(q);
    return coordinate_sign(sol, i, t);
}

}  // namespace alhazen::core

namespace alhazen {

Result solve_exact(const Query& q, const SolveOptions& opt) {
    require_finite(q);  // NaN / infinity: std::invalid_argument naming the field, as on every path
    return core::solve_exact_with(q, opt, true);
}

}  // namespace alhazen

namespace alhazen::core {

Result solve_exact_with(const Query& q, const SolveOptions& opt, bool fast_isolation) {
    if (opt.bits < 1 || opt.bits > max_bits)
        throw std::invalid_argument("bits must be between 1 and " + std::to_string(max_bits) + ", got " +
                                    std::to_string(opt.bits));
    RecordBudget budget;  // one budget for the whole record, rounding included
    ExactSolution sol = exact_solution(q, fast_isolation);
    Result res;
    res.classification = sol.ec.cls;
    if (sol.ec.cls.status != Status::reflects) return res;
    const Invariants& v = sol.ec.inv;
    if (opt.want_algebraic) {  // before rounding refines the bracket further
        res.has_algebraic = true;
        fill_algebraic(sol, res.algebraic);
    }
    bool all_exact = true;
    for (int i = 0; i < 3; ++i) {
        RoundedCoordinate rc;
        if (sol.algebraic) {
            AlgebraicCoordinate c(sol, i);
            rc = round_coordinate(c, opt.bits, opt.want_enclosure);
        } else {
            const ExactClassification& ec = sol.ec;
            QuadCoordinate c(v.ctr[i] + ec.x.p * v.s[i] + ec.y.p * v.l[i], ec.x.q * v.s[i] + ec.y.q * v.l[i], ec.d);
            rc = round_coordinate(c, opt.bits, opt.want_enclosure);
        }
        res.n[i] = rc.n;
        if (opt.want_enclosure) res.enclosure[i] = rc.enclosure;
        all_exact = all_exact && rc.exact;
    }
    res.n_exact = all_exact;
    return res;
}

}  // namespace alhazen::core
