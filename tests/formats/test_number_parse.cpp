// Tests of alhazen::parse_number (src/core/number_parse.cpp).
//
// Expected values are derived by hand (0.1 = 1/10, 0x1.8p+1 = 3, ...), by
// independent exact arithmetic in the test (powers of two with GMP), or by
// the C library (glibc's strtod is correctly rounded; printf("%a") and
// printf("%.1100e") print a double exactly) — never by the parser itself.
#define BOOST_TEST_MODULE number_parse
#include <boost/test/unit_test.hpp>

#include <gmpxx.h>
#include <mpfr.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "alhazen/types.hpp"
#include "support/random.hpp"

using alhazen::NumberParse;
using alhazen::parse_number;

namespace {

NumberParse ok(const std::string& text) {
    NumberParse p = parse_number(text);
    BOOST_TEST_INFO("text: " << text.substr(0, 60) << " error: " << p.error);
    BOOST_REQUIRE(p.ok);
    BOOST_REQUIRE(p.error.empty());
    return p;
}

void check(const std::string& text, const std::string& exact, bool is_double, double nearest) {
    NumberParse p = ok(text);
    BOOST_TEST_INFO("text: " << text);
    BOOST_TEST(p.value.exact_text() == exact);
    BOOST_TEST(p.value.is_double() == is_double);
    BOOST_TEST(p.value.as_double() == nearest);
    BOOST_TEST(std::signbit(p.value.as_double()) == std::signbit(nearest));
}

void check_error(const std::string& text, const std::string& reason_part) {
    NumberParse p = parse_number(text);
    BOOST_TEST_INFO("text: " << text.substr(0, 60) << " error: " << p.error);
    BOOST_TEST(!p.ok);
    BOOST_TEST(p.error.find(reason_part) != std::string::npos);
}

std::string pow2_text(unsigned k) {
    mpz_class p = mpz_class(1) << k;
    return p.get_str(10);
}

}  // namespace

BOOST_AUTO_TEST_CASE(decimals_are_exact) {
    check("0.1", "1/10", false, 0.1);
    check("1e-3", "1/1000", false, 1e-3);
    check("-2.5E+7", "-25000000", true, -2.5e7);
    check("+7", "7", true, 7.0);
    check("42", "42", true, 42.0);
    check("0.5", "1/2", true, 0.5);
    check("0.125", "1/8", true, 0.125);
    check(".5", "1/2", true, 0.5);
    check("5.", "5", true, 5.0);
    check("-1.25e-1", "-1/8", true, -0.125);
    check("007.500", "15/2", true, 7.5);
    check("2.2", "11/5", false, 2.2);
    check("1E2", "100", true, 100.0);
    check("1e+0", "1", true, 1.0);
    check("123456789012345678901234567890", "123456789012345678901234567890", false, 123456789012345678901234567890.0);
}

BOOST_AUTO_TEST_CASE(hex_floats_are_exact) {
    check("0x1.8p+1", "3", true, 3.0);
    check("0X1P-3", "1/8", true, 0.125);
    check("-0x.8p1", "-1", true, -1.0);
    check("0x10", "16", true, 16.0);
    check("0xA.8", "21/2", true, 10.5);
    check("0xff.fp0", "4095/16", true, 255.9375);
    check("0x1.6a09e667f3bcdp-1", "6369051672525773/9007199254740992", true, 0x1.6a09e667f3bcdp-1);
}

BOOST_AUTO_TEST_CASE(rationals_are_reduced) {
    check("1/3", "1/3", false, 1.0 / 3.0);
    check("6/4", "3/2", true, 1.5);
    check("-10/5", "-2", true, -2.0);
    check("+3/9", "1/3", false, 1.0 / 3.0);
    check("0/7", "0", true, 0.0);
    check("-2/3", "-2/3", false, -2.0 / 3.0);
}

BOOST_AUTO_TEST_CASE(negative_zero_is_zero) {
    for (const char* t : {"-0", "-0.0", "-0e5", "-0x0p+0", "-0/3", "+0", "0", "0x0", "-.0"}) check(t, "0", true, 0.0);
}

BOOST_AUTO_TEST_CASE(binary64_boundaries) {
    const double denorm_min = std::numeric_limits<double>::denorm_min();
    // 2^-1074, the least subnormal, three ways.
    check("0x1p-1074", "1/" + pow2_text(1074), true, denorm_min);
    check("0x0.0000000000001p-1022", "1/" + pow2_text(1074), true, denorm_min);
    check("1/" + pow2_text(1074), "1/" + pow2_text(1074), true, denorm_min);
    // 2^-1075 is half of it: a tie between 0 and 2^-1074, to even (0).
    check("0x1p-1075", "1/" + pow2_text(1075), false, 0.0);
    check("-0x1p-1075", "-1/" + pow2_text(1075), false, -0.0);
    // 3 * 2^-1076 = 0.75 * 2^-1074 rounds up to 2^-1074.
    check("0x3p-1076", "3/" + pow2_text(1076), false, denorm_min);
    // The largest subnormal and the least normal.
    check("0x0.fffffffffffffp-1022", std::to_string(0xfffffffffffffULL) + "/" + pow2_text(1074), true,
          0x0.fffffffffffffp-1022);
    check("0x1p-1022", "1/" + pow2_text(1022), true, DBL_MIN);
    // DBL_MAX is a double; 2^1024 and DBL_MAX + half an ulp are not (nearest finite: DBL_MAX).
    const std::string dbl_max_text = mpz_class((mpz_class(1) << 1024) - (mpz_class(1) << 971)).get_str(10);
    check("0x1.fffffffffffffp+1023", dbl_max_text, true, DBL_MAX);
    check(dbl_max_text, dbl_max_text, true, DBL_MAX);
    check("0x1p1024", pow2_text(1024), false, DBL_MAX);
    check("-0x1p1024", "-" + pow2_text(1024), false, -DBL_MAX);
    check("0x1.fffffffffffff8p+1023", mpz_class((mpz_class(1) << 1024) - (mpz_class(1) << 970)).get_str(10), false, DBL_MAX);
    check("1e400", "1" + std::string(400, '0'), false, DBL_MAX);
    // 2^53 + 1 needs 54 bits: a tie between 2^53 and 2^53 + 2, to even (2^53).
    check("9007199254740993", "9007199254740993", false, 9007199254740992.0);
    check("9007199254740992", "9007199254740992", true, 9007199254740992.0);
    check("9007199254740994", "9007199254740994", true, 9007199254740994.0);
    check("9007199254740995", "9007199254740995", false, 9007199254740996.0);  // tie, to even (up)
    // 1 + 2^-52 is a double; 1 + 2^-53 is a tie to 1; 1 + 3*2^-53 a tie to 1 + 2^-51.
    check("0x1.0000000000001p0", "4503599627370497/4503599627370496", true, 1.0 + 0x1p-52);
    check("0x1.00000000000008p0", "9007199254740993/9007199254740992", false, 1.0);
    check("0x1.00000000000018p0", "9007199254740995/9007199254740992", false, 1.0 + 0x1p-51);
    // The shortest decimal of 2^-1074 is not 2^-1074.
    NumberParse p = ok("4.9406564584124654e-324");
    BOOST_TEST(!p.value.is_double());
    BOOST_TEST(p.value.as_double() == denorm_min);
}

BOOST_AUTO_TEST_CASE(exponent_limit) {
    // The written exponent is limited to |exponent| <= 100000: beyond it, an
    // error at once (no 3-gigabit power is computed).
    check_error("1e999999999", "exponent out of range");
    check_error("1e100001", "exponent out of range");
    check_error("1e-100001", "exponent out of range");
    check_error("0x1p999999999999999999999999", "exponent out of range");
    check_error("0e999999999", "exponent out of range");
    // Within it, the value itself is limited to max_number_bits (4096) bits in
    // its numerator and denominator: 10^1233 < 2^4096 < 10^1234 (1233 log2 10
    // = 4095.9), and 2^4095 has 4096 bits, 2^4096 has 4097.
    NumberParse big = ok("1e1233");
    BOOST_TEST(big.value.exact_text() == "1" + std::string(1233, '0'));
    BOOST_TEST(!big.value.is_double());
    NumberParse small = ok("1e-1233");
    BOOST_TEST(small.value.exact_text() == "1/1" + std::string(1233, '0'));
    BOOST_TEST(small.value.as_double() == 0.0);
    check_error("1e1234", "number too large");
    check_error("1e-1234", "number too large");
    check_error("1e100000", "number too large");
    BOOST_TEST(ok("0x1p4095").value.exact_text().size() > 1200u);
    check_error("0x1p4096", "number too large");
    check_error("0x1p-4096", "number too large");
    BOOST_TEST(ok("0x1p-4095").ok);
    // Leading zeros and factors that cancel do not count: lowest terms.
    BOOST_TEST(ok("0" + std::string(5000, '0') + "5").value.exact_text() == "5");
    BOOST_TEST(ok("1" + std::string(1300, '0') + "/1" + std::string(1300, '0')).value.exact_text() == "1");
}

BOOST_AUTO_TEST_CASE(every_error_kind) {
    check_error("", "empty");
    check_error("nan", "NaN");
    check_error("-NaN", "NaN");
    check_error("nan(0x1)", "NaN");
    check_error("inf", "infinity");
    check_error("-Infinity", "infinity");
    check_error("+INF", "infinity");
    check_error("abc", "not a number");
    check_error("--1", "not a number");
    check_error("+", "sign without a number");
    check_error("-", "sign without a number");
    check_error(".", "no digits");
    check_error("1.5x", "unexpected 'x' at position 4");
    check_error("1..2", "unexpected '.' at position 3");
    check_error("1 2", "unexpected ' ' at position 2");
    check_error("1e", "missing exponent digits");
    check_error("1e+", "missing exponent digits");
    check_error("1ex", "unexpected 'x' at position 3");
    check_error("0x", "no hexadecimal digits");
    check_error("0xg", "unexpected 'g' at position 3");
    check_error("0x1p", "missing exponent digits");
    check_error("0x1.8e3p", "missing exponent digits");
    check_error("0x1q", "unexpected 'q'");
    check_error("1/0", "division by zero");
    check_error("-5/000", "division by zero");
    check_error("1/", "missing denominator");
    check_error("/2", "not a number");
    check_error("1/-2", "denominator must be an unsigned integer");
    check_error("1/2/3", "unexpected '/' at position 4");
    check_error("1.5/2", "unexpected '.' at position 2");
    check_error("0x1/2", "unexpected '/'");
    check_error("1/2x", "unexpected 'x' at position 4");
    check_error(std::string("1\0", 2), "byte 0x00 at position 2");
    check_error("1\xc3\xa9", "byte 0xc3 at position 2");
    // The length limit: max_number_chars characters are accepted, one more is not.
    // (Leading zeros keep the value small: the bit limit is tested above.)
    std::string longest = std::string(alhazen::max_number_chars - 1, '0') + "7";
    NumberParse p = ok(longest);
    BOOST_TEST(p.value.exact_text() == "7");
    check_error(longest + "7", "number too long (more than 100000 characters)");
}

// Random doubles: "%a" and the exact decimal expansion "%.1100e" both parse
// to a Number that is exactly that double.
BOOST_AUTO_TEST_CASE(random_doubles_round_trip_exactly) {
    std::mt19937_64 rng(alhazen_test::test_seed("random_doubles_round_trip_exactly", 20240601));
    const long n = alhazen_test::iterations(2000);
    char buf[1300];
    for (long i = 0; i < n; ++i) {
        double d;
        std::uint64_t bits = rng();
        std::memcpy(&d, &bits, sizeof d);
        if (!std::isfinite(d)) continue;
        std::snprintf(buf, sizeof buf, "%a", d);
        NumberParse h = ok(buf);
        BOOST_TEST(h.value.is_double());
        BOOST_TEST(h.value.as_double() == d);
        std::snprintf(buf, sizeof buf, "%.1100e", d);
        NumberParse e = ok(buf);
        BOOST_TEST(e.value.is_double());
        BOOST_TEST(e.value.as_double() == d);
        BOOST_TEST(e.value.exact_text() == h.value.exact_text());
    }
}

// Random short decimals: the nearest double agrees with glibc's correctly
// rounded strtod, and is_double agrees with an independent test: the value
// is a double iff strtod's result converts back (exactly, via GMP) to the
// same rational.
BOOST_AUTO_TEST_CASE(random_decimals_agree_with_strtod) {
    std::mt19937_64 rng(alhazen_test::test_seed("random_decimals_agree_with_strtod", 77));
    const long n = alhazen_test::iterations(3000);
    for (long i = 0; i < n; ++i) {
        std::string text = (rng() & 1) ? "-" : "";
        int digits = 1 + static_cast<int>(rng() % 25);
        for (int k = 0; k < digits; ++k) text.push_back(static_cast<char>('0' + rng() % 10));
        int exp10 = static_cast<int>(rng() % 700) - 350;
        if (rng() % 4 == 0) exp10 = static_cast<int>(rng() % 20) - 10;
        text += "e" + std::to_string(exp10);
        double ref = std::strtod(text.c_str(), nullptr);
        if (!std::isfinite(ref)) continue;
        NumberParse p = ok(text);
        BOOST_TEST_INFO("text: " << text);
        BOOST_TEST(p.value.as_double() == ref);
        // Exact comparison of the rational with the double ref.
        mpq_class exact(p.value.exact_text(), 10);
        mpq_class as_q(ref);  // GMP converts a double exactly
        BOOST_TEST(p.value.is_double() == (exact == as_q));
    }
}

// Random dyadic rationals m / 2^k: is_double agrees with the brief's
// characterisation (odd part of the numerator fits 53 bits, and the
// exponent is within the binary64 range including subnormals).
BOOST_AUTO_TEST_CASE(random_dyadics_is_double_characterisation) {
    std::mt19937_64 rng(alhazen_test::test_seed("random_dyadics_is_double_characterisation", 5));
    const long n = alhazen_test::iterations(3000);
    for (long i = 0; i < n; ++i) {
        unsigned bits = 1 + static_cast<unsigned>(rng() % 60);
        mpz_class m(static_cast<unsigned long>((rng() >> (64 - bits)) | 1u));  // odd, <= bits bits
        long k = static_cast<long>(rng() % 2300) - 1150;  // value m * 2^k
        std::string text = m.get_str(10) + (k >= 0 ? "" : "/" + pow2_text(static_cast<unsigned>(-k)));
        if (k > 0) text = mpz_class(m << static_cast<unsigned>(k)).get_str(10);
        NumberParse p = ok(text);
        // m * 2^k with m odd of L bits is binary64 iff L <= 53, k >= -1074 and
        // the top bit 2^(k+L-1) <= 2^1023.
        long len = static_cast<long>(mpz_sizeinbase(m.get_mpz_t(), 2));
        bool expected = len <= 53 && k >= -1074 && k + len - 1 <= 1023;
        BOOST_TEST_INFO("m=" << m.get_str() << " k=" << k);
        BOOST_TEST(p.value.is_double() == expected);
        if (expected) BOOST_TEST(p.value.as_double() == std::ldexp(m.get_d(), static_cast<int>(k)));
    }
}

// ------------------------------------------------------------------------
// NumberMode::binary64.  Oracles: glibc's strtod (correctly rounded for
// decimal and hexadecimal text, ties to even, subnormals, ERANGE with an
// infinity on overflow) and MPFR (mpfr_set_q at 53 bits in the binary64
// exponent range, then mpfr_subnormalize) for p/q; exact decimal texts of
// midpoints are built with GMP in the test.  Never the parser itself.

namespace {

using alhazen::NumberMode;

NumberParse b64(const std::string& text) { return parse_number(text, NumberMode::binary64); }

// strtod's value of `text`, with +0 for -0 (the library's -0 is +0); sets
// overflow when strtod returns an infinity.
double strtod_oracle(const std::string& text, bool& overflow) {
    const double d = std::strtod(text.c_str(), nullptr);
    overflow = std::isinf(d);
    return d + 0.0;
}

// The correctly rounded binary64 value of q by MPFR; overflow when it is an infinity.
double mpfr_oracle(const mpq_class& q, bool& overflow) {
    const mpfr_exp_t emin = mpfr_get_emin(), emax = mpfr_get_emax();
    mpfr_set_emin(-1073);
    mpfr_set_emax(1024);
    mpfr_t x;
    mpfr_init2(x, 53);
    int t = mpfr_set_q(x, q.get_mpq_t(), MPFR_RNDN);
    t = mpfr_subnormalize(x, t, MPFR_RNDN);
    (void)t;
    const double d = mpfr_get_d(x, MPFR_RNDN);
    mpfr_clear(x);
    mpfr_set_emin(emin);
    mpfr_set_emax(emax);
    overflow = std::isinf(d);
    return d + 0.0;
}

// The exact decimal text of n / 10^k (k >= 0).
std::string decimal_text(mpz_class n, long k) {
    std::string sign = n < 0 ? "-" : "";
    n = abs(n);
    std::string digits = n.get_str(10);
    if (k == 0) return sign + digits;
    if (static_cast<long>(digits.size()) <= k) digits = std::string(static_cast<std::size_t>(k) - digits.size() + 1, '0') + digits;
    digits.insert(digits.size() - static_cast<std::size_t>(k), ".");
    return sign + digits;
}

// The exact decimal text of the dyadic q = m / 2^k (k >= 0): m 5^k / 10^k.
std::string dyadic_decimal(const mpq_class& q) {
    const mpz_class& den = q.get_den();
    const long k = static_cast<long>(mpz_sizeinbase(den.get_mpz_t(), 2)) - 1;
    BOOST_REQUIRE(den == (mpz_class(1) << static_cast<mp_bitcnt_t>(k)));
    mpz_class five;
    mpz_ui_pow_ui(five.get_mpz_t(), 5, static_cast<unsigned long>(k));
    return decimal_text(q.get_num() * five, k);
}

void check_b64_text(const std::string& text) {
    bool overflow = false;
    const double ref = strtod_oracle(text, overflow);
    const NumberParse p = b64(text);
    BOOST_TEST_INFO("text: " << text.substr(0, 80) << " error: " << p.error);
    if (overflow) {
        BOOST_TEST(!p.ok);
        BOOST_TEST(p.error.find("overflows binary64") != std::string::npos);
        return;
    }
    BOOST_TEST_REQUIRE(p.ok);
    BOOST_TEST(p.value.is_double());
    const double got = p.value.as_double();
    BOOST_TEST(std::memcmp(&ref, &got, sizeof ref) == 0);
}

void check_b64_rational(const mpq_class& q) {
    bool overflow = false;
    const double ref = mpfr_oracle(q, overflow);
    const std::string text = q.get_num().get_str(10) + "/" + q.get_den().get_str(10);
    const NumberParse p = b64(text);
    BOOST_TEST_INFO("text: " << text.substr(0, 80) << " error: " << p.error);
    if (overflow) {
        BOOST_TEST(!p.ok);
        BOOST_TEST(p.error.find("overflows binary64") != std::string::npos);
        return;
    }
    BOOST_TEST_REQUIRE(p.ok);
    BOOST_TEST(p.value.is_double());
    const double got = p.value.as_double();
    BOOST_TEST(std::memcmp(&ref, &got, sizeof ref) == 0);
}

double random_double(std::mt19937_64& rng) {
    std::uint64_t bits = rng() & 0x7fefffffffffffffULL;  // finite, positive
    if (rng() % 4 == 0) bits &= 0x000fffffffffffffULL;  // subnormal
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
}

}  // namespace

BOOST_AUTO_TEST_CASE(binary64_mode_by_hand) {
    auto is = [](const std::string& text, double expected) {
        const NumberParse p = b64(text);
        BOOST_TEST_INFO("text: " << text << " error: " << p.error);
        BOOST_TEST_REQUIRE(p.ok);
        BOOST_TEST(p.value.is_double());
        BOOST_TEST(p.value.as_double() == expected);
        BOOST_TEST(std::signbit(p.value.as_double()) == std::signbit(expected));
    };
    is("0.1", 0x1.999999999999ap-4);            // exact mode: 1/10, not a double
    is("1.2299020657879887", 1.2299020657879887);  // a repr() output reads back as its double
    is("-2.5E+7", -2.5e7);
    is("0x1.8p+1", 3.0);
    is("1/3", 0x1.5555555555555p-2);            // 1/3 = 0x1.5555...p-2, rounded down
    is("2/3", 0x1.5555555555555p-1);            // 0x1.5555...5|55.. rounds down
    is("-1/10", -0x1.999999999999ap-4);
    is("9007199254740993", 9007199254740992.0);  // tie 2^53 + 1, to even
    is("9007199254740995", 9007199254740996.0);
    is("1e-400", 0.0);                          // below half the least subnormal: +0
    is("-1e-400", 0.0);                         // -0 is +0
    is("-0", 0.0);
    is("1e-400000", 0.0);                       // no exponent limit in binary64 mode
    is("0x1p-4000000000", 0.0);
    is("0x1p-1075", 0.0);                       // tie between 0 and 2^-1074, to even
    is("0x3p-1075", 0x1p-1073);                 // 1.5 * 2^-1074: tie, to even (2 * 2^-1074)
    is("0x1.0000000000001p-1075", 0x1p-1074);   // just above the tie
    is("1/" + pow2_text(1074), 0x1p-1074);
    is("3/" + pow2_text(1075), 0x1p-1073);
    is("0x1.fffffffffffff7ffffp+1023", DBL_MAX);
    // A decimal far longer than 19 digits (fast_float's big-integer path).
    is("0." + std::string(700, '0') + "1e700", 0.1);
    // The exact-mode limit max_number_bits does not apply: the result is one double.
    is("1/" + pow2_text(5000), 0.0);
    is(pow2_text(1000) + "/" + pow2_text(5000), 0.0);
    is("3" + std::string(1500, '0') + "/" + "1" + std::string(1500, '0'), 3.0);
}

BOOST_AUTO_TEST_CASE(binary64_mode_overflow_is_an_error) {
    const mpz_class two1024 = mpz_class(1) << 1024, half_ulp = mpz_class(1) << 970;
    const std::string threshold = mpz_class(two1024 - half_ulp).get_str(10);      // rounds to infinity (tie, to even)
    const std::string below = mpz_class(two1024 - half_ulp - 1).get_str(10);      // rounds to DBL_MAX
    for (const std::string& t : {std::string("1e309"), std::string("-1e309"), threshold, "-" + threshold,
                                std::string("0x1p1024"), std::string("0x1.fffffffffffff8p+1023"),
                                std::string("1e400000"), std::string("0x1p+4000000000"), "1" + std::string(400, '0') + "/3",
                                threshold + "/1"}) {
        const NumberParse p = b64(t);
        BOOST_TEST_INFO("text: " << t.substr(0, 40));
        BOOST_TEST(!p.ok);
        BOOST_TEST(p.error.find("the value overflows binary64") == 0u);  // the reason only: the reader names the field
        bool overflow = false;
        if (t.find('/') == std::string::npos) {
            (void)strtod_oracle(t, overflow);
            BOOST_TEST(overflow);  // strtod agrees that it overflows
        }
    }
    const NumberParse p = b64(below);
    BOOST_TEST_REQUIRE(p.ok);
    BOOST_TEST(p.value.as_double() == DBL_MAX);
    const NumberParse m = b64("-" + below);
    BOOST_TEST_REQUIRE(m.ok);
    BOOST_TEST(m.value.as_double() == -DBL_MAX);
}

BOOST_AUTO_TEST_CASE(binary64_mode_errors_are_the_exact_modes) {
    // The grammar is the same: a syntax error has the same message in both modes.
    for (const char* t : {"", "abc", "1e", "1.2.3", "0x", "0x1p", "--1", "+", "1/0", "1/-2", "/2", "1e+",
                          "nan", "-inf", "Infinity", "1,5", "0x1.8q3", "12abc", ".", "1/2/3", "1e5x"}) {
        const NumberParse e = parse_number(t), b = b64(t);
        BOOST_TEST_INFO("text: '" << t << "' exact: " << e.error << " binary64: " << b.error);
        BOOST_TEST(!e.ok);
        BOOST_TEST(!b.ok);
        BOOST_TEST(e.error == b.error);
    }
    const NumberParse tl = b64(std::string(alhazen::max_number_chars + 1, '1'));
    BOOST_TEST(!tl.ok);
    BOOST_TEST(tl.error.find("too long") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(binary64_mode_random_decimals_agree_with_strtod) {
    std::mt19937_64 rng(alhazen_test::test_seed("binary64_mode_random_decimals_agree_with_strtod", 4242));
    const long n = alhazen_test::iterations(20000);
    for (long i = 0; i < n; ++i) {
        std::string text = (rng() % 3 == 0) ? "-" : (rng() % 8 == 0 ? "+" : "");
        const int kind = static_cast<int>(rng() % 8);
        int digits = 1 + static_cast<int>(rng() % (kind == 0 ? 800 : 25));
        std::string d;
        for (int k = 0; k < digits; ++k) d.push_back(static_cast<char>('0' + rng() % 10));
        if (rng() % 2) d.insert(rng() % (d.size() + 1), ".");
        if (d == ".") d = "0.5";
        text += d;
        if (rng() % 3) {
            int exp10 = static_cast<int>(rng() % 700) - 350;
            if (kind == 1) exp10 = 290 + static_cast<int>(rng() % 30);    // near overflow
            if (kind == 2) exp10 = -300 - static_cast<int>(rng() % 50);   // subnormal range
            text += (rng() % 2 ? "e" : "E") + std::to_string(exp10);
        }
        check_b64_text(text);
    }
}

BOOST_AUTO_TEST_CASE(binary64_mode_halfway_cases) {
    // The exact midpoint of two adjacent doubles rounds to the even one;
    // just above and just below it round up and down.  Checked against the
    // parity rule by hand and against strtod; decimal and hexadecimal text.
    std::mt19937_64 rng(alhazen_test::test_seed("binary64_mode_halfway_cases", 99));
    const long n = alhazen_test::iterations(1500);
    for (long i = 0; i < n; ++i) {
        double a = random_double(rng);
        if (i == 0) a = DBL_MAX;
        if (i == 1) a = 0.0;
        if (i == 2) a = std::numeric_limits<double>::denorm_min();
        if (i == 3) a = 0x1p-1022 - 0x1p-1074;  // largest subnormal
        const double b = std::nextafter(a, INFINITY);
        const mpq_class qa(a), qb = std::isinf(b) ? mpq_class(mpz_class(1) << 1024) : mpq_class(b);
        const mpq_class mid = (qa + qb) / 2;
        std::uint64_t abits;
        std::memcpy(&abits, &a, sizeof abits);
        const double even = (abits & 1) ? b : a;
        const std::string mid_text = dyadic_decimal(mid);
        // Just above / below: the midpoint's last digit position, 6 places further.
        const long k = static_cast<long>(mid_text.size() - mid_text.find('.') - 1);
        mpz_class scaled;
        mpz_ui_pow_ui(scaled.get_mpz_t(), 10, static_cast<unsigned long>(k + 6));
        mpq_class mid_scaled = mid * mpq_class(scaled);
        mid_scaled.canonicalize();
        BOOST_REQUIRE(mid_scaled.get_den() == 1);
        const std::string above = decimal_text(mid_scaled.get_num() + 1, k + 6);
        const std::string below = decimal_text(mid_scaled.get_num() - 1, k + 6);
        for (const std::string& t : {mid_text, above, below}) check_b64_text(t);
        for (const std::string& t : {mid_text, above, below}) check_b64_text("-" + t);
        const NumberParse pm = b64(mid_text);
        if (std::isinf(even)) {
            BOOST_TEST(!pm.ok);  // the midpoint between DBL_MAX and 2^1024 rounds to infinity
        } else {
            BOOST_TEST_REQUIRE(pm.ok);
            BOOST_TEST(pm.value.as_double() == even);
            const NumberParse pa = b64(above), pb = b64(below);
            BOOST_TEST_REQUIRE(pb.ok);
            BOOST_TEST(pb.value.as_double() == a);
            if (!std::isinf(b)) {
                BOOST_TEST_REQUIRE(pa.ok);
                BOOST_TEST(pa.value.as_double() == b);
            }
        }
        // The same midpoint as a hexadecimal float and as p/q.
        char hex[64];
        std::snprintf(hex, sizeof hex, "%a", a);
        if (a != 0.0 && !std::isinf(b)) {
            const mpq_class scaled_mid = mid;
            check_b64_rational(scaled_mid);
        }
        check_b64_text(hex);
    }
}

BOOST_AUTO_TEST_CASE(binary64_mode_random_hex_floats_agree_with_strtod) {
    std::mt19937_64 rng(alhazen_test::test_seed("binary64_mode_random_hex_floats_agree_with_strtod", 5));
    const long n = alhazen_test::iterations(5000);
    static const char hexd[] = "0123456789abcdef";
    for (long i = 0; i < n; ++i) {
        std::string text = (rng() % 2) ? "-0x" : "0x";
        const int digits = 1 + static_cast<int>(rng() % 40);
        for (int k = 0; k < digits; ++k) text.push_back(hexd[rng() % 16]);
        if (rng() % 2) text.insert(3 + rng() % static_cast<unsigned>(digits), ".");
        if (text.back() == '.') text += "8";
        text += "p" + std::to_string(static_cast<int>(rng() % 2300) - 1150);
        check_b64_text(text);
    }
}

BOOST_AUTO_TEST_CASE(binary64_mode_random_rationals_agree_with_mpfr) {
    std::mt19937_64 rng(alhazen_test::test_seed("binary64_mode_random_rationals_agree_with_mpfr", 17));
    gmp_randclass gr(gmp_randinit_default);
    gr.seed(static_cast<unsigned long>(rng()));
    const long n = alhazen_test::iterations(4000);
    for (long i = 0; i < n; ++i) {
        const unsigned long pb = 1 + rng() % 1200, qb = 1 + rng() % 1200;
        mpz_class p = gr.get_z_bits(pb), q = gr.get_z_bits(qb);
        if (q == 0) q = 1;
        if (rng() % 2) p = -p;
        // Ties: p / q with q a power of two and p odd just beyond 53 bits.
        if (rng() % 8 == 0) {
            p = (mpz_class(1) << 53) + 1 + 2 * mpz_class(static_cast<unsigned long>(rng() % 1000));
            q = mpz_class(1) << static_cast<mp_bitcnt_t>(rng() % 1200);
        }
        mpq_class v(p, q);
        v.canonicalize();
        check_b64_rational(v);
    }
}
