// alhazen core — MPFR intervals with outward rounding (see interval.hpp).
#include "core/interval.hpp"

#include <initializer_list>
#include <utility>

namespace alhazen::core {

Ival::Ival(mpfr_prec_t prec) {
    mpfr_init2(lo, prec);
    try {
        mpfr_init2(hi, prec);
    } catch (...) {
        mpfr_clear(lo);
        throw;
    }
    mpfr_set_zero(lo, 1);
    mpfr_set_zero(hi, 1);
}
Ival::Ival(const Ival& o) {
    mpfr_init2(lo, mpfr_get_prec(o.lo));
    try {
        mpfr_init2(hi, mpfr_get_prec(o.hi));
    } catch (...) {
        mpfr_clear(lo);
        throw;
    }
    mpfr_set(lo, o.lo, MPFR_RNDD);
    mpfr_set(hi, o.hi, MPFR_RNDU);
}
Ival& Ival::operator=(const Ival& o) {
    if (this != &o) {
        mpfr_set(lo, o.lo, MPFR_RNDD);
        mpfr_set(hi, o.hi, MPFR_RNDU);
    }
    return *this;
}
Ival::~Ival() {
    mpfr_clear(lo);
    mpfr_clear(hi);
}

namespace {

// z = t rounded in direction rnd at z's precision: mpfr_set_q's value (one correctly rounded
// result), taken without its division when the (canonical) denominator is 1 or a power of
// two: RND(n / 2^k) = RND(n) / 2^k exactly (the scaling is exact in MPFR's exponent range).
void set_q_rounded(mpfr_ptr z, mpq_srcptr t, mpfr_rnd_t rnd) {
    mpz_srcptr n = mpq_numref(t), d = mpq_denref(t);
    if (mpz_cmp_ui(d, 1) == 0) {
        mpfr_set_z(z, n, rnd);
        return;
    }
    if (mpz_popcount(d) == 1) {
        mpfr_set_z(z, n, rnd);
        mpfr_div_2ui(z, z, mpz_scan1(d, 0), rnd);  // exact
        return;
    }
    mpfr_set_q(z, t, rnd);
}

}  // namespace

void iv_set(Ival& x, const mpq_class& t) {
    set_q_rounded(x.lo, t.get_mpq_t(), MPFR_RNDD);
    set_q_rounded(x.hi, t.get_mpq_t(), MPFR_RNDU);
}
void iv_set(Ival& x, const mpz_class& t) {
    mpfr_set_z(x.lo, t.get_mpz_t(), MPFR_RNDD);
    mpfr_set_z(x.hi, t.get_mpz_t(), MPFR_RNDU);
}
void iv_set(Ival& x, const mpq_class& l, const mpq_class& h) {
    set_q_rounded(x.lo, l.get_mpq_t(), MPFR_RNDD);
    set_q_rounded(x.hi, h.get_mpq_t(), MPFR_RNDU);
}

void iv_add(Ival& r, const Ival& a, const Ival& b) {
    mpfr_add(r.lo, a.lo, b.lo, MPFR_RNDD);
    mpfr_add(r.hi, a.hi, b.hi, MPFR_RNDU);
}

void iv_sub(Ival& r, const Ival& a, const Ival& b) {
    if (&r == &b) {
        Ival t(b);
        iv_sub(r, a, t);
        return;
    }
    mpfr_sub(r.lo, a.lo, b.hi, MPFR_RNDD);
    mpfr_sub(r.hi, a.hi, b.lo, MPFR_RNDU);
}

namespace {

using MpfrOp = int (*)(mpfr_ptr, mpfr_srcptr, mpfr_srcptr, mpfr_rnd_t);

// r = [min, max] of op over the four endpoint pairs, each rounded outward
// (sound for * always and for / when b excludes 0): the rule for the cases
// iv_mul and iv_div do not split by signs (a zero or non-finite endpoint,
// both operands around 0, endpoints of two precisions).
void four_products(Ival& r, const Ival& a, const Ival& b, MpfrOp op) {
    mpfr_prec_t p = r.prec();
    MpfrVar t(p), lo(p), hi(p);
    op(lo, a.lo, b.lo, MPFR_RNDD);
    op(hi, a.lo, b.lo, MPFR_RNDU);
    for (const auto& pr : {std::make_pair(a.lo, b.hi), std::make_pair(a.hi, b.lo), std::make_pair(a.hi, b.hi)}) {
        op(t, pr.first, pr.second, MPFR_RNDD);
        mpfr_min(lo, lo, t, MPFR_RNDD);
        op(t, pr.first, pr.second, MPFR_RNDU);
        mpfr_max(hi, hi, t, MPFR_RNDU);
    }
    mpfr_swap(r.lo, lo);
    mpfr_swap(r.hi, hi);
}


// -1, +1: the interval [lo, hi] (lo <= hi, both nonzero and finite) is negative, positive;
// 0: it contains 0 strictly inside; 2: anything else (a zero, an infinite or NaN endpoint,
// lo > hi): the four-product rule decides.
int side(const Ival& a) {
    if (!mpfr_regular_p(a.lo) || !mpfr_regular_p(a.hi) || mpfr_cmp(a.lo, a.hi) > 0) return 2;
    if (mpfr_sgn(a.lo) > 0) return 1;
    return mpfr_sgn(a.hi) < 0 ? -1 : 0;
}

// r = [op(a1, b1) rounded down, op(a2, b2) rounded up] (r.lo and r.hi of one precision, as
// four_products leaves them), through a temporary when r is an operand.  The caller has chosen the
// pairs that attain the minimum and the maximum over the four endpoint pairs: rounding is
// monotone, so these are four_products' results exactly.
void two_products(Ival& r, mpfr_srcptr a1, mpfr_srcptr b1, mpfr_srcptr a2, mpfr_srcptr b2, MpfrOp op, bool alias) {
    const mpfr_prec_t p = r.prec();
    if (!alias) {
        op(r.lo, a1, b1, MPFR_RNDD);
        op(r.hi, a2, b2, MPFR_RNDU);
        return;
    }
    // A stack temporary up to 4096 bits (MPFR's custom interface), else a heap one.
    constexpr mpfr_prec_t stack_prec = 4096;
    mp_limb_t buf[stack_prec / GMP_NUMB_BITS];
    if (p <= stack_prec) {
        mpfr_t t;
        mpfr_custom_init(buf, p);
        mpfr_custom_init_set(t, MPFR_ZERO_KIND, 0, p, buf);
        op(t, a1, b1, MPFR_RNDD);
        op(r.hi, a2, b2, MPFR_RNDU);  // in place when r.hi is an operand
        mpfr_set(r.lo, t, MPFR_RNDN);  // exact: same precision
        return;
    }
    MpfrVar t(p), u(p);
    op(t, a1, b1, MPFR_RNDD);
    op(u, a2, b2, MPFR_RNDU);
    mpfr_swap(r.lo, t);
    mpfr_swap(r.hi, u);
}

}  // namespace

void iv_mul(Ival& r, const Ival& a, const Ival& b) {
    // The endpoint pairs attaining the minimum and the maximum of a b, by the signs of a and b.
    const int sa = side(a), sb = side(b);
    if (sa == 2 || sb == 2 || (sa == 0 && sb == 0) || mpfr_get_prec(r.lo) != mpfr_get_prec(r.hi)) {
        four_products(r, a, b, mpfr_mul);
        return;
    }
    const bool alias = &r == &a || &r == &b;
    if (sa > 0) {
        if (sb > 0) return two_products(r, a.lo, b.lo, a.hi, b.hi, mpfr_mul, alias);
        if (sb < 0) return two_products(r, a.hi, b.lo, a.lo, b.hi, mpfr_mul, alias);
        return two_products(r, a.hi, b.lo, a.hi, b.hi, mpfr_mul, alias);
    }
    if (sa < 0) {
        if (sb > 0) return two_products(r, a.lo, b.hi, a.hi, b.lo, mpfr_mul, alias);
        if (sb < 0) return two_products(r, a.hi, b.hi, a.lo, b.lo, mpfr_mul, alias);
        return two_products(r, a.lo, b.hi, a.lo, b.lo, mpfr_mul, alias);
    }
    if (sb > 0) return two_products(r, a.lo, b.hi, a.hi, b.hi, mpfr_mul, alias);
    return two_products(r, a.hi, b.lo, a.lo, b.lo, mpfr_mul, alias);
}

bool iv_div(Ival& r, const Ival& a, const Ival& b) {
    if (mpfr_sgn(b.lo) <= 0 && mpfr_sgn(b.hi) >= 0) return false;
    // b excludes 0: the quotients' extremes by the signs of a and b.
    const int sa = side(a), sb = side(b);
    if (sa == 2 || sb == 2 || sb == 0 || mpfr_get_prec(r.lo) != mpfr_get_prec(r.hi)) {
        four_products(r, a, b, mpfr_div);
        return true;
    }
    const bool alias = &r == &a || &r == &b;
    if (sb > 0) {
        if (sa > 0) two_products(r, a.lo, b.hi, a.hi, b.lo, mpfr_div, alias);
        else if (sa < 0) two_products(r, a.lo, b.lo, a.hi, b.hi, mpfr_div, alias);
        else two_products(r, a.lo, b.lo, a.hi, b.lo, mpfr_div, alias);
    } else {
        if (sa > 0) two_products(r, a.hi, b.hi, a.lo, b.lo, mpfr_div, alias);
        else if (sa < 0) two_products(r, a.hi, b.lo, a.lo, b.hi, mpfr_div, alias);
        else two_products(r, a.hi, b.hi, a.lo, b.hi, mpfr_div, alias);
    }
    return true;
}

void iv_intersect(Ival& r, const Ival& a, const Ival& b) {
    mpfr_max(r.lo, a.lo, b.lo, MPFR_RNDD);
    mpfr_min(r.hi, a.hi, b.hi, MPFR_RNDU);
}

void iv_sqrt(Ival& r, const Ival& a) {
    if (mpfr_sgn(a.lo) < 0)
        mpfr_set_zero(r.lo, 1);
    else
        mpfr_sqrt(r.lo, a.lo, MPFR_RNDD);
    mpfr_sqrt(r.hi, a.hi, MPFR_RNDU);
}

USign iv_sign(const Ival& x) {
    if (mpfr_sgn(x.lo) > 0) return USign::certain(Sign::positive);
    if (mpfr_sgn(x.hi) < 0) return USign::certain(Sign::negative);
    if (mpfr_zero_p(x.lo) && mpfr_zero_p(x.hi)) return USign::certain(Sign::zero);
    return USign::undecided();
}

namespace {

// The integer value of a coefficient (nullptr when it is not an integer).
mpz_srcptr integer_of(const mpz_class& c) { return c.get_mpz_t(); }
mpz_srcptr integer_of(const mpq_class& c) {
    return mpz_cmp_ui(mpq_denref(c.get_mpq_t()), 1) == 0 ? mpq_numref(c.get_mpq_t()) : nullptr;
}

// acc += c (outward).  A nonzero integer c of at most prec bits is exact at acc's precision,
// so adding it directly (mpfr_add_z, one directed rounding) gives what iv_set then iv_add give;
// otherwise (0 too: the signs of zero sums follow mpfr_add) c is enclosed in tmp first.
template <class C>
void add_coefficient(Ival& acc, const C& c, Ival& tmp) {
    mpz_srcptr z = integer_of(c);
    if (z && mpz_sgn(z) != 0 && static_cast<mpfr_prec_t>(mpz_sizeinbase(z, 2)) <= mpfr_get_prec(acc.lo) &&
        mpfr_get_prec(acc.lo) == mpfr_get_prec(acc.hi)) {
        mpfr_add_z(acc.lo, acc.lo, z, MPFR_RNDD);
        mpfr_add_z(acc.hi, acc.hi, z, MPFR_RNDU);
        return;
    }
    iv_set(tmp, c);
    iv_add(acc, acc, tmp);
}

}  // namespace

// Horner's rule in outward rounding; accumulated in r itself unless r is y (then in a copy):
// the same operations, so the same bits either way.
template <class P>
static void eval_impl(Ival& r, const P& p, const Ival& y) {
    if (p.empty()) {
        mpfr_set_zero(r.lo, 1);
        mpfr_set_zero(r.hi, 1);
        return;
    }
    if (&r == &y || mpfr_get_prec(r.lo) != mpfr_get_prec(r.hi)) {
        Ival acc(r.prec());
        eval_impl(acc, p, y);
        r = acc;
        return;
    }
    Ival c(r.prec());
    iv_set(r, p.back());
    for (std::size_t i = p.size() - 1; i-- > 0;) {
        iv_mul(r, r, y);
        add_coefficient(r, p[i], c);
    }
}

void iv_eval(Ival& r, const QPoly& p, const Ival& y) { eval_impl(r, p, y); }
void iv_eval(Ival& r, const ZPoly& p, const Ival& y) { eval_impl(r, p, y); }

}  // namespace alhazen::core
