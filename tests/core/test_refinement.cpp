// Refinement of an isolated real algebraic number (src/core/refinement.*),
// checked directly: the brackets refine() returns contain the root (exact
// sign change, evaluated here by the test's own Horner rule in mpq, and the
// root's value from MPFR's correctly rounded rootn at high precision) and
// shrink to the asked width (hi - lo <= 2^-k computed here); exact signs at
// the root and rationality against values known by construction.
#define BOOST_TEST_MODULE core_refinement
#include <boost/test/unit_test.hpp>

#include <mpfr.h>

#include <random>

#include "core/exact_test_util.hpp"
#include "core/refinement.hpp"
#include "support/random.hpp"

using alhazen::core::IsolatedRoot;
using alhazen::core::make_bracket;
using alhazen::core::QPoly;
using alhazen::core::rational_root;
using alhazen::core::refine;
using alhazen::core::RootBracket;
using alhazen::core::sign_at_root;
using alhazen::core::ZPoly;
using exact_test::pow2;

namespace {

// The test's own exact evaluation (Horner in mpq).
mpq_class value(const ZPoly& f, const mpq_class& t) {
    mpq_class acc = 0;
    for (std::size_t i = f.size(); i-- > 0;) acc = acc * t + mpq_class(f[i]);
    return acc;
}

// The product of the polynomials (constant term first).
ZPoly times(const ZPoly& p, const ZPoly& q) {
    ZPoly r(p.size() + q.size() - 1);
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = 0; j < q.size(); ++j) r[i + j] += p[i] * q[j];
    return r;
}

RootBracket bracket(const ZPoly& f, const mpq_class& lo, const mpq_class& hi) {
    IsolatedRoot r;
    r.lo = lo;
    r.hi = hi;
    return make_bracket(f, r);
}

// True when b brackets a root of f by an exact sign change (or is exact at a root).
bool brackets_a_root(const RootBracket& b) {
    if (b.exact) return b.lo == b.hi && sgn(value(b.f, b.lo)) == 0;
    return b.lo < b.hi && sgn(value(b.f, b.lo)) * sgn(value(b.f, b.hi)) < 0;
}

// True when hi - lo <= 2^-k (exact).
bool width_at_most(const RootBracket& b, long k) { return b.hi - b.lo <= pow2(-k); }

// True when the MPFR number x (exact value) lies in [lo, hi].
bool contains(const RootBracket& b, const mpfr_t x) {
    mpq_class q;
    mpfr_get_q(q.get_mpq_t(), x);
    return b.lo <= q && q <= b.hi;
}

}  // namespace

// y^n - m: the root m^(1/n) from MPFR's correctly rounded rootn (at a
// precision far beyond the asked width, so its rounding error is inside).
BOOST_AUTO_TEST_CASE(brackets_of_nth_roots_contain_the_root_and_reach_the_width) {
    std::mt19937_64 rng(alhazen_test::test_seed("refinement_nth_roots", 41));
    const long n_cases = alhazen_test::iterations(60);
    for (long i = 0; i < n_cases; ++i) {
        const unsigned n = 2 + static_cast<unsigned>(rng() % 4);
        const unsigned long m = 2 + rng() % 1000;
        ZPoly f(n + 1);
        f[0] = -static_cast<long>(m);
        f[n] = 1;
        // m^(1/n) in (1, m): f(1) < 0 < f(m) unless m is an n-th power.
        mpz_class r;
        if (mpz_root(r.get_mpz_t(), mpz_class(m).get_mpz_t(), n) != 0) continue;
        RootBracket b = bracket(f, mpq_class(r), mpq_class(r + 1));
        for (long k : {8L, 64L, 300L, 2000L}) {
            refine(b, k);
            BOOST_TEST_INFO("y^" << n << " - " << m << ", k = " << k);
            BOOST_TEST(!b.exact);
            BOOST_TEST(brackets_a_root(b));
            BOOST_TEST(width_at_most(b, k));
            mpfr_t x;
            mpfr_init2(x, static_cast<mpfr_prec_t>(k + 200));
            mpfr_set_ui(x, m, MPFR_RNDN);
            mpfr_rootn_ui(x, x, n, MPFR_RNDD);
            mpfr_t xu;
            mpfr_init2(xu, static_cast<mpfr_prec_t>(k + 200));
            mpfr_set_ui(xu, m, MPFR_RNDN);
            mpfr_rootn_ui(xu, xu, n, MPFR_RNDU);
            BOOST_TEST(contains(b, x));
            BOOST_TEST(contains(b, xu));
            mpfr_clears(x, xu, static_cast<mpfr_ptr>(nullptr));
        }
    }
}

// Two roots 2^-200 apart: the bracket of one (isolated by hand) never
// jumps to the other, and reaches the width.
BOOST_AUTO_TEST_CASE(close_roots_stay_separated) {
    const mpz_class q = mpz_class(1) << 200;
    // (y - 1)(q y - (q + 1))(y - 3): roots 1, 1 + 2^-200, 3.
    ZPoly f = times(times(ZPoly{-1, 1}, ZPoly{-(q + 1), q}), ZPoly{-3, 1});
    const mpq_class second = 1 + pow2(-200);
    RootBracket b = bracket(f, 1 + pow2(-201), mpq_class(2));
    for (long k : {10L, 150L, 400L}) {
        refine(b, k);
        BOOST_TEST(brackets_a_root(b));
        BOOST_TEST(width_at_most(b, k));
        BOOST_TEST((b.lo <= second && second <= b.hi));
        BOOST_TEST(b.lo > 1);
    }
}

// A rational root is found exactly (refinement may land on it) and
// recognised by rational_root; an irrational one is not.
BOOST_AUTO_TEST_CASE(rational_roots_are_recognised_exactly) {
    // (3y - 1)(y^2 - 2): roots 1/3 and +-sqrt 2.
    const ZPoly f = times(ZPoly{-1, 3}, ZPoly{-2, 0, 1});
    RootBracket b = bracket(f, mpq_class(0), mpq_class(1));
    mpq_class v;
    BOOST_TEST(rational_root(b, v));
    BOOST_TEST(v == mpq_class(1, 3));
    RootBracket s = bracket(f, mpq_class(1), mpq_class(2));
    BOOST_TEST(!rational_root(s, v));
    BOOST_TEST(brackets_a_root(s));
    // A rational root inside a refined (inexact) bracket: still recognised.
    RootBracket m = bracket(times(ZPoly{-1, 2}, ZPoly{-3, 0, 1}), mpq_class(0), mpq_class(1));  // (2y - 1)(y^2 - 3)
    refine(m, 20);
    BOOST_TEST(brackets_a_root(m));
    BOOST_TEST((m.lo <= mpq_class(1, 2) && mpq_class(1, 2) <= m.hi));
    BOOST_TEST(rational_root(m, v));
    BOOST_TEST(v == mpq_class(1, 2));
    BOOST_TEST(m.exact);
}

// Exact signs at the root, with expected values by hand.
BOOST_AUTO_TEST_CASE(sign_at_root_against_hand_values) {
    // y* = sqrt 2 as a root of (y^2 - 2)(y - 5) (not square-free in h's sense: gcd path).
    const ZPoly f = times(ZPoly{-2, 0, 1}, ZPoly{-5, 1});
    RootBracket b = bracket(f, mpq_class(1), mpq_class(2));
    BOOST_TEST(sign_at_root(b, QPoly{mpq_class(-2), mpq_class(0), mpq_class(1)}) == 0);  // y^2 - 2
    BOOST_TEST(sign_at_root(b, QPoly{mpq_class(-14142135, 10000000), mpq_class(1)}) == 1);  // y - 1.4142135
    BOOST_TEST(sign_at_root(b, QPoly{mpq_class(-14142136, 10000000), mpq_class(1)}) == -1);  // y - 1.4142136
    // sqrt 2 - 99/70 < 0 < sqrt 2 - 140/99 (continued-fraction convergents, by hand).
    BOOST_TEST(sign_at_root(b, QPoly{mpq_class(-99, 70), mpq_class(1)}) == -1);
    BOOST_TEST(sign_at_root(b, QPoly{mpq_class(-140, 99), mpq_class(1)}) == 1);
    BOOST_TEST(sign_at_root(b, QPoly{mpq_class(7)}) == 1);
    BOOST_TEST(sign_at_root(b, QPoly{}) == 0);
    BOOST_TEST(brackets_a_root(b));
}

// make_bracket refuses an interval without a sign change.
BOOST_AUTO_TEST_CASE(make_bracket_checks_the_sign_change) {
    BOOST_CHECK_THROW(bracket(ZPoly{-2, 0, 1}, mpq_class(2), mpq_class(3)), std::logic_error);
    BOOST_CHECK_THROW(bracket(ZPoly{-4, 0, 1}, mpq_class(2), mpq_class(3)), std::logic_error);  // root at lo
}
