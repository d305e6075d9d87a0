// alhazen core — closed intervals with MPFR endpoints and outward rounding.
//
// Every operation rounds the lower endpoint toward -inf and the upper toward
// +inf, so the result contains every value of the exact operation on members
// of the operands (the inclusion property).  Used as a filter: a sign read
// from an interval that excludes 0 is certain; an undecided one goes to an
// exact test.  Division by an interval containing 0 reports failure instead
// of returning an unbounded interval.
// Internal header: MPFR types allowed.  Objects are per call, never shared.
#pragma once

#include <gmpxx.h>
#include <mpfr.h>

#include "core/quartic.hpp"
#include "core/uncertain.hpp"

namespace alhazen::core {

/// One MPFR number owned by scope (RAII): cleared on every exit, exceptions
/// included (a resource limit or std::bad_alloc thrown from inside MPFR).
class MpfrVar {
public:
    explicit MpfrVar(mpfr_prec_t prec) { mpfr_init2(v_, prec); }
    ~MpfrVar() { mpfr_clear(v_); }
    MpfrVar(const MpfrVar&) = delete;
    MpfrVar& operator=(const MpfrVar&) = delete;
    operator mpfr_ptr() const noexcept { return v_; }

private:
    mutable mpfr_t v_;
};

class Ival {
public:
    explicit Ival(mpfr_prec_t prec);
    Ival(const Ival& o);
    Ival& operator=(const Ival& o);
    ~Ival();
    mpfr_prec_t prec() const { return mpfr_get_prec(lo); }
    mpfr_t lo, hi;
};

/// Sets x to the tightest enclosure of t at x's precision.
void iv_set(Ival& x, const mpq_class& t);
void iv_set(Ival& x, const mpz_class& t);
/// Sets x to an interval containing [l, h].
void iv_set(Ival& x, const mpq_class& l, const mpq_class& h);
void iv_add(Ival& r, const Ival& a, const Ival& b);
void iv_sub(Ival& r, const Ival& a, const Ival& b);
void iv_mul(Ival& r, const Ival& a, const Ival& b);
/// Returns false (r unchanged) when b contains 0.
bool iv_div(Ival& r, const Ival& a, const Ival& b);
/// Sets r to the intersection of a and b (both contain the same value).
void iv_intersect(Ival& r, const Ival& a, const Ival& b);
/// Square root of an interval with lo >= 0 (a negative lo is clamped to 0
/// only when the caller knows the exact value is >= 0).
void iv_sqrt(Ival& r, const Ival& a);
/// Returns the certain sign when the interval is strictly positive /
/// negative (Sign::positive / negative) or the point 0 (Sign::zero), and
/// undecided otherwise (uncertain.hpp: the one sign convention).
USign iv_sign(const Ival& x);
/// Encloses p(y) for y in the interval, by Horner's rule.
void iv_eval(Ival& r, const QPoly& p, const Ival& y);
void iv_eval(Ival& r, const ZPoly& p, const Ival& y);

}  // namespace alhazen::core
