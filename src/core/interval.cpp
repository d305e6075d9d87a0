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

void iv_set(Ival& x, const mpq_class& t) {
    mpfr_set_q(x.lo, t.get_mpq_t(), MPFR_RNDD);
    mpfr_set_q(x.hi, t.get_mpq_t(), MPFR_RNDU);
}
void iv_set(Ival& x, const mpz_class& t) {
    mpfr_set_z(x.lo, t.get_mpz_t(), MPFR_RNDD);
    mpfr_set_z(x.hi, t.get_mpz_t(), MPFR_RNDU);
}
void iv_set(Ival& x, const mpq_class& l, const mpq_class& h) {
    mpfr_set_q(x.lo, l.get_mpq_t(), MPFR_RNDD);
    mpfr_set_q(x.hi, h.get_mpq_t(), MPFR_RNDU);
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
// (sound for * always and for / when b excludes 0).  Case on signs is
// faster, but the four-product rule is simplest and sound.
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

}  // namespace

void iv_mul(Ival& r, const Ival& a, const Ival& b) { four_products(r, a, b, mpfr_mul); }

bool iv_div(Ival& r, const Ival& a, const Ival& b) {
    if (mpfr_sgn(b.lo) <= 0 && mpfr_sgn(b.hi) >= 0) return false;
    four_products(r, a, b, mpfr_div);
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

template <class P>
static void eval_impl(Ival& r, const P& p, const Ival& y) {
    Ival acc(r.prec()), c(r.prec());
    if (p.empty()) {
        mpfr_set_zero(r.lo, 1);
        mpfr_set_zero(r.hi, 1);
        return;
    }
    iv_set(acc, p.back());
    for (std::size_t i = p.size() - 1; i-- > 0;) {
        iv_mul(acc, acc, y);
        iv_set(c, p[i]);
        iv_add(acc, acc, c);
    }
    r = acc;
}

void iv_eval(Ival& r, const QPoly& p, const Ival& y) { eval_impl(r, p, y); }
void iv_eval(Ival& r, const ZPoly& p, const Ival& y) { eval_impl(r, p, y); }

}  // namespace alhazen::core
