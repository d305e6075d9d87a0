// Tests of the allocation-free binary64 reader core::read_binary64
// (src/core/number_parse.cpp, "Fast path"): it gives a value only when the
// text is exactly that binary64 value (exact mode) or, for decimals under
// --numbers double, fast_float's correctly rounded value; everything else
// is deferred to the exact parser (false), never rounded silently.
//
// Expected values are derived by hand (0x1.8p+1 = 3, 0x1.fffffffffffffp+0 =
// 2 - 2^-52, 0x1p-1074 the smallest subnormal, ...) and checked against
// <cfloat> constants and std::ldexp, or come from independent oracles:
// glibc's printf("%a") (exact) for random bit patterns, the FPU's inexact /
// underflow / overflow flags of std::ldexp for random dyadic values, and
// glibc's strtod (correctly rounded) for decimals.  Whenever the reader
// declines, parse_number must still give the documented result or error
// message (written out by hand from the grammar in docs/cli.md, "Numbers").
#define BOOST_TEST_MODULE binary64_reader
#include <boost/test/unit_test.hpp>

#include <cfenv>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "alhazen/types.hpp"
#include "core/number_text.hpp"

using alhazen::NumberMode;
using alhazen::core::read_binary64;

namespace {

std::uint64_t bits_of(double d) {
    std::uint64_t b;
    std::memcpy(&b, &d, sizeof b);
    return b;
}

// The reader accepts `text` in both modes (a hex float) or in `mode`, with
// exactly the bits of `want`; parse_number agrees.
void accepts(const std::string& text, double want, NumberMode mode) {
    BOOST_TEST_CONTEXT("text " << text) {
        double d = -1.0;
        BOOST_TEST_REQUIRE(read_binary64(text, mode, d));
        BOOST_TEST(bits_of(d) == bits_of(want));
        const alhazen::NumberParse p = alhazen::parse_number(text, mode);
        BOOST_TEST_REQUIRE(p.ok);
        BOOST_TEST(p.value.is_double());
        BOOST_TEST(bits_of(p.value.as_double()) == bits_of(want));
    }
}

void accepts_hex(const std::string& text, double want) {
    accepts(text, want, NumberMode::exact);
    accepts(text, want, NumberMode::binary64);
}

// The reader declines `text` in `mode`.
void declines(const std::string& text, NumberMode mode) {
    double d = 0.0;
    BOOST_TEST(!read_binary64(text, mode, d), "text " << text);
}

std::string error_of(const std::string& text, NumberMode mode = NumberMode::exact) {
    const alhazen::NumberParse p = alhazen::parse_number(text, mode);
    BOOST_TEST(!p.ok, "text " << text);
    return p.error;
}

}  // namespace

BOOST_AUTO_TEST_CASE(hex_values_by_hand) {
    accepts_hex("0x1p+0", 1.0);
    accepts_hex("0x1.8p+1", 3.0);      // 1.5 * 2
    accepts_hex("-0x1.8p+1", -3.0);
    accepts_hex("+0x1p-1", 0.5);
    accepts_hex("0X1P+3", 8.0);
    accepts_hex("0x1p3", 8.0);
    accepts_hex("0x1p-0", 1.0);
    accepts_hex("0xAp0", 10.0);
    accepts_hex("0xa.8p0", 10.5);      // 10 + 8/16
    accepts_hex("0x.8p1", 1.0);        // 1/2 * 2
    accepts_hex("0x8.p-3", 1.0);
    accepts_hex("0x10", 16.0);         // no exponent
    accepts_hex("0x0000000000000000001p0", 1.0);  // leading zeros are not significant
    accepts_hex("0x0.0001p16", 1.0);   // 16^-4 * 2^16
    accepts_hex("0x1.000000000000000p+0", 1.0);   // 16 significant hex digits
    // 0x123456789abcde has 1 + 13*4 = 53 bits; two zero digits after it: * 2^8.
    accepts_hex("0x123456789abcde00", std::ldexp(static_cast<double>(0x123456789abcdeULL), 8));
    // 53 significant bits: 1.fffffffffffff = 2 - 2^-52.
    accepts_hex("0x1.fffffffffffffp+0", 2.0 - std::ldexp(1.0, -52));
    accepts_hex("-0x1.fffffffffffffp+0", -(2.0 - std::ldexp(1.0, -52)));
}

// The "%a" shape (one digit, '.', 8 to 15 digits, exponent) is read eight
// digits at a time: its boundaries, by hand.
BOOST_AUTO_TEST_CASE(hex_printf_shape_by_hand) {
    accepts_hex("0x1.00000001p+0", 1.0 + std::ldexp(1.0, -32));        // k = 8: 33 bits
    accepts_hex("0X1.00000001P+0", 1.0 + std::ldexp(1.0, -32));
    accepts_hex("0x1.fffffffffffff00p+0", 2.0 - std::ldexp(1.0, -52));  // k = 15, 53 bits
    accepts_hex("0x1.123456789abcdp-1", std::ldexp(static_cast<double>(0x1123456789abcdULL), -53));
    accepts_hex("0x0.123456789abcdp-1022", std::ldexp(static_cast<double>(0x123456789abcdULL), -1074));
    accepts_hex("0xA.BCDEF0123p+4", std::ldexp(static_cast<double>(0xABCDEF0123ULL), 4 - 36));
    accepts_hex("0x0.00000000p+5", 0.0);
    for (const char* t : {"0x1.000000000000001p+0",   // k = 15: 1 + 2^-60, 61 bits
                          "0xf.fffffffffffffp+0",     // 4 + 52 = 56 bits
                          "0x1.0000000g000000p+0",    // not a hex digit
                          "0x1.00000000p+1000000",    // exponent out of range
                          "0x1.00000000p+",           // no exponent digits
                          "0x1.0000.0000p+0", "0x1.00000000pp+0"})
        declines(t, NumberMode::exact);
    BOOST_TEST(error_of("0x1.0000000g000000p+0") == "unexpected 'g' at position 12");
}

BOOST_AUTO_TEST_CASE(hex_zeros_are_plus_zero) {
    for (const char* z : {"0x0p+0", "-0x0p+0", "+0x0", "0x0.000p-5", "-0x.0p0", "0x0p+100000", "0x0p-100000"}) {
        double d = -1.0;
        BOOST_TEST_REQUIRE(read_binary64(z, NumberMode::exact, d), z);
        BOOST_TEST(bits_of(d) == 0u, z);  // +0, never -0 (the exact parser's canonical 0)
        const alhazen::NumberParse p = alhazen::parse_number(z);
        BOOST_TEST(bits_of(p.value.as_double()) == 0u, z);
    }
}

BOOST_AUTO_TEST_CASE(hex_boundaries) {
    // Subnormals: the smallest (2^-1074) in two spellings, the largest
    // (2^-1022 - 2^-1074 = 0x0.fffffffffffffp-1022), and the smallest normal.
    accepts_hex("0x1p-1074", std::numeric_limits<double>::denorm_min());
    accepts_hex("0x0.0000000000001p-1022", std::numeric_limits<double>::denorm_min());
    accepts_hex("-0x1p-1074", -std::numeric_limits<double>::denorm_min());
    accepts_hex("0x0.fffffffffffffp-1022", DBL_MIN - std::numeric_limits<double>::denorm_min());
    accepts_hex("0x1p-1022", DBL_MIN);
    accepts_hex("0x1.8p-1073", 3 * std::numeric_limits<double>::denorm_min());  // 1.5 * 2^-1073 = 3 * 2^-1074
    // The largest finite value 0x1.fffffffffffffp+1023, and 2^1023.
    accepts_hex("0x1.fffffffffffffp+1023", DBL_MAX);
    accepts_hex("0x1p+1023", std::ldexp(1.0, 1023));
    accepts_hex("-0x1.fffffffffffffp+1023", -DBL_MAX);
    // Not binary64 values: declined in both modes (54 bits; 2^-1075; 1.5 * 2^-1074;
    // 2^1024; 4 - 2^-52 = 0x3.fffffffffffff (2 + 52 bits); 1 + 2^-56).
    for (const char* t : {"0x1.fffffffffffff8p+0", "0x1p-1075", "0x1.8p-1074", "0x1p+1024", "0x2p+1023",
                          "0x3.fffffffffffffp+0", "0x1.00000000000001p+0", "0x1.fffffffffffff8p+1023"})
        for (NumberMode m : {NumberMode::exact, NumberMode::binary64}) declines(t, m);
    // More than 16 significant hex digits: declined even when the value is
    // a double (the exact parser decides: 1.0 exactly).
    declines("0x1.0000000000000000p+0", NumberMode::exact);
    {
        const alhazen::NumberParse p = alhazen::parse_number("0x1.0000000000000000p+0");
        BOOST_TEST(p.ok);
        BOOST_TEST(p.value.is_double());
        BOOST_TEST(p.value.as_double() == 1.0);
    }
    // What the exact parser then gives (by hand): 2 - 2^-53 is the rational
    // (2^54 - 1) / 2^53, not a double; under --numbers double it is the tie
    // between 2 - 2^-52 (odd last bit) and 2 (even), so 2.
    {
        const alhazen::NumberParse p = alhazen::parse_number("0x1.fffffffffffff8p+0");
        BOOST_TEST(p.ok);
        BOOST_TEST(!p.value.is_double());
        BOOST_TEST(p.value.exact_text() == "18014398509481983/9007199254740992");
        const alhazen::NumberParse q = alhazen::parse_number("0x1.fffffffffffff8p+0", NumberMode::binary64);
        BOOST_TEST(q.ok);
        BOOST_TEST(q.value.as_double() == 2.0);
    }
    // 2^1024 under --numbers double: the overflow error, unchanged.
    BOOST_TEST(error_of("0x1p+1024", NumberMode::binary64).rfind("the value overflows binary64", 0) == 0);
}

BOOST_AUTO_TEST_CASE(exponent_limits_and_malformed_input) {
    // |exponent| <= 100000 is read; beyond it the exact parser's error.
    declines("0x1p+100001", NumberMode::exact);
    BOOST_TEST(error_of("0x1p+100001") == "exponent out of range (the limit is |exponent| <= 100000)");
    BOOST_TEST(error_of("0x0p+100001") == "exponent out of range (the limit is |exponent| <= 100000)");
    declines("0x1p+100000", NumberMode::exact);  // 2^100000: a rational, and too large
    BOOST_TEST(error_of("0x1p+100000").rfind("number too large", 0) == 0);
    declines("0x1p-100000", NumberMode::exact);
    // Malformed: declined, and the messages are the exact parser's (by hand
    // from its grammar: positions are 1-based, counted in the field).
    for (const char* t : {"", "-", "+", "0x", "0xg", "0x1p", "0x1p+", "0x1.8p+1.5", "0x.p1", "0x1q", "--1", "+-1",
                          "0x1p+1e", "0x1.2.3", "0x-1", "0x1p++1", "1/0", "1e", "1.2.3", ".", "nan", "inf"})
        for (NumberMode m : {NumberMode::exact, NumberMode::binary64}) declines(t, m);
    BOOST_TEST(error_of("") == "empty field");
    BOOST_TEST(error_of("-") == "a sign without a number");
    BOOST_TEST(error_of("0x") == "no hexadecimal digits after 0x");
    BOOST_TEST(error_of("0xg") == "unexpected 'g' at position 3");
    BOOST_TEST(error_of("0x1p") == "missing exponent digits");
    BOOST_TEST(error_of("0x1p+") == "missing exponent digits");
    BOOST_TEST(error_of("0x1.8p+1.5") == "unexpected '.' at position 9");
    BOOST_TEST(error_of("0x1q") == "unexpected 'q' at position 4");
    BOOST_TEST(error_of("1/0") == "division by zero");
    BOOST_TEST(error_of("nan") == "NaN is not a finite number");
    BOOST_TEST(error_of("-inf", NumberMode::binary64) == "infinity is not a finite number");
    // A field longer than max_number_chars is declined (the exact parser's "too long").
    declines("0x1" + std::string(alhazen::max_number_chars, '0') + "p0", NumberMode::exact);
}

BOOST_AUTO_TEST_CASE(decimals_in_exact_mode) {
    // Exactly binary64 values: M 10^-k with 5^k | M, or M 10^k fitting 64 bits.
    accepts("2", 2.0, NumberMode::exact);
    accepts("-2", -2.0, NumberMode::exact);
    accepts("0.5", 0.5, NumberMode::exact);
    accepts("0.0625", 0.0625, NumberMode::exact);  // 625 / 10^4 = 1 / 16
    accepts("1.25e2", 125.0, NumberMode::exact);
    accepts(".5", 0.5, NumberMode::exact);
    accepts("5.", 5.0, NumberMode::exact);
    accepts("1e19", 1e19, NumberMode::exact);      // 2^19 5^19, 5^19 < 2^53
    accepts("9007199254740992", 9007199254740992.0, NumberMode::exact);  // 2^53
    accepts("00012", 12.0, NumberMode::exact);
    double z = -1.0;
    BOOST_TEST(read_binary64("-0.0", NumberMode::exact, z));
    BOOST_TEST(bits_of(z) == 0u);
    // Not binary64 values (0.1 = 1/10; 2^53 + 1): declined, rationals for the exact parser.
    for (const char* t : {"0.1", "9007199254740993", "0.3", "1e-400", "1/3"}) declines(t, NumberMode::exact);
    BOOST_TEST(alhazen::parse_number("9007199254740993").value.exact_text() == "9007199254740993");
    BOOST_TEST(!alhazen::parse_number("0.1").value.is_double());
}

BOOST_AUTO_TEST_CASE(decimals_in_binary64_mode) {
    // Correctly rounded, ties to even (values by hand / <cfloat>).
    accepts("0.1", 0x1.999999999999ap-4, NumberMode::binary64);
    accepts("-0.1", -0x1.999999999999ap-4, NumberMode::binary64);
    accepts("1.7976931348623157e308", DBL_MAX, NumberMode::binary64);
    accepts("4.9406564584124654e-324", std::numeric_limits<double>::denorm_min(), NumberMode::binary64);
    // 2^-1075 = 2.4703282292062327208...e-324 is the tie between 0 and 2^-1074.
    accepts("2.4703282292062328e-324", std::numeric_limits<double>::denorm_min(), NumberMode::binary64);
    accepts("2.4703282292062327e-324", 0.0, NumberMode::binary64);
    accepts("9007199254740993", 9007199254740992.0, NumberMode::binary64);  // tie 2^53 + 1: even 2^53
    accepts("1e-400", 0.0, NumberMode::binary64);
    // Beyond DBL_MAX + half an ulp: declined, and the overflow error.
    declines("1.7976931348623159e308", NumberMode::binary64);
    BOOST_TEST(error_of("1.7976931348623159e308", NumberMode::binary64).rfind("the value overflows binary64", 0) == 0);
    // Against glibc's strtod (correctly rounded) on random decimal texts.
    std::mt19937_64 rng(7);
    for (int i = 0; i < 20000; ++i) {
        char t[64];
        std::uint64_t b = rng();
        double v;
        std::memcpy(&v, &b, sizeof v);
        if (!std::isfinite(v)) continue;
        std::snprintf(t, sizeof t, "%.*e", static_cast<int>(rng() % 20), std::fabs(v));
        const double want = std::strtod(t, nullptr);
        double d = 0.0;
        if (std::isinf(want)) {  // e.g. "2e+308": the overflow error's case
            BOOST_TEST_REQUIRE(!read_binary64(t, NumberMode::binary64, d), t);
            continue;
        }
        BOOST_TEST_REQUIRE(read_binary64(t, NumberMode::binary64, d), t);
        BOOST_TEST_REQUIRE(bits_of(d) == bits_of(want), t);
    }
}

// Random bit patterns written by printf("%a") (exact) read back bit for bit.
BOOST_AUTO_TEST_CASE(random_doubles_via_printf) {
    std::mt19937_64 rng(11);
    for (int i = 0; i < 100000; ++i) {
        std::uint64_t b = rng();
        if (i % 4 == 0) b &= 0x800FFFFFFFFFFFFFULL;  // subnormals (and zeros)
        double v;
        std::memcpy(&v, &b, sizeof v);
        if (!std::isfinite(v)) continue;
        char t[64];
        std::snprintf(t, sizeof t, "%a", v);
        double d = 1.0;
        BOOST_TEST_REQUIRE(read_binary64(t, NumberMode::exact, d), t);
        BOOST_TEST_REQUIRE(bits_of(d) == bits_of(v == 0 ? 0.0 : v), t);
    }
}

// Random dyadic values m 2^e (m of 1 to 64 bits): accepted exactly when
// std::ldexp computes m 2^e with no inexact, underflow or overflow flag
// (the FPU's own verdict on being a binary64 value), and then equal to it.
BOOST_AUTO_TEST_CASE(random_dyadics_never_rounded) {
    std::mt19937_64 rng(13);
    int accepted = 0, declined = 0;
    for (int i = 0; i < 200000; ++i) {
        const int nbits = 1 + static_cast<int>(rng() % 64);
        std::uint64_t m = rng() >> (64 - nbits);
        m |= std::uint64_t(1) << (nbits - 1);
        if (m > (std::uint64_t(1) << 53) && (m & 1) == 0) m |= 1;  // keep it beyond 53 bits
        const int e = static_cast<int>(rng() % 2300) - 1150;
        char t[64];
        std::snprintf(t, sizeof t, "0x%llxp%+d", static_cast<unsigned long long>(m), e);
        // The FPU's verdict: m (<= 2^53 converts exactly; otherwise the value
        // is a double only if m's odd part fits, which ldexp of the exact
        // odd part decides the same way).
        std::uint64_t odd = m;
        int ee = e;
        while ((odd & 1) == 0) odd >>= 1, ++ee;
        bool exact = false;
        double want = 0;
        if (odd < (std::uint64_t(1) << 53)) {
            std::feclearexcept(FE_ALL_EXCEPT);
            want = std::ldexp(static_cast<double>(odd), ee);
            exact = !std::fetestexcept(FE_INEXACT | FE_UNDERFLOW | FE_OVERFLOW) && std::isfinite(want);
        }
        double d = 0.0;
        const bool got = read_binary64(t, NumberMode::exact, d);
        BOOST_TEST_REQUIRE(got == exact, t);
        if (got) {
            BOOST_TEST_REQUIRE(bits_of(d) == bits_of(want), t);
            ++accepted;
        } else {
            ++declined;
        }
    }
    BOOST_TEST(accepted > 10000);  // both outcomes are exercised
    BOOST_TEST(declined > 10000);
}

// Every digit position of the "%a" fraction (the 16-byte SSE2 reading and
// the two-group hex8 reading, by the field's length): a byte that is not a
// hex digit there makes the reader decline (the exact parser reports it);
// any hex digit there gives the value glibc's strtod reads (exact for these
// texts: at most 53 significant bits), in either case.
BOOST_AUTO_TEST_CASE(hex_fraction_digits_each_position) {
    const char bad[] = {'g', 'G', '/', ':', '@', '`', '.', '-', 'x', 'p', ' ', '\x7f', '\x80', '\xe6', '\xff'};
    const char good[] = "0123456789abcdefABCDEF";
    std::mt19937_64 rng(20261215);
    for (int i = 0; i < 400; ++i) {
        double v;
        const std::uint64_t b = (rng() & 0x800FFFFFFFFFFFFFULL) | (std::uint64_t{1 + rng() % 2046} << 52);
        std::memcpy(&v, &b, sizeof v);
        char t[64];
        std::snprintf(t, sizeof t, "%a", v);
        const std::string text = t;
        const std::size_t dot = text.find('.'), p = text.find('p');
        if (dot == std::string::npos) continue;
        for (std::size_t k = dot + 1; k < p; ++k) {
            for (char c : bad) {
                std::string m = text;
                m[k] = c;
                declines(m, NumberMode::exact);
                declines(m, NumberMode::binary64);
            }
            std::string m = text;
            m[k] = good[rng() % (sizeof good - 1)];
            accepts_hex(m, std::strtod(m.c_str(), nullptr));
        }
    }
}
