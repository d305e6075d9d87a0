// Tests of the MPFR intervals (src/core/interval.cpp): iv_mul and iv_div pick the two endpoint
// pairs that attain the extremes from the operands' signs; the reference here is the definition,
// computed independently with MPFR: the minimum over the four endpoint products (quotients)
// rounded down and the maximum rounded up, at the result's precision.  Both must be equal bit for
// bit (value, sign, precision), for every sign pattern (positive, negative, containing 0, a zero
// endpoint, a point), every aliasing of the result with an operand, and precisions from 2 to 5000
// bits (the stack temporary up to 4096, the heap beyond).  iv_set from a rational equals
// mpfr_set_q's directed roundings (integers, dyadics, other rationals).  Seeded (printed).
#define BOOST_TEST_MODULE core_interval
#include <boost/test/unit_test.hpp>

#include <gmpxx.h>
#include <mpfr.h>

#include <cstdint>
#include <random>
#include <string>

#include "core/interval.hpp"
#include "support/random.hpp"

using namespace alhazen::core;

namespace {

using Op = int (*)(mpfr_ptr, mpfr_srcptr, mpfr_srcptr, mpfr_rnd_t);

// The definition: [min of the four op results rounded down, max rounded up] at precision p.
void reference(mpfr_ptr lo, mpfr_ptr hi, const Ival& a, const Ival& b, Op op) {
    const mpfr_prec_t p = mpfr_get_prec(lo);
    mpfr_t t;
    mpfr_init2(t, p);
    bool first = true;
    for (mpfr_srcptr x : {static_cast<mpfr_srcptr>(a.lo), static_cast<mpfr_srcptr>(a.hi)})
        for (mpfr_srcptr y : {static_cast<mpfr_srcptr>(b.lo), static_cast<mpfr_srcptr>(b.hi)}) {
            op(t, x, y, MPFR_RNDD);
            if (first) mpfr_set(lo, t, MPFR_RNDN);
            else mpfr_min(lo, lo, t, MPFR_RNDD);  // (of two zeros, -0: MPFR's minimum)
            op(t, x, y, MPFR_RNDU);
            if (first) mpfr_set(hi, t, MPFR_RNDN);
            else mpfr_max(hi, hi, t, MPFR_RNDU);
            first = false;
        }
    mpfr_clear(t);
}

bool same(mpfr_srcptr x, mpfr_srcptr y) {
    return mpfr_get_prec(x) == mpfr_get_prec(y) && mpfr_equal_p(x, y) && mpfr_signbit(x) == mpfr_signbit(y);
}

// A random endpoint pair of the given kind at precision p: 0 positive, 1 negative, 2 around 0,
// 3 a zero lower end, 4 a zero upper end, 5 a point.
void random_interval(Ival& a, int kind, std::mt19937_64& rng) {
    const mpfr_prec_t p = a.prec();
    auto rnd = [&](mpfr_ptr z) {
        mpz_class m(std::to_string(rng() >> 1));
        mpfr_set_z_2exp(z, m.get_mpz_t(), static_cast<long>(rng() % 200) - 100 - 63, MPFR_RNDN);
        if (rng() % 4 == 0) mpfr_mul_2si(z, z, -static_cast<long>(p), MPFR_RNDN);  // a tiny width
    };
    rnd(a.lo);
    rnd(a.hi);
    if (mpfr_cmp(a.lo, a.hi) > 0) mpfr_swap(a.lo, a.hi);
    switch (kind) {
        case 1:
            mpfr_neg(a.lo, a.lo, MPFR_RNDN);
            mpfr_neg(a.hi, a.hi, MPFR_RNDN);
            mpfr_swap(a.lo, a.hi);
            break;
        case 2: mpfr_neg(a.lo, a.lo, MPFR_RNDN); break;
        case 3: mpfr_set_zero(a.lo, 1); break;
        case 4:
            mpfr_neg(a.lo, a.lo, MPFR_RNDN);
            mpfr_set_zero(a.hi, 1);
            break;
        case 5: mpfr_set(a.hi, a.lo, MPFR_RNDN); break;
        default: break;
    }
}

}  // namespace

BOOST_AUTO_TEST_CASE(products_and_quotients_equal_the_four_product_definition) {
    const std::uint64_t seed = alhazen_test::test_seed("products_and_quotients_equal_the_four_product_definition", 0x1a7);
    std::mt19937_64 rng(seed);
    long checked = 0;
    const long n = alhazen_test::iterations(3000);
    for (long it = 0; it < n; ++it) {
        const mpfr_prec_t precs[] = {2, 53, 64, 200, 1100, 4096, 5000};
        const mpfr_prec_t p = precs[rng() % 7];
        Ival a(p), b(p);
        random_interval(a, static_cast<int>(rng() % 6), rng);
        random_interval(b, static_cast<int>(rng() % 6), rng);
        mpfr_t lo, hi;
        mpfr_init2(lo, p);
        mpfr_init2(hi, p);
        for (int op = 0; op < 2; ++op) {
            const bool div = op == 1;
            if (div && mpfr_sgn(b.lo) <= 0 && mpfr_sgn(b.hi) >= 0) {
                Ival r(p);
                BOOST_TEST(!iv_div(r, a, b));  // b contains 0
                continue;
            }
            reference(lo, hi, a, b, div ? mpfr_div : mpfr_mul);
            // r separate, r == a, r == b.
            for (int alias = 0; alias < 3; ++alias) {
                Ival x(a), y(b), r(p);
                Ival& out = alias == 0 ? r : alias == 1 ? x : y;
                if (div)
                    BOOST_TEST(iv_div(out, x, y));
                else
                    iv_mul(out, x, y);
                BOOST_TEST((same(out.lo, lo) && same(out.hi, hi)),
                           (div ? "div" : "mul") << " alias " << alias << " prec " << p);
                ++checked;
            }
        }
        mpfr_clear(lo);
        mpfr_clear(hi);
    }
    BOOST_TEST(checked >= 3 * n);
}

BOOST_AUTO_TEST_CASE(iv_set_of_a_rational_equals_mpfr_set_q) {
    const std::uint64_t seed = alhazen_test::test_seed("iv_set_of_a_rational_equals_mpfr_set_q", 0x5e7);
    std::mt19937_64 rng(seed);
    const long n = alhazen_test::iterations(2000);
    long checked = 0;
    for (long it = 0; it < n; ++it) {
        const mpfr_prec_t p = static_cast<mpfr_prec_t>(2 + rng() % 300);
        mpz_class num(std::to_string(rng())), den = 1;
        num = num * mpz_class(std::to_string(rng())) * mpz_class(std::to_string(rng()));  // up to 192 bits
        if (rng() & 1) num = -num;
        switch (rng() % 3) {
            case 0: break;                                                          // an integer
            case 1: den <<= static_cast<mp_bitcnt_t>(1 + rng() % 300); break;        // a dyadic
            default: den = mpz_class(std::to_string(rng() | 1)) * 3; break;         // any other
        }
        mpq_class q(num, den);
        q.canonicalize();
        Ival x(p);
        iv_set(x, q);
        mpfr_t lo, hi;
        mpfr_init2(lo, p);
        mpfr_init2(hi, p);
        mpfr_set_q(lo, q.get_mpq_t(), MPFR_RNDD);
        mpfr_set_q(hi, q.get_mpq_t(), MPFR_RNDU);
        BOOST_TEST((same(x.lo, lo) && same(x.hi, hi)), "iv_set(" << q.get_str() << ") at " << p);
        Ival y(p);
        iv_set(y, q, q);
        BOOST_TEST((same(y.lo, lo) && same(y.hi, hi)));
        mpfr_clear(lo);
        mpfr_clear(hi);
        ++checked;
    }
    BOOST_TEST(checked == n);
}

// iv_eval against Horner's rule written here from the definitions (iv_set by mpfr_set_q, the
// four-product reference, outward additions), on integer and rational coefficients with zeros
// among them, y around 0 and away from it, the result aliasing y or not.
BOOST_AUTO_TEST_CASE(iv_eval_equals_horner_from_the_definitions) {
    const std::uint64_t seed = alhazen_test::test_seed("iv_eval_equals_horner_from_the_definitions", 0xe7a1);
    std::mt19937_64 rng(seed);
    const long n = alhazen_test::iterations(1500);
    long checked = 0;
    for (long it = 0; it < n; ++it) {
        const mpfr_prec_t precs[] = {2, 53, 64, 200, 1100};
        const mpfr_prec_t p = precs[rng() % 5];
        const std::size_t deg = rng() % 5;
        QPoly q(deg + 1);
        ZPoly z(deg + 1);
        for (std::size_t i = 0; i <= deg; ++i) {
            mpz_class c(std::to_string(rng() % 3 == 0 ? 0 : rng() >> (rng() % 64)));
            if (rng() & 1) c = -c;
            z[i] = c;
            q[i] = rng() % 3 == 0 ? mpq_class(c, mpz_class(std::to_string(rng() | 1)) * 3) : mpq_class(c);
            q[i].canonicalize();
        }
        Ival y(p);
        random_interval(y, static_cast<int>(rng() % 6), rng);
        for (int which = 0; which < 2; ++which) {
            // Reference Horner.
            Ival acc(p), c(p);
            auto set = [&](Ival& x, const mpq_class& v) {
                mpfr_set_q(x.lo, v.get_mpq_t(), MPFR_RNDD);
                mpfr_set_q(x.hi, v.get_mpq_t(), MPFR_RNDU);
            };
            auto coef = [&](std::size_t i) { return which == 0 ? q[i] : mpq_class(z[i]); };
            set(acc, coef(deg));
            for (std::size_t i = deg; i-- > 0;) {
                mpfr_t lo, hi;
                mpfr_init2(lo, p);
                mpfr_init2(hi, p);
                reference(lo, hi, acc, y, mpfr_mul);
                mpfr_set(acc.lo, lo, MPFR_RNDN);
                mpfr_set(acc.hi, hi, MPFR_RNDN);
                mpfr_clear(lo);
                mpfr_clear(hi);
                set(c, coef(i));
                mpfr_add(acc.lo, acc.lo, c.lo, MPFR_RNDD);
                mpfr_add(acc.hi, acc.hi, c.hi, MPFR_RNDU);
            }
            Ival r(p), yy(y);
            if (which == 0) {
                iv_eval(r, q, y);
                iv_eval(yy, q, yy);  // the result is the argument
            } else {
                iv_eval(r, z, y);
                iv_eval(yy, z, yy);
            }
            BOOST_TEST((same(r.lo, acc.lo) && same(r.hi, acc.hi)), "iv_eval degree " << deg << " prec " << p);
            BOOST_TEST((same(yy.lo, acc.lo) && same(yy.hi, acc.hi)), "iv_eval in place");
            ++checked;
        }
    }
    BOOST_TEST(checked == 2 * n);
}
