// The fuzz oracles' exact dyadic arithmetic (tests/fuzz/exact_dyadic.hpp) against GMP rationals,
// an independent exact method:
//   - of_double is the exact value of every kind of double (normal, subnormal, zeros, extremes);
//   - cmp equals the sign of the rational difference, add the rational sum whenever it reports
//     success, and it succeeds whenever both aligned magnitudes are below 2^127 (its contract);
//   - on random dyadics with mantissas of 1..128 bits and exponents spread so that every branch
//     (sign, top-bit position, alignment, zero) is taken, and on hand-picked boundary cases.
#define BOOST_TEST_MODULE fuzz_exact_dyadic
#include <boost/test/unit_test.hpp>

#include <gmpxx.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <random>

#include "fuzz/exact_dyadic.hpp"

namespace {

using alhazen_fuzz::Dyadic;
using alhazen_fuzz::u128;

mpq_class value(const Dyadic& x) {
    mpz_class m(static_cast<unsigned long>(static_cast<std::uint64_t>(x.m >> 64)));
    m = (m << 64) + mpz_class(static_cast<unsigned long>(static_cast<std::uint64_t>(x.m)));
    mpq_class v(x.neg ? mpz_class(-m) : m);
    if (x.e >= 0)
        mpq_mul_2exp(v.get_mpq_t(), v.get_mpq_t(), static_cast<mp_bitcnt_t>(x.e));
    else
        mpq_div_2exp(v.get_mpq_t(), v.get_mpq_t(), static_cast<mp_bitcnt_t>(-x.e));
    return v;
}

int sign(const mpq_class& v) { return sgn(v) < 0 ? -1 : sgn(v) > 0 ? 1 : 0; }

// A random dyadic: 0..128 mantissa bits, exponent in [base - spread, base + spread].
Dyadic random_dyadic(std::mt19937_64& g, std::int64_t base, int spread) {
    Dyadic x;
    const int bits = static_cast<int>(g() % 129);
    u128 m = (static_cast<u128>(g()) << 64) | g();
    x.m = bits == 0 ? 0 : bits == 128 ? m : m & ((static_cast<u128>(1) << bits) - 1);
    x.neg = (g() & 1) != 0;
    x.e = base + static_cast<std::int64_t>(g() % (2 * static_cast<unsigned>(spread) + 1)) - spread;
    return x;
}

void check_pair(const Dyadic& x, const Dyadic& y) {
    const mpq_class vx = value(x), vy = value(y);
    BOOST_TEST(alhazen_fuzz::cmp(x, y) == sign(vx - vy));
    BOOST_TEST(alhazen_fuzz::cmp(y, x) == sign(vy - vx));
    Dyadic s;
    const bool ok = alhazen_fuzz::add(x, y, s);
    if (ok) BOOST_TEST(value(s) == vx + vy);
    // The contract: success whenever both operands align below 2^127 (or one is zero).
    if (x.m != 0 && y.m != 0) {
        const std::int64_t e = std::min(x.e, y.e);
        const bool fits = alhazen_fuzz::bit_length(x.m) + (x.e - e) <= 127 && alhazen_fuzz::bit_length(y.m) + (y.e - e) <= 127;
        BOOST_TEST(ok == fits);
    } else {
        BOOST_TEST(ok);
    }
}

}  // namespace

BOOST_AUTO_TEST_CASE(of_double_is_exact) {
    const double cases[] = {0.0,  -0.0,    1.0,     -1.0,       0.1,     -1e300, DBL_MAX, -DBL_MAX, DBL_MIN,
                            -DBL_MIN, 0x1p-1074, -0x1p-1074, 0x1.fffffffffffffp-1023, 3.0, 0x1p-24, 0x1.8p+24};
    for (double d : cases) BOOST_TEST(value(alhazen_fuzz::of_double(d)) == mpq_class(d), d);
    std::mt19937_64 g(11);
    for (int i = 0; i < 20000; ++i) {
        std::uint64_t bits = g();
        double d;
        std::memcpy(&d, &bits, sizeof d);
        if (!std::isfinite(d)) continue;
        BOOST_TEST(value(alhazen_fuzz::of_double(d)) == mpq_class(d));
    }
}

BOOST_AUTO_TEST_CASE(cmp_and_add_equal_gmp) {
    std::mt19937_64 g(7);
    for (int i = 0; i < 20000; ++i) {
        // Close exponents (alignment and equal top bits are common) and far ones.
        const int spread = i % 3 == 0 ? 2 : i % 3 == 1 ? 70 : 300;
        check_pair(random_dyadic(g, 0, spread), random_dyadic(g, 0, spread));
    }
    // Equal values in different representations, and neighbours.
    for (int i = 0; i < 5000; ++i) {
        Dyadic x = random_dyadic(g, -60, 40);
        if (x.m == 0 || alhazen_fuzz::bit_length(x.m) > 120) continue;
        const int k = static_cast<int>(g() % static_cast<unsigned>(128 - alhazen_fuzz::bit_length(x.m)));
        Dyadic y{x.neg, x.m << k, x.e - k};  // the same value
        check_pair(x, y);
        BOOST_TEST(alhazen_fuzz::cmp(x, y) == 0);
        y.m += 1;  // one unit of the last place more in magnitude
        check_pair(x, y);
        y.m -= 2;
        check_pair(x, y);
    }
}

BOOST_AUTO_TEST_CASE(boundary_cases) {
    const u128 top = ~static_cast<u128>(0);
    const Dyadic cases[] = {
        {false, 0, 0},         {true, 0, 5},           {false, 1, -64},       {true, 1, -64},
        {false, top, -128},    {true, top, 0},         {false, top >> 1, 1},  {false, static_cast<u128>(1) << 126, -126},
        {false, static_cast<u128>(1) << 127, -127},    {false, 3, -1075},     {true, 5, 1200},
        {false, (static_cast<u128>(1) << 53) - 1, -1074}};
    for (const Dyadic& x : cases)
        for (const Dyadic& y : cases) check_pair(x, y);
    // Adjacent doubles, as the volume target's half-way points use them: always exact.
    const double ds[] = {1.0, -1.0, 0x1p-1022, 0x1p-1074, 0.0, -0.0, DBL_MAX, 0x1.fffffffffffffp+0, -0x1p+1};
    for (double d : ds)
        for (double n : {std::nextafter(d, HUGE_VAL), std::nextafter(d, -HUGE_VAL)}) {
            if (!std::isfinite(n)) continue;
            Dyadic s;
            BOOST_TEST(alhazen_fuzz::add(alhazen_fuzz::of_double(d), alhazen_fuzz::of_double(n), s));
            BOOST_TEST(value(s) == mpq_class(d) + mpq_class(n));
        }
}
